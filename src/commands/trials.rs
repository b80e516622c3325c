//! `grove trials`: carry one task out many times in seeded random worlds and count, per object,
//! how often it was grabbed first, second, third… (the heat maps of figures 8.4 and 8.5).

use super::run::MetricArg;
use crate::progress;
use anyhow::Context;
use grove_agents::scenario::RobotSpec;
use grove_agents::trials::{TrialError, Trials};
use grove_agents::{robots_from_arg, trials, Metric};
use grove_framework::runtime::block_on_virtual;
use grove_framework::task::write_atomically;
use grove_framework::task::Tree;
use indicatif::ProgressBar;
use std::io::IsTerminal;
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
    /// Show a one-line progress bar on standard error, trials done of all (the default on a
    /// terminal).
    #[arg(long, conflicts_with = "no_progress")]
    pub progress: bool,
    /// Show no progress bar.
    #[arg(long)]
    pub no_progress: bool,
}

/// Runs the trials one at a time, moving `bar` on after each, and adds their results up
/// exactly as `trials::run` does for the whole set (same counts, orders, trial numbers).
async fn run_with_bar(
    tree: &Tree,
    robots: &[RobotSpec],
    n: u32,
    seed: u64,
    metric: Metric,
    bar: &ProgressBar,
) -> Result<Trials, TrialError> {
    let mut all: Option<Trials> = None;
    let mut refused = Vec::new();
    let mut first_refusal = None;
    for i in 0..n {
        let s = trials::trial_seed(seed, i);
        let one = match trials::run(tree, robots, 1, s, metric).await {
            Ok(one) => one,
            Err(TrialError::Setup { error, .. }) => {
                return Err(TrialError::Setup {
                    trial: i + 1,
                    seed: s,
                    error,
                })
            }
            Err(TrialError::Run { error, .. }) => {
                refused.push((i + 1, error.to_string()));
                first_refusal.get_or_insert(TrialError::Run {
                    trial: i + 1,
                    seed: s,
                    error,
                });
                bar.inc(1);
                continue;
            }
        };
        refused.extend(one.refused.iter().map(|(_, why)| (i + 1, why.clone())));
        match &mut all {
            None => {
                let mut first = one;
                first.violations = first
                    .violations
                    .into_iter()
                    .map(|(_, v)| (i + 1, v))
                    .collect();
                first.refused.clear();
                all = Some(first);
            }
            Some(sum) => {
                for (row, counts) in one.counts.iter().enumerate() {
                    let into = &mut sum.counts[row];
                    if into.len() < counts.len() {
                        into.resize(counts.len(), 0);
                    }
                    for (pos, c) in counts.iter().enumerate() {
                        into[pos] += c;
                    }
                }
                sum.orders.extend(one.orders);
                sum.seeds.extend(one.seeds);
                sum.completed += one.completed;
                sum.violations
                    .extend(one.violations.into_iter().map(|(_, v)| (i + 1, v)));
            }
        }
        bar.inc(1);
    }
    let Some(mut sum) = all else {
        return match first_refusal {
            Some(e) => Err(e),
            // No trial ran at all (n = 0): the library's answer for an empty set.
            None => trials::run(tree, robots, n, seed, metric).await,
        };
    };
    sum.refused = refused;
    let columns = sum.columns();
    for row in &mut sum.counts {
        row.resize(columns, 0);
    }
    Ok(sum)
}

/// Runs `grove trials`: prints the table of grab positions, writes the heat map if asked, and
/// exits non-zero if a trial did not complete or broke a constraint.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let tree = super::read_tree(&args.task)?;
    let robots = robots_from_arg(&args.robots)?;
    let show_progress = args.progress || (!args.no_progress && std::io::stderr().is_terminal());
    let results = if show_progress {
        let bar = progress::bar(u64::from(args.trials), "trials");
        let results = block_on_virtual(run_with_bar(
            &tree,
            &robots,
            args.trials,
            args.seed,
            args.metric.into(),
            &bar,
        ));
        bar.abandon();
        results
    } else {
        block_on_virtual(trials::run(
            &tree,
            &robots,
            args.trials,
            args.seed,
            args.metric.into(),
        ))
    }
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
