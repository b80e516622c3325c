//! The live monitor's page in a real browser (headless chromium): a finished tea-time run served
//! by `grove run --monitor`, and a recorded 300-leaf run served by `grove monitor --trace`.
//! Every agent and every node must be on the page with its final state, the timeline must
//! replay an earlier moment, and `/events` must carry exactly the lines of `--json`.
//! Real sockets, on 127.0.0.1 only; no paused clock here.

mod monitor_support;

use grove_framework::runtime::{block_on_virtual, IdealBody, Team};
use grove_framework::task::{Node, Tree};
use monitor_support::*;
use std::collections::BTreeMap;
use std::sync::Arc;

/// Every node of `tree` for every agent, with the state the trace ends in (`none` if none).
fn expected(
    tree: &Tree,
    agents: &[String],
    lines: &[String],
    n: usize,
) -> BTreeMap<(String, String), String> {
    let last = final_states(lines, n);
    let mut out = BTreeMap::new();
    for agent in agents {
        for (path, _) in tree.nodes() {
            let key = (
                agent.clone(),
                path.0
                    .iter()
                    .map(|i| i.to_string())
                    .collect::<Vec<_>>()
                    .join(","),
            );
            let state = last.get(&key).cloned().unwrap_or_else(|| "none".into());
            out.insert(key, state);
        }
    }
    out
}

#[test]
fn tea_time_page_shows_every_agent_and_node_with_its_final_state() {
    let Some(chromium) = chromium() else { return };
    let served = Served::start(&[
        "run",
        "--task",
        TEA_TIME,
        "--json",
        "--monitor",
        "127.0.0.1:0",
        "--monitor-linger",
        "300",
    ]);
    let first = events(&served.addr);
    let second = events(&served.addr);
    assert_eq!(
        first.lines, second.lines,
        "every client gets the run from the start"
    );
    let tree = grove_framework::parse(TEA_TIME).unwrap();
    let agents = vec!["robot1".to_string(), "robot2".to_string()];

    let dom = dump_dom(&chromium, &served.url("/"), 5000);
    assert!(
        dom.contains("data-finished=\"true\""),
        "the page saw the end"
    );
    let (columns, rows) = page_states(&dom);
    assert_eq!(columns, agents, "one column per agent, side by side");
    assert_eq!(rows, expected(&tree, &agents, &first.lines, usize::MAX));
    assert!(
        rows.values().all(|s| s != "none"),
        "every node changed state"
    );
    // The OR's committed branch and the claim holders are named on the page.
    assert!(dom.contains("committed"), "the OR's branch is shown");
    assert!(dom.contains("claimed by robot"), "claim holders are shown");

    // The timeline: the page opened at line k shows the states after the first k lines.
    let k = first.lines.len() / 3;
    let dom = dump_dom(&chromium, &served.url(&format!("/?at={k}")), 5000);
    let (_, rows) = page_states(&dom);
    assert_eq!(rows, expected(&tree, &agents, &first.lines, k));
    assert_ne!(
        rows,
        expected(&tree, &agents, &first.lines, usize::MAX),
        "a third of the way in is not the end"
    );

    // The README's picture (GROVE_SCREENSHOT=docs/monitor.png writes it there).
    let png = std::env::temp_dir().join(format!("grove-monitor-{}.png", std::process::id()));
    screenshot(&chromium, &served.url("/"), &png, 1280, 760);
    let bytes = std::fs::read(&png).expect("the screenshot is written");
    assert!(bytes.starts_with(b"\x89PNG\r\n\x1a\n") && bytes.len() > 10_000);
    if let Some(to) = std::env::var_os("GROVE_SCREENSHOT") {
        std::fs::copy(&png, to).expect("copying the screenshot");
    }
    let _ = std::fs::remove_file(&png);

    let stdout = served.stop();
    let json: Vec<String> = stdout.lines().map(str::to_string).collect();
    assert!(json.len() > 50);
    assert_eq!(
        first.lines, json,
        "/events carries exactly the lines of --json"
    );
}

/// Thirty groups of ten leaves (one group an OR of two halves), carried out by three agents on
/// ideal bodies with grove's own PickAndPlace, recorded as JSON lines.
fn record_300_leaves() -> (Tree, Vec<String>) {
    let mut next = 0;
    let mut leaves = |n: usize| -> Vec<Node> {
        (0..n)
            .map(|_| {
                next += 1;
                Node::leaf("PLACE", &format!("o{next}"))
            })
            .collect()
    };
    let mut groups: Vec<Node> = (0..29).map(|_| Node::then(leaves(10))).collect();
    groups.push(Node::or(vec![Node::then(leaves(5)), Node::then(leaves(5))]));
    let tree = Tree::new(Node::and(groups));
    assert_eq!(tree.leaves().len(), 300);
    let mut team = Team::new(
        grove_nodes::standard_rules(),
        grove_nodes::standard_behaviours(grove_nodes::Weights::default()),
    );
    for (i, name) in ["robot1", "robot2", "robot3"].into_iter().enumerate() {
        let salt = i as u64 + 1;
        team = team.member(
            name,
            Arc::new(IdealBody::new(move |object: &str| {
                let h = object
                    .bytes()
                    .fold(salt, |h, b| h.wrapping_mul(31).wrapping_add(u64::from(b)));
                0.1 + (h % 100) as f64 / 100.0
            })),
        );
    }
    let report = block_on_virtual(team.run(&tree))
        .expect("a runtime")
        .expect("the team runs");
    assert!(report.completed);
    let lines = report
        .trace
        .to_json_lines()
        .lines()
        .map(str::to_string)
        .collect();
    (tree, lines)
}

#[test]
fn a_recorded_300_leaf_run_is_served_whole_and_replayable() {
    let Some(chromium) = chromium() else { return };
    let (tree, lines) = record_300_leaves();
    let dir = std::env::temp_dir().join(format!("grove-monitor-300-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let file = dir.join("run.jsonl");
    std::fs::write(&file, lines.join("\n") + "\n").unwrap();
    let agents = agents(&lines);
    assert_eq!(agents.len(), 3);

    // With the tree given, every node is on the page, even those that never changed state.
    let served = Served::start(&[
        "monitor",
        "--trace",
        file.to_str().unwrap(),
        "--listen",
        "127.0.0.1:0",
        "--task",
        &tree.to_string(),
    ]);
    let stream = events(&served.addr);
    assert_eq!(
        stream.lines, lines,
        "/events carries the recorded lines exactly"
    );
    assert_eq!(
        stream.named,
        vec![("end".to_string(), format!("{{\"lines\":{}}}", lines.len()))]
    );
    let dom = dump_dom(&chromium, &served.url("/"), 20_000);
    assert!(dom.contains("data-finished=\"true\""));
    let (columns, rows) = page_states(&dom);
    assert_eq!(columns, agents);
    assert_eq!(rows.len(), 3 * tree.nodes().len());
    assert_eq!(rows, expected(&tree, &agents, &lines, usize::MAX));
    let leaves: Vec<String> = tree
        .nodes()
        .into_iter()
        .filter(|(_, n)| n.as_leaf().is_some())
        .map(|(p, _)| {
            p.0.iter()
                .map(|i| i.to_string())
                .collect::<Vec<_>>()
                .join(",")
        })
        .collect();
    let done_leaves = rows
        .iter()
        .filter(|((_, p), s)| leaves.contains(p) && *s == "done")
        .count();
    assert_eq!(
        done_leaves,
        3 * 295,
        "every agent sees 295 leaves done (5 behind the OR)"
    );

    let k = lines.len() / 2;
    let dom = dump_dom(&chromium, &served.url(&format!("/?at={k}")), 20_000);
    let (_, rows) = page_states(&dom);
    assert_eq!(rows, expected(&tree, &agents, &lines, k));
    served.stop();

    // Without the tree, the page builds it from the trace's own lines.
    let served = Served::start(&[
        "monitor",
        "--trace",
        file.to_str().unwrap(),
        "--listen",
        "127.0.0.1:0",
    ]);
    let dom = dump_dom(&chromium, &served.url("/"), 20_000);
    let (columns, rows) = page_states(&dom);
    assert_eq!(columns, agents);
    let last = final_states(&lines, usize::MAX);
    let shown: BTreeMap<_, _> = rows.into_iter().filter(|(_, s)| s != "none").collect();
    assert_eq!(shown, last, "every node of the trace, with its final state");
    served.stop();
    let _ = std::fs::remove_dir_all(&dir);
}
