//! The per-sample cost of intent recognition: one hand sample fed to each method, with 5 and
//! with 20 objects on the table.
//!
//! Run: `cargo bench -p grove-agents --bench intent`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use grove_agents::intent::{HandSample, Method, Reach, Target, Tracker};
use nalgebra::Vector3;
use rand::SeedableRng;

fn targets(n: usize) -> Vec<Target> {
    (0..n)
        .map(|k| {
            let x = (k as f64 - (n - 1) as f64 / 2.0) * 0.08;
            Target::new(format!("o{k}"), Vector3::new(x, 0.0, 0.05))
        })
        .collect()
}

fn track() -> Vec<HandSample> {
    let reach = Reach::straight(
        Vector3::new(0.0, -0.4, 0.1),
        Vector3::new(0.08, 0.0, 0.05),
        0.2,
        0.8,
    );
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(1);
    Tracker::default().sample(&reach, 0.0, 1.0, &mut rng)
}

fn per_sample(c: &mut Criterion) {
    let samples = track();
    for n in [5, 20] {
        for method in Method::ALL {
            let mut r = method.recognizer(targets(n));
            let mut k = 0;
            c.bench_function(&format!("intent/{method}/{n} objects"), |b| {
                b.iter(|| {
                    // A fresh reach every pass over the track, so decisions keep being made.
                    if k == samples.len() {
                        r.restart();
                        k = 0;
                    }
                    let out = r.observe(black_box(&samples[k]));
                    k += 1;
                    black_box(out)
                })
            });
        }
    }
}

criterion_group!(benches, per_sample);
criterion_main!(benches);
