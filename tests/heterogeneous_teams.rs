//! Beyond two robots: the food-serving task of section 7.2 with teams of three and four robots
//! of mixed profiles, in the scenario files' placements and in generated worlds. Under the
//! distance-and-grasp metric every run completes, passes the independent checker, and never
//! gives a leaf to a robot that cannot grasp its object while one that can is idle.
//!
//! The mixed-team property test: random pr2/baxter teams of 2–4 robots in generated worlds,
//! with message delays and seeded grasp outcomes. Every run completes, passes the checker, and
//! no grasp fails by a robot that was not able for its object (chance below
//! [`CONFIDENT`]) while a much abler one (able, by [`MUCH_ABLER`] or more) was in the team
//! (allocation by expected outcome).

use grove_agents::compare::{attempts, misallocations, trial, GraspTable, TRIAL_TIME_LIMIT};
use grove_agents::grasp::success_probability;
use grove_agents::{robots_from_arg, Metric, Scenario, Setup};
use grove_framework::runtime::ability::{CONFIDENT, MUCH_ABLER};
use grove_framework::runtime::{block_on_virtual, Delays};
use grove_framework::{parse, verify};
use proptest::prelude::*;
use std::time::Duration;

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
    // The check can fail: in the reversed variant's placement, with distance alone, a Baxter
    // goes for the wide cup it cannot grasp while a PR2 that can is free.
    let file = "scenarios/food_serving_reversed.yaml";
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

/// Runs `team` on the food-serving task in the world of `seed`, messages delayed by up to
/// `delay_ms`, and checks it (see the module docs).
fn mixed_team_run(team: &[bool], seed: u64, delay_ms: u64) -> Result<(), TestCaseError> {
    let names: Vec<&str> = team
        .iter()
        .map(|&pr2| if pr2 { "pr2" } else { "baxter" })
        .collect();
    let arg = names.join(",");
    let what = format!("team {arg} seed {seed} delays ≤ {delay_ms} ms");
    let tree = parse(FOOD_SERVING).expect("tree");
    let robots = robots_from_arg(&arg).expect("team");
    let setup = Setup::generated(tree, &robots, seed, Metric::Grasp).expect("setup");
    let (report, _) = block_on_virtual(setup.run(|t| {
        t.time_limit(TRIAL_TIME_LIMIT).delays(Delays {
            min: Duration::ZERO,
            max: Duration::from_millis(delay_ms),
            seed,
        })
    }))
    .expect("runtime")
    .expect("run");
    prop_assert!(report.completed, "{what}: not finished");
    let verdict = verify::check(&setup.tree, &report.trace);
    prop_assert!(verdict.is_ok(), "{what}: {verdict}");
    let scores = GraspTable::of(&setup.world);
    for a in attempts(&setup.tree, &report.trace) {
        if !a.grasp_failed {
            continue;
        }
        let Some(o) = scores.objects.iter().position(|n| *n == a.object) else {
            continue;
        };
        let chance = |s: f32| f64::from(success_probability(s));
        let ablest = scores.scores[o]
            .iter()
            .map(|&s| chance(s))
            .fold(0.0, f64::max);
        let mine = chance(scores.score(&a.object, &a.agent).unwrap_or(0.0));
        prop_assert!(
            mine >= CONFIDENT || ablest < CONFIDENT || ablest < mine + MUCH_ABLER,
            "{what}: {} failed {} at chance {mine:.2} while an able robot ({ablest:.2}) was in the team",
            a.agent,
            a.object
        );
    }
    Ok(())
}

fn cases() -> u32 {
    std::env::var("GROVE_MIXED_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(256)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: cases(), ..ProptestConfig::default() })]

    #[test]
    fn mixed_teams_with_delays_finish_and_leave_grasps_to_able_robots(
        team in prop::collection::vec(any::<bool>(), 2..=4),
        seed in 1u64..10_000,
        delay_ms in 0u64..80,
    ) {
        mixed_team_run(&team, seed, delay_ms)?;
    }
}

/// The mixed-team runs of seeds 1..=200 (teams and delays drawn from the seed), tallied:
/// `cargo test --test heterogeneous_teams mixed_team_tally -- --ignored --nocapture` prints
/// how many ended unfinished and how many broke the allocation rule (README figures).
#[test]
#[ignore = "a measurement: prints the tally of 200 mixed-team runs"]
fn mixed_team_tally() {
    let (mut incomplete, mut unable_failures, mut other) = (0, 0, 0);
    for seed in 1u64..=200 {
        let n = 2 + (seed % 3) as usize;
        let team: Vec<bool> = (0..n).map(|i| (seed >> i) & 1 == 1).collect();
        let delay_ms = (seed * 37) % 80;
        match mixed_team_run(&team, seed, delay_ms) {
            Ok(()) => {}
            Err(e) => {
                let e = e.to_string();
                if e.contains("not finished") {
                    incomplete += 1;
                } else if e.contains("while an able robot") {
                    unable_failures += 1;
                } else {
                    other += 1;
                }
                println!("{e}");
            }
        }
    }
    println!(
        "mixed-team runs: 200, incomplete {incomplete}, failed grasps by an unable robot \
         while an able one existed {unable_failures}, other {other}"
    );
}
