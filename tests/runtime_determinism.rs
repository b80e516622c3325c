//! Same seed, same run: the trace of a run depends only on its inputs.

use grove_agents::{robots_from_arg, Metric, Setup};
use grove_framework::parse;
use grove_framework::runtime::{block_on_virtual, Delays};
use std::time::Duration;

fn trace_of(seed: u64) -> String {
    let tree = parse(
        "(AND (THEN (PLACE a) (OR (PLACE b) (PLACE c))) (AND (PLACE d) (PLACE e) (PLACE f)))",
    )
    .unwrap();
    let setup =
        Setup::generated(tree, &robots_from_arg("3").unwrap(), seed, Metric::Grasp).unwrap();
    let (report, _) = block_on_virtual(setup.run(|t| {
        t.delays(Delays {
            min: Duration::ZERO,
            max: Duration::from_millis(80),
            seed,
        })
    }))
    .unwrap()
    .unwrap();
    assert!(report.completed);
    report.trace.to_json_lines()
}

#[test]
fn the_same_seed_gives_the_same_trace() {
    for seed in [1, 2, 3] {
        assert_eq!(trace_of(seed), trace_of(seed), "seed {seed}");
    }
}

#[test]
fn different_seeds_give_different_worlds() {
    assert_ne!(trace_of(1), trace_of(2));
}
