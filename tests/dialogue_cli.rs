//! `grove parse`, `grove teach --script` and `grove tasks` as a user runs them.

use std::path::PathBuf;
use std::process::{Command, Output};

fn grove(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_grove"))
        .args(args)
        .env_remove("GROVE_LIBRARY")
        .output()
        .expect("the grove binary runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn fresh_dir(label: &str) -> PathBuf {
    let nanos = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos())
        .unwrap_or(0);
    let dir =
        std::env::temp_dir().join(format!("grove-cli-{label}-{}-{nanos}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

#[test]
fn parse_prints_the_tree_on_one_line() {
    let out = grove(&[
        "parse",
        "place the pink bar on the green leg while holding the yellow bar",
    ]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(
        text(&out.stdout),
        "(WHILE (PLACE pink_bar green_leg on) (HOLD yellow_bar))\n"
    );
}

#[test]
fn parse_refuses_with_one_line_naming_the_word() {
    let out = grove(&["parse", "place the cup and"]);
    assert!(!out.status.success());
    assert!(out.stdout.is_empty());
    let err = text(&out.stderr);
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("word 4 `and` (column 15)"), "{err}");

    let out = grove(&["parse", "the cup on the table"]);
    assert!(!out.status.success());
    assert!(text(&out.stderr).contains("word 1 `the`"));
}

#[test]
fn parse_yaml_and_library_names() {
    let out = grove(&[
        "parse",
        "--yaml",
        "Place the cup, then the sugar and the tea",
    ]);
    assert!(out.status.success());
    assert_eq!(
        text(&out.stdout),
        "tree: \"(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))\"\n"
    );

    let dir = fresh_dir("names");
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::write(dir.join("tea.yaml"), "name: tea\ntree: (PLACE tea)\n").unwrap();
    let lib = dir.to_string_lossy().into_owned();
    let out = grove(&["parse", "--library", &lib, "tea then place the cup"]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    assert_eq!(text(&out.stdout), "(THEN (PLACE tea) (PLACE cup))\n");
    // Without the library the name is unknown.
    let out = grove(&["parse", "tea then place the cup"]);
    assert!(!out.status.success());
    assert!(text(&out.stderr).contains("not a task I know"));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn teach_a_script_then_list_the_tasks() {
    let dir = fresh_dir("teach");
    std::fs::create_dir_all(&dir).unwrap();
    let script = dir.join("script.txt");
    std::fs::write(
        &script,
        "# table 4.3\nMake recipe.\nEKET\nPlace the green leg in front of you.\n\
         Place the blue leg onto the base.\nStore recipe.\n",
    )
    .unwrap();
    let lib = dir.join("library");
    let lib = lib.to_string_lossy().into_owned();
    let script = script.to_string_lossy().into_owned();
    let out = grove(&["teach", "--library", &lib, "--script", &script]);
    assert!(out.status.success(), "{}", text(&out.stderr));
    let stdout = text(&out.stdout);
    let lines: Vec<&str> = stdout.lines().collect();
    assert_eq!(
        lines,
        [
            "H: Make recipe.",
            "R: Ok, make recipe. What is the name of the recipe?",
            "H: EKET",
            "R: Ok, recipe for eket. Please start with the instructions.",
            "H: Place the green leg in front of you.",
            "R: Ok, place the green leg in front of you.",
            "((PLACE green_leg robot in+front+of): done in 5.7 s of simulated time (robot1 1))",
            "R: What's the next step?",
            "H: Place the blue leg onto the base.",
            "R: Ok, place the blue leg onto the base.",
            "((PLACE blue_leg base onto): done in 7.1 s of simulated time (robot1 1))",
            "R: What's the next step?",
            "H: Store recipe.",
            "R: Ok, recipe for eket is complete and stored.",
        ]
    );

    let out = grove(&["tasks", "--library", &lib]);
    assert!(out.status.success());
    assert_eq!(
        text(&out.stdout),
        "eket: (THEN (PLACE green_leg robot in+front+of) (PLACE blue_leg base onto))\n"
    );

    // A corrupt file is named, the good task still listed, and the exit code tells.
    std::fs::write(dir.join("library").join("broken.yaml"), "tree: (THEN\n").unwrap();
    let out = grove(&["tasks", "--library", &lib]);
    assert!(!out.status.success());
    assert!(text(&out.stdout).starts_with("eket: "));
    assert!(
        text(&out.stderr).contains("broken.yaml"),
        "{}",
        text(&out.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
