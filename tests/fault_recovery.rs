//! Fault recovery with a person (chapter 5) in whole runs: each issue kind down each answer
//! path (the dialogue's lines, the resolution, what becomes of the leaf), checked by the
//! independent checker; the team going on while one robot talks; supervision of the monitor
//! and dialogue actors in the middle of a fault.

use grove_agents::disturb::Disturbances;
use grove_agents::recovery::run_disturbed;
use grove_agents::recovery::{disturbed_team, SimPerson, SimResolver, SimWatch};
use grove_agents::{robots_from_arg, Metric, Setup};
use grove_dialogue::person::{Answer, Person, PersonError, ScriptedPerson};
use grove_framework::runtime::{AttemptWatch, BoxFuture, FaultWatch, Recovery};
use grove_framework::task::Leaf;
use grove_framework::trace::{EventKind, NodeState, Trace};
use grove_framework::{parse, verify};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use Answer::{No, Yes};

fn setup(task: &str, robots: &str) -> Setup {
    let tree = parse(task).unwrap();
    Setup::generated(tree, &robots_from_arg(robots).unwrap(), 3, Metric::Grasp).unwrap()
}

/// Runs `task` with `robots`, the disturbances `yaml` and the answers; checks the run.
async fn run(task: &str, robots: &str, yaml: &str, answers: &[Answer]) -> Trace {
    let setup = setup(task, robots);
    let d = Disturbances::from_text(yaml, "test").unwrap();
    let person = Arc::new(ScriptedPerson::new(answers.iter().copied()));
    let (report, _) = run_disturbed(&setup, &d, person, |t| t).await.unwrap();
    assert!(report.completed, "{}", report.trace.to_json_lines());
    let v = verify::check(&setup.tree, &report.trace);
    assert!(v.is_ok(), "{v}\n{}", report.trace.to_json_lines());
    report.trace
}

/// The recovery lines of a trace (and each leaf's end on the agent that raised issues).
fn lines(trace: &Trace) -> Vec<String> {
    trace
        .events
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::Issue { issue } => Some(format!("{} {} issue {issue}", e.agent, e.path)),
            EventKind::Resolution { resolution } => {
                Some(format!("{} {} resolution {resolution}", e.agent, e.path))
            }
            EventKind::Say { text } => Some(format!("{} say {text}", e.agent)),
            EventKind::Hear { text } => Some(format!("{} hear {text}", e.agent)),
            _ => None,
        })
        .collect()
}

/// How many times `agent` started working on the leaf at `path`.
fn attempts(trace: &Trace, agent: &str, path: &[usize]) -> usize {
    trace
        .events
        .iter()
        .filter(|e| e.agent == agent && e.path.0 == path)
        .filter(|e| {
            matches!(
                e.kind,
                EventKind::State {
                    state: NodeState::Working,
                    ..
                }
            )
        })
        .count()
}

const TWO: &str = "(THEN (PLACE green_leg) (PLACE pink_bar))";

#[tokio::test(start_paused = true)]
async fn dropped_then_the_person_places_it() {
    let t = run(
        TWO,
        "1",
        "- {object: pink_bar, step: 5, do: take}",
        &[No, Yes],
    )
    .await;
    assert_eq!(
        lines(&t),
        vec![
            "robot1 [1] issue dropped",
            "robot1 say I dropped the pink bar. Should I try again?",
            "robot1 hear no",
            "robot1 say Will you place the pink bar?",
            "robot1 hear yes",
            "robot1 say Thank you.",
            "robot1 [1] resolution human_finish",
        ]
    );
    assert_eq!(attempts(&t, "robot1", &[1]), 1);
}

#[tokio::test(start_paused = true)]
async fn dropped_then_the_robot_tries_again() {
    for answers in [&[Yes][..], &[No, No]] {
        let t = run(TWO, "1", "- {object: pink_bar, step: 4, do: take}", answers).await;
        let l = lines(&t);
        assert_eq!(l[0], "robot1 [1] issue dropped");
        assert_eq!(l.last().unwrap(), "robot1 [1] resolution robot_retry");
        // Retried once, and the second attempt (not taken: a take is for the first) succeeds.
        assert_eq!(attempts(&t, "robot1", &[1]), 2, "{answers:?}");
    }
}

#[tokio::test(start_paused = true)]
async fn missed_down_every_path() {
    for (answers, resolution, tries) in [
        (&[Yes][..], "robot_retry", 2),
        (&[No, Yes], "human_finish", 1),
        (&[No, No], "robot_retry", 2),
    ] {
        let t = run(TWO, "1", "- {object: pink_bar, step: 2, do: take}", answers).await;
        let l = lines(&t);
        assert_eq!(l[0], "robot1 [1] issue missed");
        assert_eq!(
            l[1],
            "robot1 say I missed the pink bar. Should I try again?"
        );
        assert_eq!(
            *l.last().unwrap(),
            format!("robot1 [1] resolution {resolution}")
        );
        assert_eq!(attempts(&t, "robot1", &[1]), tries, "{answers:?}");
    }
}

#[tokio::test(start_paused = true)]
async fn unreachable_handed_over_placed_or_asked_again() {
    let yaml = "- {object: pink_bar, do: out_of_reach}";
    let t = run(TWO, "1", yaml, &[Yes]).await;
    assert_eq!(
        lines(&t),
        vec![
            "robot1 [1] issue unreachable",
            "robot1 say I cannot reach the pink bar. Can you hand it to me?",
            "robot1 hear yes",
            "robot1 say Please hand me the pink bar. I will finish placing the pink bar.",
            "robot1 [1] resolution robot_finish",
        ]
    );
    let t = run(TWO, "1", yaml, &[No, Yes]).await;
    assert_eq!(
        lines(&t).last().unwrap(),
        "robot1 [1] resolution human_finish"
    );
    // No, no: the robot comes back to it and asks again; the answers ran out: yes.
    let t = run(TWO, "1", yaml, &[No, No]).await;
    let resolutions: Vec<String> = lines(&t)
        .into_iter()
        .filter(|l| l.contains("resolution"))
        .collect();
    assert_eq!(
        resolutions,
        vec![
            "robot1 [1] resolution robot_retry",
            "robot1 [1] resolution robot_finish"
        ]
    );
}

#[tokio::test(start_paused = true)]
async fn positioning_asks_for_help_and_slows_down() {
    let clean = run(TWO, "1", "[]", &[]).await;
    let t = run(TWO, "1", "- {object: pink_bar, do: needs_help}", &[No]).await;
    assert_eq!(
        lines(&t),
        vec![
            "robot1 [1] issue positioning",
            "robot1 say I need help to place the pink bar. Please help me align it while I put it down. Thank you.",
            "robot1 [1] resolution collab_finish",
        ]
    );
    assert!(lines(&clean).is_empty(), "no issue without a disturbance");
    assert!(
        t.makespan() > clean.makespan(),
        "aligning slows steps 5–6 down"
    );
}

#[tokio::test(start_paused = true)]
async fn the_team_goes_on_while_one_robot_talks() {
    // Two robots, an AND: while one waits for the person, the other places the rest.
    let task = "(AND (PLACE part_0) (PLACE part_1) (PLACE part_2) (PLACE part_3))";
    let t = run(
        task,
        "2",
        "- {object: part_0, step: 2, do: take}",
        &[No, No],
    )
    .await;
    let issue = t
        .events
        .iter()
        .find(|e| matches!(e.kind, EventKind::Issue { .. }))
        .unwrap();
    let talker = issue.agent.clone();
    let other = if talker == "robot1" {
        "robot2"
    } else {
        "robot1"
    };
    assert!(
        t.events.iter().any(|e| e.agent == other
            && e.t >= issue.t
            && matches!(
                e.kind,
                EventKind::State {
                    state: NodeState::Working,
                    ..
                }
            )),
        "{other} worked after the issue"
    );
}

/// A monitor that fails once, on arrival, when asked about step `step` of an attempt at
/// `object` (before the wrapped monitor or the person do anything).
struct FailingWatch {
    inner: SimWatch,
    armed: Arc<AtomicBool>,
}

struct FailingAttempt {
    inner: Box<dyn AttemptWatch>,
    steps: usize,
    armed: Option<Arc<AtomicBool>>,
}

impl FaultWatch for FailingWatch {
    fn attempt(&self, agent: &str, leaf: &Leaf) -> Option<Box<dyn AttemptWatch>> {
        let inner = self.inner.attempt(agent, leaf)?;
        Some(Box::new(FailingAttempt {
            inner,
            steps: 0,
            armed: (leaf.object == "pink_bar").then(|| self.armed.clone()),
        }))
    }
}

impl AttemptWatch for FailingAttempt {
    fn finished(&mut self, name: &str) -> Option<String> {
        self.steps += 1;
        self.inner.finished(name)
    }
    fn starting(&mut self) -> Option<String> {
        if self.steps == 1
            && self
                .armed
                .as_ref()
                .is_some_and(|a| a.swap(false, Ordering::SeqCst))
        {
            panic!("the monitor fails (test)");
        }
        self.inner.starting()
    }
    fn resolved(&mut self, resolution: &str) {
        self.inner.resolved(resolution)
    }
}

/// A person whose first question makes the dialogue fail (before anyone answers).
struct FailingPerson {
    inner: ScriptedPerson,
    armed: AtomicBool,
}

impl Person for FailingPerson {
    fn say<'a>(&'a self, agent: &'a str, text: &'a str) -> BoxFuture<'a, Result<(), PersonError>> {
        self.inner.say(agent, text)
    }
    fn ask_yes_no<'a>(
        &'a self,
        agent: &'a str,
        question: &'a str,
    ) -> BoxFuture<'a, Result<Answer, PersonError>> {
        if self.armed.swap(false, Ordering::SeqCst) {
            panic!("the dialogue fails (test)");
        }
        self.inner.ask_yes_no(agent, question)
    }
}

#[tokio::test(start_paused = true)]
async fn monitor_and_dialogue_fail_in_the_middle_of_a_fault_and_the_run_ends_right() {
    let setup = setup(TWO, "1");
    let d = Disturbances::from_text("- {object: pink_bar, step: 2, do: take}", "test").unwrap();
    let sim = Arc::new(SimPerson::new(d));
    let world = setup.world.clone().shared();
    let person = Arc::new(FailingPerson {
        inner: ScriptedPerson::new([No, Yes]),
        armed: AtomicBool::new(true),
    });
    let armed = Arc::new(AtomicBool::new(true));
    let team = disturbed_team(world.clone(), setup.weights, sim.clone(), person.clone()).recovery(
        Recovery {
            watch: Arc::new(FailingWatch {
                inner: SimWatch::new(world.clone(), sim.disturbances().monitors(), sim.clone()),
                armed: armed.clone(),
            }),
            resolver: Arc::new(SimResolver::new(world, person, sim)),
        },
    );
    let report = team.run(&setup.tree).await.unwrap();
    assert!(report.completed);
    assert!(!armed.load(Ordering::SeqCst), "the monitor failed");
    let restarts = report
        .trace
        .events
        .iter()
        .filter(|e| e.kind == EventKind::Restarted)
        .count();
    assert_eq!(restarts, 2, "{}", report.trace.to_json_lines());
    let v = verify::check(&setup.tree, &report.trace);
    assert!(v.is_ok(), "{v}");
    // The dialogue picked up where it failed: its question is said once, answered once.
    assert_eq!(
        lines(&report.trace),
        vec![
            "robot1 [1] issue missed",
            "robot1 say I missed the pink bar. Should I try again?",
            "robot1 hear no",
            "robot1 say Will you place the pink bar?",
            "robot1 hear yes",
            "robot1 say Thank you.",
            "robot1 [1] resolution human_finish",
        ]
    );
}
