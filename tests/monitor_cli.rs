//! The live monitor and the progress bars without a browser: what the server sends, how long it
//! stays, and the command lines' errors. Real sockets, on 127.0.0.1 only; no paused clock here.

mod monitor_support;

use monitor_support::*;
use std::process::Command;

fn grove(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_grove"))
        .args(args)
        .output()
        .expect("grove runs")
}

#[test]
fn events_carry_exactly_the_json_lines_and_the_page_is_self_contained() {
    let served = Served::start(&[
        "run",
        "--task",
        "(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))",
        "--seed",
        "3",
        "--json",
        "--monitor",
        "127.0.0.1:0",
        "--monitor-linger",
        "300",
    ]);
    let stream = events(&served.addr);
    assert_eq!(
        stream.named,
        vec![(
            "end".to_string(),
            format!("{{\"lines\":{}}}", stream.lines.len())
        )]
    );

    let (head, page) = get(&served.addr, "/");
    assert!(head.contains("200"), "{head}");
    let csp = "content-security-policy: default-src 'self'";
    assert!(head.to_ascii_lowercase().contains(csp), "{head}");
    let (head, script) = get(&served.addr, "/page.js");
    assert!(
        head.to_ascii_lowercase().contains("text/javascript"),
        "{head}"
    );
    for text in [&page, &script] {
        assert!(
            !text.contains("http://") && !text.contains("https://"),
            "nothing loaded from elsewhere"
        );
    }
    assert!(page.contains("src=\"/page.js\""));
    let (_, meta) = get(&served.addr, "/meta");
    let meta: serde_json::Value = serde_json::from_str(&meta).expect("/meta is JSON");
    assert_eq!(meta["agents"], serde_json::json!(["robot1", "robot2"]));
    assert_eq!(meta["nodes"].as_array().map(Vec::len), Some(5));

    let stdout = served.stop();
    let json: Vec<String> = stdout.lines().map(str::to_string).collect();
    assert!(json.len() > 20);
    assert_eq!(
        stream.lines, json,
        "/events carries exactly the lines of --json"
    );
}

#[test]
fn a_recorded_trace_is_served_from_the_start_to_every_client() {
    let out = grove(&["run", "--task", TEA_TIME, "--seed", "2", "--json"]);
    assert!(out.status.success());
    let lines: Vec<String> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(str::to_string)
        .collect();
    let file = std::env::temp_dir().join(format!("grove-monitor-cli-{}.jsonl", std::process::id()));
    std::fs::write(&file, lines.join("\n")).unwrap();
    let served = Served::start(&[
        "monitor",
        "--trace",
        file.to_str().unwrap(),
        "--listen",
        "127.0.0.1:0",
    ]);
    for _ in 0..3 {
        assert_eq!(events(&served.addr).lines, lines);
    }
    served.stop();
    let _ = std::fs::remove_file(&file);
}

#[test]
fn linger_stops_the_server_after_the_run() {
    let out = grove(&[
        "run",
        "--task",
        "(PLACE cup)",
        "--monitor",
        "127.0.0.1:0",
        "--monitor-linger",
        "0",
    ]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("monitor at http://127.0.0.1:"), "{stderr}");
}

#[test]
fn bad_monitor_arguments_get_one_line_errors() {
    let bad_trace =
        std::env::temp_dir().join(format!("grove-monitor-bad-{}.jsonl", std::process::id()));
    std::fs::write(&bad_trace, "{\"t\": 0}\nnot json\n").unwrap();
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (
            vec![
                "monitor",
                "--trace",
                bad_trace.to_str().unwrap(),
                "--listen",
                "127.0.0.1:0",
            ],
            ":2: not JSON",
        ),
        (
            vec![
                "monitor",
                "--trace",
                "/no/such/trace.jsonl",
                "--listen",
                "127.0.0.1:0",
            ],
            "reading the trace /no/such/trace.jsonl",
        ),
        (
            vec!["run", "--task", "(PLACE cup)", "--monitor", "nowhere"],
            "cannot listen on `nowhere`",
        ),
        (
            vec!["run", "--task", "(PLACE cup)", "--monitor-linger", "5"],
            "--monitor",
        ),
        (
            vec![
                "run",
                "--task",
                "(PLACE cup)",
                "--monitor",
                "127.0.0.1:0",
                "--monitor-linger=-1",
            ],
            "is not a number of seconds",
        ),
    ];
    for (args, says) in cases {
        let out = grove(&args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!out.status.success(), "{args:?} should fail");
        assert!(stderr.contains(says), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
    }
    let _ = std::fs::remove_file(&bad_trace);
}

#[test]
fn trials_with_a_progress_bar_count_exactly_as_without() {
    let task = "(THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea)))";
    let base = ["trials", "--task", task, "--trials", "4", "--seed", "5"];
    let with: Vec<&str> = base.iter().copied().chain(["--progress"]).collect();
    let without: Vec<&str> = base.iter().copied().chain(["--no-progress"]).collect();
    let a = grove(&with);
    let b = grove(&without);
    assert!(a.status.success() && b.status.success());
    assert_eq!(
        String::from_utf8_lossy(&a.stdout),
        String::from_utf8_lossy(&b.stdout)
    );
    assert!(String::from_utf8_lossy(&a.stdout).contains("4 trials"));
}

#[test]
fn run_with_progress_keeps_the_json_clean() {
    let tree = "(AND (PLACE cup) (PLACE sugar))";
    let a = grove(&["run", "--task", tree, "--json", "--progress"]);
    let b = grove(&["run", "--task", tree, "--json"]);
    assert!(a.status.success() && b.status.success());
    assert_eq!(a.stdout, b.stdout, "the bar goes to standard error only");
}

#[test]
fn clients_connected_before_the_start_see_the_whole_run_live() {
    let served = Served::start(&[
        "run",
        "--task",
        TEA_TIME,
        "--json",
        "--monitor",
        "127.0.0.1:0",
        "--monitor-wait",
        "3",
        "--monitor-linger",
        "300",
    ]);
    let addr = served.addr.clone();
    let clients: Vec<_> = (0..3)
        .map(|_| {
            let addr = addr.clone();
            std::thread::spawn(move || events(&addr).lines)
        })
        .collect();
    let got: Vec<Vec<String>> = clients
        .into_iter()
        .map(|c| c.join().expect("a client"))
        .collect();
    let stdout = served.stop();
    let json: Vec<String> = stdout.lines().map(str::to_string).collect();
    assert!(json.len() > 50);
    for lines in got {
        assert_eq!(lines, json);
    }
}

#[test]
fn a_team_over_processes_is_served_too() {
    // The launcher's merged stream is what the monitor serves, as for a run in one process.
    let served = Served::start(&[
        "run",
        "--task",
        TEA_TIME,
        "--processes",
        "--speed",
        "50",
        "--json",
        "--monitor",
        "127.0.0.1:0",
        "--monitor-linger",
        "300",
    ]);
    let stream = events(&served.addr);
    let (_, meta) = get(&served.addr, "/meta");
    let meta: serde_json::Value = serde_json::from_str(&meta).expect("/meta is JSON");
    assert_eq!(meta["agents"], serde_json::json!(["robot1", "robot2"]));
    let stdout = served.stop();
    let json: Vec<String> = stdout.lines().map(str::to_string).collect();
    assert!(json.len() > 20, "{stdout}");
    assert_eq!(
        stream.lines, json,
        "/events carries exactly the merged lines"
    );
    let agents: std::collections::BTreeSet<String> = json
        .iter()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter_map(|v| v["agent"].as_str().map(str::to_string))
        .collect();
    assert_eq!(agents.len(), 2, "both processes' lines are there");
}
