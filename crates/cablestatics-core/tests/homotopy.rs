//! The homotopy engine: stored start systems, the m-m system's derivatives, the tracker on a known
//! homotopy, and parameter homotopies from the stored m = 3 start system to real robots, ending
//! with the paper's Table III.

mod common;

use cablestatics_core::homotopy::{
    same_point, track_paths, Homotopy, PathResult, PathStatus, TrackerOptions,
};
use cablestatics_core::linalg::C64;
use cablestatics_core::start::{generic_count, stored_start};
use cablestatics_core::systems::mm::{quaternion_isotropy, MmParams};
use cablestatics_core::systems::{solve_mm, Scaling};
use cablestatics_core::RunContext;
use cablestatics_core::{statics, Cable, Pose, Robot};
use nalgebra::{DMatrix, Vector3, Vector4};
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;

fn size(z: &[C64]) -> f64 {
    z.iter().map(|v| v.norm()).fold(1.0, f64::max)
}

/// Every sampled stored solution solves its system (residual relative to the size of the point,
/// squared since the cable equations are quadratic), stays away from `e . e = 0`, and all stored
/// solutions are distinct.
fn check_stored(m: usize, stride: usize) {
    let d = stored_start(m).unwrap();
    assert_eq!(d.solutions.len(), generic_count(m).unwrap(), "m = {m}");
    assert_eq!(d.m(), m);
    for z in d.solutions.iter().step_by(stride) {
        assert_eq!(z.len(), 7 + m);
        let s = size(z);
        let r = d.params.residual_norm(z);
        assert!(r <= 1e-10 * s * s, "m = {m}: residual {r:e} at |z| = {s:e}");
        assert!(quaternion_isotropy(z) > 1e-8);
    }
    for (i, a) in d.solutions.iter().enumerate().step_by(stride) {
        for b in &d.solutions[i + 1..] {
            assert!(!same_point(a, b, 1e-6), "m = {m}: repeated solution");
        }
    }
}

#[test]
fn stored_start_systems_are_complete_and_solve() {
    check_stored(2, 1);
    check_stored(3, 1);
    check_stored(4, 7);
    check_stored(5, 7);
    check_stored(6, 1);
}

#[test]
fn jacobian_matches_finite_differences_at_a_seeded_solution() {
    for m in 2..=6 {
        let d = stored_start(m).unwrap();
        let (p, z) = (d.params, d.solutions[0].clone());
        let n = p.dim();
        let mut f = vec![C64::new(0.0, 0.0); n];
        let mut jac = DMatrix::zeros(n, n);
        p.residual_and_jacobian(&z, &mut f, &mut jac);
        let (mut fp, mut fm) = (f.clone(), f.clone());
        let h = 1e-6;
        for j in 0..n {
            // Step along an imaginary direction too: F is holomorphic.
            let dz = C64::new(0.0, h);
            let (mut zp, mut zm) = (z.clone(), z.clone());
            zp[j] += dz;
            zm[j] -= dz;
            p.residual(&zp, &mut fp);
            p.residual(&zm, &mut fm);
            for i in 0..n {
                let fd = (fp[i] - fm[i]) / (dz * 2.0);
                assert!((fd - jac[(i, j)]).norm() < 1e-6 * (1.0 + fd.norm()));
            }
        }
    }
}

/// Total-degree homotopy `gamma (1 - s) (z^4 - 1) + s p(z)` to a quartic with known roots.
struct Quartic {
    roots: [C64; 4],
}

const GAMMA: C64 = C64::new(-0.28, 0.96);

impl Quartic {
    fn target(&self, z: C64) -> (C64, C64) {
        let mut v = C64::new(1.0, 0.0);
        let mut d = C64::new(0.0, 0.0);
        for r in self.roots {
            d = d * (z - r) + v;
            v *= z - r;
        }
        (v, d)
    }
}

impl Homotopy for Quartic {
    fn dim(&self) -> usize {
        1
    }
    fn value(&self, z: &[C64], s: f64, out: &mut [C64]) {
        let (p, _) = self.target(z[0]);
        out[0] = GAMMA * (1.0 - s) * (z[0].powi(4) - 1.0) + p * s;
    }
    fn value_and_jacobian(&self, z: &[C64], s: f64, out: &mut [C64], jac: &mut DMatrix<C64>) {
        self.value(z, s, out);
        let (_, d) = self.target(z[0]);
        jac[(0, 0)] = GAMMA * (1.0 - s) * z[0].powi(3) * 4.0 + d * s;
    }
    fn derivative_s(&self, z: &[C64], _s: f64, out: &mut [C64]) {
        let (p, _) = self.target(z[0]);
        out[0] = p - GAMMA * (z[0].powi(4) - 1.0);
    }
}

#[test]
fn tracker_finds_the_roots_of_a_quartic() {
    let q = Quartic {
        roots: [
            C64::new(1.0, 0.0),
            C64::new(-2.0, 0.0),
            C64::new(0.0, 0.5),
            C64::new(3.0, -1.0),
        ],
    };
    let starts: Vec<Vec<C64>> = (0..4)
        .map(|k| vec![C64::from_polar(1.0, std::f64::consts::FRAC_PI_2 * k as f64)])
        .collect();
    let results = track_paths(
        &q,
        &starts,
        &TrackerOptions::default(),
        &RunContext::unbounded(),
    );
    for root in q.roots {
        let hits = results
            .iter()
            .filter(|r| r.is_success() && (r.endpoint[0] - root).norm() < 1e-12)
            .count();
        assert_eq!(hits, 1, "root {root}: {results:?}");
    }
}

/// A fixed generic complex chart for the target systems.
fn chart() -> Vector4<C64> {
    Vector4::new(
        C64::new(0.31, -0.72),
        C64::new(-0.55, 0.18),
        C64::new(0.83, 0.41),
        C64::new(-0.12, -0.64),
    )
}

/// Track the stored m = 3 start solutions to the real 3-cable robot `robot`; check that every path
/// has a status and every real successful endpoint is a genuine equilibrium. Returns the results
/// and the real equilibria (pose, tensions).
fn solve_three(robot: &Robot) -> (Vec<PathResult>, Vec<(Pose, Vec<f64>)>) {
    let start = stored_start(3).unwrap();
    let scaling = Scaling::of_robot(robot);
    let target = scaling.params(robot, &[0, 1, 2], chart()).unwrap();
    let results = solve_mm(
        &start.params,
        &start.solutions,
        &target,
        &TrackerOptions::default(),
        &RunContext::unbounded(),
    )
    .0;
    assert_eq!(results.len(), 156);
    let mut real = Vec::new();
    for r in results.iter().filter(|r| r.is_success()) {
        let Some((pose, lambda)) = scaling.real_solution(&r.endpoint, 1e-8) else {
            continue;
        };
        let st = statics(robot, &pose, &[0, 1, 2]);
        assert!(st.relative_residual < 1e-8, "{pose:?}: {st:?}");
        let tensions: Vec<f64> = (0..3)
            .map(|i| lambda[i] * robot.length(i).unwrap())
            .collect();
        let states = cablestatics_core::cable_states(robot, &pose);
        for (i, (c, tau)) in states.iter().zip(&tensions).enumerate() {
            let rho = robot.length(i).unwrap();
            assert!((c.distance - rho).abs() < 1e-8 * rho);
            assert!((tau - st.tensions[i]).abs() < 1e-6 * robot.weight());
        }
        real.push((pose, tensions));
    }
    (results, real)
}

#[test]
fn random_real_three_cable_robot() {
    let mut rng = ChaCha20Rng::seed_from_u64(2024);
    let mut u = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
    // Anchors on a ceiling of size ~10, attach points on a platform of size ~1; lengths from a
    // pose below the ceiling so that the robot has at least that configuration.
    let anchors: Vec<Vector3<f64>> = (0..3)
        .map(|_| Vector3::new(5.0 * u(), 5.0 * u(), 0.5 * u()))
        .collect();
    let attach: Vec<Vector3<f64>> = (0..3).map(|_| Vector3::new(u(), u(), u())).collect();
    let pose = Pose::new(
        Vector3::new(u(), u(), -6.0),
        [1.0, 0.3 * u(), 0.3 * u(), 0.3 * u()],
    );
    let pose = pose.unwrap();
    let cables = (0..3)
        .map(|i| {
            let b = pose.position + pose.rotation_matrix() * attach[i];
            let l = (b - anchors[i]).norm();
            Cable::new((i + 1).to_string(), anchors[i], attach[i], Some(l))
        })
        .collect();
    let robot = Robot::new("random", cables, 7.0, -Vector3::z(), Vector3::zeros()).unwrap();
    let (results, real) = solve_three(&robot);
    let finished = results
        .iter()
        .filter(|r| !matches!(r.status, PathStatus::Failed(_)))
        .count();
    assert_eq!(finished, 156, "some paths failed");
    assert!(!real.is_empty());
}

#[test]
fn paper_table_three() {
    let t = common::tables();
    let robot = common::robot(&t, "table3_robot");
    let (results, real) = solve_three(&robot);
    let ok = results.iter().filter(|r| r.is_success()).count();
    assert_eq!(ok, 156, "only {ok} of 156 paths succeeded");
    let feasible: Vec<&(Pose, Vec<f64>)> = real
        .iter()
        .filter(|(_, tau)| tau.iter().all(|&v| v >= -1e-9))
        .collect();
    let rows = t["table3"]["rows"].as_array().unwrap();
    assert_eq!(
        feasible.len(),
        rows.len(),
        "feasible equilibria: {feasible:?}"
    );
    for row in rows {
        let v = |i: usize| common::row_f64(row, i);
        let e = [v(0), v(1), v(2), v(3)];
        let x = Vector3::new(v(4), v(5), v(6));
        let tau = [v(7), v(8), v(9)];
        let found = feasible.iter().any(|(pose, t)| {
            let q = pose.euler_parameters();
            let same_e = (0..4).all(|k| (q[k] - e[k]).abs() < 1e-5 * (1.0 + e[k].abs()));
            let same_x = (pose.position - x).norm() < 1e-5;
            let same_t = (0..3).all(|k| (t[k] - tau[k]).abs() < 0.01);
            same_e && same_x && same_t
        });
        assert!(found, "Table III row {row} not found among {feasible:?}");
    }
}

#[test]
fn parameter_points_round_trip() {
    let d = stored_start(2).unwrap();
    let flat = d.params.to_flat();
    assert_eq!(flat.len(), MmParams::n_params(2));
    assert_eq!(MmParams::from_flat(2, &flat).unwrap(), d.params);
}
