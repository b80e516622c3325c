//! `grove run` with people in the team, as CONTRACTS.md ("A person in the team") has it: the
//! JSON lines a run prints (`intent`, `collision`, `say`/`hear`, `separation`), the checker's
//! verdict on them, and clear one-line errors on bad input.

use grove_framework::trace::Trace;
use grove_framework::{parse, verify};
use serde_json::Value;
use std::process::Command;

fn grove(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_grove"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("grove runs")
}

const TEA: &str = "(THEN (AND (PLACE cup) (PLACE teapot)) (AND (PLACE apple) (PLACE burger)))";

#[test]
fn the_tea_scenario_prints_intents_collisions_dialogue_and_separation() {
    let out = grove(&[
        "run",
        "--scenario",
        "scenarios/tea_human.yaml",
        "--person",
        "scenarios/tea_human_person.yaml",
        "--answers",
        "scenarios/tea_human_answers.txt",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let lines: Vec<Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).expect("every line is JSON"))
        .collect();
    let event =
        |name: &str| -> Vec<&Value> { lines.iter().filter(|l| l["event"] == name).collect() };
    let intents = event("intent");
    assert!(intents
        .iter()
        .all(|l| l["agent"] == "human-1" && l["object"].is_string()));
    assert_eq!(intents[0]["object"], "cup");
    let collisions = event("collision");
    assert_eq!(collisions.len(), 2);
    assert!(collisions
        .iter()
        .all(|l| l["agent"] == "baxter-2" && l["path"].is_array()));
    let said: Vec<&str> = event("say")
        .iter()
        .filter_map(|l| l["text"].as_str())
        .collect();
    assert_eq!(
        said[0],
        "It appears that you are going to grab the cup. Should I grab the cup?"
    );
    let heard: Vec<&str> = event("hear")
        .iter()
        .filter_map(|l| l["text"].as_str())
        .collect();
    assert_eq!(heard, ["yes", "no"]);
    let sep = event("separation");
    assert_eq!(sep.len(), 1);
    assert!(
        sep[0]["min"].as_f64().is_some_and(|m| m >= 0.1),
        "{}",
        sep[0]
    );
    // Only node state lines carry "state".
    assert!(lines
        .iter()
        .filter(|l| l.get("state").is_some())
        .all(|l| l.get("event").is_none() && l["node"].is_string()));
    let tree = parse(TEA).expect("the tree");
    let verdict = verify::check(&tree, &Trace::from_json_lines(&text));
    assert!(verdict.is_ok(), "{verdict}");
}

#[test]
fn a_generated_world_with_a_person_and_a_robot_runs_to_the_end() {
    let out = grove(&[
        "run",
        "--task",
        TEA,
        "--robots",
        "human,baxter",
        "--method",
        "dissertation",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    let trace = Trace::from_json_lines(&text);
    assert!(trace.agents().contains(&"human-1".to_string()));
    let verdict = verify::check(&parse(TEA).expect("the tree"), &trace);
    assert!(verdict.is_ok(), "{verdict}");
}

#[test]
fn bad_input_gets_one_line_errors() {
    let dir = std::env::temp_dir().join(format!("grove-human-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temp dir");
    let order = dir.join("order.yaml");
    std::fs::write(&order, "[cup, spoon]\n").expect("write");
    let order = order.display().to_string();
    for (args, says) in [
        (
            vec!["run", "--task", TEA, "--robots", "human,robot9"],
            "robot9",
        ),
        (
            vec![
                "run",
                "--task",
                TEA,
                "--robots",
                "human,baxter",
                "--method",
                "psychic",
            ],
            "psychic",
        ),
        (
            vec![
                "run",
                "--task",
                TEA,
                "--robots",
                "human,baxter",
                "--person",
                &order,
            ],
            "spoon",
        ),
        (
            vec![
                "run",
                "--task",
                TEA,
                "--robots",
                "human,baxter",
                "--stop-distance",
                "0.5",
                "--slow-distance",
                "0.2",
            ],
            "stop distance",
        ),
    ] {
        let out = grove(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
    }
}
