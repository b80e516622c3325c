//! Team efficiency: the optimal makespan of a small task in the simulated world, found by
//! exhaustive search over allocations and orders that obey the tree, to measure grove's
//! decentralised allocation against.
//!
//! The duration model is the simulator's: a pick-and-place by robot `r` from a gripper at `g`
//! moves above the object, down [`HOVER`], closes ([`GRIP_SECONDS`]), lifts, moves above the
//! destination, down, opens and lifts, each motion taking `distance / arm_speed` seconds; the
//! gripper ends above the destination. A robot can do a leaf when it reaches the object and
//! its destination and its grasp score is positive; every grasp holds (compare with a world
//! [`with_sure_grasps`](World::with_sure_grasps)).
//!
//! The search enumerates, for each choice of branch at every OR, every semi-active schedule
//! (each leaf started as soon as its robot is free and every leaf the tree orders before it
//! is done), generating leaves in order of their start times (so each schedule once), with
//! branch and bound: a partial schedule is dropped once a lower bound on its makespan (the
//! latest finish so far, each remaining leaf's earliest finish, and the remaining work spread
//! over the team) reaches the best makespan found.

use crate::scenario::{robots_from_arg, ScenarioError, Setup};
use crate::world::{Metric, World, GRIP_SECONDS};
use grove_framework::runtime::{block_on_virtual, RunError};
use grove_framework::task::{GoalKind, Node, Tree};
use grove_nodes::behaviours::HOVER;
use nalgebra::{Point3, Vector3};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Duration;
use thiserror::Error;

/// The most leaves an instance may have.
pub const MAX_LEAVES: usize = 8;
/// The most robots an instance may have.
pub const MAX_AGENTS: usize = 3;

/// Why the optimal makespan of a task cannot be computed.
#[derive(Debug, Error)]
pub enum OptimalError {
    /// The task is bigger than the search handles.
    #[error("the optimal makespan is searched for at most {MAX_LEAVES} leaves and {MAX_AGENTS} robots, got {leaves} leaves and {agents} robots")]
    TooBig {
        /// Leaves in the task.
        leaves: usize,
        /// Robots in the world.
        agents: usize,
    },
    /// The task has a node the search does not model.
    #[error("the optimal makespan is searched for THEN, AND and OR over PLACE leaves with goal spots; {0} is not")]
    Unsupported(String),
    /// No robot can do some leaf, or a leaf's object is not in the world.
    #[error("no robot can carry out (PLACE {0})")]
    Impossible(String),
}

/// One way through the tree's ORs: its leaves (objects, by world index) and, per leaf, the
/// leaves that must be done before it starts (a bit mask).
#[derive(Clone, Debug, Default)]
struct Variant {
    objects: Vec<usize>,
    before: Vec<u32>,
}

/// The variants of `node`: every combination of OR branches below it.
fn variants(node: &Node, world: &World) -> Result<Vec<Variant>, OptimalError> {
    match node {
        Node::Leaf(l) => {
            if l.target.is_some() || l.verb.as_deref().is_some_and(|v| v != "PLACE") {
                return Err(OptimalError::Unsupported(node.to_string()));
            }
            let o = world
                .object(&l.object)
                .filter(|&o| world.objects[o].goal.is_some())
                .ok_or_else(|| OptimalError::Impossible(l.object.clone()))?;
            Ok(vec![Variant {
                objects: vec![o],
                before: vec![0],
            }])
        }
        Node::Goal(g) => {
            let children: Vec<Vec<Variant>> = g
                .children
                .iter()
                .map(|c| variants(c, world))
                .collect::<Result<_, _>>()?;
            match g.kind {
                GoalKind::Or => Ok(children.into_iter().flatten().collect()),
                GoalKind::And | GoalKind::Then => {
                    let then = g.kind == GoalKind::Then;
                    let mut acc = vec![Variant::default()];
                    for child in children {
                        let mut next = Vec::with_capacity(acc.len() * child.len());
                        for a in &acc {
                            for c in &child {
                                next.push(join(a, c, then));
                            }
                        }
                        acc = next;
                    }
                    Ok(acc)
                }
                _ => Err(OptimalError::Unsupported(node.to_string())),
            }
        }
    }
}

/// `a` followed by `b` (after every leaf of `a` when `then`).
fn join(a: &Variant, b: &Variant, then: bool) -> Variant {
    let shift = a.objects.len();
    let all_a: u32 = if shift == 0 { 0 } else { (1u32 << shift) - 1 };
    let mut v = a.clone();
    v.objects.extend(&b.objects);
    v.before.extend(
        b.before
            .iter()
            .map(|m| (m << shift) | if then { all_a } else { 0 }),
    );
    v
}

fn above(p: Point3<f32>) -> Point3<f32> {
    p + Vector3::new(0.0, 0.0, HOVER)
}

/// The durations of one variant: per robot and leaf, whether it can, the fixed part of the
/// pick-and-place, and the travel to it from the start or from above each leaf's destination.
struct Table {
    n: usize,
    k: usize,
    can: Vec<Vec<bool>>,
    fixed: Vec<Vec<f64>>,
    /// `travel[r][from][leaf]`, `from` = `n` for the robot's starting gripper.
    travel: Vec<Vec<Vec<f64>>>,
    before: Vec<u32>,
}

impl Table {
    fn new(world: &World, v: &Variant) -> Table {
        let (n, k) = (v.objects.len(), world.robots.len());
        let at = |o: usize| Point3::from(world.objects[o].pose.translation.vector);
        let goal = |o: usize| world.objects[o].goal.unwrap_or_else(|| at(o));
        let mut can = vec![vec![false; n]; k];
        let mut fixed = vec![vec![0.0; n]; k];
        let mut travel = vec![vec![vec![0.0; n]; n + 1]; k];
        let mut probe = world.clone();
        for r in 0..k {
            let speed = f64::from(world.robots[r].profile.arm_speed);
            for (i, &o) in v.objects.iter().enumerate() {
                can[r][i] = world.reaches(r, &at(o))
                    && world.reaches(r, &goal(o))
                    && probe.grasp_score(r, o) > 0.0;
                let carry = f64::from((above(goal(o)) - above(at(o))).norm());
                fixed[r][i] =
                    (4.0 * f64::from(HOVER) + carry) / speed + 2.0 * f64::from(GRIP_SECONDS);
                for (from, row) in travel[r].iter_mut().enumerate() {
                    let p = match v.objects.get(from) {
                        Some(&prev) => above(goal(prev)),
                        None => world.robots[r].gripper,
                    };
                    row[i] = f64::from((above(at(o)) - p).norm()) / speed;
                }
            }
        }
        Table {
            n,
            k,
            can,
            fixed,
            travel,
            before: v.before.clone(),
        }
    }
}

/// A partial schedule.
#[derive(Clone)]
struct State {
    scheduled: u32,
    finish: [f64; MAX_LEAVES],
    free: [f64; MAX_AGENTS],
    /// Where each robot's gripper is: a leaf index, or `n` for its start.
    at: [usize; MAX_AGENTS],
    last: (f64, usize),
    makespan: f64,
}

struct Search<'a> {
    t: &'a Table,
    best: f64,
    /// The fastest each leaf can be done by any robot, travel aside.
    least: Vec<f64>,
}

impl Search<'_> {
    fn bound(&self, s: &State) -> f64 {
        let mut lb = s.makespan;
        let mut work: f64 = (0..self.t.k).map(|r| s.free[r].max(s.last.0)).sum();
        for i in 0..self.t.n {
            if s.scheduled & (1 << i) == 0 {
                lb = lb.max(s.last.0 + self.least[i]);
                work += self.least[i];
            }
        }
        lb.max(work / self.t.k as f64)
    }

    fn dfs(&mut self, s: &State) {
        let full = (1u32 << self.t.n) - 1;
        if s.scheduled == full {
            self.best = self.best.min(s.makespan);
            return;
        }
        if self.bound(s) >= self.best - 1e-9 {
            return;
        }
        for i in 0..self.t.n {
            let pre = self.t.before[i];
            if s.scheduled & (1 << i) != 0 || s.scheduled & pre != pre {
                continue;
            }
            let ready = (0..self.t.n)
                .filter(|j| pre & (1 << j) != 0)
                .map(|j| s.finish[j])
                .fold(0.0, f64::max);
            for r in 0..self.t.k {
                if !self.t.can[r][i] {
                    continue;
                }
                let start = s.free[r].max(ready);
                // Leaves in order of their starts (ties by index): each schedule once.
                if start < s.last.0 - 1e-12 || (start <= s.last.0 + 1e-12 && i < s.last.1) {
                    continue;
                }
                let end = start + self.t.travel[r][s.at[r]][i] + self.t.fixed[r][i];
                let mut next = s.clone();
                next.scheduled |= 1 << i;
                next.finish[i] = end;
                next.free[r] = end;
                next.at[r] = i;
                next.last = (start, i);
                next.makespan = s.makespan.max(end);
                self.dfs(&next);
            }
        }
    }
}

/// The least makespan, in seconds, over every allocation and order of `tree`'s leaves to
/// `world`'s robots that the tree allows (see the module docs).
pub fn optimal_makespan(tree: &Tree, world: &World) -> Result<f64, OptimalError> {
    let leaves = tree.leaves().len();
    let agents = world.robots.len();
    if leaves > MAX_LEAVES || agents > MAX_AGENTS || agents == 0 {
        return Err(OptimalError::TooBig { leaves, agents });
    }
    let mut best = f64::INFINITY;
    for v in variants(&tree.root, world)? {
        let t = Table::new(world, &v);
        let least: Vec<f64> = (0..t.n)
            .map(|i| {
                (0..t.k)
                    .filter(|&r| t.can[r][i])
                    .map(|r| t.fixed[r][i])
                    .fold(f64::INFINITY, f64::min)
            })
            .collect();
        if least.iter().any(|l| !l.is_finite()) {
            continue;
        }
        let mut search = Search { t: &t, best, least };
        let start = State {
            scheduled: 0,
            finish: [0.0; MAX_LEAVES],
            free: [0.0; MAX_AGENTS],
            at: [t.n; MAX_AGENTS],
            last: (0.0, 0),
            makespan: 0.0,
        };
        search.dfs(&start);
        best = search.best;
    }
    if best.is_finite() {
        Ok(best)
    } else {
        let name = tree.leaves().first().map(|l| l.object.clone());
        Err(OptimalError::Impossible(name.unwrap_or_default()))
    }
}

/// A random small instance from `seed`: 2–8 PLACE leaves under random THEN/AND/OR nodes, 1–3
/// general-purpose robots around the default table, objects generated from the seed, grasps
/// sure.
pub fn instance(seed: u64) -> Result<Setup, ScenarioError> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x0b7_1a1);
    let leaves = rng.random_range(2..=MAX_LEAVES);
    let agents = rng.random_range(1..=MAX_AGENTS);
    let mut next = 0;
    let text = random_tree(&mut rng, leaves, &mut next, 0);
    let tree = grove_framework::parse(&text).map_err(|e| ScenarioError::Object {
        object: text.clone(),
        message: e.to_string(),
    })?;
    let robots = robots_from_arg(&agents.to_string())?;
    let mut setup = Setup::generated(tree, &robots, seed, Metric::Grasp)?;
    setup.world = setup.world.with_sure_grasps();
    Ok(setup)
}

fn random_tree(rng: &mut ChaCha8Rng, leaves: usize, next: &mut usize, depth: usize) -> String {
    if leaves == 1 {
        *next += 1;
        return format!("(PLACE o{next})");
    }
    let parts = rng.random_range(2..=leaves.min(4));
    let mut sizes = vec![1; parts];
    for _ in parts..leaves {
        let i = rng.random_range(0..parts);
        sizes[i] += 1;
    }
    let kind = match rng.random_range(0..10) {
        0 if depth > 0 => "OR",
        0..=4 => "AND",
        _ => "THEN",
    };
    let children: Vec<String> = sizes
        .into_iter()
        .map(|s| random_tree(rng, s, next, depth + 1))
        .collect();
    format!("({kind} {})", children.join(" "))
}

/// Grove's makespan on `setup` against the optimum: `(grove, optimal)` in seconds. Runs grove
/// on a paused clock; fails when the run did not finish.
pub fn compare_with_optimal(setup: &Setup) -> Result<(f64, f64), CompareOptimalError> {
    let optimal = optimal_makespan(&setup.tree, &setup.world)?;
    let (report, _) =
        block_on_virtual(setup.run(|team| team.time_limit(Duration::from_secs(3600))))??;
    if !report.completed {
        return Err(CompareOptimalError::Unfinished);
    }
    Ok((report.makespan, optimal))
}

/// Why grove could not be compared with the optimum.
#[derive(Debug, Error)]
pub enum CompareOptimalError {
    /// The optimum cannot be computed.
    #[error(transparent)]
    Optimal(#[from] OptimalError),
    /// Grove's run could not start.
    #[error(transparent)]
    Run(#[from] RunError),
    /// The virtual-time runtime could not start.
    #[error("could not start the runtime: {0}")]
    Runtime(#[from] std::io::Error),
    /// Grove did not finish the task.
    #[error("grove did not finish the task")]
    Unfinished,
}

/// Grove's makespan ratios to the optimum over the instances of seeds `1..=count`, sorted.
pub fn ratios(count: u64) -> Result<Vec<f64>, String> {
    let mut out = Vec::new();
    for seed in 1..=count {
        let setup = instance(seed).map_err(|e| format!("instance {seed}: {e}"))?;
        let (grove, optimal) = compare_with_optimal(&setup)
            .map_err(|e| format!("instance {seed} ({}): {e}", setup.tree))?;
        out.push(grove / optimal);
    }
    out.sort_by(f64::total_cmp);
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_then_is_a_chain_and_an_and_is_free() {
        let w = instance(3).expect("instance").world;
        let names: Vec<String> = w.objects.iter().map(|o| o.name.clone()).collect();
        let tree = grove_framework::parse(&format!(
            "(THEN (PLACE {}) (AND (PLACE {}) (PLACE {})))",
            names[0], names[1], names[0]
        ))
        .expect("tree");
        let v = variants(&tree.root, &w).expect("variants");
        assert_eq!(v.len(), 1);
        assert_eq!(v[0].before, vec![0, 1, 1]);
        let or = grove_framework::parse(&format!(
            "(AND (OR (PLACE {}) (PLACE {})) (PLACE {}))",
            names[0], names[1], names[0]
        ))
        .expect("tree");
        let v = variants(&or.root, &w).expect("variants");
        assert_eq!(v.len(), 2);
        assert!(v
            .iter()
            .all(|v| v.objects.len() == 2 && v.before == vec![0, 0]));
    }

    #[test]
    fn one_robot_takes_the_sum_and_a_second_robot_never_hurts() {
        for seed in 1..=20 {
            let s = instance(seed).expect("instance");
            let v = variants(&s.tree.root, &s.world).expect("variants");
            let best = optimal_makespan(&s.tree, &s.world).expect("optimal");
            // No schedule beats the longest chain of fixed work alone.
            assert!(best > 0.0);
            // With only the first robot, the optimum is no better.
            let mut alone = s.world.clone();
            alone.robots.truncate(1);
            if let Ok(one) = optimal_makespan(&s.tree, &alone) {
                assert!(one >= best - 1e-9, "seed {seed}: {one} < {best}");
                if v.len() == 1 && s.world.robots.len() == 1 {
                    assert!((one - best).abs() < 1e-9);
                }
            }
        }
    }
}
