//! `grove run` with people in the team, as CONTRACTS.md ("A person in the team") has it: the
//! JSON lines a run prints (`intent`, `collision`, `say`/`hear`, `separation`), the checker's
//! verdict on them, and clear one-line errors on bad input.

mod monitor_support;

use grove_framework::trace::Trace;
use grove_framework::{parse, verify};
use monitor_support::{events, get, Served};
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
    for method in ["dissertation", "bayes-path"] {
        let out = grove(&[
            "run",
            "--task",
            TEA,
            "--robots",
            "human,baxter",
            "--method",
            method,
            "--json",
        ]);
        assert!(
            out.status.success(),
            "{method}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let text = String::from_utf8_lossy(&out.stdout);
        let trace = Trace::from_json_lines(&text);
        assert!(trace.agents().contains(&"human-1".to_string()));
        let verdict = verify::check(&parse(TEA).expect("the tree"), &trace);
        assert!(verdict.is_ok(), "{method}: {verdict}");
    }
}

/// The live monitor serves a run with a person: `/meta` names the person among the agents,
/// and `/events` carries exactly the lines of `--json`, intents, collisions, dialogue and the
/// separation line included.
#[test]
fn the_monitor_serves_a_run_with_a_person() {
    let served = Served::start(&[
        "run",
        "--scenario",
        "scenarios/tea_human.yaml",
        "--person",
        "scenarios/tea_human_person.yaml",
        "--answers",
        "scenarios/tea_human_answers.txt",
        "--json",
        "--monitor",
        "127.0.0.1:0",
        "--monitor-linger",
        "300",
    ]);
    let stream = events(&served.addr);
    let (_, meta) = get(&served.addr, "/meta");
    let meta: Value = serde_json::from_str(&meta).expect("/meta is JSON");
    let stdout = served.stop();
    let json: Vec<String> = stdout.lines().map(str::to_string).collect();
    assert_eq!(
        stream.lines, json,
        "/events carries exactly the lines of --json"
    );
    assert_eq!(
        stream.named,
        vec![("end".to_string(), format!("{{\"lines\":{}}}", json.len()))]
    );
    let agents: Vec<&str> = meta["agents"]
        .as_array()
        .map(|a| a.iter().filter_map(Value::as_str).collect())
        .unwrap_or_default();
    assert!(agents.contains(&"human-1"), "{meta}");
    for event in ["intent", "collision", "say", "hear", "separation"] {
        let tag = format!("\"event\":\"{event}\"");
        assert!(
            stream.lines.iter().any(|l| l.contains(&tag)),
            "no {event} line"
        );
    }
    let verdict = verify::check(
        &parse(TEA).expect("the tree"),
        &Trace::from_json_lines(&stdout),
    );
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
