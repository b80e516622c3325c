//! Shared by the tests that run teams of simulated robots in generated worlds: the team of
//! long-reach robots and the generated setup of a tree.
#![allow(dead_code)]

use grove_agents::scenario::{ProfileSpec, RobotSpec};
use grove_agents::world::generic_profile;
use grove_agents::{robots_from_arg, Metric, Setup};
use grove_framework::parse;

/// `n` generic robots that reach the whole table. With the stock reach some spots are within
/// one robot's reach only; when every robot able to finish an action is holding, or a knocked
/// object rolls out of the free robots' reach mid-action, nobody can finish it without dropping
/// a hold. That is the world's doing, not the runtime's, so tests of the runtime leave reach
/// out of it.
pub fn long_reach(n: usize) -> Vec<RobotSpec> {
    let mut profile = generic_profile();
    profile.reach.max_distance = 2.0;
    (1..=n)
        .map(|i| RobotSpec {
            name: Some(format!("robot{i}")),
            profile: Some(ProfileSpec::Inline(profile.clone())),
            base: None,
        })
        .collect()
}

/// The world generated for `tree` (notation) and `robots` (as `--robots` takes them) with the
/// grasp metric.
pub fn generated(tree: &str, robots: &str, seed: u64) -> Setup {
    Setup::generated(
        parse(tree).expect("the test's tree parses"),
        &robots_from_arg(robots).expect("the test's robots"),
        seed,
        Metric::Grasp,
    )
    .expect("the test's world is generated")
}
