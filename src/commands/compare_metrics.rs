//! `grove compare-metrics`: the experiment of section 7.2 — a scenario run with the
//! distance-only and with the distance-and-grasp metric, side by side.

use anyhow::Context;
use grove_agents::compare::{compare, metric_name};
use grove_agents::{robots_from_arg, Scenario};
use grove_framework::picture;
use grove_framework::task::write_atomically;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `grove compare-metrics`.
#[derive(clap::Args)]
pub struct Args {
    /// A scenario file (YAML/JSON); repeat the flag for several scenarios.
    #[arg(long, required = true)]
    pub scenario: Vec<PathBuf>,
    /// The team, replacing the scenario's: a count (2) or built-in profiles (pr2,baxter,pr2).
    #[arg(long)]
    pub robots: Option<String>,
    /// The seed of generated objects and of grasp outcomes, replacing the scenario's.
    #[arg(long)]
    pub seed: Option<u64>,
    /// Write each trial's timing diagram (SVG) to this directory, as
    /// `<scenario>-distance.svg` and `<scenario>-grasp.svg`.
    #[arg(long, value_name = "DIR")]
    pub diagrams: Option<PathBuf>,
}

/// Runs `grove compare-metrics`. Exits non-zero when a distance-and-grasp trial did not finish.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let robots = args.robots.as_deref().map(robots_from_arg).transpose()?;
    if let Some(dir) = &args.diagrams {
        std::fs::create_dir_all(dir)
            .with_context(|| format!("creating the directory {}", dir.display()))?;
    }
    let mut ok = true;
    for (i, path) in args.scenario.iter().enumerate() {
        let origin = path.display().to_string();
        let scenario = Scenario::load(path)?;
        let comparison = compare(&scenario, &origin, robots.clone(), args.seed)
            .with_context(|| format!("running {origin}"))?;
        if i > 0 {
            println!();
        }
        print!("{}", comparison.render());
        ok &= comparison.grasp.completed;
        if let Some(dir) = &args.diagrams {
            let stem = path.file_stem().map_or_else(
                || format!("scenario{}", i + 1),
                |s| s.to_string_lossy().into_owned(),
            );
            for (trial, suffix) in [
                (&comparison.distance, "distance"),
                (&comparison.grasp, "grasp"),
            ] {
                let file = dir.join(format!("{stem}-{suffix}.svg"));
                let svg = picture::timing_svg(&comparison.tree, &trial.trace);
                write_atomically(&file, svg.as_bytes())
                    .with_context(|| format!("writing {}", file.display()))?;
                println!(
                    "  {} timing diagram: {}",
                    metric_name(trial.metric),
                    file.display()
                );
            }
        }
    }
    Ok(if ok {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    })
}
