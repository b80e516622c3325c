//! `grove run` with faults on purpose, and `grove chaos` (CONTRACTS.md, "Faults on purpose").

use std::process::Command;

fn grove(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_grove"))
        .args(args)
        .output()
        .expect("grove runs")
}

const TEA_TIME: &str = "(AND (THEN (PLACE left_bread) (OR (PLACE meat) (PLACE lettuce)) \
                        (PLACE right_bread)) (THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea))))";

#[test]
fn a_run_with_every_fault_still_finishes_and_keeps_the_contract() {
    let out = grove(&[
        "run",
        "--task",
        TEA_TIME,
        "--robots",
        "3",
        "--seed",
        "4",
        "--max-delay",
        "100",
        "--drop",
        "0.2",
        "--duplicate",
        "0.2",
        "--node-panics",
        "0.01",
        "--kill",
        "robot2@4.5",
        "--late",
        "robot3@2",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let mut dead = Vec::new();
    let mut joined = Vec::new();
    for line in stdout.lines() {
        let v: serde_json::Value = serde_json::from_str(line).expect("every line is JSON");
        match v.get("event").and_then(|e| e.as_str()) {
            Some("dead") => dead.push((v["agent"].clone(), v["t"].as_f64())),
            Some("joined") => joined.push((v["agent"].clone(), v["t"].as_f64())),
            _ => {}
        }
        if v.get("state").is_some() {
            assert!(v.get("event").is_none(), "{line}");
        }
    }
    assert_eq!(dead, [(serde_json::json!("robot2"), Some(4.5))]);
    assert_eq!(joined, [(serde_json::json!("robot3"), Some(2.0))]);
    let trace = grove_framework::trace::Trace::from_json_lines(&stdout);
    let tree = grove_framework::parse(TEA_TIME).unwrap();
    let verdict = grove_framework::verify::check(&tree, &trace);
    assert!(verdict.is_ok(), "{verdict}");
}

#[test]
fn a_task_nobody_left_can_do_ends_with_its_reason() {
    let out = grove(&[
        "run",
        "--task",
        "(THEN (PLACE cup) (PLACE tea))",
        "--robots",
        "1",
        "--kill",
        "robot1@1",
    ]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("every agent of the team died"), "{err}");
}

#[test]
fn fault_flags_out_of_range_or_naming_nobody_are_refused() {
    for (args, says) in [
        (vec!["--drop", "1.5"], "not a probability"),
        (vec!["--duplicate", "x"], "not a number"),
        (vec!["--kill", "robot2"], "robot2@12.5"),
        (
            vec!["--kill", "robot9@3"],
            "no agent of the team is named `robot9`",
        ),
        (vec!["--late", "robot1@-2"], "between 0"),
    ] {
        let mut all = vec!["run", "--task", "(PLACE cup)"];
        all.extend(args.iter());
        let out = grove(&all);
        assert!(!out.status.success(), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

#[test]
fn chaos_ends_with_its_summary_line() {
    let out = grove(&["chaos", "--runs", "12", "--seed", "7"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success(), "{stdout}");
    assert_eq!(
        stdout.lines().last(),
        Some("chaos: 12 runs, 0 violations, 0 incomplete, 0 panics")
    );
}
