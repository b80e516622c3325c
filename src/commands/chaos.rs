//! `grove chaos`: random trees × teams × faults on purpose (delays, losses, duplicates, node
//! panics, agents killed, a late joiner), each run judged by the independent checker
//! (CONTRACTS.md, "Faults on purpose").

use anyhow::Context;
use grove_agents::chaos::{ChaosCase, ChaosSummary};
use std::process::ExitCode;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

/// Arguments of `grove chaos`.
#[derive(clap::Args)]
pub struct Args {
    /// How many runs.
    #[arg(long, default_value_t = 100)]
    pub runs: u64,
    /// The first run's seed; run i uses seed + i.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print every run, not only the failed ones.
    #[arg(long)]
    pub verbose: bool,
    /// Write the trace of every failed run to DIR/chaos-SEED.jsonl.
    #[arg(long, value_name = "DIR")]
    pub traces: Option<std::path::PathBuf>,
}

/// Runs `grove chaos`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    // Count panics (none are expected: injected node failures are errors, not panics) without
    // printing each one's message over the report.
    let panics = Arc::new(AtomicUsize::new(0));
    let counter = panics.clone();
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        counter.fetch_add(1, Ordering::Relaxed);
        default_hook(info);
    }));
    let mut summary = ChaosSummary::default();
    for i in 0..args.runs {
        let seed = args.seed.wrapping_add(i);
        let before = panics.load(Ordering::Relaxed);
        let case = ChaosCase::from_seed(seed);
        let outcome = std::panic::catch_unwind(|| case.run());
        summary.runs += 1;
        let panicked = panics.load(Ordering::Relaxed) > before || outcome.is_err();
        if panicked {
            summary.panics += 1;
            println!("PANIC {}", case.describe());
        }
        let Ok(outcome) = outcome else { continue };
        if outcome.refused.is_some() {
            summary.refused += 1;
        }
        if !outcome.violations.is_empty() {
            summary.violations += 1;
            println!("VIOLATION {}", case.describe());
            for v in &outcome.violations {
                println!("  {v}");
            }
        }
        let failed = !outcome.ok();
        if let (true, Some(dir)) = (failed, &args.traces) {
            let path = dir.join(format!("chaos-{seed}.jsonl"));
            grove_framework::task::write_atomically(&path, outcome.trace.as_bytes())
                .with_context(|| format!("writing {}", path.display()))?;
        }
        if outcome.should_complete && !outcome.completed {
            summary.incomplete += 1;
            println!(
                "INCOMPLETE {}: {}",
                case.describe(),
                outcome
                    .stall
                    .as_deref()
                    .unwrap_or("stopped at the time limit")
            );
        } else if args.verbose {
            let how = if outcome.completed {
                "completed".to_string()
            } else if let Some(r) = &outcome.refused {
                format!("refused: {r}")
            } else {
                format!(
                    "stopped as expected: {}",
                    outcome.stall.as_deref().unwrap_or("-")
                )
            };
            println!(
                "ok {} ({how}; {} resent, {} duplicates)",
                case.describe(),
                outcome.resent,
                outcome.duplicates
            );
        }
    }
    println!("{summary}");
    Ok(
        if summary.violations + summary.incomplete + summary.panics > 0 {
            ExitCode::FAILURE
        } else {
            ExitCode::SUCCESS
        },
    )
}
