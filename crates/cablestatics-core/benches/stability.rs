//! Throughput of the batch stability classification (statics + reduced Hessian + class) on the
//! paper's Table III robot, at random poses near its stable equilibrium, all cables taut.
//!
//! Run: `cargo bench -p cablestatics-core --bench stability`.

use cablestatics_core::{BatchClassifier, Cable, Pose, Robot, Tolerances};
use criterion::{criterion_group, criterion_main, Criterion, Throughput};
use nalgebra::Vector3;
use std::hint::black_box;

fn table3() -> Robot {
    let c = |n: &str, a: [f64; 3], b: [f64; 3], l: f64| {
        Cable::new(n, Vector3::from(a), Vector3::from(b), Some(l))
    };
    Robot::new(
        "Table III",
        vec![
            c("1", [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 7.5),
            c("2", [10.0, 0.0, 0.0], [0.0, 1.0, 0.0], 10.0),
            c("3", [0.0, 12.0, 0.0], [0.0, 0.0, 1.0], 9.5),
        ],
        10.0,
        Vector3::z(),
        Vector3::zeros(),
    )
    .unwrap()
}

/// Deterministic pseudo-random poses (a small linear congruential generator keeps the bench free
/// of extra dependencies).
fn poses(n: usize) -> Vec<Pose> {
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = || {
        state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
    };
    (0..n)
        .map(|_| {
            let x = Vector3::new(2.93 + next(), 4.08 + next(), 6.05 + next());
            let q = [1.0, -3.36 + next(), 0.54 + next(), 1.71 + next()];
            Pose::new(x, q).unwrap()
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let robot = table3();
    let poses = poses(10_000);
    let taut = [0usize, 1, 2];
    let mut group = c.benchmark_group("batch_stability");
    group.throughput(Throughput::Elements(poses.len() as u64));
    group.bench_function("table3_3_taut", |b| {
        let mut clf = BatchClassifier::new(Tolerances::default());
        b.iter(|| {
            let mut stable = 0usize;
            for p in &poses {
                stable += clf.classify(&robot, black_box(p), &taut).stable as usize;
            }
            black_box(stable)
        })
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
