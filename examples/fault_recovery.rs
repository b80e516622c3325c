//! Figure 5.4 of the dissertation: the EKET base built by one Baxter-like robot while a person
//! disturbs it, each fault talked over (figure 5.3) and recovered from.
//!
//! - `cargo run --example fault_recovery [DIAGRAM.svg]`: runs `scenarios/eket_faults.yaml` with
//!   `scenarios/eket_faults_disturb.yaml` and `scenarios/eket_faults_answers.txt`, prints the
//!   dialogue with the issues and resolutions, checks the run with the independent checker and
//!   writes the timing diagram (issues and resolutions marked on the bars; default
//!   `fault_recovery.svg` in the temporary folder).
//! - `cargo run --example fault_recovery -- stats [N]`: N seeded random runs (default 1000),
//!   disturbed and undisturbed: disturbances made against issues raised, and the makespan cost
//!   of each kind of fault (the README's figures).
//! - `cargo run --example fault_recovery -- trial SEED`: one random run's trace, as JSON lines.

use anyhow::{bail, Context};
use grove_agents::disturb::Disturbances;
use grove_agents::recovery::run_disturbed;
use grove_agents::recovery_trials::{random_trial, run_trial, Tally};
use grove_agents::{Metric, Scenario, Setup};
use grove_dialogue::person::{Person, ScriptedPerson};
use grove_framework::runtime::block_on_virtual;
use grove_framework::trace::EventKind;
use grove_framework::{picture, verify};
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn main() -> anyhow::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.first().map(String::as_str) {
        Some("stats") => {
            let n = match args.get(1) {
                Some(n) => n.parse().context("stats N: N is a number of runs")?,
                None => 1000,
            };
            stats(n)
        }
        Some("trial") => {
            let Some(seed) = args.get(1).and_then(|s| s.parse().ok()) else {
                bail!("trial SEED: give the seed, a number");
            };
            let trial = random_trial(seed, true);
            eprintln!("{} robots, {}\n{}", trial.robots, trial.tree, trial.disturb);
            let run = block_on_virtual(run_trial(&trial))?.map_err(anyhow::Error::msg)?;
            print!("{}", run.report.trace.to_json_lines());
            eprintln!("{}", run.verdict);
            Ok(())
        }
        other => eket(other.map(PathBuf::from)),
    }
}

fn eket(diagram: Option<PathBuf>) -> anyhow::Result<()> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
    let file = dir.join("eket_faults.yaml");
    let scenario = Scenario::load(&file)?;
    let setup = Setup::from_scenario(
        &scenario,
        &file.display().to_string(),
        None,
        None,
        Metric::Grasp,
    )?;
    let disturbances = Disturbances::load(&dir.join("eket_faults_disturb.yaml"))?;
    let person: Arc<dyn Person> =
        Arc::new(ScriptedPerson::load(&dir.join("eket_faults_answers.txt"))?);
    println!("task: {}", setup.tree);
    let (report, _) = block_on_virtual(run_disturbed(&setup, &disturbances, person, |t| t))??;
    for e in &report.trace.events {
        let line = match &e.kind {
            EventKind::Issue { issue } => format!("-- issue {issue} on {}", e.path),
            EventKind::Resolution { resolution } => format!("-- resolution {resolution}"),
            EventKind::Say { text } => format!("R: {text}"),
            EventKind::Hear { text } => format!("H: {text}"),
            _ => continue,
        };
        println!("{:7.2} s  {:<9} {line}", e.t, e.agent);
    }
    let verdict = verify::check(&setup.tree, &report.trace);
    print!("{verdict}");
    if !verdict.is_ok() || !report.completed {
        bail!("the run is not right:\n{verdict}");
    }
    let path = diagram.unwrap_or_else(|| std::env::temp_dir().join("fault_recovery.svg"));
    std::fs::write(&path, picture::timing_svg(&setup.tree, &report.trace))
        .with_context(|| format!("writing {}", path.display()))?;
    println!("timing diagram: {}", path.display());
    Ok(())
}

/// What one kind of single fault costs: the extra makespan over the same run undisturbed.
#[derive(Default)]
struct Cost {
    runs: usize,
    extra: f64,
}

fn stats(n: u64) -> anyhow::Result<()> {
    let mut disturbed = Tally::default();
    let mut clean = Tally::default();
    let mut failures = 0;
    let mut costs: std::collections::BTreeMap<&str, Cost> = Default::default();
    for seed in 0..n {
        for (flag, tally) in [(true, &mut disturbed), (false, &mut clean)] {
            let trial = random_trial(seed, flag);
            let run = block_on_virtual(run_trial(&trial))?.map_err(anyhow::Error::msg)?;
            if !run.verdict.is_ok() || !run.report.completed {
                failures += 1;
            }
            *tally += run.tally;
        }
        // The cost of one fault: the first leaf of the undisturbed trial, disturbed once.
        let base = random_trial(seed, false);
        let clean_run = block_on_virtual(run_trial(&base))?.map_err(anyhow::Error::msg)?;
        let Some(object) = base.tree.leaves().first().map(|l| l.object.clone()) else {
            continue;
        };
        for (kind, yaml) in [
            (
                "missed, retried",
                format!("- {{object: {object}, step: 2, do: take}}"),
            ),
            (
                "dropped, retried",
                format!("- {{object: {object}, step: 5, do: take}}"),
            ),
            (
                "unreachable, handed over",
                format!("- {{object: {object}, do: out_of_reach}}"),
            ),
            (
                "positioning, aligned",
                format!("- {{object: {object}, do: needs_help}}"),
            ),
        ] {
            let mut t = base.clone();
            t.disturb = yaml;
            t.answers = Vec::new();
            let run = block_on_virtual(run_trial(&t))?.map_err(anyhow::Error::msg)?;
            if run.report.completed {
                let c = costs.entry(kind).or_default();
                c.runs += 1;
                c.extra += run.report.makespan - clean_run.report.makespan;
            }
        }
    }
    println!("{n} seeded random runs (2–6 leaves, 1–4 robots, random answers):");
    println!(
        "  disturbed:   {} disturbances made, {} detected ({:.1}%), {} issues raised, {} false",
        disturbed.made,
        disturbed.detected,
        100.0 * disturbed.detected as f64 / disturbed.made.max(1) as f64,
        disturbed.issues,
        disturbed.false_issues
    );
    println!(
        "  undisturbed: {} issues raised ({} false)",
        clean.issues, clean.false_issues
    );
    println!("  runs the checker refused or left unfinished: {failures}");
    println!("makespan cost of one fault on the first leaf (answers: yes):");
    for (kind, c) in &costs {
        println!(
            "  {kind:<26} {:+.2} s on average over {} runs",
            c.extra / c.runs.max(1) as f64,
            c.runs
        );
    }
    Ok(())
}
