//! A person and a Baxter-like robot make tea together (figures 6.1 and 6.5 of the
//! dissertation): the robot follows the person's hand, infers which object they are going for
//! (the intent recogniser), and settles each collision by asking.
//!
//! The robot starts on the cup; the person goes for it too: "It appears that you are going to
//! grab the cup. Should I grab the cup?" — yes: the robot goes on and the person takes the
//! teapot. Then both go for the apple; this time the answer is no: the robot stops (its apple
//! node back to `active`, its arm withdrawn) and takes the burger while the person finishes
//! the apple.
//!
//! `cargo run --example human_robot [-- METHOD]` prints the timeline, the checker's verdict
//! and the smallest separation of the robot's arm from the person's hand, and writes
//! `human_robot.svg`, the timing diagram of both agents (figure 6.5). METHOD is the intent
//! recogniser: `bayes-path` (default), `bayes`, `dissertation` or `dissertation-motion`.

use grove_agents::human_team::HumanSetup;
use grove_agents::intent::Method;
use grove_agents::{Metric, Scenario};
use grove_dialogue::{Answer, ScriptedPerson};
use grove_framework::runtime::block_on_virtual;
use grove_framework::{picture, task, verify};
use std::collections::BTreeMap;
use std::sync::Arc;

const SCENARIO: &str = include_str!("../scenarios/tea_human.yaml");

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let method: Method = match std::env::args().nth(1) {
        Some(m) => m.parse()?,
        None => Method::BayesPath,
    };
    let scenario = Scenario::from_text(SCENARIO, "scenarios/tea_human.yaml")?;
    let mut setup = HumanSetup::from_scenario(
        &scenario,
        "scenarios/tea_human.yaml",
        None,
        None,
        Metric::Grasp,
    )?
    .with_orders(BTreeMap::from([(
        "human-1".to_string(),
        vec!["cup".into(), "teapot".into(), "apple".into()],
    )]))?;
    setup.config.method = method;
    print!("{}", task::to_text(&setup.tree));
    let person = Arc::new(ScriptedPerson::new([Answer::Yes, Answer::No]));
    let run = block_on_virtual(setup.run(person, |team| team))??;
    print!("\n{}", picture::timeline_text(&run.report.trace));
    print!("{run}");
    let verdict = verify::check(&setup.tree, &run.report.trace);
    println!(
        "checker: {}",
        if verdict.is_ok() {
            "every constraint kept"
        } else {
            "VIOLATIONS"
        }
    );
    if !verdict.is_ok() {
        println!("{verdict}");
    }
    task::write_atomically(
        std::path::Path::new("human_robot.svg"),
        picture::timing_svg(&setup.tree, &run.report.trace).as_bytes(),
    )?;
    println!("timing diagram: human_robot.svg");
    Ok(())
}
