//! The default world for mixed teams (CONTRACTS.md, "Teams of different robots"): every
//! object gets a seeded random shape and size, some too wide for one of the grippers, and is
//! always grasped well by at least one robot of the team — so runs finish.

use grove_agents::compare::{trial, GraspTable};
use grove_agents::scenario::GENERATED_MIN_SCORE;
use grove_agents::{robots_from_arg, Metric, Scenario, Setup};
use grove_framework::runtime::{block_on_virtual, MAX_ATTEMPTS};
use grove_framework::{parse, verify};

const SIX: &str = "(AND (PLACE a) (PLACE b) (PLACE c) (PLACE d) (PLACE e) (PLACE f))";

#[test]
fn the_reported_stall_finishes() {
    // Seed 2 used to give `d` a ball only the Baxter could grasp, at score 12: it failed three
    // times and the PR2 (score 0) never tried.
    let tree = parse(SIX).expect("tree");
    let robots = robots_from_arg("pr2,baxter").expect("team");
    let setup = Setup::generated(tree, &robots, 2, Metric::Grasp).expect("setup");
    let t = block_on_virtual(trial(&setup, Metric::Grasp))
        .expect("runtime")
        .expect("run");
    assert!(t.completed, "{:?}", t.attempts);
    assert!(verify::check(&setup.tree, &t.trace).is_ok());
}

#[test]
fn every_generated_object_has_a_robot_that_grasps_it_well_and_some_are_too_wide_for_one() {
    let tree = parse(SIX).expect("tree");
    let mut one_sided = 0;
    for team in ["pr2,baxter", "baxter,pr2", "pr2,baxter,pr2"] {
        let robots = robots_from_arg(team).expect("team");
        for seed in 1..=12 {
            let setup =
                Setup::generated(tree.clone(), &robots, seed, Metric::Grasp).expect("setup");
            let scores = GraspTable::of(&setup.world);
            assert_eq!(scores.objects.len(), 6);
            for (o, row) in scores.objects.iter().zip(&scores.scores) {
                let best = row.iter().copied().fold(0.0, f32::max);
                assert!(
                    best >= GENERATED_MIN_SCORE,
                    "{team} seed {seed}: {o} {row:?}"
                );
                if row.contains(&0.0) {
                    one_sided += 1;
                }
            }
        }
    }
    assert!(one_sided > 0, "no object was ungraspable for any robot");
}

#[test]
fn generated_mixed_team_runs_finish() {
    let tree = parse(SIX).expect("tree");
    let robots = robots_from_arg("pr2,baxter").expect("team");
    for seed in 1..=8 {
        let setup = Setup::generated(tree.clone(), &robots, seed, Metric::Grasp).expect("setup");
        let t = block_on_virtual(trial(&setup, Metric::Grasp))
            .expect("runtime")
            .expect("run");
        assert!(t.completed, "seed {seed}: {:?}", t.attempts);
        assert!(verify::check(&setup.tree, &t.trace).is_ok(), "seed {seed}");
    }
}

#[test]
fn a_failed_grasp_is_retried_by_the_same_robot() {
    // A PR2 and a Baxter, and one object only the PR2 can grasp, about half the time: after a
    // failure the PR2 must decide again and retry (it used to wait for news that never came),
    // up to MAX_ATTEMPTS.
    let yaml = "task: (THEN (PLACE bar) (PLACE cube))\n\
        robots: [{profile: pr2, base: [0.0, -0.6, 90]}, {profile: baxter, base: [0.0, 0.6, -90]}]\n\
        objects: [{name: bar, shape: {cylinder: {radius: 0.04, height: 0.08}}, at: [0.0, 0.05], goal: [0.1, -0.2]},\n\
                  {name: cube, shape: {box: {size: [0.04, 0.04, 0.04]}}, at: [0.0, 0.2], goal: [-0.1, 0.2]}]\n";
    let scenario = Scenario::from_text(yaml, "inline").expect("scenario");
    let mut retried_and_done = 0;
    for seed in 1..=12 {
        let setup = Setup::from_scenario(&scenario, "inline", None, Some(seed), Metric::Grasp)
            .expect("setup");
        let scores = GraspTable::of(&setup.world).scores[0].clone();
        assert!(
            scores[0] > 10.0 && scores[0] < 40.0,
            "hard for the PR2: {scores:?}"
        );
        assert_eq!(scores[1], 0.0, "too wide for the Baxter");
        let t = block_on_virtual(trial(&setup, Metric::Grasp))
            .expect("runtime")
            .expect("run");
        let failures = t.failed_grasps as u32;
        if t.completed {
            assert!(failures < MAX_ATTEMPTS, "seed {seed}");
            if failures > 0 {
                retried_and_done += 1;
            }
        } else {
            // Only a robot that used up its attempts may leave the leaf undone.
            assert_eq!(failures, MAX_ATTEMPTS, "seed {seed}: {:?}", t.attempts);
        }
        let bar: Vec<_> = t.attempts.iter().filter(|a| a.object == "bar").collect();
        assert_eq!(
            bar.len() as u32,
            failures + u32::from(t.completed),
            "{:?}",
            t.attempts
        );
    }
    assert!(retried_and_done > 0, "no seed exercised a retry");
}
