//! Carrying out what a teaching dialogue asks, in the simulator: [`SimRunner`] implements the
//! dialogue's `TaskRunner`, so a taught step runs at once on a simulated team.

use crate::scenario::{RobotSpec, Setup};
use crate::world::Metric;
use grove_dialogue::TaskRunner;
use grove_framework::runtime::block_on_virtual;
use grove_framework::task::Tree;
use std::collections::BTreeMap;

/// Runs each task on a fresh simulated table (objects generated from the seed), in virtual
/// time, on a thread of its own (so it can be called from any async context).
#[derive(Clone, Debug)]
pub struct SimRunner {
    robots: Vec<RobotSpec>,
    seed: u64,
    metric: Metric,
    narrate: bool,
}

impl SimRunner {
    /// A runner with this team, seed and allocation metric.
    pub fn new(robots: Vec<RobotSpec>, seed: u64, metric: Metric) -> SimRunner {
        SimRunner {
            robots,
            seed,
            metric,
            narrate: false,
        }
    }

    /// Also prints what each run did on standard output, as `(TREE: summary)`.
    pub fn narrated(mut self) -> SimRunner {
        self.narrate = true;
        self
    }

    /// Runs `tree` now, on the calling thread, and says in one line how it went.
    pub fn run_now(&self, tree: &Tree) -> Result<String, String> {
        let setup = Setup::generated(tree.clone(), &self.robots, self.seed, self.metric)
            .map_err(|e| e.to_string())?;
        let (report, _) = block_on_virtual(setup.run(|team| team))
            .map_err(|e| e.to_string())?
            .map_err(|e| e.to_string())?;
        if !report.completed {
            return Err(format!(
                "the team did not finish it in {:.0} s",
                report.makespan
            ));
        }
        let mut per_agent: BTreeMap<String, usize> = BTreeMap::new();
        for e in &report.trace.events {
            if let grove_framework::trace::EventKind::State { node, state } = &e.kind {
                if *state == grove_framework::trace::NodeState::Working && node.starts_with('(') {
                    *per_agent.entry(e.agent.clone()).or_default() += 1;
                }
            }
        }
        let who: Vec<String> = per_agent.iter().map(|(a, n)| format!("{a} {n}")).collect();
        Ok(format!(
            "done in {:.1} s of simulated time ({})",
            report.makespan,
            who.join(", ")
        ))
    }
}

impl TaskRunner for SimRunner {
    async fn run(&self, tree: &Tree) -> Result<String, String> {
        let runner = self.clone();
        let tree = tree.clone();
        tokio::task::spawn_blocking(move || {
            let result = runner.run_now(&tree);
            if let (true, Ok(summary)) = (runner.narrate, &result) {
                use std::io::Write;
                let _ = writeln!(std::io::stdout(), "({tree}: {summary})");
            }
            result
        })
        .await
        .map_err(|e| format!("the simulation stopped: {e}"))?
    }
}
