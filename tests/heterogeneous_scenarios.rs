//! Section 7.2 of the dissertation: the food-serving task with a PR2-like and a Baxter-like
//! robot in three placements (scenarios/food_serving_{1,2,3}.yaml), each run with the
//! distance-only metric and with the distance-and-grasp metric.
//!
//! As in tables 7.1 and 7.2, the PR2 (sideways grasps only) cannot grasp the apple, the orange
//! or the sandwich, and the Baxter (top-down only) can grasp everything, some objects poorly.
//! Distance alone sends the PR2 to an object it cannot grasp, so it fails grasps whatever the
//! seed (a grasp of score 0 never holds); the distance-and-grasp metric, weighing the chance
//! that a grasp holds, gives every object to a robot able to grasp it. Scenario 2 is the
//! continuous case: both robots can grasp the burger, the PR2 far better, and it goes to the
//! PR2 under the grasp metric. One test per scenario says who places what.

use grove_agents::compare::{compare, misallocations, Comparison};
use grove_agents::grasp::success_probability;
use grove_agents::Scenario;
use grove_framework::runtime::ability::CONFIDENT;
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
fn the_scenarios_are_the_food_serving_task_of_figure_7_1_with_the_tables_abilities() {
    for file in SCENARIOS {
        let c = run(file, 1);
        assert_eq!(
            c.tree.to_string(),
            "(AND (THEN (PLACE cup) (AND (PLACE sugar) (PLACE teapot))) (THEN (PLACE sandwich) \
             (OR (PLACE orange) (PLACE apple)) (PLACE burger)))",
            "{file}"
        );
        assert_eq!(c.scores.robots, ["pr2-1", "baxter-2"], "{file}");
        let score = |o: &str, r: &str| c.scores.score(o, r).unwrap_or(-1.0);
        // Table 7.1: the PR2 cannot grasp the apple, the orange or the sandwich ...
        for o in ["apple", "orange", "sandwich"] {
            assert_eq!(score(o, "pr2-1"), 0.0, "{file}: {o}");
        }
        // ... but grasps the cup and the teapot; table 7.2: the Baxter grasps everything.
        for o in ["cup", "teapot"] {
            assert!(score(o, "pr2-1") > 0.0, "{file}: {o}");
        }
        for o in &c.scores.objects {
            assert!(score(o, "baxter-2") > 0.0, "{file}: {o}");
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
            // Every grasp went to a robot able for it.
            for a in &g.attempts {
                let s = c.scores.score(&a.object, &a.agent).unwrap_or(0.0);
                assert!(
                    f64::from(success_probability(s)) >= CONFIDENT,
                    "{file} seed {seed}: {} took {} at score {s}",
                    a.agent,
                    a.object
                );
            }

            let d = &c.distance;
            // Distance alone fails grasps where it sends the PR2 to what it cannot grasp
            // (scenarios 1 and 3; in scenario 2 only the Baxter's poor grasps may fail).
            assert!(
                d.failed_grasps > 0 || file == SCENARIOS[1],
                "{file} seed {seed}:\n{}",
                c.render()
            );
            // ... in scenarios 1 and 3 deterministically so: the PR2 went for an object it
            // scores 0 on (in scenario 2 the Baxter's poor grasps fail).
            let hopeless = d
                .attempts
                .iter()
                .find(|a| c.scores.score(&a.object, &a.agent) == Some(0.0));
            if file != SCENARIOS[1] {
                let hopeless =
                    hopeless.unwrap_or_else(|| panic!("{file} seed {seed}:\n{}", c.render()));
                assert_eq!(hopeless.agent, "pr2-1");
                assert!(hopeless.grasp_failed && !hopeless.done, "{hopeless:?}");
            }
            assert!(
                verify::check(&c.tree, &d.trace).is_ok(),
                "{file} seed {seed}"
            );
        }
    }
}

/// Who placed each object under the distance-and-grasp metric, for seeds 1 to 3.
fn placed_by_grasp(file: &str, expected: &[(&str, &str)]) {
    for seed in 1..=3 {
        let c = run(file, seed);
        let placed = c.grasp.placed_by();
        for (object, robot) in expected {
            assert_eq!(
                placed.get(*object).map(String::as_str),
                Some(*robot),
                "{file} seed {seed}: {object}\n{}",
                c.render()
            );
        }
        assert_eq!(placed.len(), 6, "{file} seed {seed}: {placed:?}");
    }
}

#[test]
fn scenario_1_the_pr2_places_the_cup_and_the_teapot_the_baxter_the_food() {
    // As in the dissertation's grasp trial: "the cup, sugar, and tea were all allocated to the
    // PR2, and the other objects were allocated to the Baxter".
    placed_by_grasp(
        SCENARIOS[0],
        &[
            ("cup", "pr2-1"),
            ("teapot", "pr2-1"),
            ("sugar", "pr2-1"),
            ("sandwich", "baxter-2"),
            ("orange", "baxter-2"),
            ("burger", "baxter-2"),
        ],
    );
    // Distance alone: the Baxter goes for the cup, nearer it, first.
    let c = run(SCENARIOS[0], 1);
    let first = c.distance.attempts.iter().find(|a| a.object == "cup");
    assert_eq!(first.map(|a| a.agent.as_str()), Some("baxter-2"));
}

#[test]
fn scenario_2_the_burger_both_can_grasp_goes_to_the_pr2_that_grasps_it_better() {
    let c = run(SCENARIOS[1], 1);
    let pr2 = c.scores.score("burger", "pr2-1").unwrap_or(0.0);
    let baxter = c.scores.score("burger", "baxter-2").unwrap_or(0.0);
    // The continuous case (tables: 91 vs 13): both can, the PR2 far better.
    assert!(baxter > 0.0 && pr2 > 3.0 * baxter, "{pr2} vs {baxter}");
    placed_by_grasp(
        SCENARIOS[1],
        &[
            ("burger", "pr2-1"),
            ("cup", "pr2-1"),
            ("teapot", "pr2-1"),
            ("sandwich", "baxter-2"),
            ("orange", "baxter-2"),
        ],
    );
}

#[test]
fn scenario_3_the_baxter_places_the_apple_and_the_burger_the_pr2_the_teapot() {
    placed_by_grasp(
        SCENARIOS[2],
        &[
            ("apple", "baxter-2"),
            ("burger", "baxter-2"),
            ("teapot", "pr2-1"),
            ("cup", "pr2-1"),
            ("sandwich", "baxter-2"),
            ("sugar", "baxter-2"),
        ],
    );
}

#[test]
fn the_reversed_variant_keeps_the_baxter_from_the_wide_cup() {
    let c = run("scenarios/food_serving_reversed.yaml", 1);
    assert_eq!(c.scores.score("cup", "baxter-2"), Some(0.0));
    assert!(c.grasp.completed && c.grasp.failed_grasps == 0);
    assert_eq!(
        c.grasp.placed_by().get("cup").map(String::as_str),
        Some("pr2-1")
    );
    assert!(c.distance.failed_grasps > 0);
}

#[test]
fn the_allocation_check_passes_the_grasp_metric_and_catches_distance_only() {
    let mut caught = 0;
    for file in SCENARIOS {
        let c = run(file, 1);
        let wrong = misallocations(&c.tree, &c.world, &c.grasp.trace);
        assert!(wrong.is_empty(), "{file}: {wrong:?}");
        let wrong = misallocations(&c.tree, &c.world, &c.distance.trace);
        caught += usize::from(!wrong.is_empty());
        for m in &wrong {
            assert_eq!(c.scores.score(&m.object, &m.agent), Some(0.0), "{m:?}");
            assert!(!m.idle_able.is_empty());
        }
    }
    // The check can fail: distance alone misallocates in at least one scenario.
    assert!(caught > 0, "distance-only should misallocate somewhere");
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
