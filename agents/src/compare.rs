//! The experiment of section 7.2 of the dissertation: one scenario run with the distance-only
//! metric and with the distance-and-grasp metric (equation 7.1), compared by their grasp
//! scores (tables 7.1 and 7.2), who carried out which leaf, how many grasps failed and how
//! long the task took; and a check, from a run's trace, that the grasp metric never gave a leaf
//! to a robot that cannot grasp its object while one that can was free.
//!
//! ```no_run
//! use grove_agents::compare::compare;
//! use grove_agents::Scenario;
//!
//! let scenario = Scenario::load("scenarios/food_serving_1.yaml".as_ref()).unwrap();
//! let comparison = compare(&scenario, "scenarios/food_serving_1.yaml", None, None).unwrap();
//! print!("{}", comparison.render());
//! ```

use crate::grasp;
use crate::scenario::{RobotSpec, Scenario, ScenarioError, Setup};
use crate::world::{Metric, World};
use grove_framework::runtime::{block_on_virtual, RunError};
use grove_framework::task::{Path, Tree};
use grove_framework::trace::{EventKind, NodeState, Trace};
use std::collections::{BTreeMap, BTreeSet};
use std::fmt::Write as _;
use std::time::Duration;
use thiserror::Error;

/// How long a trial may take, in virtual seconds, before it counts as not finished.
pub const TRIAL_TIME_LIMIT: Duration = Duration::from_secs(3600);

/// Grasp scores (0–100) per object per robot, as tables 7.1 and 7.2 give them.
#[derive(Clone, Debug, PartialEq)]
pub struct GraspTable {
    /// The robots' names, in team order (the columns).
    pub robots: Vec<String>,
    /// The objects' names, in the order the world lists them (the rows).
    pub objects: Vec<String>,
    /// `scores[object][robot]`.
    pub scores: Vec<Vec<f32>>,
}

impl GraspTable {
    /// The scores in `world` as its objects lie now.
    pub fn of(world: &World) -> GraspTable {
        let scores = world
            .objects
            .iter()
            .map(|o| {
                world
                    .robots
                    .iter()
                    .map(|r| grasp::score(&o.shape, &o.pose, &r.base, &r.profile).score)
                    .collect()
            })
            .collect();
        GraspTable {
            robots: world.robots.iter().map(|r| r.name.clone()).collect(),
            objects: world.objects.iter().map(|o| o.name.clone()).collect(),
            scores,
        }
    }

    /// The score of robot `robot` for object `object`, by name.
    pub fn score(&self, object: &str, robot: &str) -> Option<f32> {
        let o = self.objects.iter().position(|n| n == object)?;
        let r = self.robots.iter().position(|n| n == robot)?;
        Some(self.scores[o][r])
    }
}

/// One attempt at a leaf: who worked on it, from when, and whether the grasp failed.
#[derive(Clone, Debug, PartialEq)]
pub struct Attempt {
    /// The leaf's path in the tree.
    pub path: Path,
    /// The object the leaf moves.
    pub object: String,
    /// The agent that worked on it.
    pub agent: String,
    /// When it started working, in virtual seconds.
    pub start: f64,
    /// Whether this attempt ended in a failed grasp.
    pub grasp_failed: bool,
    /// Whether this attempt got the leaf done.
    pub done: bool,
}

/// One trial: a scenario run with one metric.
#[derive(Clone, Debug)]
pub struct Trial {
    /// The metric.
    pub metric: Metric,
    /// Whether the task was finished within [`TRIAL_TIME_LIMIT`].
    pub completed: bool,
    /// Virtual seconds until every agent saw the task done (or the limit).
    pub makespan: f64,
    /// How many grasps failed.
    pub failed_grasps: usize,
    /// Every attempt at a leaf, in the order they started.
    pub attempts: Vec<Attempt>,
    /// The run's trace (for timing diagrams and checks).
    pub trace: Trace,
}

impl Trial {
    /// The agent that got each object placed, by object name.
    pub fn placed_by(&self) -> BTreeMap<String, String> {
        self.attempts
            .iter()
            .filter(|a| a.done)
            .map(|a| (a.object.clone(), a.agent.clone()))
            .collect()
    }
}

/// Both trials of one scenario and its grasp scores.
#[derive(Clone, Debug)]
pub struct Comparison {
    /// The scenario's name (or its file).
    pub name: String,
    /// The task.
    pub tree: Tree,
    /// The world at the start.
    pub world: World,
    /// The grasp scores at the start.
    pub scores: GraspTable,
    /// The distance-only trial.
    pub distance: Trial,
    /// The distance-and-grasp trial.
    pub grasp: Trial,
}

/// Why a comparison could not be made.
#[derive(Debug, Error)]
pub enum CompareError {
    /// The scenario cannot be set up.
    #[error(transparent)]
    Scenario(#[from] ScenarioError),
    /// A run could not start.
    #[error(transparent)]
    Run(#[from] RunError),
    /// The virtual-time runtime could not start.
    #[error("could not start the runtime: {0}")]
    Runtime(#[from] std::io::Error),
}

/// The name the report uses for a metric.
pub fn metric_name(metric: Metric) -> &'static str {
    match metric {
        Metric::Distance => "distance-only",
        Metric::Grasp => "distance-and-grasp",
    }
}

/// Runs `setup` once in virtual time (within [`TRIAL_TIME_LIMIT`]) and reads the trial off its
/// trace. Must be awaited inside a runtime with a paused clock (see
/// [`grove_framework::runtime::block_on_virtual`]).
pub async fn trial(setup: &Setup, metric: Metric) -> Result<Trial, RunError> {
    let (report, _) = setup.run(|team| team.time_limit(TRIAL_TIME_LIMIT)).await?;
    let attempts = attempts(&setup.tree, &report.trace);
    let failed_grasps = report
        .trace
        .events
        .iter()
        .filter(|e| e.kind == EventKind::GraspFailed)
        .count();
    Ok(Trial {
        metric,
        completed: report.completed,
        makespan: report.makespan,
        failed_grasps,
        attempts,
        trace: report.trace,
    })
}

/// Runs `scenario` (`origin` names it in errors) with both metrics, in virtual time. `robots`
/// replaces the scenario's team, `seed` its seed (see [`Setup::from_scenario`]).
pub fn compare(
    scenario: &Scenario,
    origin: &str,
    robots: Option<Vec<RobotSpec>>,
    seed: Option<u64>,
) -> Result<Comparison, CompareError> {
    let distance = Setup::from_scenario(scenario, origin, robots.clone(), seed, Metric::Distance)?;
    let with_grasp = Setup::from_scenario(scenario, origin, robots, seed, Metric::Grasp)?;
    let (d, g) = block_on_virtual(async {
        let d = trial(&distance, Metric::Distance).await?;
        let g = trial(&with_grasp, Metric::Grasp).await?;
        Ok::<_, RunError>((d, g))
    })??;
    Ok(Comparison {
        name: scenario.name.clone().unwrap_or_else(|| origin.to_string()),
        tree: with_grasp.tree.clone(),
        scores: GraspTable::of(&with_grasp.world),
        world: with_grasp.world,
        distance: d,
        grasp: g,
    })
}

/// Every attempt at a leaf in `trace`: each `working` state of a leaf starts one, and the
/// attempt ends when that agent's leaf leaves `working` (done, or a failure).
pub fn attempts(tree: &Tree, trace: &Trace) -> Vec<Attempt> {
    let mut out: Vec<Attempt> = Vec::new();
    // (agent, path) -> index of its open attempt.
    let mut open: BTreeMap<(String, Vec<usize>), usize> = BTreeMap::new();
    for e in &trace.events {
        let key = (e.agent.clone(), e.path.0.clone());
        match &e.kind {
            EventKind::State { state, .. } => {
                let Some(leaf) = tree.get(&e.path).and_then(|n| n.as_leaf()) else {
                    continue;
                };
                match state {
                    NodeState::Working => {
                        open.insert(key, out.len());
                        out.push(Attempt {
                            path: e.path.clone(),
                            object: leaf.object.clone(),
                            agent: e.agent.clone(),
                            start: e.t,
                            grasp_failed: false,
                            done: false,
                        });
                    }
                    NodeState::Done => {
                        if let Some(i) = open.remove(&key) {
                            out[i].done = true;
                        }
                    }
                    NodeState::Active | NodeState::Inactive => {
                        open.remove(&key);
                    }
                }
            }
            EventKind::GraspFailed => {
                if let Some(&i) = open.get(&key) {
                    out[i].grasp_failed = true;
                }
            }
            _ => {}
        }
    }
    out
}

/// A leaf given to a robot that cannot grasp its object while one that can was free.
#[derive(Clone, Debug, PartialEq)]
pub struct Misallocation {
    /// When the robot started working on it, in virtual seconds.
    pub t: f64,
    /// The leaf's path.
    pub path: Path,
    /// The object.
    pub object: String,
    /// The robot that took it (grasp score 0).
    pub agent: String,
    /// The robots with a positive score that were not working on anything then.
    pub idle_able: Vec<String>,
}

/// Checks the allocation of a run: at each start of work on a leaf by agent A, A's grasp score
/// for the leaf's object must be positive whenever another agent with a positive score for it
/// was idle (working on no leaf). Scores come from `world`, the world at the start: objects that
/// have not been moved yet keep their pose (a failed grasp nudges an object by a few
/// centimetres, so after failures this is an approximation). Returns every violation; under
/// the distance-and-grasp metric there should be none.
pub fn misallocations(tree: &Tree, world: &World, trace: &Trace) -> Vec<Misallocation> {
    let scores = GraspTable::of(world);
    let mut working: BTreeMap<String, BTreeSet<Vec<usize>>> = BTreeMap::new();
    let mut out = Vec::new();
    for e in &trace.events {
        let EventKind::State { state, .. } = &e.kind else {
            continue;
        };
        let Some(leaf) = tree.get(&e.path).and_then(|n| n.as_leaf()) else {
            continue;
        };
        if *state == NodeState::Working {
            if scores.score(&leaf.object, &e.agent) == Some(0.0) {
                let idle_able: Vec<String> = scores
                    .robots
                    .iter()
                    .filter(|r| **r != e.agent)
                    .filter(|r| scores.score(&leaf.object, r).is_some_and(|s| s > 0.0))
                    .filter(|r| working.get(*r).is_none_or(|w| w.is_empty()))
                    .cloned()
                    .collect();
                if !idle_able.is_empty() {
                    out.push(Misallocation {
                        t: e.t,
                        path: e.path.clone(),
                        object: leaf.object.clone(),
                        agent: e.agent.clone(),
                        idle_able,
                    });
                }
            }
            working
                .entry(e.agent.clone())
                .or_default()
                .insert(e.path.0.clone());
        } else if let Some(w) = working.get_mut(&e.agent) {
            w.remove(&e.path.0);
        }
    }
    out
}

impl Comparison {
    /// The trials, distance-only first.
    pub fn trials(&self) -> [&Trial; 2] {
        [&self.distance, &self.grasp]
    }

    /// The comparison as text: the grasp scores per object per robot, then one line per trial
    /// (failed grasps, makespan, completed), then who placed what in each trial.
    pub fn render(&self) -> String {
        let mut out = String::new();
        let _ = writeln!(out, "{}: {}", self.name, self.tree);
        let _ = writeln!(out, "grasp scores (0-100) at the start");
        let width = self
            .scores
            .objects
            .iter()
            .map(String::len)
            .max()
            .unwrap_or(6)
            .max(6);
        let mut head = format!("  {:<width$}", "object");
        for r in &self.scores.robots {
            let _ = write!(head, "  {r:>10}");
        }
        let _ = writeln!(out, "{head}");
        for (o, row) in self.scores.objects.iter().zip(&self.scores.scores) {
            let mut line = format!("  {o:<width$}");
            for s in row {
                let _ = write!(line, "  {:>10}", s.round() as i64);
            }
            let _ = writeln!(out, "{line}");
        }
        let _ = writeln!(
            out,
            "  {:<20} {:>13} {:>13} {:>10}",
            "trial", "failed grasps", "makespan (s)", "completed"
        );
        for t in self.trials() {
            let _ = writeln!(
                out,
                "  {:<20} {:>13} {:>13.1} {:>10}",
                metric_name(t.metric),
                t.failed_grasps,
                t.makespan,
                if t.completed { "yes" } else { "no" }
            );
        }
        for t in self.trials() {
            let _ = writeln!(out, "  {}:", metric_name(t.metric));
            for robot in &self.scores.robots {
                let picked: Vec<String> = t
                    .attempts
                    .iter()
                    .filter(|a| a.agent == *robot)
                    .map(|a| {
                        let s = self.scores.score(&a.object, robot).unwrap_or(0.0);
                        let mark = if a.grasp_failed {
                            " failed"
                        } else if a.done {
                            ""
                        } else {
                            " gave up"
                        };
                        format!("{} ({:.0}){mark}", a.object, s)
                    })
                    .collect();
                let _ = writeln!(out, "    {robot:<10} {}", picked.join(", "));
            }
        }
        out
    }
}
