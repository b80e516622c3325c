//! `grove compare-metrics` and `grove run --robots pr2,baxter` on the command line.

use std::process::Command;

fn grove(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_grove"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(args)
        .output()
        .expect("grove runs")
}

#[test]
fn compare_metrics_prints_the_table_and_writes_both_diagrams() {
    let dir = std::env::temp_dir().join(format!("grove-compare-{}", std::process::id()));
    let out = grove(&[
        "compare-metrics",
        "--scenario",
        "scenarios/food_serving_2.yaml",
        "--diagrams",
        dir.to_str().expect("utf-8 temp dir"),
    ]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let row = |name: &str| -> Vec<String> {
        stdout
            .lines()
            .find(|l| l.trim_start().starts_with(name))
            .unwrap_or_else(|| panic!("no {name} row in\n{stdout}"))
            .split_whitespace()
            .map(str::to_string)
            .collect()
    };
    // The grasp metric fails no grasp and finishes; distance alone fails some.
    let grasp = row("distance-and-grasp ");
    assert_eq!(grasp[1], "0", "{stdout}");
    assert_eq!(grasp[3], "yes", "{stdout}");
    let distance = row("distance-only ");
    assert_ne!(distance[1], "0", "{stdout}");
    // The scores table (tables 7.1/7.2): the PR2 cannot grasp the apple, the Baxter can.
    let apple = row("apple");
    assert_eq!(apple.get(1).map(String::as_str), Some("0"), "{stdout}");
    assert_ne!(apple.last().map(String::as_str), Some("0"), "{stdout}");
    for suffix in ["distance", "grasp"] {
        let svg = std::fs::read_to_string(dir.join(format!("food_serving_2-{suffix}.svg")))
            .expect("diagram written");
        assert!(
            svg.starts_with("<svg") || svg.starts_with("<?xml"),
            "{suffix}"
        );
        assert!(svg.contains("teapot"), "{suffix}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn compare_metrics_names_a_missing_scenario() {
    let out = grove(&[
        "compare-metrics",
        "--scenario",
        "scenarios/no_such_file.yaml",
    ]);
    assert!(!out.status.success());
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("no_such_file.yaml"), "{stderr}");
}

#[test]
fn the_reported_mixed_team_run_finishes_on_the_command_line() {
    let out = grove(&[
        "run",
        "--task",
        "(AND (PLACE a) (PLACE b) (PLACE c) (PLACE d) (PLACE e) (PLACE f))",
        "--robots",
        "pr2,baxter",
        "--seed",
        "2",
        "--json",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8_lossy(&out.stdout);
    let done: std::collections::BTreeSet<String> = stdout
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter(|v| v["state"] == "done" && v["path"].as_array().is_some_and(|p| p.len() == 1))
        .map(|v| v["path"].to_string())
        .collect();
    assert_eq!(done.len(), 6, "{stdout}");
}
