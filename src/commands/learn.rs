//! `grove learn FILE`: a task tree learned from good and bad demonstrations.
//!
//! The learned tree is the last line of standard output. `--verify` first prints one line per
//! demonstration saying whether the tree accepts (good) or rejects (bad) it. The GA shows its
//! generations on standard error when that is a terminal.

use anyhow::Context;
use grove_framework::learn::{
    self, demos::as_words, Demonstrations, ExactLearner, Fitness, GaConfig, Language,
};
use grove_framework::Tree;
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::process::ExitCode;

/// Which learner to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Method {
    /// A consistent tree whenever one exists, the most specific first (default).
    Exact,
    /// The dissertation's genetic algorithm (k=1000, 20 generations, p_c 0.8, p_m 0.4).
    Ga,
}

/// Which fitness the GA uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum FitnessArg {
    /// Equations 9.1-9.3 as written.
    Written,
    /// Good demonstrations that a rule rejects count as bad ones.
    Corrected,
}

/// Arguments of `grove learn`.
#[derive(clap::Args)]
pub struct Args {
    /// The demonstration file (JSON or YAML):
    /// {"good": [[0,1,2],...], "bad": [[1,0],...], "objects": {"0": "cup"}}.
    file: PathBuf,
    /// The learner.
    #[arg(long, value_enum, default_value_t = Method::Exact)]
    method: Method,
    /// Seed of the GA (the exact learner is deterministic and ignores it).
    #[arg(long, default_value_t = 0)]
    seed: u64,
    /// Fitness of the GA.
    #[arg(long, value_enum, default_value_t = FitnessArg::Written)]
    fitness: FitnessArg,
    /// Print the file's object names as the tree's leaves instead of the ids (ids without a
    /// name stay ids).
    #[arg(long)]
    objects: bool,
    /// Before the tree, print each demonstration and whether the tree accepts (good) or
    /// rejects (bad) it; exit 1 when any is misclassified.
    #[arg(long)]
    verify: bool,
}

/// Runs `grove learn`.
pub fn run(args: Args) -> anyhow::Result<ExitCode> {
    let demos = Demonstrations::load(&args.file)?;
    let tree: Tree = match args.method {
        Method::Exact => {
            let learned = ExactLearner::default()
                .learn(&demos)
                .with_context(|| format!("learning from {}", args.file.display()))?;
            tracing::info!(steps = learned.steps, "exact learner done");
            learned.tree
        }
        Method::Ga => {
            let config = GaConfig {
                seed: args.seed,
                fitness: match args.fitness {
                    FitnessArg::Written => Fitness::AsWritten,
                    FitnessArg::Corrected => Fitness::Corrected,
                },
                ..GaConfig::default()
            };
            let terminal = std::io::stderr().is_terminal();
            let outcome = learn::learn_ga(&demos, &config, &mut |p| {
                if terminal {
                    let best = p.best_fitness.map_or("-".to_string(), |f| f.to_string());
                    eprint!(
                        "\rgeneration {}/{}  best fitness {best}  dictionary {}   ",
                        p.generation + 1,
                        p.generations,
                        p.dictionary
                    );
                    let _ = std::io::stderr().flush();
                }
            })
            .with_context(|| format!("learning from {}", args.file.display()))?;
            if terminal {
                eprintln!();
            }
            outcome.tree
        }
    };
    let mut code = ExitCode::SUCCESS;
    if args.verify {
        let language = Language::of(&tree)?;
        let mut wrong = 0;
        for (i, g) in demos.good.iter().enumerate() {
            let ok = language.accepts(&as_words(g));
            wrong += usize::from(!ok);
            let verdict = if ok { "accepted" } else { "REJECTED (wrong)" };
            println!("good #{} {:?}: {verdict}", i + 1, g);
        }
        for (i, b) in demos.bad.iter().enumerate() {
            let ok = !language.fits_partial(&as_words(b));
            wrong += usize::from(!ok);
            let verdict = if ok { "rejected" } else { "ACCEPTED (wrong)" };
            println!("bad #{} {:?}: {verdict}", i + 1, b);
        }
        if wrong > 0 {
            eprintln!("grove: the tree misclassifies {wrong} demonstration(s)");
            code = ExitCode::FAILURE;
        }
    }
    let shown = if args.objects {
        demos.name_leaves(&tree)
    } else {
        tree
    };
    println!("{shown}");
    Ok(code)
}
