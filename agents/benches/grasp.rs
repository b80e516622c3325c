//! Grasp scoring per object, for each shape kind and each built-in profile.
//!
//! Run: `cargo bench -p grove-agents --bench grasp`.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use grove_agents::grasp::{self, standing_pose};
use grove_agents::profile::CapabilityProfile;
use grove_agents::shape::ObjectShape;
use nalgebra::{Isometry3, Translation3, UnitQuaternion};
use std::f32::consts::FRAC_PI_2;

fn shapes() -> [(&'static str, ObjectShape); 3] {
    [
        (
            "box",
            ObjectShape::Box {
                size: [0.06, 0.05, 0.12],
            },
        ),
        (
            "cylinder",
            ObjectShape::Cylinder {
                radius: 0.03,
                height: 0.1,
            },
        ),
        ("ball", ObjectShape::Ball { radius: 0.03 }),
    ]
}

fn bench_score(c: &mut Criterion) {
    let base = Isometry3::identity();
    let mut group = c.benchmark_group("grasp_score");
    for profile in [CapabilityProfile::pr2(), CapabilityProfile::baxter()] {
        for (kind, shape) in shapes() {
            let pose = standing_pose(&shape, 0.5, -0.15, 0.3);
            group.bench_function(format!("{}/{kind}", profile.name), |b| {
                b.iter(|| {
                    grasp::score(
                        black_box(&shape),
                        black_box(&pose),
                        black_box(&base),
                        black_box(&profile),
                    )
                })
            });
        }
        // The slow case: a knocked-over cylinder is not symmetric about the vertical, so every
        // ray is cast, and parry3d casts rays on cylinders by GJK.
        let (_, can) = shapes()[1];
        let lying = Isometry3::from_parts(
            Translation3::new(0.5, -0.15, 0.03),
            UnitQuaternion::from_euler_angles(FRAC_PI_2, 0.0, 0.3),
        );
        group.bench_function(format!("{}/cylinder_lying", profile.name), |b| {
            b.iter(|| {
                grasp::score(
                    black_box(&can),
                    black_box(&lying),
                    black_box(&base),
                    black_box(&profile),
                )
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_score);
criterion_main!(benches);
