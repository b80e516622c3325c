//! A failed node actor is restarted by its agent with its state intact, and the task still
//! completes correctly.

use grove_agents::{robots_from_arg, Metric, Setup};
use grove_framework::parse;
use grove_framework::runtime::{Delays, Fault};
use grove_framework::task::Path;
use grove_framework::trace::EventKind;
use grove_framework::verify;
use std::time::Duration;

const TEA_TIME: &str = "(AND (THEN (PLACE left_bread) (OR (PLACE meat) (PLACE lettuce)) \
                        (PLACE right_bread)) (THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea))))";

fn setup() -> Setup {
    let tree = parse(TEA_TIME).unwrap();
    Setup::generated(tree, &robots_from_arg("2").unwrap(), 3, Metric::Grasp).unwrap()
}

#[tokio::test(start_paused = true)]
async fn failed_node_actors_restart_with_their_state() {
    let setup = setup();
    let faults = [
        (2.0, 0, vec![]),     // robot1's root, while both robots work
        (3.0, 0, vec![0, 0]), // the leaf robot1 is working on
        (6.0, 1, vec![1]),    // robot2's THEN of the tea branch
        (7.5, 1, vec![0, 1]), // robot2's OR, around when it is decided
    ];
    let (report, _) = setup
        .run(|mut team| {
            for (at, agent, path) in &faults {
                team = team.fault(Fault {
                    at: Duration::from_secs_f64(*at),
                    agent: *agent,
                    path: Path(path.clone()),
                });
            }
            team
        })
        .await
        .unwrap();
    let restarts = report
        .trace
        .events
        .iter()
        .filter(|e| e.kind == EventKind::Restarted)
        .count();
    assert_eq!(restarts, faults.len(), "every fault restarts one actor");
    assert!(report.completed, "the task completes despite the failures");
    let verdict = verify::check(&setup.tree, &report.trace);
    assert!(verdict.is_ok(), "{verdict}");
}

#[tokio::test(start_paused = true)]
async fn restarts_at_any_moment_keep_every_constraint() {
    let setup = setup();
    let tree = setup.tree.clone();
    let paths: Vec<Path> = tree.nodes().into_iter().map(|(p, _)| p).collect();
    for i in 0..40u64 {
        let at = Duration::from_millis(250 * i);
        let path = paths[(i as usize * 7) % paths.len()].clone();
        let (report, _) = setup
            .run(|team| {
                team.delays(Delays {
                    min: Duration::from_millis(5),
                    max: Duration::from_millis(150),
                    seed: i,
                })
                .fault(Fault {
                    at,
                    agent: (i % 2) as usize,
                    path: path.clone(),
                })
            })
            .await
            .unwrap();
        assert!(report.completed, "fault at {at:?} on {path}: not completed");
        let verdict = verify::check(&tree, &report.trace);
        assert!(verdict.is_ok(), "fault at {at:?} on {path}:\n{verdict}");
    }
}
