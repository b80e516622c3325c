//! Chaos runs: random trees, random teams and every fault grove survives on purpose — message
//! delays, losses and duplicates, node actors that panic, agents killed at random times, an
//! agent that joins late — each run judged by the independent checker
//! (`grove_framework::verify`), which knows nothing of the executor.
//!
//! A case is drawn from a seed ([`ChaosCase::from_seed`]), so every run can be repeated
//! (`grove chaos --runs 1 --seed S`). A run is judged on three counts:
//!
//! - **violations**: the checker found a constraint broken (a leaf done twice, THEN order, two
//!   OR branches, a WHILE without its hold...);
//! - **incomplete**: the task was not finished although a capable agent survived (enough
//!   agents for the tree's WHILEs, and every leaf within some survivor's reach at the start);
//!   a run whose survivors cannot finish must instead end promptly with a stall that says
//!   why, which is not counted;
//! - **panics**: code panicked (injected node failures are returned errors, not panics).

use crate::scenario::RobotSpec;
use crate::{robots_from_arg, Metric, Setup};
use grove_framework::runtime::{block_on_virtual, Delays, LinkFaults, RunReport};
use grove_framework::task::{GoalKind, Node, Tree};
use grove_framework::verify;
use grove_nodes::standard_behaviours;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::Duration;

/// One chaos run's setting.
#[derive(Clone, Debug, PartialEq)]
pub struct ChaosCase {
    /// The seed it was drawn from (also the world's and the faults').
    pub seed: u64,
    /// The task.
    pub tree: Tree,
    /// How many generic robots.
    pub agents: usize,
    /// The longest random delay of a peer message.
    pub max_delay: Duration,
    /// The chance a peer message is lost.
    pub drop: f64,
    /// The chance a peer message is delivered twice.
    pub duplicate: f64,
    /// The chance a node actor fails on a message.
    pub node_panics: f64,
    /// Agents killed, by index, and when.
    pub kills: Vec<(usize, Duration)>,
    /// An agent that joins late, and when.
    pub late: Option<(usize, Duration)>,
}

/// How one chaos run went.
#[derive(Clone, Debug)]
pub struct ChaosOutcome {
    /// The case.
    pub case: ChaosCase,
    /// The checker's verdict, in words, when it found violations.
    pub violations: Vec<String>,
    /// The task was finished.
    pub completed: bool,
    /// A capable agent survived, so the task had to be finished.
    pub should_complete: bool,
    /// Why the run stopped unfinished, when it did.
    pub stall: Option<String>,
    /// The run could not start (the team refused the tree): a setup error, in words.
    pub refused: Option<String>,
    /// Peer messages sent again by the gateways, and duplicates they dropped.
    pub resent: u64,
    /// Duplicates received and dropped.
    pub duplicates: u64,
    /// The run's trace, as JSON Lines.
    pub trace: String,
}

impl ChaosOutcome {
    /// The run broke no rule and finished when it had to.
    pub fn ok(&self) -> bool {
        self.violations.is_empty() && (self.completed || !self.should_complete)
    }
}

/// A random tree of THEN, AND, OR and at most one level of WHILE, with `(PLACE oN)` and
/// `(HOLD oN)` leaves, each object once.
fn tree(rng: &mut ChaCha8Rng) -> Tree {
    fn node(rng: &mut ChaCha8Rng, depth: usize, in_while: bool, next: &mut usize) -> Node {
        let leaf = |verb: &str, next: &mut usize| {
            *next += 1;
            Node::leaf(verb, &format!("o{next}"))
        };
        if depth == 0 || rng.random_bool(0.35) {
            return leaf("PLACE", next);
        }
        let n = rng.random_range(2..=3);
        match rng.random_range(0..if in_while { 3 } else { 4 }) {
            0 => Node::then(
                (0..n)
                    .map(|_| node(rng, depth - 1, in_while, next))
                    .collect(),
            ),
            1 => Node::and(
                (0..n)
                    .map(|_| node(rng, depth - 1, in_while, next))
                    .collect(),
            ),
            2 => Node::or(
                (0..n)
                    .map(|_| node(rng, depth - 1, in_while, next))
                    .collect(),
            ),
            _ => {
                let hold = leaf("HOLD", next);
                let action = node(rng, depth - 1, true, next);
                let children = if rng.random_bool(0.5) {
                    vec![hold, action]
                } else {
                    vec![action, hold]
                };
                Node::goal(GoalKind::While, children)
            }
        }
    }
    let mut next = 0;
    Tree::new(node(rng, 3, false, &mut next))
}

impl ChaosCase {
    /// The case drawn from `seed`.
    pub fn from_seed(seed: u64) -> ChaosCase {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xc4a0_5eed);
        let tree = tree(&mut rng);
        let agents = rng.random_range(1..=6);
        let chance = |rng: &mut ChaCha8Rng, max: f64| {
            if rng.random_bool(0.5) {
                rng.random_range(0.0..max)
            } else {
                0.0
            }
        };
        let max_delay = Duration::from_millis(if rng.random_bool(0.5) {
            rng.random_range(0..=300)
        } else {
            0
        });
        let drop = chance(&mut rng, 0.3);
        let duplicate = chance(&mut rng, 0.3);
        let node_panics = if rng.random_bool(0.3) {
            rng.random_range(0.0..0.02)
        } else {
            0.0
        };
        let mut kills = Vec::new();
        if agents > 1 {
            for _ in 0..rng.random_range(0..=2) {
                let who = rng.random_range(0..agents);
                if kills.iter().all(|(k, _)| *k != who) {
                    kills.push((who, Duration::from_millis(rng.random_range(0..40_000))));
                }
            }
        }
        let late = (agents > 1 && rng.random_bool(0.5)).then(|| {
            (
                rng.random_range(0..agents),
                Duration::from_millis(rng.random_range(0..20_000)),
            )
        });
        ChaosCase {
            seed,
            tree,
            agents,
            max_delay,
            drop,
            duplicate,
            node_panics,
            kills,
            late,
        }
    }

    /// The case in one line, for a report.
    pub fn describe(&self) -> String {
        let kills: Vec<String> = self
            .kills
            .iter()
            .map(|(a, t)| format!("robot{}@{}", a + 1, t.as_secs_f64()))
            .collect();
        let late = self
            .late
            .map(|(a, t)| format!(" --late robot{}@{}", a + 1, t.as_secs_f64()))
            .unwrap_or_default();
        format!(
            "seed {}: --robots {} --max-delay {} --drop {} --duplicate {} --node-panics {}{}{late} --task \"{}\"",
            self.seed,
            self.agents,
            self.max_delay.as_millis(),
            self.drop,
            self.duplicate,
            self.node_panics,
            kills
                .iter()
                .map(|k| format!(" --kill {k}"))
                .collect::<String>(),
            self.tree
        )
    }

    /// Runs the case on virtual time and judges it.
    pub fn run(&self) -> ChaosOutcome {
        let mut outcome = ChaosOutcome {
            case: self.clone(),
            violations: Vec::new(),
            completed: false,
            should_complete: false,
            stall: None,
            refused: None,
            resent: 0,
            duplicates: 0,
            trace: String::new(),
        };
        let robots = match robots_from_arg(&self.agents.to_string()) {
            Ok(r) => r,
            Err(e) => {
                outcome.refused = Some(e.to_string());
                return outcome;
            }
        };
        let setup = match Setup::generated(self.tree.clone(), &robots, self.seed, Metric::Grasp) {
            Ok(s) => s,
            Err(e) => {
                outcome.refused = Some(e.to_string());
                return outcome;
            }
        };
        outcome.should_complete = self.capable_survivor(&setup, &robots);
        let case = self.clone();
        let names: Vec<String> = setup.world.robots.iter().map(|r| r.name.clone()).collect();
        let job = setup.run(move |mut team| {
            if !case.max_delay.is_zero() {
                team = team.delays(Delays {
                    min: Duration::ZERO,
                    max: case.max_delay,
                    seed: case.seed,
                });
            }
            team = team
                .link_faults(LinkFaults {
                    drop: case.drop,
                    duplicate: case.duplicate,
                    seed: case.seed,
                })
                .node_panics(case.node_panics, case.seed)
                .time_limit(Duration::from_secs(4 * 3600));
            for (who, at) in &case.kills {
                team = team.kill(names[*who].clone(), *at);
            }
            if let Some((who, at)) = case.late {
                team = team.late(names[who].clone(), at);
            }
            team
        });
        let report: RunReport = match block_on_virtual(job) {
            Ok(Ok((report, _))) => report,
            Ok(Err(e)) => {
                outcome.refused = Some(e.to_string());
                outcome.should_complete = false;
                return outcome;
            }
            Err(e) => {
                outcome.refused = Some(e.to_string());
                return outcome;
            }
        };
        outcome.completed = report.completed;
        outcome.stall = report.stall.as_ref().map(ToString::to_string);
        outcome.resent = report.links.resent;
        outcome.duplicates = report.links.duplicates;
        outcome.trace = report.trace.to_json_lines();
        let verdict = if report.completed {
            verify::check(&self.tree, &report.trace)
        } else {
            verify::check_partial(&self.tree, &report.trace)
        };
        outcome.violations = verdict.violations.iter().map(ToString::to_string).collect();
        outcome
    }

    /// Whether some agent that is not killed can finish the task: enough of them for the
    /// tree's WHILEs (two), and each leaf within some survivor's reach at the start.
    fn capable_survivor(&self, setup: &Setup, robots: &[RobotSpec]) -> bool {
        let killed_at = |i: usize| self.kills.iter().find(|(k, _)| *k == i).map(|(_, t)| *t);
        // A late joiner counts only if someone is still alive to tell it what was done.
        if let Some((late, at)) = self.late {
            let someone_there =
                (0..robots.len()).any(|i| i != late && killed_at(i).is_none_or(|t| t > at));
            if !someone_there {
                return false;
            }
        }
        let survivors: Vec<usize> = (0..robots.len())
            .filter(|&i| killed_at(i).is_none())
            .collect();
        let (team, _) = crate::sim_team(setup.world.clone(), setup.weights);
        let behaviours = standard_behaviours(setup.weights);
        // Able for sure: a positive potential, and a grasp that cannot slip (a robot whose
        // grasp may fail can use up its attempts; the team then stops for want of luck, not
        // for a fault of the runtime's).
        let mut world = setup.world.clone();
        let mut sure = |i: usize, object: &str| {
            world
                .object(object)
                .is_some_and(|o| crate::grasp::success_probability(world.grasp_score(i, o)) >= 1.0)
        };
        let sure: Vec<Vec<bool>> = (0..robots.len())
            .map(|i| {
                self.tree
                    .leaves()
                    .iter()
                    .map(|leaf| sure(i, &leaf.object))
                    .collect()
            })
            .collect();
        let leaves = self.tree.leaves();
        let able = |i: usize, leaf: &grove_framework::task::Leaf| {
            let certain = leaves
                .iter()
                .position(|l| *l == leaf)
                .is_some_and(|k| sure.get(i).is_some_and(|row| row[k]));
            certain
                && team.members().get(i).is_some_and(|m| {
                    behaviours.for_leaf(leaf).potential(leaf, m.body.as_ref()) > 0.0
                })
        };
        if !self
            .tree
            .leaves()
            .iter()
            .all(|leaf| survivors.iter().any(|&i| able(i, leaf)))
        {
            return false;
        }
        // Each WHILE: a survivor able to hold, and whichever of them holds (the team picks
        // its holder before anyone dies, and does not swap a living holder), for each action
        // leaf another able to do it.
        whiles(&self.tree.root).into_iter().all(|(hold, action)| {
            let holders: Vec<usize> = survivors
                .iter()
                .copied()
                .filter(|&h| able(h, &hold))
                .collect();
            !holders.is_empty()
                && holders.iter().all(|&h| {
                    action
                        .iter()
                        .all(|leaf| survivors.iter().any(|&a| a != h && able(a, leaf)))
                })
        })
    }
}

/// Each WHILE of the tree: its HOLD leaf and the leaves of its action.
fn whiles(
    node: &Node,
) -> Vec<(
    grove_framework::task::Leaf,
    Vec<grove_framework::task::Leaf>,
)> {
    let mut out = Vec::new();
    if node.kind() == Some(&GoalKind::While) {
        let hold = node
            .children()
            .iter()
            .filter_map(Node::as_leaf)
            .find(|l| l.is_hold())
            .cloned();
        if let Some(hold) = hold {
            let action = node
                .children()
                .iter()
                .filter(|c| c.as_leaf() != Some(&hold))
                .flat_map(|c| {
                    Tree::new(c.clone())
                        .leaves()
                        .into_iter()
                        .cloned()
                        .collect::<Vec<_>>()
                })
                .collect();
            out.push((hold, action));
        }
    }
    for c in node.children() {
        out.extend(whiles(c));
    }
    out
}

/// A chaos campaign's counts.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct ChaosSummary {
    /// Runs made.
    pub runs: usize,
    /// Runs in which the checker found a violation.
    pub violations: usize,
    /// Runs unfinished although a capable agent survived.
    pub incomplete: usize,
    /// Runs in which code panicked.
    pub panics: usize,
    /// Runs the team refused before the start (a tree it cannot do).
    pub refused: usize,
}

impl std::fmt::Display for ChaosSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "chaos: {} runs, {} violations, {} incomplete, {} panics",
            self.runs, self.violations, self.incomplete, self.panics
        )
    }
}
