//! Learning task trees from demonstrations: the dissertation's figures 9.2 and 9.3, learned by
//! its genetic algorithm and by grove's exact learner, side by side.
//!
//! ```text
//! cargo run --release --example learning                         # the two figures
//! cargo run --release --example learning -- --success-rates 100  # GA over 100 seeds
//! cargo run --release --example learning -- --scaling            # exact learner, 7/12/20 objects
//! ```

use grove_framework::learn::{
    self, demos::as_words, sample, Fitness, GaConfig, Language, LearnError,
};
use grove_framework::Tree;
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::time::{Duration, Instant};

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.first().map(String::as_str) {
        None => figures(),
        Some("--success-rates") => {
            let seeds = args.get(1).and_then(|s| s.parse().ok()).unwrap_or(100);
            success_rates(seeds)
        }
        Some("--scaling") => scaling(),
        Some(other) => {
            eprintln!("unknown argument {other}; try --success-rates [SEEDS] or --scaling");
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
            println!(
                "{:<24}fitness {}, dictionary of {}",
                "", outcome.fitness, outcome.dictionary
            );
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
        if same {
            "= ground truth"
        } else {
            "≠ ground truth"
        },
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

/// The exact learner on random ground truths: 200 per size, 30 sampled good demonstrations
/// and 10 bad ones each; then with every execution as good (when there are at most 5000).
fn scaling() -> Result<(), LearnError> {
    for objects in [7u32, 12, 20] {
        let mut times = Vec::new();
        let mut consistent = 0;
        let mut steps = 0u64;
        let trials = 200u64;
        for seed in 0..trials {
            let mut rng = ChaCha8Rng::seed_from_u64(seed);
            let truth = sample::random_tree(&mut rng, objects);
            let demos = sample::demonstrations(&mut rng, &truth, 30, 10);
            let start = Instant::now();
            let learned = learn::learn_exact(&demos)?;
            times.push(start.elapsed());
            steps += learned.steps;
            let language = Language::of(&learned.tree).map_err(|e| LearnError::NoTreeForGoods {
                reason: e.to_string(),
            })?;
            if demos.good.iter().all(|g| language.accepts(&as_words(g)))
                && demos
                    .bad
                    .iter()
                    .all(|b| !language.fits_partial(&as_words(b)))
            {
                consistent += 1;
            }
        }
        times.sort();
        let mean = times.iter().sum::<Duration>() / times.len() as u32;
        println!(
            "{objects:>2} objects, 30 good + 10 bad: mean {:.1} µs, median {:.1} µs, max {:.1} µs per learn; {consistent}/{trials} consistent; {:.0} steps on average",
            mean.as_secs_f64() * 1e6,
            times[times.len() / 2].as_secs_f64() * 1e6,
            times.last().map_or(0.0, |t| t.as_secs_f64() * 1e6),
            steps as f64 / trials as f64
        );
        let mut exact = 0;
        let mut tried = 0;
        for seed in 0..trials {
            let mut rng = ChaCha8Rng::seed_from_u64(10_000 + seed);
            let truth = sample::random_tree(&mut rng, objects);
            let Some(all) = sample::all_executions(&truth, 5000) else {
                continue;
            };
            tried += 1;
            let demos = learn::Demonstrations::new(all, sample::violations(&mut rng, &truth, 10));
            if learn::equivalent(&learn::learn_exact(&demos)?.tree, &truth) {
                exact += 1;
            }
        }
        println!("{:>2} objects, every execution given: {exact}/{tried} learned the ground truth exactly", objects);
    }
    Ok(())
}
