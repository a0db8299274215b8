//! The generic solution counts on real robots: for m = 2 to 6 taut cables, the parameter homotopy
//! from the stored start system to seeded random real robots (anchors, attach points and the pose
//! that gives the lengths all drawn independently) ends every path at a distinct, nonsingular,
//! finite solution, so the m-m system has exactly 24, 156, 216, 140 and 40 solutions there, and
//! every real one is an equilibrium of the robot. The direct problem's report shows the same
//! counts for every taut subset.

use cablestatics_core::dgp::solve;
use cablestatics_core::dgp::{DgpOptions, DgpOutcome};
use cablestatics_core::homotopy::{same_point, PathStatus, TrackerOptions};
use cablestatics_core::linalg::C64;
use cablestatics_core::start::{generic_count, stored_start};
use cablestatics_core::systems::{solve_mm, Scaling};
use cablestatics_core::RunContext;
use cablestatics_core::{statics, Cable, Pose, Robot};
use nalgebra::{Vector3, Vector4};
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;

/// A fixed generic complex chart.
fn chart() -> Vector4<C64> {
    Vector4::new(
        C64::new(-0.41, 0.67),
        C64::new(0.72, 0.15),
        C64::new(-0.23, -0.58),
        C64::new(0.36, 0.49),
    )
}

/// A random suspended robot of `m` cables: anchors spread over a 10 x 10 ceiling, attach points
/// in a unit box around G, lengths from a random pose 4 to 8 below the ceiling.
fn random_robot(m: usize, seed: u64) -> Robot {
    let mut rng = ChaCha20Rng::seed_from_u64(seed);
    let mut u = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
    let anchors: Vec<Vector3<f64>> = (0..m)
        .map(|_| Vector3::new(5.0 * u(), 5.0 * u(), 0.5 * u()))
        .collect();
    let attach: Vec<Vector3<f64>> = (0..m).map(|_| Vector3::new(u(), u(), u())).collect();
    let pose = Pose::new(
        Vector3::new(u(), u(), -6.0 + 2.0 * u()),
        [1.0, 0.3 * u(), 0.3 * u(), 0.3 * u()],
    )
    .unwrap();
    let r = pose.rotation_matrix();
    let cables = (0..m)
        .map(|i| {
            let l = (pose.position + r * attach[i] - anchors[i]).norm();
            Cable::new((i + 1).to_string(), anchors[i], attach[i], Some(l))
        })
        .collect();
    Robot::new("random", cables, 10.0, -Vector3::z(), Vector3::zeros()).unwrap()
}

fn check_counts(m: usize, seed: u64) {
    let robot = random_robot(m, seed);
    let taut: Vec<usize> = (0..m).collect();
    let data = stored_start(m).unwrap();
    let scaling = Scaling::of_robot(&robot);
    let target = scaling.params(&robot, &taut, chart()).unwrap();
    let results = solve_mm(
        &data.params,
        &data.solutions,
        &target,
        &TrackerOptions::default(),
        &RunContext::unbounded(),
    )
    .0;
    let count = generic_count(m).unwrap();
    let bad: Vec<(usize, PathStatus, f64, f64)> = results
        .iter()
        .enumerate()
        .filter(|(_, r)| !r.is_success())
        .map(|(i, r)| {
            let size = r.endpoint.iter().map(|v| v.norm()).fold(0.0, f64::max);
            (i, r.status, r.s, size)
        })
        .collect();
    assert!(bad.is_empty(), "m = {m}, seed {seed}: {bad:?}");
    assert_eq!(results.len(), count);
    for (i, a) in results.iter().enumerate() {
        for b in &results[i + 1..] {
            assert!(
                !same_point(&a.endpoint, &b.endpoint, 1e-6),
                "m = {m}, seed {seed}: two paths end at one solution"
            );
        }
    }
    let mut real = 0;
    for r in &results {
        if let Some((pose, _)) = scaling.real_solution(&r.endpoint, 1e-8) {
            let st = statics(&robot, &pose, &taut);
            assert!(st.relative_residual < 1e-8, "m = {m}: {st:?}");
            real += 1;
        }
    }
    // The pose the lengths came from may not be an equilibrium, but real solutions come in
    // an even number (complex ones pair with their conjugates) out of an even count.
    assert_eq!((count - real) % 2, 0, "m = {m}, seed {seed}: {real} real");
}

#[test]
fn two_cables_24() {
    for seed in 0..10 {
        check_counts(2, seed);
    }
}

#[test]
fn three_cables_156() {
    for seed in 0..6 {
        check_counts(3, 10 + seed);
    }
}

#[test]
fn four_cables_216() {
    for seed in 0..5 {
        check_counts(4, 20 + seed);
    }
}

#[test]
fn five_cables_140() {
    for seed in 0..5 {
        check_counts(5, 30 + seed);
    }
}

#[test]
fn six_cables_40() {
    for seed in 0..8 {
        check_counts(6, 40 + seed);
    }
}

/// The full direct problem on a random robot of each size: the report of every taut subset of 2
/// or more cables shows the generic count of finite, nonsingular solutions, and nothing failed,
/// singular or at infinity.
#[test]
fn dgp_report_shows_the_generic_counts() {
    for m in 2..=6 {
        let robot = random_robot(m, 50 + m as u64);
        let DgpOutcome {
            subsets: reports, ..
        } = solve(
            &robot,
            &DgpOptions {
                seed: 7,
                ..DgpOptions::default()
            },
            &RunContext::unbounded(),
        )
        .unwrap();
        for r in reports.iter().filter(|r| r.taut.len() >= 2) {
            let count = generic_count(r.taut.len()).unwrap();
            assert_eq!(
                (
                    r.counts.paths,
                    r.counts.success,
                    r.counts.singular,
                    r.counts.at_infinity,
                    r.counts.failed
                ),
                (count, count, 0, 0, 0),
                "m = {m}: {r:?}"
            );
        }
    }
}
