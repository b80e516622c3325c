//! The task library folder: names, atomic files, corrupt files.

mod support;

use grove_dialogue::{check_name, Library, LibraryError};
use grove_framework::task;
use support::TempDir;

#[test]
fn store_reload_and_list() {
    let dir = TempDir::new("lib");
    let (mut library, problems) = Library::open(&dir.0).unwrap();
    assert!(library.is_empty() && problems.is_empty());
    let tree = task::parse("(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))").unwrap();
    let stored = library.store("Tea Time", &tree).unwrap();
    assert_eq!(stored.name, "tea_time");
    assert!(!stored.replaced);
    assert_eq!(stored.file, dir.0.join("tea_time.yaml"));
    let text = std::fs::read_to_string(&stored.file).unwrap();
    assert!(text.contains("name: \"tea_time\""), "{text}");
    let again = library.store("tea-time", &tree).unwrap();
    assert!(again.replaced);
    // No temporary file is left behind.
    let names: Vec<String> = std::fs::read_dir(&dir.0)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["tea_time.yaml"]);
    let (reloaded, problems) = Library::open(&dir.0).unwrap();
    assert!(problems.is_empty());
    assert_eq!(reloaded.get("tea time"), Some(&tree));
    assert_eq!(reloaded.len(), 1);
}

#[test]
fn bad_names_are_refused() {
    let dir = TempDir::new("names");
    let (mut library, _) = Library::open(&dir.0).unwrap();
    let tree = task::parse("(PLACE cup)").unwrap();
    for bad in ["", "../escape", "a/b", "c:\\x", "tea and cake", "dot.dot"] {
        let e = library.store(bad, &tree).unwrap_err();
        assert!(matches!(e, LibraryError::BadName { .. }), "{bad:?}: {e}");
        assert!(!e.to_string().contains('\n'));
    }
    assert!(!dir.0.exists(), "nothing was written");
    assert!(check_name("sandwich").is_ok());
}

#[test]
fn a_corrupt_file_is_named_and_the_others_load() {
    let dir = TempDir::new("corrupt");
    std::fs::create_dir_all(&dir.0).unwrap();
    std::fs::write(dir.0.join("good.yaml"), "name: good\ntree: (PLACE cup)\n").unwrap();
    std::fs::write(
        dir.0.join("broken.yaml"),
        "name: broken\ntree: (THEN (PLACE cup)\n",
    )
    .unwrap();
    std::fs::write(dir.0.join("garbage.yml"), "{{{{ not yaml").unwrap();
    std::fs::write(dir.0.join("nameless.json"), "{\"tree\": \"(PLACE tea)\"}").unwrap();
    // An interrupted write's temporary file, and files that are not tasks, are skipped.
    std::fs::write(dir.0.join(".good.yaml.tmp-42"), "name: good\ntr").unwrap();
    std::fs::write(dir.0.join("README.md"), "# my tasks").unwrap();
    let (library, problems) = Library::open(&dir.0).unwrap();
    let names: Vec<&str> = library.iter().map(|(n, _)| n).collect();
    assert_eq!(names, ["good", "nameless"]);
    let files: Vec<String> = problems
        .iter()
        .map(|p| p.file.file_name().unwrap().to_string_lossy().into_owned())
        .collect();
    assert_eq!(files, ["broken.yaml", "garbage.yml"]);
    for p in &problems {
        let line = p.to_string();
        assert!(!line.contains('\n'), "{line}");
        assert!(line.contains(&p.file.display().to_string()), "{line}");
    }
}
