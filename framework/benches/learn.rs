//! Time per learn: the exact learner on random ground truths of 7, 12 and 20 objects (30
//! sampled good demonstrations, 10 bad ones), and the dissertation's GA at its parameters
//! (k = 1000, 20 generations) on figures 9.2 and 9.3, both fitness variants.
//!
//! `cargo bench -p grove-framework --bench learn`

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion};
use grove_framework::learn::{self, sample, Demonstrations, Fitness, GaConfig};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::hint::black_box;

fn instance(objects: u32, seed: u64) -> Demonstrations {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let truth = sample::random_tree(&mut rng, objects);
    sample::demonstrations(&mut rng, &truth, 30, 10)
}

fn exact(c: &mut Criterion) {
    let mut group = c.benchmark_group("exact");
    for objects in [7u32, 12, 20] {
        // Eight ground truths per size, learned in turn: one iteration is eight learns.
        let demos: Vec<Demonstrations> = (0..8).map(|s| instance(objects, 100 + s)).collect();
        group.bench_with_input(BenchmarkId::new("8 learns", objects), &demos, |b, demos| {
            b.iter(|| {
                for d in demos {
                    let _ = black_box(learn::learn_exact(black_box(d)));
                }
            })
        });
    }
    group.finish();
}

fn ga(c: &mut Criterion) {
    let mut group = c.benchmark_group("ga");
    group.sample_size(10);
    for exp in [sample::figure_9_2(), sample::figure_9_3()] {
        for (label, fitness) in [
            ("written", Fitness::AsWritten),
            ("corrected", Fitness::Corrected),
        ] {
            let config = GaConfig {
                fitness,
                ..GaConfig::default()
            };
            let id = BenchmarkId::new(label, exp.name);
            group.bench_with_input(id, &exp.demos, |b, demos| {
                b.iter(|| black_box(learn::learn_ga(demos, &config, &mut |_| {})))
            });
        }
    }
    group.finish();
}

criterion_group!(benches, exact, ga);
criterion_main!(benches);
