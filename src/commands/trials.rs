//! `grove trials`: carry one task out many times in seeded random worlds and count, per object,
//! how often it was grabbed first, second, third… (the heat maps of figures 8.4 and 8.5).

use super::run::MetricArg;
use anyhow::Context;
use grove_agents::{robots_from_arg, trials};
use grove_framework::runtime::block_on_virtual;
use grove_framework::task::write_atomically;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `grove trials`.
#[derive(clap::Args)]
pub struct Args {
    /// The task: a tree in notation, or a task file (YAML/JSON).
    #[arg(long)]
    pub task: String,
    /// The team: a count of generic robots (2), or built-in profiles (pr2,baxter).
    #[arg(long, default_value = "2")]
    pub robots: String,
    /// How many trials.
    #[arg(long, default_value_t = 30, value_parser = clap::value_parser!(u32).range(1..=100_000))]
    pub trials: u32,
    /// The seed of the first trial's world; trial i uses seed + i.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Allocate by `distance` alone, or by distance and `grasp` score (equation 7.1).
    #[arg(long, value_enum, default_value_t = MetricArg::Grasp)]
    pub metric: MetricArg,
    /// Write the heat map (SVG) to this file.
    #[arg(long, value_name = "FILE.svg")]
    pub heatmap: Option<PathBuf>,
    /// The heat map's title; default: how many trials and robots.
    #[arg(long)]
    pub title: Option<String>,
}

/// Runs `grove trials`: prints the table of grab positions, writes the heat map if asked, and
/// exits non-zero if a trial did not complete or broke a constraint.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let tree = super::read_tree(&args.task)?;
    let robots = robots_from_arg(&args.robots)?;
    let results = block_on_virtual(trials::run(
        &tree,
        &robots,
        args.trials,
        args.seed,
        args.metric.into(),
    ))
    .context("could not start the runtime")??;
    println!("{tree}");
    println!(
        "{} trials with {} robots, seeds {}..={}: how often each object was grabbed in each position",
        results.trials(),
        robots.len(),
        args.seed,
        trials::trial_seed(args.seed, args.trials - 1)
    );
    print!("{}", results.table());
    if let Some(path) = &args.heatmap {
        let title = args.title.clone().unwrap_or_else(|| {
            format!(
                "Grab order over {} trials, {} robots",
                results.trials(),
                robots.len()
            )
        });
        write_atomically(path, results.heatmap_svg(&title).as_bytes())
            .with_context(|| format!("writing the heat map to {}", path.display()))?;
        println!("heat map: {}", path.display());
    }
    let mut ok = true;
    if !results.refused.is_empty() {
        eprintln!(
            "grove: {} of {} trials refused before the start (not counted):",
            results.refused.len(),
            args.trials
        );
        for (trial, why) in &results.refused {
            eprintln!("  trial {trial}: {why}");
        }
        ok = false;
    }
    let ran = args.trials - results.refused.len() as u32;
    if results.completed < ran {
        eprintln!(
            "grove: {} of {ran} trials did not finish the task",
            ran - results.completed,
        );
        ok = false;
    }
    for (trial, report) in &results.violations {
        eprintln!("grove: trial {trial} broke a constraint:\n{report}");
        ok = false;
    }
    Ok(if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
