//! `grove demo`: the tea-time task of figures 3.1 / 4.4 with two simulated robots, its timeline
//! on the terminal and its timing diagram as SVG.

use super::run::{run as run_task, Args as RunArgs, MetricArg, TableArgs};
use std::path::PathBuf;
use std::process::ExitCode;

/// The tea-time task of figure 4.4: a sandwich (left bread, then meat or lettuce, then right
/// bread) and tea (cup, then sugar and tea in any order), in any order.
pub const TEA_TIME: &str = "(AND (THEN (PLACE left_bread) (OR (PLACE meat) (PLACE lettuce)) \
                            (PLACE right_bread)) (THEN (PLACE cup) (AND (PLACE sugar) (PLACE tea))))";

/// Arguments of `grove demo`.
#[derive(clap::Args)]
pub struct Args {
    /// Where to write the timing diagram.
    #[arg(long, default_value = "tea-time.svg")]
    diagram: PathBuf,
    /// The seed of the generated world.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// Print JSON Lines instead of the timeline.
    #[arg(long)]
    json: bool,
}

/// Runs `grove demo`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    if !args.json {
        println!("grove demo: tea time (figure 4.4) with two robots, in virtual time");
        println!("task: {TEA_TIME}\n");
    }
    run_task(RunArgs {
        table: TableArgs {
            task: Some(TEA_TIME.to_string()),
            scenario: None,
            robots: Some("2".into()),
            seed: Some(args.seed),
            metric: MetricArg::Grasp,
        },
        json: args.json,
        trace: None,
        diagram: Some(args.diagram),
        realtime: false,
        max_delay: None,
        drop: None,
        duplicate: None,
        node_panics: None,
        kill: Vec::new(),
        late: Vec::new(),
        monitor: None,
        monitor_linger: None,
        monitor_wait: None,
        progress: false,
        no_progress: false,
        distributed: Default::default(),
        person: None,
        answers: None,
        method: "bayes-path".into(),
        stop_distance: None,
        slow_distance: None,
        disturb: None,
        human: None,
        speech: Default::default(),
    })
}
