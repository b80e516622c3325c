//! `grove intent`: offline intent recognition of a recorded hand track against a scenario's
//! objects (one JSON line per frame), or the evaluation of the methods on synthetic reaches.

use anyhow::Context;
use grove_agents::intent::evaluate::{evaluate, EvalConfig};
use grove_agents::intent::{Follower, Method, Target, TrackReader};
use grove_agents::{Metric, Scenario, Setup};
use nalgebra::Vector3;
use std::io::{BufRead, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Arguments of `grove intent`.
#[derive(clap::Args)]
pub struct Args {
    /// The scenario whose objects the person may reach for (YAML/JSON).
    #[arg(long, required_unless_present = "evaluate")]
    pub scenario: Option<PathBuf>,
    /// The hand track: JSON Lines {"t": seconds, "hand": [x, y, z]}, or `-` for standard input.
    #[arg(long, required_unless_present = "evaluate")]
    pub track: Option<String>,
    /// The method: dissertation, dissertation-motion, bayes (the default) or bayes-path. With
    /// --evaluate: only this one.
    #[arg(long, value_name = "NAME")]
    pub method: Option<Method>,
    /// Instead of a track, measure the methods on synthetic reaches and print a table.
    #[arg(long, conflicts_with_all = ["scenario", "track"])]
    pub evaluate: bool,
    /// With --evaluate: trials per object spacing.
    #[arg(long, default_value_t = 200, requires = "evaluate",
          value_parser = clap::value_parser!(u32).range(1..=1_000_000))]
    pub trials: u32,
    /// With --evaluate: the seed of the synthetic reaches.
    #[arg(long, default_value_t = 1, requires = "evaluate")]
    pub seed: u64,
    /// With --evaluate: how much the simulated paths bow out (standard deviation per axis
    /// across the line, as a fraction of the reach's length; default 0.02).
    #[arg(long, requires = "evaluate", value_parser = curvature)]
    pub curvature: Option<f64>,
}

fn curvature(arg: &str) -> Result<f64, String> {
    match arg.parse::<f64>() {
        Ok(c) if (0.0..=0.5).contains(&c) => Ok(c),
        _ => Err(format!("`{arg}`: give a fraction between 0 and 0.5")),
    }
}

/// Runs `grove intent`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    if args.evaluate {
        let mut config = EvalConfig {
            trials: args.trials,
            seed: args.seed,
            ..EvalConfig::default()
        };
        if let Some(c) = args.curvature {
            config.person.curvature = c;
        }
        let methods: Vec<Method> = match args.method {
            Some(m) => vec![m],
            None => Method::ALL.to_vec(),
        };
        print!("{}", evaluate(&config, &methods).table());
        return Ok(ExitCode::SUCCESS);
    }
    let (Some(scenario), Some(track)) = (&args.scenario, &args.track) else {
        anyhow::bail!("give --scenario FILE and --track FILE, or --evaluate");
    };
    let targets = targets(scenario)?;
    let method = args.method.unwrap_or(Method::BayesPath);
    let input: Box<dyn BufRead> = if track == "-" {
        Box::new(std::io::stdin().lock())
    } else {
        let file = std::fs::File::open(track).with_context(|| format!("cannot read {track}"))?;
        Box::new(std::io::BufReader::new(file))
    };
    let origin = if track == "-" {
        "standard input".to_string()
    } else {
        track.clone()
    };
    let mut follower = Follower::new(method.recognizer(targets));
    let mut out = std::io::stdout().lock();
    for sample in TrackReader::new(input, origin) {
        let sample = sample?;
        let frame = follower.step(&sample);
        let started = frame.started.map(|i| follower.targets()[i].name.as_str());
        // Written by hand to keep the contract's key order (t first).
        writeln!(
            out,
            "{{\"t\":{},\"started\":{}}}",
            serde_json::Value::from(frame.t),
            serde_json::Value::from(started)
        )
        .context("writing to standard output")?;
    }
    Ok(ExitCode::SUCCESS)
}

/// The scenario's objects and where their centres are, in the table frame.
fn targets(path: &Path) -> anyhow::Result<Vec<Target>> {
    let origin = path.display().to_string();
    let scenario = Scenario::load(path)?;
    let setup = Setup::from_scenario(&scenario, &origin, None, None, Metric::Grasp)?;
    let targets: Vec<Target> = setup
        .world
        .objects
        .iter()
        .map(|o| {
            let p = o.pose.translation.vector;
            Target::new(
                o.name.clone(),
                Vector3::new(f64::from(p.x), f64::from(p.y), f64::from(p.z)),
            )
        })
        .collect();
    if targets.is_empty() {
        anyhow::bail!("{origin}: the scenario has no objects to reach for");
    }
    Ok(targets)
}
