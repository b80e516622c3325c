//! Independent WHILEs at the same time (issue 13): with the arms for them (a holder and a
//! worker per WHILE), two independent WHILEs hold at once; with fewer they take turns and
//! still finish; a free agent dying while both hold leaves the other to finish. Every run is
//! judged by the independent checker.

mod team_support;

use team_support::generated;

use grove_framework::runtime::{Delays, RunReport};
use grove_framework::task::Tree;
use grove_framework::trace::{NodeState, Trace};
use grove_framework::verify;
use std::time::Duration;

const TWO: &str = "(AND (WHILE (HOLD a) (PLACE x)) (WHILE (HOLD b) (PLACE y)))";

/// One attempt at a leaf: who, from when to when.
#[derive(Debug, Clone)]
struct Attempt {
    agent: String,
    start: f64,
    end: f64,
}

/// The attempts at the leaf at `path`, from `working` to the agent's next state of that leaf
/// (an attempt never ended ends at the trace's end).
fn attempts(trace: &Trace, path: &[usize]) -> Vec<Attempt> {
    let last = trace.events.last().map_or(0.0, |e| e.t);
    let mut out: Vec<(Attempt, bool)> = Vec::new();
    for e in &trace.events {
        if e.path.0 != path {
            continue;
        }
        let Some(state) = e.state() else { continue };
        if state == NodeState::Working {
            let a = Attempt {
                agent: e.agent.clone(),
                start: e.t,
                end: last,
            };
            out.push((a, false));
        } else if let Some((a, ended)) = out
            .iter_mut()
            .rev()
            .find(|(a, ended)| a.agent == e.agent && !ended)
        {
            a.end = e.t;
            *ended = true;
        }
    }
    out.into_iter().map(|(a, _)| a).collect()
}

/// Whether some attempt of `a` and some of `b` are under way at the same time.
fn overlap(a: &[Attempt], b: &[Attempt]) -> bool {
    a.iter()
        .any(|x| b.iter().any(|y| x.start < y.end && y.start < x.end))
}

fn assert_valid(tree: &Tree, report: &RunReport, what: &str) {
    assert!(report.completed, "{what}: {tree} not completed");
    let verdict = verify::check(tree, &report.trace);
    assert!(verdict.is_ok(), "{what}: {tree}:\n{verdict}");
}

fn delays(seed: u64, max_ms: u64) -> Delays {
    Delays {
        min: Duration::ZERO,
        max: Duration::from_millis(max_ms),
        seed,
    }
}

fn makespan(report: &RunReport) -> f64 {
    report.trace.events.last().map_or(0.0, |e| e.t)
}

#[tokio::test(start_paused = true)]
async fn with_four_robots_two_independent_whiles_hold_at_the_same_time() {
    for seed in 0..12u64 {
        let setup = generated(TWO, "4", seed);
        let (report, world) = setup
            .run(|t| t.delays(delays(seed, seed * 10)))
            .await
            .unwrap();
        let what = format!("seed {seed}");
        assert_valid(&setup.tree, &report, &what);
        let (a, b) = (
            attempts(&report.trace, &[0, 0]),
            attempts(&report.trace, &[1, 0]),
        );
        assert!(overlap(&a, &b), "{what}: the holds took turns: {a:?} {b:?}");
        let (ha, hb) = (&a.last().unwrap().agent, &b.last().unwrap().agent);
        assert_ne!(ha, hb, "{what}: one agent held both");
        // Each action was done by an agent that held nothing then.
        for path in [[0, 1], [1, 1]] {
            for x in attempts(&report.trace, &path) {
                assert!(x.agent != *ha && x.agent != *hb, "{what}: a holder acted");
            }
        }
        assert!(world.objects.iter().all(|o| o.held_by.is_none()), "{what}");
    }
}

/// The two WHILEs with four robots end sooner than with the holds one after the other: the
/// makespan is shorter than the two holds' durations added up.
#[tokio::test(start_paused = true)]
async fn overlapping_holds_shorten_the_run() {
    for seed in 1..=5u64 {
        let setup = generated(TWO, "4", seed);
        let (report, _) = setup.run(|t| t).await.unwrap();
        assert_valid(&setup.tree, &report, &format!("seed {seed}"));
        let held: f64 = [[0, 0], [1, 0]]
            .iter()
            .flat_map(|p| attempts(&report.trace, p))
            .map(|a| a.end - a.start)
            .sum();
        assert!(
            makespan(&report) < held,
            "seed {seed}: makespan {} not below the holds' sum {held}",
            makespan(&report)
        );
    }
}

/// Two robots: one slot (a holder and a worker), so the holds take turns, and the run ends.
/// Three robots: still one slot (⌊3 / 2⌋ = 1), the third arm idles.
#[tokio::test(start_paused = true)]
async fn with_two_or_three_robots_the_holds_take_turns_and_finish() {
    for robots in ["2", "3"] {
        for seed in 0..10u64 {
            let setup = generated(TWO, robots, seed);
            let (report, _) = setup
                .run(|t| {
                    t.delays(delays(seed, seed * 15))
                        .time_limit(Duration::from_secs(600))
                })
                .await
                .unwrap();
            let what = format!("{robots} robots, seed {seed}");
            assert_valid(&setup.tree, &report, &what);
            let (a, b) = (
                attempts(&report.trace, &[0, 0]),
                attempts(&report.trace, &[1, 0]),
            );
            assert!(!overlap(&a, &b), "{what}: holds overlap: {a:?} {b:?}");
        }
    }
}

/// Six robots, three independent WHILEs: three slots, every hold at once.
#[tokio::test(start_paused = true)]
async fn with_six_robots_three_whiles_hold_together() {
    let text = "(AND (WHILE (HOLD a) (PLACE x)) (WHILE (HOLD b) (PLACE y)) \
                (WHILE (HOLD c) (PLACE z)))";
    for seed in 0..6u64 {
        let setup = generated(text, "6", seed);
        let (report, _) = setup.run(|t| t.delays(delays(seed, 30))).await.unwrap();
        let what = format!("seed {seed}");
        assert_valid(&setup.tree, &report, &what);
        let holds: Vec<Vec<Attempt>> = [[0, 0], [1, 0], [2, 0]]
            .iter()
            .map(|p| attempts(&report.trace, p))
            .collect();
        let start = holds
            .iter()
            .map(|h| h.last().unwrap().start)
            .fold(0.0, f64::max);
        let end = holds
            .iter()
            .map(|h| h.last().unwrap().end)
            .fold(f64::INFINITY, f64::min);
        assert!(start < end, "{what}: not all three at once: {holds:?}");
    }
}

/// WHILEs nested two deep need three arms a chain: six robots carry two chains at once, five
/// only one at a time.
#[tokio::test(start_paused = true)]
async fn nested_chains_run_together_with_three_arms_each() {
    let text = "(AND (WHILE (HOLD a) (WHILE (HOLD b) (PLACE x))) \
                (WHILE (HOLD c) (WHILE (HOLD d) (PLACE y))))";
    for (robots, together) in [("6", true), ("5", false)] {
        for seed in 0..4u64 {
            let setup = generated(text, robots, seed);
            let (report, _) = setup
                .run(|t| t.time_limit(Duration::from_secs(600)))
                .await
                .unwrap();
            let what = format!("{robots} robots, seed {seed}");
            assert_valid(&setup.tree, &report, &what);
            let (a, c) = (
                attempts(&report.trace, &[0, 0]),
                attempts(&report.trace, &[1, 0]),
            );
            assert_eq!(overlap(&a, &c), together, "{what}: {a:?} {c:?}");
        }
    }
}

/// Four robots, both holding: one of the two free robots dies half-way through the overlap.
/// The other is left to do both actions, and the run still ends, valid.
#[tokio::test(start_paused = true)]
async fn a_free_robot_dying_while_both_hold_leaves_one_to_finish() {
    for seed in 1..=4u64 {
        let setup = generated(TWO, "4", seed);
        let (clean, _) = setup.run(|t| t).await.unwrap();
        let (a, b) = (
            attempts(&clean.trace, &[0, 0]),
            attempts(&clean.trace, &[1, 0]),
        );
        let (a, b) = (a.last().unwrap(), b.last().unwrap());
        let from = a.start.max(b.start);
        let to = a.end.min(b.end);
        assert!(from < to, "seed {seed}: no overlap to kill in");
        let free = setup
            .world
            .robots
            .iter()
            .find(|r| r.name != a.agent && r.name != b.agent)
            .unwrap()
            .name
            .clone();
        let at = Duration::from_secs_f64((from + to) / 2.0);
        let (report, _) = setup
            .run(|t| {
                t.kill(free.clone(), at)
                    .time_limit(Duration::from_secs(600))
            })
            .await
            .unwrap();
        assert_valid(&setup.tree, &report, &format!("seed {seed}, {free} killed"));
    }
}
