//! The fault-recovery property (issue 10): random trees, teams of 1–4 robots, random
//! disturbances and random answers → the independent checker passes (its rule (g): every issue
//! has the one resolution figure 5.3 gives for the answers heard), the task completes, every
//! disturbance made raises its issue and no issue is raised without one, and the answers are
//! used in order.

use grove_agents::recovery_trials::{random_trial, run_trial};
use grove_dialogue::person::Answer;
use grove_framework::runtime::block_on_virtual;
use grove_framework::trace::EventKind;
use proptest::prelude::*;

fn check(seed: u64, disturbed: bool) -> Result<(), TestCaseError> {
    let trial = random_trial(seed, disturbed);
    let run = block_on_virtual(run_trial(&trial))
        .unwrap()
        .map_err(TestCaseError::fail)?;
    let ctx = || format!("{} robots, {}\n{}", trial.robots, trial.tree, trial.disturb);
    prop_assert!(run.report.completed, "not completed: {}", ctx());
    prop_assert!(run.verdict.is_ok(), "{}\n{}", run.verdict, ctx());
    prop_assert_eq!(
        run.tally.detected,
        run.tally.made,
        "{:?} {}",
        run.acted,
        ctx()
    );
    prop_assert_eq!(run.tally.false_issues, 0, "{}", ctx());
    if !disturbed {
        prop_assert_eq!(run.tally.issues, 0);
    }
    // The answers heard are the answers file's, in order, then yes.
    let heard: Vec<String> = run
        .report
        .trace
        .events
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::Hear { text } => Some(text.clone()),
            _ => None,
        })
        .collect();
    for (i, h) in heard.iter().enumerate() {
        let expected = trial.answers.get(i).copied().unwrap_or(Answer::Yes);
        prop_assert_eq!(h.as_str(), expected.word());
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    #[test]
    fn disturbed_runs_recover(seed in any::<u64>()) {
        check(seed, true)?;
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(40))]

    #[test]
    fn undisturbed_runs_raise_nothing(seed in any::<u64>()) {
        check(seed, false)?;
    }
}
