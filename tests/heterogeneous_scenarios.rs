//! Section 7.2 of the dissertation: the food-serving task with a PR2-like and a Baxter-like
//! robot in three placements (scenarios/food_serving_{1,2,3}.yaml), each run with the
//! distance-only metric and with the distance-and-grasp metric.
//!
//! The placements put an object the nearer robot cannot grasp at all (score 0: too wide for
//! the Baxter's gripper, or out of the PR2's reach) where allocating by distance sends that robot
//! to it, so distance-only fails grasps whatever the seed (a grasp of score 0 never holds), while
//! the distance-and-grasp metric never gives a robot an object it cannot grasp, and the grasps
//! it does give score at least 55 (they hold more than 99.7 % of the time).

use grove_agents::compare::{compare, misallocations, Comparison};
use grove_agents::Scenario;
use grove_framework::verify;

const SCENARIOS: [&str; 3] = [
    "scenarios/food_serving_1.yaml",
    "scenarios/food_serving_2.yaml",
    "scenarios/food_serving_3.yaml",
];

fn run(file: &str, seed: u64) -> Comparison {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let scenario = Scenario::load(&path).unwrap_or_else(|e| panic!("{file}: {e}"));
    compare(&scenario, file, None, Some(seed)).unwrap_or_else(|e| panic!("{file}: {e}"))
}

#[test]
fn the_scenarios_are_the_food_serving_task_of_figure_7_1() {
    for file in SCENARIOS {
        let c = run(file, 1);
        assert_eq!(
            c.tree.to_string(),
            "(AND (THEN (PLACE cup) (AND (PLACE sugar) (PLACE teapot))) (THEN (PLACE sandwich) \
             (OR (PLACE orange) (PLACE apple)) (PLACE burger)))",
            "{file}"
        );
        assert_eq!(c.scores.robots, ["pr2-1", "baxter-2"], "{file}");
        // Each robot has objects only it can grasp, as in tables 7.1 and 7.2.
        for robot in 0..2 {
            let only: Vec<&String> = c
                .scores
                .objects
                .iter()
                .zip(&c.scores.scores)
                .filter(|(_, row)| row[robot] > 0.0 && row[1 - robot] == 0.0)
                .map(|(o, _)| o)
                .collect();
            assert!(
                !only.is_empty(),
                "{file}: robot {robot} has no object of its own"
            );
        }
        // Every object can be grasped well by some robot.
        for (o, row) in c.scores.objects.iter().zip(&c.scores.scores) {
            assert!(row.iter().any(|s| *s >= 55.0), "{file}: {o} {row:?}");
        }
    }
}

#[test]
fn distance_and_grasp_never_fails_a_grasp_and_distance_only_does() {
    for file in SCENARIOS {
        for seed in 1..=3 {
            let c = run(file, seed);
            let g = &c.grasp;
            assert!(
                g.completed,
                "{file} seed {seed}: grasp metric did not finish"
            );
            assert_eq!(g.failed_grasps, 0, "{file} seed {seed}:\n{}", c.render());
            assert!(
                verify::check(&c.tree, &g.trace).is_ok(),
                "{file} seed {seed}"
            );
            for a in &g.attempts {
                let s = c.scores.score(&a.object, &a.agent).unwrap_or(0.0);
                assert!(
                    s >= 55.0,
                    "{file} seed {seed}: {} took {} at score {s}",
                    a.agent,
                    a.object
                );
            }

            let d = &c.distance;
            assert!(
                d.completed,
                "{file} seed {seed}: distance metric did not finish"
            );
            assert!(d.failed_grasps > 0, "{file} seed {seed}:\n{}", c.render());
            // ... and deterministically so: some robot went for an object it scores 0 on.
            let hopeless = d
                .attempts
                .iter()
                .find(|a| c.scores.score(&a.object, &a.agent) == Some(0.0));
            let hopeless =
                hopeless.unwrap_or_else(|| panic!("{file} seed {seed}:\n{}", c.render()));
            assert!(hopeless.grasp_failed && !hopeless.done, "{hopeless:?}");
            assert!(
                verify::check(&c.tree, &d.trace).is_ok(),
                "{file} seed {seed}"
            );
            // Knocking objects about costs time.
            assert!(
                d.makespan > g.makespan,
                "{file} seed {seed}:\n{}",
                c.render()
            );
        }
    }
}

#[test]
fn the_allocation_check_passes_the_grasp_metric_and_catches_distance_only() {
    for file in SCENARIOS {
        let c = run(file, 1);
        let wrong = misallocations(&c.tree, &c.world, &c.grasp.trace);
        assert!(wrong.is_empty(), "{file}: {wrong:?}");
        let wrong = misallocations(&c.tree, &c.world, &c.distance.trace);
        assert!(
            !wrong.is_empty(),
            "{file}: distance-only should misallocate"
        );
        for m in &wrong {
            assert_eq!(c.scores.score(&m.object, &m.agent), Some(0.0), "{m:?}");
            assert!(!m.idle_able.is_empty());
        }
    }
}

#[test]
fn the_report_lists_scores_trials_and_allocations() {
    let c = run(SCENARIOS[0], 1);
    let text = c.render();
    for needle in [
        "food serving, scenario 1",
        "pr2-1",
        "baxter-2",
        "distance-only",
        "distance-and-grasp",
        "failed grasps",
        "makespan (s)",
        "teapot",
        "burger",
    ] {
        assert!(text.contains(needle), "missing {needle:?} in\n{text}");
    }
    // One row per object, the score of each robot in it.
    let cup = text
        .lines()
        .find(|l| l.trim_start().starts_with("cup "))
        .unwrap_or_else(|| panic!("{text}"));
    let numbers: Vec<i64> = cup
        .split_whitespace()
        .skip(1)
        .map(|n| n.parse().unwrap_or(-1))
        .collect();
    let expected: Vec<i64> = c.scores.scores[0]
        .iter()
        .map(|s| s.round() as i64)
        .collect();
    assert_eq!(numbers, expected, "{cup}");
}
