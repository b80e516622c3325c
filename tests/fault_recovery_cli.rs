//! `grove run --disturb FILE --answers FILE --human terminal|scripted` (CONTRACTS.md, "Fault
//! recovery with a person"): the JSON lines, the terminal face, and bad input.

use std::io::Write;
use std::process::{Command, Stdio};

fn grove() -> Command {
    Command::new(env!("CARGO_BIN_EXE_grove"))
}

const SCENARIO: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/eket_faults.yaml");
const DISTURB: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/scenarios/eket_faults_disturb.yaml"
);
const ANSWERS: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/scenarios/eket_faults_answers.txt"
);

fn events(stdout: &[u8]) -> Vec<serde_json::Value> {
    String::from_utf8_lossy(stdout)
        .lines()
        .map(|l| serde_json::from_str(l).expect("every line is JSON"))
        .collect()
}

/// The recovery lines, as `event word`.
fn recovery(evs: &[serde_json::Value]) -> Vec<String> {
    evs.iter()
        .filter_map(|v| {
            let e = v.get("event")?.as_str()?;
            let word = match e {
                "issue" => v["issue"].as_str()?,
                "resolution" => v["resolution"].as_str()?,
                "hear" => v["text"].as_str()?,
                _ => return None,
            };
            Some(format!("{e} {word}"))
        })
        .collect()
}

const FIGURE_5_4: [&str; 17] = [
    "issue dropped",
    "hear no",
    "hear yes",
    "resolution human_finish",
    "issue dropped",
    "hear yes",
    "resolution robot_retry",
    "issue positioning",
    "resolution collab_finish",
    "issue missed",
    "hear yes",
    "resolution robot_retry",
    "issue positioning",
    "resolution collab_finish",
    "issue unreachable",
    "hear yes",
    "resolution robot_finish",
];

#[test]
fn the_eket_run_of_figure_5_4_in_json_lines() {
    let out = grove()
        .args([
            "run",
            "--scenario",
            SCENARIO,
            "--disturb",
            DISTURB,
            "--answers",
            ANSWERS,
        ])
        .arg("--json")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let evs = events(&out.stdout);
    assert_eq!(recovery(&evs), FIGURE_5_4);
    for v in &evs {
        match v.get("event").and_then(|e| e.as_str()) {
            Some("say" | "hear") => {
                assert!(v.get("path").is_none() && v.get("state").is_none(), "{v}");
                assert!(v["text"].is_string() && v["agent"] == "baxter-1");
            }
            Some("issue" | "resolution") => {
                assert!(v["path"].is_array() && v.get("state").is_none(), "{v}");
            }
            _ => {}
        }
    }
    let said: Vec<&str> = evs
        .iter()
        .filter(|v| v["event"] == "say")
        .filter_map(|v| v["text"].as_str())
        .collect();
    assert_eq!(said[0], "I dropped the pink bar. Should I try again?");
}

#[test]
fn the_terminal_face_reads_the_answers_from_the_keyboard() {
    let mut child = grove()
        .args([
            "run",
            "--scenario",
            SCENARIO,
            "--disturb",
            DISTURB,
            "--human",
            "terminal",
        ])
        .arg("--json")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // A word that is no answer is asked again.
    child
        .stdin
        .take()
        .unwrap()
        .write_all(b"maybe\nno\nyes\nyes\nyes\nyes\n")
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert_eq!(recovery(&events(&out.stdout)), FIGURE_5_4);
    let shown = String::from_utf8_lossy(&out.stderr);
    assert!(
        shown.contains("I dropped the pink bar. Should I try again?"),
        "{shown}"
    );
}

#[test]
fn without_flags_a_run_raises_nothing() {
    let out = grove()
        .args(["run", "--scenario", SCENARIO, "--json"])
        .output()
        .unwrap();
    assert!(out.status.success());
    assert!(recovery(&events(&out.stdout)).is_empty());
}

#[test]
fn bad_recovery_input_is_one_clear_line() {
    let dir = std::env::temp_dir().join(format!("grove-fault-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("bad.yaml");
    std::fs::write(&bad, "- {object: pink_bar, step: 9, do: take}\n").unwrap();
    let unknown = dir.join("unknown.yaml");
    std::fs::write(&unknown, "- {object: teapot, do: needs_help}\n").unwrap();
    let answers = dir.join("answers.txt");
    std::fs::write(&answers, "yes\nperhaps\n").unwrap();
    let cases: [(Vec<&str>, &str); 4] = [
        (
            vec!["--disturb", bad.to_str().unwrap()],
            "entry 1 (`pink_bar`): step 9",
        ),
        (
            vec!["--disturb", unknown.to_str().unwrap()],
            "no such object",
        ),
        (
            vec!["--answers", answers.to_str().unwrap()],
            ":2: `perhaps` is not an answer",
        ),
        (vec!["--human", "robot"], "`robot` is not a person's face"),
    ];
    for (flags, expected) in cases {
        let out = grove()
            .args(["run", "--scenario", SCENARIO, "--json"])
            .args(&flags)
            .output()
            .unwrap();
        assert!(!out.status.success(), "{flags:?}");
        assert!(out.stdout.is_empty(), "{flags:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(expected), "{flags:?}: {err}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}
