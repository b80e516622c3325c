//! Trials: one task carried out many times, each time in a world generated from its own seed
//! (objects at seeded random spots), counting per object how often it was grabbed first,
//! second, third… — the experiment behind the heat maps of figures 8.4 and 8.5.
//!
//! An object is *grabbed* when a gripper closes on it successfully (the `close` step of a
//! pick-and-place or a HOLD); its position is the rank of its first grab in the run. Every
//! trial's trace is also judged by the independent checker, so a table built from runs that
//! broke a constraint says so.
//!
//! ```
//! use grove_agents::{robots_from_arg, trials, Metric};
//! use grove_framework::runtime::block_on_virtual;
//!
//! let tree = grove_framework::parse("(WHILE (HOLD green) (PLACE yellow))").unwrap();
//! let robots = robots_from_arg("2").unwrap();
//! let t = block_on_virtual(trials::run(&tree, &robots, 3, 1, Metric::Grasp)).unwrap().unwrap();
//! assert_eq!(t.count("green", 0), 3); // the held object is always grabbed first
//! print!("{}", t.table());
//! ```

use crate::scenario::{RobotSpec, ScenarioError, Setup};
use crate::world::Metric;
use grove_framework::picture::{heatmap_svg, ordinal};
use grove_framework::runtime::RunError;
use grove_framework::task::Tree;
use grove_framework::trace::{EventKind, Trace};
use grove_framework::verify;
use std::fmt::Write;
use thiserror::Error;

/// Why the trials could not be run.
#[derive(Debug, Error)]
pub enum TrialError {
    /// A trial's world could not be generated.
    #[error("trial {trial} (seed {seed}): {error}")]
    Setup {
        /// The trial, from 1.
        trial: u32,
        /// Its seed.
        seed: u64,
        /// Why.
        error: ScenarioError,
    },
    /// The team refused the task in every trial (it is checked before each).
    #[error("trial {trial} (seed {seed}): {error}")]
    Run {
        /// The trial, from 1.
        trial: u32,
        /// Its seed.
        seed: u64,
        /// Why.
        error: RunError,
    },
}

/// The results of a set of trials.
#[derive(Clone, Debug, PartialEq)]
pub struct Trials {
    /// The objects the task's leaves act on, in the order first named (the heat map's rows).
    pub objects: Vec<String>,
    /// `counts[object][position]`: how many trials grabbed `object` in `position` (0 = first).
    pub counts: Vec<Vec<u32>>,
    /// Each trial's grab order, in trial order.
    pub orders: Vec<Vec<String>>,
    /// Each trial's seed, in trial order.
    pub seeds: Vec<u64>,
    /// How many trials completed the task.
    pub completed: u32,
    /// The trials (from 1) whose trace the checker rejected, with its report.
    pub violations: Vec<(u32, String)>,
    /// The trials (from 1) whose world the team could not carry the task out in (refused by
    /// `Team::check` before the start, e.g. the only robot able to hold an object is also the
    /// only one able to do its action), with why. They count in no position.
    pub refused: Vec<(u32, String)>,
}

/// The seed of trial `i` (from 0) of a set started from `seed`.
pub fn trial_seed(seed: u64, i: u32) -> u64 {
    seed.wrapping_add(u64::from(i))
}

/// The objects of `trace` in the order they were first grabbed (a successful `close` step).
pub fn grab_order(tree: &Tree, trace: &Trace) -> Vec<String> {
    let mut order: Vec<String> = Vec::new();
    for e in &trace.events {
        let EventKind::Step { step } = &e.kind else {
            continue;
        };
        if step != "close" {
            continue;
        }
        let Some(leaf) = tree.get(&e.path).and_then(|n| n.as_leaf()) else {
            continue;
        };
        if !order.contains(&leaf.object) {
            order.push(leaf.object.clone());
        }
    }
    order
}

/// Runs `tree` `trials` times with `robots`, trial `i` in the default world generated from
/// [`trial_seed`]`(seed, i)`, and counts the grab orders. Runs on the tokio runtime it is
/// polled on (virtual time under `block_on_virtual`).
pub async fn run(
    tree: &Tree,
    robots: &[RobotSpec],
    trials: u32,
    seed: u64,
    metric: Metric,
) -> Result<Trials, TrialError> {
    let mut objects: Vec<String> = Vec::new();
    for leaf in tree.leaves() {
        if !objects.contains(&leaf.object) {
            objects.push(leaf.object.clone());
        }
    }
    let mut out = Trials {
        counts: vec![Vec::new(); objects.len()],
        objects,
        orders: Vec::new(),
        seeds: Vec::new(),
        completed: 0,
        violations: Vec::new(),
        refused: Vec::new(),
    };
    let mut first_refusal = None;
    for i in 0..trials {
        let s = trial_seed(seed, i);
        let setup = Setup::generated(tree.clone(), robots, s, metric).map_err(|error| {
            TrialError::Setup {
                trial: i + 1,
                seed: s,
                error,
            }
        })?;
        let report = match setup.run(|team| team).await {
            Ok((report, _)) => report,
            Err(error) => {
                out.refused.push((i + 1, error.to_string()));
                first_refusal.get_or_insert(TrialError::Run {
                    trial: i + 1,
                    seed: s,
                    error,
                });
                continue;
            }
        };
        if report.completed {
            out.completed += 1;
        }
        let verdict = verify::check(tree, &report.trace);
        if !verdict.is_ok() {
            out.violations.push((i + 1, verdict.to_string()));
        }
        let order = grab_order(tree, &report.trace);
        for (position, object) in order.iter().enumerate() {
            if let Some(row) = out.objects.iter().position(|o| o == object) {
                let counts = &mut out.counts[row];
                if counts.len() <= position {
                    counts.resize(position + 1, 0);
                }
                counts[position] += 1;
            }
        }
        out.orders.push(order);
        out.seeds.push(s);
    }
    if trials > 0 && out.refused.len() == trials as usize {
        if let Some(e) = first_refusal {
            return Err(e);
        }
    }
    let columns = out.columns();
    for row in &mut out.counts {
        row.resize(columns, 0);
    }
    Ok(out)
}

impl Trials {
    /// How many trials were run (not counting refused ones).
    pub fn trials(&self) -> usize {
        self.orders.len()
    }

    /// The number of grab positions: the most objects any trial grabbed.
    pub fn columns(&self) -> usize {
        self.orders.iter().map(Vec::len).max().unwrap_or(0)
    }

    /// How many trials grabbed `object` in `position` (0 = first); 0 for an unknown object.
    pub fn count(&self, object: &str, position: usize) -> u32 {
        self.objects
            .iter()
            .position(|o| o == object)
            .and_then(|r| self.counts[r].get(position))
            .copied()
            .unwrap_or(0)
    }

    /// The counts as a text table: one row per object, one column per grab position, and the
    /// row's total (trials in which the object was grabbed at all).
    pub fn table(&self) -> String {
        let columns = self.columns();
        let name_w = self
            .objects
            .iter()
            .map(|o| o.chars().count())
            .chain(std::iter::once("object".len()))
            .max()
            .unwrap_or(6);
        let mut out = String::new();
        let _ = write!(out, "{:<name_w$}", "object");
        for c in 0..columns {
            let _ = write!(out, " {:>5}", ordinal(c + 1));
        }
        let _ = writeln!(out, " {:>6}", "total");
        for (r, object) in self.objects.iter().enumerate() {
            let _ = write!(out, "{object:<name_w$}");
            for c in 0..columns {
                let _ = write!(out, " {:>5}", self.counts[r].get(c).copied().unwrap_or(0));
            }
            let total: u32 = self.counts[r].iter().sum();
            let _ = writeln!(out, " {total:>6}");
        }
        out
    }

    /// The heat map of figures 8.4 / 8.5 as an SVG document.
    pub fn heatmap_svg(&self, title: &str) -> String {
        heatmap_svg(title, &self.objects, self.columns(), &self.counts)
    }
}
