//! `grove learn` from the command line: the contract's output and errors.

use std::process::Command;

fn grove() -> Command {
    Command::new(env!("CARGO_BIN_EXE_grove"))
}

fn write(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("grove-learn-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

const FIGURE_9_3: &str = r#"{"good": [[0,1],[2,3],[1,0]], "bad": [[2,1,0,3]], "objects": {"0": "cup", "1": "sugar", "2": "tea", "3": "milk"}}"#;

fn last_line(out: &std::process::Output) -> String {
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .last()
        .unwrap_or_default()
        .to_string()
}

#[test]
fn prints_the_learned_tree_last() {
    let file = write("fig93.json", FIGURE_9_3);
    let out = grove().arg("learn").arg(&file).output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(last_line(&out), "(OR (AND 0 1) (THEN 2 3))");
    let tree = grove_framework::parse(&last_line(&out)).unwrap();
    assert_eq!(
        tree.to_string(),
        last_line(&out),
        "the notation reads back unchanged"
    );
}

#[test]
fn names_objects_on_request() {
    let file = write("fig93n.json", FIGURE_9_3);
    let out = grove()
        .args(["learn", "--objects"])
        .arg(&file)
        .output()
        .unwrap();
    assert!(out.status.success());
    assert_eq!(last_line(&out), "(OR (AND cup sugar) (THEN tea milk))");
}

#[test]
fn verify_lists_every_demonstration() {
    let file = write(
        "fig93v.yaml",
        "good: [[0, 1], [2, 3], [1, 0]]\nbad: [[2, 1, 0, 3]]\n",
    );
    let out = grove()
        .args(["learn", "--verify"])
        .arg(&file)
        .output()
        .unwrap();
    assert!(out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert_eq!(stdout.matches(": accepted").count(), 3, "{stdout}");
    assert_eq!(stdout.matches(": rejected").count(), 1, "{stdout}");
    assert_eq!(last_line(&out), "(OR (AND 0 1) (THEN 2 3))");
}

#[test]
fn the_ga_is_seeded() {
    let file = write("fig93g.json", FIGURE_9_3);
    let run = |seed: &str| {
        grove()
            .args([
                "learn",
                "--method",
                "ga",
                "--fitness",
                "corrected",
                "--seed",
                seed,
            ])
            .arg(&file)
            .output()
            .unwrap()
    };
    let (a, b) = (run("5"), run("5"));
    assert!(a.status.success(), "{}", String::from_utf8_lossy(&a.stderr));
    assert_eq!(last_line(&a), last_line(&b));
    assert!(
        grove_framework::parse(&last_line(&a)).is_ok(),
        "{}",
        last_line(&a)
    );
    assert!(
        a.stderr.is_empty(),
        "no progress line when stderr is not a terminal"
    );
}

#[test]
fn fails_clearly() {
    let conflict = write("conflict.json", r#"{"good": [[0,1]], "bad": [[0,1]]}"#);
    let out = grove().arg("learn").arg(&conflict).output().unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad demonstration #1"), "{err}");

    let malformed = write("malformed.json", r#"{"good": [[0,1]"#);
    let out = grove().arg("learn").arg(&malformed).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("malformed.json"));

    let repeated = write("repeated.yaml", "good: [[0, 1, 0]]\n");
    let out = grove().arg("learn").arg(&repeated).output().unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("more than once"));

    let missing = grove()
        .args(["learn", "/nonexistent/demos.json"])
        .output()
        .unwrap();
    assert!(!missing.status.success());
}
