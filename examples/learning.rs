//! Learning task trees from demonstrations: the dissertation's figures 9.2 and 9.3, learned by
//! its genetic algorithm and by grove's exact learner, side by side.
//!
//! ```text
//! cargo run --release --example learning                         # the two figures
//! cargo run --release --example learning -- --success-rates 100  # GA over 100 seeds
//! ```

use grove_framework::learn::{
    self, demos::as_words, sample, Fitness, GaConfig, Language, LearnError,
};
use grove_framework::Tree;
use std::time::{Duration, Instant};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        None => figures(),
        Some("--success-rates") => {
            let seeds = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(100);
            success_rates(seeds)
        }
        Some(other) => {
            eprintln!("unknown argument {other}; try --success-rates [SEEDS]");
            std::process::exit(2);
        }
    };
    if let Err(e) = result {
        eprintln!("learning: {e}");
        std::process::exit(1);
    }
}

fn figures() -> Result<(), LearnError> {
    for exp in [sample::figure_9_2(), sample::figure_9_3()] {
        println!("== {}", exp.name);
        println!("good: {:?}", exp.demos.good);
        println!("bad:  {:?}", exp.demos.bad);
        println!("ground truth:           {}", exp.truth);
        let start = Instant::now();
        let exact = learn::learn_exact(&exp.demos)?;
        let took = start.elapsed();
        report("exact learner", &exact.tree, &exp, took);
        for (label, fitness) in [
            ("GA, fitness as written", Fitness::AsWritten),
            ("GA, corrected fitness", Fitness::Corrected),
        ] {
            let config = GaConfig {
                fitness,
                ..GaConfig::default()
            };
            let start = Instant::now();
            let outcome = learn::learn_ga(&exp.demos, &config, &mut |_| {})?;
            let took = start.elapsed();
            report(label, &outcome.tree, &exp, took);
            println!("{:<24}fitness {}, dictionary of {}", "", outcome.fitness, outcome.dictionary);
        }
        println!();
    }
    Ok(())
}

fn report(label: &str, tree: &Tree, exp: &sample::Experiment, took: Duration) {
    let same = learn::equivalent(tree, &exp.truth);
    let (good, bad) = consistency(tree, exp);
    println!(
        "{label:<24}{tree}\n{:<24}{} · accepts {good}/{} good · rejects {bad}/{} bad · {:.3} ms",
        "",
        if same { "= ground truth" } else { "≠ ground truth" },
        exp.demos.good.len(),
        exp.demos.bad.len(),
        took.as_secs_f64() * 1e3
    );
}

fn consistency(tree: &Tree, exp: &sample::Experiment) -> (usize, usize) {
    let Ok(language) = Language::of(tree) else {
        return (0, 0);
    };
    let good = exp
        .demos
        .good
        .iter()
        .filter(|g| language.accepts(&as_words(g)))
        .count();
    let bad = exp
        .demos
        .bad
        .iter()
        .filter(|b| !language.fits_partial(&as_words(b)))
        .count();
    (good, bad)
}

fn success_rates(seeds: u64) -> Result<(), LearnError> {
    println!("GA at k=1000, MAX_ITERS=20, p_c=0.8, p_m=0.4; success = language-equivalent to the ground truth");
    for exp in [sample::figure_9_2(), sample::figure_9_3()] {
        for (label, fitness) in [
            ("as written", Fitness::AsWritten),
            ("corrected", Fitness::Corrected),
        ] {
            let mut found = 0;
            let mut total = Duration::ZERO;
            for seed in 0..seeds {
                let config = GaConfig {
                    fitness,
                    seed,
                    ..GaConfig::default()
                };
                let start = Instant::now();
                let outcome = learn::learn_ga(&exp.demos, &config, &mut |_| {})?;
                total += start.elapsed();
                if learn::equivalent(&outcome.tree, &exp.truth) {
                    found += 1;
                }
            }
            println!(
                "{:<22} fitness {label:<10}: {found}/{seeds} seeds found the ground truth, {:.1} ms per run",
                exp.name,
                total.as_secs_f64() * 1e3 / seeds as f64
            );
        }
    }
    let start = Instant::now();
    let runs = 1000;
    for _ in 0..runs {
        learn::learn_exact(&sample::figure_9_2().demos)?;
    }
    println!(
        "exact learner, figure 9.2: {:.1} µs per learn",
        start.elapsed().as_secs_f64() * 1e6 / runs as f64
    );
    Ok(())
}
