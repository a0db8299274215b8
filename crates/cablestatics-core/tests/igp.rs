//! The inverse problem of 3, 4 and 5 taut cables with the position of G assigned: the stored
//! start systems have the generic numbers of solutions (24, 16, 6), random real instances end
//! every path at a distinct nonsingular solution, an independent monodromy seed finds the same
//! number, for 5 cables the univariate determinant finds the same solutions as the homotopy, and
//! a direct-problem equilibrium is among the inverse problem's solutions at its position.

use cablestatics_core::dgp::solve as dgp_solve;
use cablestatics_core::dgp::{DgpOptions, DgpOutcome};
use cablestatics_core::homotopy::monodromy::{random_point, MonodromyOptions};
use cablestatics_core::homotopy::{same_point, PathStatus, TrackerOptions};
use cablestatics_core::homotopy::{solve_from_start, Retries};
use cablestatics_core::igp::pencil::pencil_roots;
use cablestatics_core::igp::system::{isotropy, IgpParams};
use cablestatics_core::igp::{solve, Condition, IgpOptions};
use cablestatics_core::linalg::{CVector3, C64};
use cablestatics_core::start::{igp_generic_count, igp_monodromy, stored_igp_start};
use cablestatics_core::RunContext;
use cablestatics_core::{Cable, Robot};
use nalgebra::{Vector3, Vector4};
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;

fn uniform(rng: &mut ChaCha20Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
}

/// A random real instance: offsets from anchors on a ceiling to G 4 to 8 below, attach points in
/// a unit box, gravity down, random real conditions, a fixed complex chart.
fn random_real(m: usize, seed: u64) -> IgpParams {
    let mut rng = ChaCha20Rng::seed_from_u64(seed);
    let mut u = || uniform(&mut rng);
    let real = |v: Vector3<f64>| v.map(|c| C64::new(c, 0.0));
    let x = Vector3::new(u(), u(), -6.0 + 2.0 * u());
    let offsets: Vec<CVector3> = (0..m)
        .map(|_| real(x - Vector3::new(5.0 * u(), 5.0 * u(), 0.5 * u())) / C64::new(10.0, 0.0))
        .collect();
    let attach: Vec<CVector3> = (0..m)
        .map(|_| real(Vector3::new(u(), u(), u())) / C64::new(10.0, 0.0))
        .collect();
    let conditions: Vec<Vector4<C64>> = (0..m - 3)
        .map(|_| Vector4::new(u(), u(), u(), u()).map(|v| C64::new(v, 0.0)))
        .collect();
    let chart = Vector4::new(
        C64::new(-0.41, 0.67),
        C64::new(0.72, 0.15),
        C64::new(-0.23, -0.58),
        C64::new(0.36, 0.49),
    );
    IgpParams::new(&offsets, &attach, real(-Vector3::z()), chart, &conditions)
}

/// Track the stored start system to `target`; the endpoints, all of which must be distinct,
/// nonsingular and away from `e . e = 0`.
fn endpoints(target: &IgpParams) -> Vec<Vec<C64>> {
    let data = stored_igp_start(target.m()).unwrap();
    let (results, done) = solve_from_start(
        &data.params,
        &data.solutions,
        target,
        &TrackerOptions::default(),
        &Retries::default(),
        &RunContext::unbounded(),
    );
    assert!(done);
    for r in &results {
        assert_eq!(r.status, PathStatus::Success, "m = {}", target.m());
        assert!(target.residual_norm(&r.endpoint) < 1e-9);
        assert!(isotropy(&r.endpoint) > 1e-6);
    }
    for i in 0..results.len() {
        for j in 0..i {
            assert!(
                !same_point(&results[i].endpoint, &results[j].endpoint, 1e-6),
                "paths {i} and {j} end at one point"
            );
        }
    }
    results.into_iter().map(|r| r.endpoint).collect()
}

#[test]
fn stored_data_have_the_generic_counts() {
    for (m, count) in [(3, 24), (4, 16), (5, 6)] {
        assert_eq!(igp_generic_count(m), Some(count));
        let data = stored_igp_start(m).unwrap();
        assert_eq!(data.solutions.len(), count, "m = {m}");
        for (i, z) in data.solutions.iter().enumerate() {
            assert_eq!(z.len(), 4 + m);
            assert!(
                data.params.residual_norm(z) < 1e-10,
                "m = {m}, solution {i}"
            );
            assert!(isotropy(z) > 1e-6);
            for w in &data.solutions[..i] {
                assert!(!same_point(z, w, 1e-6));
            }
        }
        // The text form reads back to the same data.
        let text = data.to_text(&["round trip".to_string()]);
        assert_eq!(
            cablestatics_core::start::IgpStartData::parse(&text).unwrap(),
            data
        );
    }
}

#[test]
fn the_stored_data_are_what_the_generator_writes() {
    // The files' headers: seed 1, 20 stable loops.
    let options = MonodromyOptions {
        stable_loops: 20,
        ..MonodromyOptions::default()
    };
    for m in 3..=5 {
        let stored = stored_igp_start(m).unwrap();
        assert_eq!(stored.seed, 1);
        let again = igp_monodromy(m, 1, &options).data;
        assert_eq!(again.params, stored.params, "m = {m}");
        assert_eq!(again.solutions.len(), stored.solutions.len());
        for (a, b) in again.solutions.iter().zip(&stored.solutions) {
            assert!(same_point(a, b, 1e-12), "m = {m}");
        }
    }
}

#[test]
fn random_real_instances_have_the_generic_number_of_solutions() {
    for m in 3..=5 {
        for seed in 0..3 {
            let target = random_real(m, 100 * m as u64 + seed);
            assert_eq!(endpoints(&target).len(), igp_generic_count(m).unwrap());
        }
    }
}

#[test]
fn an_independent_monodromy_seed_reproduces_the_counts() {
    let options = MonodromyOptions {
        stable_loops: 15,
        ..MonodromyOptions::default()
    };
    for m in 3..=5 {
        let report = igp_monodromy(m, 2024, &options);
        assert_eq!(
            report.data.solutions.len(),
            igp_generic_count(m).unwrap(),
            "m = {m}: history {:?}",
            report.history
        );
        // The count stopped growing well before the end.
        let n = report.history.len();
        assert!(n > 15 && report.history[n - 16..].windows(2).all(|w| w[0] == w[1]));
        // And the stored start system, tracked to this seed's base point, finds exactly its
        // solutions.
        let found = endpoints(&report.data.params);
        for z in &report.data.solutions {
            assert!(found.iter().any(|w| same_point(w, z, 1e-6)), "m = {m}");
        }
    }
}

#[test]
fn the_determinant_of_five_cables_agrees_with_the_homotopy() {
    for seed in 0..4 {
        let target = random_real(5, 900 + seed);
        let homotopy = endpoints(&target);
        let pencil = pencil_roots(&target);
        assert!(pencil.tail < 1e-10, "degree bound: tail {}", pencil.tail);
        assert_eq!(pencil.spurious, 4, "seed {seed}");
        assert_eq!(pencil.solutions.len(), homotopy.len());
        for e in &pencil.solutions {
            let hit = homotopy.iter().any(|z| {
                (0..4).map(|k| (z[k] - e[k]).norm()).fold(0.0, f64::max) <= 1e-6 * e.norm().max(1.0)
            });
            assert!(
                hit,
                "seed {seed}: determinant root {e:?} not reached by a path"
            );
        }
    }
}

/// The paper's Table III robot (3 cables).
fn table3() -> Robot {
    let cable = |n: &str, a: [f64; 3], b: [f64; 3], l| {
        Cable::new(n, Vector3::from(a), Vector3::from(b), Some(l))
    };
    let cables = vec![
        cable("1", [0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 7.5),
        cable("2", [10.0, 0.0, 0.0], [0.0, 1.0, 0.0], 10.0),
        cable("3", [0.0, 12.0, 0.0], [0.0, 0.0, 1.0], 9.5),
    ];
    Robot::new("Table III", cables, 10.0, Vector3::z(), Vector3::zeros()).unwrap()
}

#[test]
fn direct_problem_equilibria_are_inverse_problem_solutions() {
    let robot = table3();
    let DgpOutcome { solutions: out, .. } = dgp_solve(
        &robot,
        &DgpOptions {
            seed: 3,
            ..DgpOptions::default()
        },
        &RunContext::unbounded(),
    )
    .unwrap();
    let all3: Vec<_> = out.iter().filter(|s| s.taut.len() == 3).collect();
    assert!(!all3.is_empty());
    for eq in all3 {
        let inv = solve(
            &robot,
            &[0, 1, 2],
            &eq.pose.position,
            &[],
            &IgpOptions::default(),
            &RunContext::unbounded(),
        )
        .unwrap();
        assert_eq!(inv.report.counts.paths, 24);
        let q = eq.pose.quaternion();
        let s = inv
            .solutions
            .iter()
            .find(|s| {
                let p = s.pose.quaternion();
                (0..4).map(|k| (p[k] - q[k]).abs()).fold(0.0, f64::max) < 1e-6
            })
            .expect("the equilibrium's orientation is an IGP solution");
        for i in 0..3 {
            assert!((s.lengths[i] - robot.length(i).unwrap()).abs() < 1e-6);
            let (t0, t1) = (s.report.statics.tensions[i], eq.report.statics.tensions[i]);
            assert!((t0 - t1).abs() < 1e-5 * robot.weight());
        }
        assert_eq!(s.report.class(), eq.report.class());
    }
}

#[test]
fn bad_inputs_are_rejected() {
    let robot = table3();
    let x = Vector3::new(3.0, 4.0, 6.0);
    let o = IgpOptions::default();
    let one = [Condition::new(1, 0, 0.2).unwrap()];
    let msg = |r: Result<_, cablestatics_core::Error>| r.map(|_: ()| ()).unwrap_err().to_string();
    let run = |t: &[usize], x: &Vector3<f64>, c: &[Condition]| {
        solve(&robot, t, x, c, &o, &RunContext::unbounded()).map(|_| ())
    };
    assert!(msg(run(&[0, 1, 2], &x, &one)).contains("exactly 0 condition"));
    assert!(msg(run(&[0, 1], &x, &[])).contains("3, 4 or 5 taut cables"));
    assert!(msg(run(&[0, 1, 2], &Vector3::new(f64::NAN, 0.0, 0.0), &[])).contains("finite"));
    assert!(msg(run(&[0, 1, 1], &x, &[])).contains("twice"));
    assert!(Condition::new(1, 1, 0.2).is_err());
    assert!(Condition::new(4, 0, 0.2).is_err());
    assert!(Condition::new(1, 0, f64::INFINITY).is_err());
    // All attach points at G: the orientation is free.
    let point = |n: &str, a: [f64; 3]| Cable::new(n, Vector3::from(a), Vector3::zeros(), None);
    let mass = Robot::new(
        "point mass",
        vec![
            point("1", [0.0, 0.0, 0.0]),
            point("2", [10.0, 0.0, 0.0]),
            point("3", [0.0, 10.0, 0.0]),
        ],
        1.0,
        -Vector3::z(),
        Vector3::zeros(),
    )
    .unwrap();
    let e = solve(
        &mass,
        &[0, 1, 2],
        &Vector3::new(2.0, 2.0, -5.0),
        &[],
        &o,
        &RunContext::unbounded(),
    )
    .unwrap_err();
    assert!(matches!(e, cablestatics_core::Error::Method(_)));
    assert!(e.to_string().contains("point mass"));
    // Attach points on a line through G: a free rotation about that line.
    let on_line = |n: &str, a: [f64; 3], t: f64| {
        Cable::new(n, Vector3::from(a), Vector3::new(t, 0.0, 0.0), None)
    };
    let rod = Robot::new(
        "rod",
        vec![
            on_line("1", [0.0, 0.0, 0.0], -1.0),
            on_line("2", [10.0, 0.0, 0.0], 1.0),
            on_line("3", [5.0, 10.0, 0.0], 0.5),
        ],
        1.0,
        -Vector3::z(),
        Vector3::zeros(),
    )
    .unwrap();
    let e = solve(
        &rod,
        &[0, 1, 2],
        &Vector3::new(5.0, 2.0, -5.0),
        &[],
        &o,
        &RunContext::unbounded(),
    )
    .unwrap_err();
    assert!(matches!(e, cablestatics_core::Error::Method(_)));
    assert!(e.to_string().contains("collinear"));
}

/// Newton from `starts` random complex points, on the system itself (no homotopy, no start
/// data): the distinct nonsingular roots away from `e . e = 0` that it converges to.
fn newton_roots(p: &IgpParams, starts: usize, seed: u64) -> Vec<Vec<C64>> {
    let n = p.dim();
    let mut rng = ChaCha20Rng::seed_from_u64(seed);
    let mut roots: Vec<Vec<C64>> = Vec::new();
    let mut f = vec![C64::new(0.0, 0.0); n];
    let mut jac = nalgebra::DMatrix::<C64>::zeros(n, n);
    for _ in 0..starts {
        let scale = 0.2 + 3.0 * (uniform(&mut rng) + 1.0);
        let mut z: Vec<C64> = (0..n)
            .map(|_| C64::new(uniform(&mut rng), uniform(&mut rng)) * scale)
            .collect();
        let mut converged = false;
        for _ in 0..60 {
            p.residual_and_jacobian(&z, &mut f, &mut jac);
            let size = 1.0 + z.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
            if f.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt() < 1e-12 * size {
                converged = true;
                break;
            }
            let Some(step) = jac
                .clone()
                .lu()
                .solve(&nalgebra::DVector::from_column_slice(&f))
            else {
                break;
            };
            for (zi, si) in z.iter_mut().zip(step.iter()) {
                *zi -= si;
            }
            if z.iter()
                .any(|v| !v.re.is_finite() || !v.im.is_finite() || v.norm() > 1e8)
            {
                break;
            }
        }
        if !converged || isotropy(&z) < 1e-6 {
            continue;
        }
        p.residual_and_jacobian(&z, &mut f, &mut jac);
        let sv = jac.clone().singular_values();
        if sv.min() < 1e-10 * sv.max() {
            continue;
        }
        if !roots.iter().any(|r| same_point(r, &z, 1e-6)) {
            roots.push(z);
        }
    }
    roots
}

/// A second, independent method for every m: plain Newton from thousands of random complex
/// starts never converges to a root that the homotopy from the stored start data missed, and
/// (with this many starts) it finds them all, so the generic counts are not an artefact of the
/// monodromy that produced the start data.
#[test]
fn newton_from_random_starts_finds_no_root_the_homotopy_missed() {
    for (m, starts) in [(3, 200_000), (4, 50_000), (5, 10_000)] {
        let target: IgpParams = random_point(m, &mut ChaCha20Rng::seed_from_u64(900 + m as u64));
        let tracked = endpoints(&target);
        let found = newton_roots(&target, starts, 7 + m as u64);
        for z in &found {
            assert!(
                tracked.iter().any(|t| same_point(t, z, 1e-6)),
                "m = {m}: Newton found a root the homotopy missed: {z:?}"
            );
        }
        assert_eq!(
            found.len(),
            tracked.len(),
            "m = {m}: Newton from {starts} starts found {} of {} roots",
            found.len(),
            tracked.len()
        );
    }
}
