//! `grove intent` from the command line: one JSON line per frame, errors that name the line,
//! standard input, and the evaluation table.

use grove_agents::intent::{HandSample, Reach, Tracker};
use nalgebra::Vector3;
use rand::SeedableRng;
use std::io::Write;
use std::process::{Command, Output, Stdio};

fn grove() -> Command {
    Command::new(env!("CARGO_BIN_EXE_grove"))
}

fn write(name: &str, text: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("grove-intent-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(name);
    std::fs::write(&path, text).unwrap();
    path
}

const SCENARIO: &str = "\
task: (AND (PLACE cup) (PLACE tea))
objects:
  - {name: cup, shape: {cylinder: {radius: 0.035, height: 0.09}}, at: [0.15, 0.0], goal: [0.3, 0.2]}
  - {name: tea, shape: {box: {size: [0.05, 0.05, 0.08]}}, at: [-0.15, 0.0], goal: [-0.3, 0.2]}
";

/// A reach from in front of the table to the cup's centre, 30 Hz, 3 mm of noise.
fn track_to_cup() -> Vec<HandSample> {
    let reach = Reach::straight(
        Vector3::new(0.0, -0.4, 0.1),
        Vector3::new(0.15, 0.0, 0.045),
        0.2,
        0.8,
    );
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(4);
    Tracker::default().sample(&reach, 0.0, 1.0, &mut rng)
}

fn lines(samples: &[HandSample]) -> String {
    samples
        .iter()
        .map(|s| s.to_json_line() + "\n")
        .collect::<String>()
}

fn frames(out: &Output) -> Vec<(f64, Option<String>)> {
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| {
            let v: serde_json::Value = serde_json::from_str(l).unwrap();
            (
                v["t"].as_f64().unwrap(),
                v["started"].as_str().map(str::to_string),
            )
        })
        .collect()
}

/// One line per sample, `t` first, with the sample's time; `started` a name or null.
fn check_format(out: &Output, samples: &[HandSample]) -> Vec<(f64, Option<String>)> {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.lines().all(|l| l.starts_with("{\"t\":")), "{text}");
    let f = frames(out);
    assert_eq!(f.len(), samples.len());
    assert!(f
        .iter()
        .zip(samples)
        .all(|((t, _), s)| (t - s.t).abs() < 1e-12));
    assert_eq!(f[0].1, None);
    f
}

/// The format, and the right decision before the hand is halfway, nothing else after.
fn check_frames(out: &Output, samples: &[HandSample]) {
    let f = check_format(out, samples);
    // Undecided, then the cup until the hand is there, and nothing after (the hand rests at
    // the cup: it goes for no other object).
    let first = f.iter().position(|(_, s)| s.is_some()).unwrap();
    assert!(f[first..]
        .iter()
        .all(|(_, s)| s.is_none() || s.as_deref() == Some("cup")));
    assert!(f.last().is_some_and(|(_, s)| s.is_none()));
    // Before the hand is halfway (t = 0.2 + 0.4).
    assert!(f[first].0 < 0.6, "decided at {}", f[first].0);
}

#[test]
fn one_json_line_per_frame_with_each_method() {
    let scenario = write("tea.yaml", SCENARIO);
    let samples = track_to_cup();
    let track = write("cup.jsonl", &lines(&samples));
    // The default method is bayes.
    for method in [None, Some("bayes"), Some("bayes-path")] {
        let mut cmd = grove();
        cmd.args(["intent", "--scenario"])
            .arg(&scenario)
            .arg("--track")
            .arg(&track);
        if let Some(m) = method {
            cmd.args(["--method", m]);
        }
        check_frames(&cmd.output().unwrap(), &samples);
    }
    // The dissertation's method counts Chance from the first frame, the hand still at rest:
    // its first decision on one reach may be wrong, so only the format is checked.
    for method in ["dissertation", "dissertation-motion"] {
        let out = grove()
            .args(["intent", "--scenario"])
            .arg(&scenario)
            .arg("--track")
            .arg(&track)
            .args(["--method", method])
            .output()
            .unwrap();
        let f = check_format(&out, &samples);
        assert!(f.iter().any(|(_, s)| s.is_some()), "{method} never decided");
    }
}

#[test]
fn reads_the_track_from_standard_input() {
    let scenario = write("tea-stdin.yaml", SCENARIO);
    let samples = track_to_cup();
    let mut child = grove()
        .args(["intent", "--scenario"])
        .arg(&scenario)
        .args(["--track", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(lines(&samples).as_bytes())
        .unwrap();
    check_frames(&child.wait_with_output().unwrap(), &samples);
}

#[test]
fn a_bad_line_is_named() {
    let scenario = write("tea-bad.yaml", SCENARIO);
    let track = write(
        "bad.jsonl",
        "{\"t\": 0.0, \"hand\": [0, -0.4, 0.1]}\n{\"t\": 0.033, \"hand\": [0, \"x\", 0.1]}\n",
    );
    let out = grove()
        .args(["intent", "--scenario"])
        .arg(&scenario)
        .arg("--track")
        .arg(&track)
        .output()
        .unwrap();
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.jsonl line 2: not a hand sample"), "{err}");
    assert_eq!(frames(&out).len(), 1);
}

#[test]
fn unknown_method_and_missing_files_are_refused() {
    let scenario = write("tea-refuse.yaml", SCENARIO);
    let out = grove()
        .args(["intent", "--scenario"])
        .arg(&scenario)
        .args(["--track", "cup.jsonl", "--method", "cosine"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("unknown intent method `cosine`"));
    let out = grove()
        .args(["intent", "--scenario"])
        .arg(&scenario)
        .args(["--track", "/nonexistent/track.jsonl"])
        .output()
        .unwrap();
    assert!(!out.status.success());
    assert!(String::from_utf8_lossy(&out.stderr).contains("cannot read /nonexistent/track.jsonl"));
    let out = grove()
        .args(["intent", "--track", "x.jsonl"])
        .output()
        .unwrap();
    assert!(!out.status.success());
}

#[test]
fn evaluate_prints_the_table() {
    let out = grove()
        .args(["intent", "--evaluate", "--trials", "10", "--seed", "3"])
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("10 trials per spacing, seed 3"), "{text}");
    // 4 spacings × 4 methods, after the header.
    assert_eq!(
        text.lines().filter(|l| l.starts_with("| ")).count(),
        17,
        "{text}"
    );
    assert!(text.contains("| 10 cm | bayes |"));
    assert!(text.contains("| 10 cm | bayes-path |"));
    // One method only.
    let out = grove()
        .args([
            "intent",
            "--evaluate",
            "--trials",
            "10",
            "--method",
            "bayes-path",
        ])
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(out.status.success());
    let rows: Vec<&str> = text.lines().filter(|l| l.starts_with("| ")).collect();
    assert_eq!(rows.len(), 5, "{text}");
    assert!(
        rows[1..].iter().all(|r| r.contains("| bayes-path |")),
        "{text}"
    );
}
