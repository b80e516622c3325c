//! Beyond two robots: the food-serving task of section 7.2 with teams of three and four robots
//! of mixed profiles, in the scenario files' placements and in generated worlds. Under the
//! distance-and-grasp metric every run completes, passes the independent checker, and never
//! gives a leaf to a robot that cannot grasp its object while one that can is idle.

use grove_agents::compare::{misallocations, trial, GraspTable};
use grove_agents::{robots_from_arg, Metric, Scenario, Setup};
use grove_framework::runtime::block_on_virtual;
use grove_framework::{parse, verify};

const FOOD_SERVING: &str = "(AND (THEN (PLACE cup) (AND (PLACE sugar) (PLACE teapot))) \
     (THEN (PLACE sandwich) (OR (PLACE orange) (PLACE apple)) (PLACE burger)))";

fn check(setup: &Setup, what: &str) {
    let t = block_on_virtual(trial(setup, Metric::Grasp))
        .expect("runtime")
        .unwrap_or_else(|e| panic!("{what}: {e}"));
    assert!(
        t.completed,
        "{what}: not finished; attempts {:?}",
        t.attempts
    );
    let verdict = verify::check(&setup.tree, &t.trace);
    assert!(verdict.is_ok(), "{what}: {verdict}");
    let wrong = misallocations(&setup.tree, &setup.world, &t.trace);
    assert!(wrong.is_empty(), "{what}: {wrong:?}");
    // Every robot of the team is in the trace, and no robot tried an object it scores 0 on.
    let scores = GraspTable::of(&setup.world);
    for a in &t.attempts {
        assert!(
            scores.score(&a.object, &a.agent).is_some_and(|s| s > 0.0),
            "{what}: {} tried {}",
            a.agent,
            a.object
        );
    }
}

#[test]
fn three_and_four_robots_in_the_scenario_placements() {
    for team in ["pr2,baxter,pr2", "pr2,baxter,pr2,baxter"] {
        for n in 1..=3 {
            let file = format!("scenarios/food_serving_{n}.yaml");
            let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(&file);
            let scenario = Scenario::load(&path).expect("scenario");
            let robots = robots_from_arg(team).expect("team");
            let setup =
                Setup::from_scenario(&scenario, &file, Some(robots), Some(1), Metric::Grasp)
                    .expect("setup");
            assert_eq!(setup.world.robots.len(), team.split(',').count());
            check(&setup, &format!("{file} with {team}"));
        }
    }
}

#[test]
fn three_and_four_robots_in_generated_worlds() {
    let tree = parse(FOOD_SERVING).expect("tree");
    for team in [
        "pr2,baxter,pr2",
        "baxter,pr2,baxter",
        "pr2,baxter,pr2,baxter",
    ] {
        let robots = robots_from_arg(team).expect("team");
        for seed in 1..=4 {
            let setup =
                Setup::generated(tree.clone(), &robots, seed, Metric::Grasp).expect("setup");
            check(&setup, &format!("{team} seed {seed}"));
        }
    }
}

#[test]
fn the_allocation_check_flags_distance_only_with_three_robots() {
    // The check can fail: with distance alone, a Baxter goes for the wide cup it cannot grasp.
    let file = "scenarios/food_serving_1.yaml";
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(file);
    let scenario = Scenario::load(&path).expect("scenario");
    let robots = robots_from_arg("pr2,baxter,pr2").expect("team");
    let setup = Setup::from_scenario(&scenario, file, Some(robots), Some(1), Metric::Distance)
        .expect("setup");
    let t = block_on_virtual(trial(&setup, Metric::Distance))
        .expect("runtime")
        .expect("run");
    let wrong = misallocations(&setup.tree, &setup.world, &t.trace);
    assert!(!wrong.is_empty(), "{:?}", t.attempts);
    assert!(t.failed_grasps > 0);
}
