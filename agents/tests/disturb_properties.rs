//! Properties of the fault side without a runtime: random disturbance files are read back as
//! written, every disturbance in the watched steps raises exactly the issue section 5.1.3 gives
//! it (and an undisturbed attempt none), and the dialogue over random answers ends in the
//! resolution figure 5.3 gives, by a table written out here independently of the machine.

use grove_agents::disturb::Disturbances;
use grove_agents::faults::{Phase, PickStep, SensorView, Watch};
use grove_dialogue::{talk, Answer, IssueKind, Recovery, Resolution, ScriptedPerson};
use proptest::prelude::*;
use std::cell::Cell;
use std::sync::Arc;

/// What the file does to one object.
#[derive(Clone, Debug)]
struct Plan {
    take: Option<u8>,
    out_of_reach: bool,
    needs_help: bool,
}

fn plan() -> impl Strategy<Value = Plan> {
    (
        prop::option::weighted(0.5, 1u8..=8),
        prop::bool::weighted(0.2),
        prop::bool::weighted(0.3),
    )
        .prop_map(|(take, out_of_reach, needs_help)| Plan {
            take,
            out_of_reach,
            needs_help,
        })
}

fn file_text(plans: &[Plan], json: bool) -> String {
    let mut entries = Vec::new();
    for (i, p) in plans.iter().enumerate() {
        let o = format!("part_{i}");
        if let Some(s) = p.take {
            entries.push(if json {
                format!(r#"{{"object": "{o}", "step": {s}, "do": "take"}}"#)
            } else {
                format!("{{object: {o}, step: {s}, do: take}}")
            });
        }
        for (on, what) in [
            (p.out_of_reach, "out_of_reach"),
            (p.needs_help, "needs_help"),
        ] {
            if on {
                entries.push(if json {
                    format!(r#"{{"object": "{o}", "do": "{what}"}}"#)
                } else {
                    format!("{{object: {o}, do: {what}}}")
                });
            }
        }
    }
    if json {
        format!("[{}]", entries.join(",\n"))
    } else if entries.is_empty() {
        "[]\n".into()
    } else {
        entries.iter().map(|e| format!("- {e}\n")).collect()
    }
}

struct Table<'a> {
    file: &'a Disturbances,
    taken: Cell<bool>,
}

impl SensorView for Table<'_> {
    fn sees(&self, _object: &str) -> bool {
        !self.taken.get()
    }
    fn within_reach(&self, object: &str) -> bool {
        !self.file.out_of_reach(object)
    }
}

/// The issues of a first attempt, up to the first that pauses the robot.
fn first_attempt(file: &Disturbances, object: &str) -> Vec<IssueKind> {
    let table = Table {
        file,
        taken: Cell::new(false),
    };
    let mut watch = Watch::new(Arc::new(file.monitors()), object);
    let mut raised = Vec::new();
    for step in PickStep::ALL {
        for phase in [Phase::Starting, Phase::Finished] {
            if phase == Phase::Starting && file.take_step(object) == Some(step) {
                table.taken.set(true);
            }
            if let Some(r) = watch.observe(step, phase, &table) {
                raised.push(r.issue);
                if r.issue.pauses_robot() {
                    return raised;
                }
            }
        }
    }
    raised
}

/// Section 5.1.3, written out: what a first attempt under `p` should raise.
fn expected_issues(p: &Plan) -> Vec<IssueKind> {
    if p.out_of_reach {
        return vec![IssueKind::Unreachable];
    }
    match p.take {
        Some(1..=3) => vec![IssueKind::Missed],
        Some(4..=5) => vec![IssueKind::Dropped],
        // Taken while being placed (steps 6–8): outside every window of the contract.
        _ if p.needs_help => vec![IssueKind::Positioning],
        _ => vec![],
    }
}

/// Figure 5.3, written out: the resolution for an issue and the answers, and how many
/// answers it takes.
fn expected_resolution(issue: IssueKind, answers: &[Answer]) -> (Resolution, usize) {
    let a = |i: usize| answers.get(i).copied().unwrap_or(Answer::Yes);
    use Resolution::*;
    match issue {
        IssueKind::Positioning => (CollabFinish, 0),
        IssueKind::Missed | IssueKind::Dropped => match (a(0), a(1)) {
            (Answer::Yes, _) => (RobotRetry, 1),
            (Answer::No, Answer::Yes) => (HumanFinish, 2),
            (Answer::No, Answer::No) => (RobotRetry, 2),
        },
        IssueKind::Unreachable => match (a(0), a(1)) {
            (Answer::Yes, _) => (RobotFinish, 1),
            (Answer::No, Answer::Yes) => (HumanFinish, 2),
            (Answer::No, Answer::No) => (RobotRetry, 2),
        },
    }
}

fn answer() -> impl Strategy<Value = Answer> {
    prop_oneof![Just(Answer::Yes), Just(Answer::No)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    #[test]
    fn every_disturbance_raises_its_issue_and_no_other(
        plans in prop::collection::vec(plan(), 0..7),
        json in any::<bool>(),
    ) {
        let text = file_text(&plans, json);
        let file = Disturbances::from_text(&text, "random").map_err(|e| {
            TestCaseError::fail(format!("{e}\n{text}"))
        })?;
        let written = plans
            .iter()
            .map(|p| usize::from(p.take.is_some()) + usize::from(p.out_of_reach)
                + usize::from(p.needs_help))
            .sum::<usize>();
        prop_assert_eq!(file.entries().len(), written);
        for (i, p) in plans.iter().enumerate() {
            let object = format!("part_{i}");
            prop_assert_eq!(first_attempt(&file, &object), expected_issues(p), "{:?}", p);
        }
        // An object the file does not name is never disturbed.
        prop_assert_eq!(first_attempt(&file, "untouched"), vec![]);
    }

    #[test]
    fn every_dialogue_ends_as_figure_5_3_says(
        issue in prop::sample::select(IssueKind::ALL.to_vec()),
        answers in prop::collection::vec(answer(), 0..3),
    ) {
        let (want, used) = expected_resolution(issue, &answers);
        prop_assert_eq!(
            Recovery::resolve(issue, &mut answers.iter().copied()).0,
            want
        );
        let person = ScriptedPerson::new(answers.clone());
        let rt = tokio::runtime::Builder::new_current_thread().build()?;
        let (got, transcript) = rt
            .block_on(talk(&person, "robot1", Recovery::new(issue, "part_0")))
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
        prop_assert_eq!(got, want);
        let heard = transcript.answers();
        prop_assert_eq!(heard.len(), used);
        for (i, a) in heard.iter().enumerate() {
            prop_assert_eq!(*a, answers.get(i).copied().unwrap_or(Answer::Yes));
        }
        prop_assert_eq!(person.remaining(), answers.len().saturating_sub(used));
        // Every dialogue names its object and ends with the robot speaking.
        prop_assert!(transcript.lines[0].text.contains("part 0"));
        prop_assert_eq!(transcript.lines.last().map(|l| l.kind.event()), Some("say"));
    }
}
