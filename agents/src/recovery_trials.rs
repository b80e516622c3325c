//! Seeded random runs with disturbances, for the fault-recovery property test and the README's
//! figures: a random task (THEN/AND/OR over 2–6 PLACE leaves), a team of 1–4 robots, random
//! disturbances (takes at steps 1–5, objects out of reach, objects needing a hand) and random
//! answers; and the [`Tally`] of what the person did against the issues the monitors raised.

use crate::disturb::Disturbances;
use crate::recovery::{run_with, Acted, SimPerson};
use crate::scenario::{robots_from_arg, Setup};
use crate::world::Metric;
use grove_dialogue::person::{Answer, ScriptedPerson};
use grove_framework::runtime::RunReport;
use grove_framework::task::{Node, Tree};
use grove_framework::trace::{EventKind, Trace};
use grove_framework::verify::{self, Verdict};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::collections::BTreeMap;
use std::sync::Arc;

/// One random run's inputs.
#[derive(Clone, Debug)]
pub struct Trial {
    /// The seed everything was drawn from (also the world's).
    pub seed: u64,
    /// The task.
    pub tree: Tree,
    /// How many generic robots.
    pub robots: usize,
    /// The disturbance file, as YAML.
    pub disturb: String,
    /// The person's answers, in order (then `yes`).
    pub answers: Vec<Answer>,
}

fn subtree(objects: &[String], rng: &mut ChaCha8Rng) -> String {
    if objects.len() == 1 {
        return format!("(PLACE {})", objects[0]);
    }
    let parts = rng.random_range(2..=objects.len().min(3));
    let mut cuts: Vec<usize> = (1..objects.len()).collect();
    while cuts.len() > parts - 1 {
        let i = rng.random_range(0..cuts.len());
        cuts.remove(i);
    }
    let mut children = Vec::new();
    let mut from = 0;
    for cut in cuts.into_iter().chain([objects.len()]) {
        children.push(subtree(&objects[from..cut], rng));
        from = cut;
    }
    let kind = match rng.random_range(0..10) {
        0..=4 => "THEN",
        5..=8 => "AND",
        _ => "OR",
    };
    format!("({kind} {})", children.join(" "))
}

/// The trial of `seed`; `disturbed == false` gives a run with no disturbance at all.
pub fn random_trial(seed: u64, disturbed: bool) -> Trial {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xfa17_5eed);
    let n = rng.random_range(2..=6);
    let objects: Vec<String> = (0..n).map(|i| format!("part_{i}")).collect();
    let text = subtree(&objects, &mut rng);
    let tree =
        grove_framework::parse(&text).unwrap_or_else(|_| Tree::new(Node::leaf("PLACE", "part_0")));
    let robots = rng.random_range(1..=4);
    let mut disturb = String::new();
    if disturbed {
        for o in &objects {
            // An object out of reach is not also taken: its first attempt stops before step 1
            // for either, and only one issue can say why.
            if rng.random_bool(0.15) {
                disturb.push_str(&format!("- {{object: {o}, do: out_of_reach}}\n"));
            } else if rng.random_bool(0.35) {
                let step = rng.random_range(1..=5);
                disturb.push_str(&format!("- {{object: {o}, step: {step}, do: take}}\n"));
            }
            if rng.random_bool(0.2) {
                disturb.push_str(&format!("- {{object: {o}, do: needs_help}}\n"));
            }
        }
    }
    if disturb.is_empty() {
        disturb.push_str("[]\n");
    }
    let answers = (0..rng.random_range(0..8))
        .map(|_| {
            if rng.random_bool(0.5) {
                Answer::Yes
            } else {
                Answer::No
            }
        })
        .collect();
    Trial {
        seed,
        tree,
        robots,
        disturb,
        answers,
    }
}

/// What the person did against what the monitors raised.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Tally {
    /// Disturbances the person made (a take, an object out of reach, an attempt at an object
    /// needing a hand reaching step 5).
    pub made: usize,
    /// Of those, how many raised their issue.
    pub detected: usize,
    /// Issues raised.
    pub issues: usize,
    /// Issues with no disturbance behind them.
    pub false_issues: usize,
}

impl std::ops::AddAssign for Tally {
    fn add_assign(&mut self, o: Tally) {
        self.made += o.made;
        self.detected += o.detected;
        self.issues += o.issues;
        self.false_issues += o.false_issues;
    }
}

/// Which disturbance an issue answers: `take` for missed/dropped, `out_of_reach` for
/// unreachable, `needs_help` for positioning.
fn class_of_issue(issue: &str) -> &'static str {
    match issue {
        "missed" | "dropped" => "take",
        "unreachable" => "out_of_reach",
        "positioning" => "needs_help",
        _ => "other",
    }
}

/// Counts what the person did (`acted`) against the issues in `trace`. An object out of reach
/// stays so until it is handed over or placed, and is raised again at each attempt: it counts
/// once, detected when raised at least once, and only if some robot came for it.
pub fn tally(tree: &Tree, trace: &Trace, acted: &[Acted]) -> Tally {
    let objects: BTreeMap<Vec<usize>, String> = tree
        .nodes()
        .into_iter()
        .filter_map(|(p, n)| n.as_leaf().map(|l| (p.0, l.object.clone())))
        .collect();
    let mut made: BTreeMap<(&'static str, String), usize> = BTreeMap::new();
    for a in acted {
        let key = match a {
            Acted::Take { object, .. } => ("take", object.clone()),
            Acted::OutOfReach { object } => ("out_of_reach", object.clone()),
            Acted::NeedsHelp { object } => ("needs_help", object.clone()),
        };
        *made.entry(key).or_default() += 1;
    }
    let mut raised: BTreeMap<(&'static str, String), usize> = BTreeMap::new();
    let mut t = Tally::default();
    let mut attempted: std::collections::BTreeSet<String> = Default::default();
    for e in &trace.events {
        if let EventKind::State {
            state: grove_framework::trace::NodeState::Working,
            ..
        } = &e.kind
        {
            attempted.extend(objects.get(&e.path.0).cloned());
        }
        if let EventKind::Issue { issue } = &e.kind {
            t.issues += 1;
            let object = objects.get(&e.path.0).cloned().unwrap_or_default();
            *raised.entry((class_of_issue(issue), object)).or_default() += 1;
        }
    }
    // An object moved out of reach that nobody came for (an OR went the other way) was never
    // there to notice.
    made.retain(|(class, object), _| *class != "out_of_reach" || attempted.contains(object));
    for (key, &n) in &made {
        let r = raised.get(key).copied().unwrap_or(0);
        t.made += n;
        if key.0 == "out_of_reach" {
            t.detected += usize::from(r > 0);
        } else {
            t.detected += n.min(r);
            t.false_issues += r.saturating_sub(n);
        }
    }
    for (key, &r) in &raised {
        if !made.contains_key(key) {
            t.false_issues += r;
        }
    }
    t
}

/// A trial's run and what came of it.
pub struct TrialRun {
    /// The run.
    pub report: RunReport,
    /// The independent checker's verdict on it.
    pub verdict: Verdict,
    /// What the person did.
    pub acted: Vec<Acted>,
    /// Disturbances against issues.
    pub tally: Tally,
}

/// Runs `trial` (on the current tokio runtime: run it on a paused clock).
pub async fn run_trial(trial: &Trial) -> Result<TrialRun, String> {
    let setup = Setup::generated(
        trial.tree.clone(),
        &robots_from_arg(&trial.robots.to_string()).map_err(|e| e.to_string())?,
        trial.seed,
        Metric::Grasp,
    )
    .map_err(|e| e.to_string())?;
    let disturbances =
        Disturbances::from_text(&trial.disturb, "trial").map_err(|e| e.to_string())?;
    let sim = Arc::new(SimPerson::new(disturbances));
    let person = Arc::new(ScriptedPerson::new(trial.answers.iter().copied()));
    let (report, _) = run_with(&setup, sim.clone(), person, |t| t)
        .await
        .map_err(|e| e.to_string())?;
    let verdict = verify::check(&trial.tree, &report.trace);
    let acted = sim.acted();
    let tally = tally(&trial.tree, &report.trace, &acted);
    Ok(TrialRun {
        report,
        verdict,
        acted,
        tally,
    })
}
