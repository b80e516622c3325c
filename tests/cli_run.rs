//! The `grove run` / `grove show` command lines, as outside programs use them (CONTRACTS.md).

use std::process::Command;

fn grove(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_grove"))
        .args(args)
        .output()
        .expect("grove runs")
}

#[test]
fn run_json_prints_one_state_change_per_line() {
    let tree = "(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))";
    let out = grove(&[
        "run", "--task", tree, "--robots", "2", "--seed", "3", "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let mut states = 0;
    let mut done_leaves = std::collections::BTreeSet::new();
    for line in stdout.lines() {
        let v: serde_json::Value = serde_json::from_str(line).expect("every line is JSON");
        assert!(
            v["t"].is_number() && v["agent"].is_string() && v["path"].is_array(),
            "{line}"
        );
        if let Some(state) = v.get("state") {
            states += 1;
            assert!(v["node"].is_string(), "{line}");
            let s = state.as_str().unwrap();
            assert!(
                ["inactive", "active", "working", "done"].contains(&s),
                "{line}"
            );
            if s == "done" && v["node"].as_str().unwrap().starts_with("(PLACE") {
                done_leaves.insert((v["agent"].to_string(), v["path"].to_string()));
            }
        } else {
            assert!(
                v["event"].is_string(),
                "non-state lines carry `event`: {line}"
            );
        }
    }
    assert!(states > 10);
    // Every agent learns that every leaf is done.
    assert_eq!(done_leaves.len(), 2 * 3);
}

#[test]
fn run_writes_trace_and_diagram_files() {
    let dir = std::env::temp_dir().join(format!("grove-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let trace = dir.join("trace.jsonl");
    let svg = dir.join("run.svg");
    let out = grove(&[
        "run",
        "--task",
        "(OR (PLACE a) (PLACE b))",
        "--trace",
        trace.to_str().unwrap(),
        "--diagram",
        svg.to_str().unwrap(),
    ]);
    assert!(out.status.success());
    let timeline = String::from_utf8(out.stdout).unwrap();
    assert!(timeline.contains("starts (PLACE"), "{timeline}");
    assert!(std::fs::read_to_string(&trace).unwrap().lines().count() > 3);
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn malformed_trees_are_refused_with_their_place() {
    let out = grove(&["run", "--task", "(THEN (PLACE cup) (PLACE tea)", "--json"]);
    assert!(!out.status.success());
    assert!(out.stdout.is_empty());
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(
        err.contains("line 1") && err.contains("never closed"),
        "{err}"
    );
    let out = grove(&["run", "--task", "(PLACE cup)", "--robots", "0"]);
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("--robots 0"));
}

#[test]
fn show_prints_text_and_dot() {
    let tree = "(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))";
    let text = String::from_utf8(grove(&["show", tree]).stdout).unwrap();
    assert_eq!(
        text,
        "THEN []\n  (PLACE cup) [0]\n  AND [1]\n    (PLACE sugar) [1, 0]\n    (PLACE tea) [1, 1]\n"
    );
    let dot = String::from_utf8(grove(&["show", tree, "--dot"]).stdout).unwrap();
    assert!(
        dot.starts_with("digraph task {") && dot.contains("n0 -> n1;"),
        "{dot}"
    );
}
