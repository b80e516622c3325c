//! Fault recovery with a person (chapter 5) in whole runs: every issue kind and answer path,
//! checked by the independent checker and against figure 5.3.

use grove_agents::disturb::Disturbances;
use grove_agents::recovery::run_disturbed;
use grove_agents::{robots_from_arg, Metric, Setup};
use grove_dialogue::person::{Answer, ScriptedPerson};
use grove_framework::trace::{EventKind, Trace};
use grove_framework::{parse, verify};
use std::sync::Arc;

/// Runs `task` with `robots` robots, the disturbances `yaml` and the answers.
async fn run(task: &str, robots: &str, yaml: &str, answers: &[Answer]) -> Trace {
    let tree = parse(task).unwrap();
    let setup = Setup::generated(
        tree.clone(),
        &robots_from_arg(robots).unwrap(),
        3,
        Metric::Grasp,
    )
    .unwrap();
    let d = Disturbances::from_text(yaml, "test").unwrap();
    let person = Arc::new(ScriptedPerson::new(answers.iter().copied()));
    let (report, _) = run_disturbed(&setup, &d, person, |t| t).await.unwrap();
    assert!(report.completed, "{}", report.trace.to_json_lines());
    let v = verify::check(&tree, &report.trace);
    assert!(v.is_ok(), "{v}\n{}", report.trace.to_json_lines());
    report.trace
}

fn lines(trace: &Trace) -> Vec<String> {
    trace
        .events
        .iter()
        .filter_map(|e| match &e.kind {
            EventKind::Issue { issue } => Some(format!("{} issue {issue}", e.agent)),
            EventKind::Resolution { resolution } => {
                Some(format!("{} resolution {resolution}", e.agent))
            }
            EventKind::Say { text } => Some(format!("{} say {text}", e.agent)),
            EventKind::Hear { text } => Some(format!("{} hear {text}", e.agent)),
            _ => None,
        })
        .collect()
}

#[tokio::test(start_paused = true)]
async fn a_dropped_bar_placed_by_the_person() {
    let t = run(
        "(THEN (PLACE green_leg) (PLACE pink_bar))",
        "1",
        "- {object: pink_bar, step: 5, do: take}",
        &[Answer::No, Answer::Yes],
    )
    .await;
    assert_eq!(
        lines(&t),
        vec![
            "robot1 issue dropped",
            "robot1 say I dropped the pink bar. Should I try again?",
            "robot1 hear no",
            "robot1 say Will you place the pink bar?",
            "robot1 hear yes",
            "robot1 say Thank you.",
            "robot1 resolution human_finish",
        ]
    );
}
