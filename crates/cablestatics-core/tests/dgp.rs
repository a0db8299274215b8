//! The homotopy DGP from cable lengths alone: the paper's Tables III and IV, and the closed-form
//! 2-2 solver as an independent cross-check.

mod common;

use cablestatics_core::dgp::{solve, DgpSolution, SubsetReport};
use cablestatics_core::dgp::{DgpOptions, DgpOutcome};
use cablestatics_core::twocable::{self, PlanarFrame};
use cablestatics_core::RunContext;
use common::*;
use nalgebra::Vector3;
use serde_json::Value;

fn check_reports(reports: &[SubsetReport], n: usize) {
    let subsets: usize = (1..=n.min(6)).map(|m| binomial(n, m)).sum();
    assert_eq!(reports.len(), subsets);
    for r in reports {
        assert!(r.is_complete(), "{r:?}");
        assert!(r.real <= r.counts.success, "{r:?}");
        if r.taut.len() == 1 {
            assert_eq!(r.counts.paths, 0);
        }
    }
}

fn binomial(n: usize, k: usize) -> usize {
    (0..k).fold(1, |acc, i| acc * (n - i) / (i + 1))
}

/// Whether the row (Euler parameters, position, tensions) is the solution `s`.
fn matches_row(s: &DgpSolution, row: &Value, n: usize) -> bool {
    let v = |i: usize| row_f64(row, i);
    let e = [v(0), v(1), v(2), v(3)];
    let x = Vector3::new(v(4), v(5), v(6));
    let q = s.pose.euler_parameters();
    let same_e = (0..4).all(|k| (q[k] - e[k]).abs() < 1e-5 * (1.0 + e[k].abs()));
    let same_x = (s.pose.position - x).norm() < 1e-5;
    let same_t = (0..n).all(|k| (s.report.statics.tensions[k] - v(7 + k)).abs() < 0.01);
    same_e && same_x && same_t
}

fn find_rows<'a>(sols: &'a [DgpSolution], rows: &[Value], n: usize) -> Vec<&'a DgpSolution> {
    rows.iter()
        .map(|row| {
            sols.iter()
                .find(|s| matches_row(s, row, n))
                .unwrap_or_else(|| panic!("row {row} not found among {:#?}", summary(sols)))
        })
        .collect()
}

fn summary(sols: &[DgpSolution]) -> Vec<String> {
    sols.iter()
        .map(|s| {
            format!(
                "{:?} e={:?} x={:?} tau={:?} feasible={} stable={}",
                s.taut,
                s.pose.euler_parameters(),
                s.pose.position.as_slice(),
                s.report.statics.tensions,
                s.feasible(),
                s.stable()
            )
        })
        .collect()
}

#[test]
fn paper_table_three_from_lengths() {
    let t = tables();
    let robot = robot(&t, "table3_robot");
    let start = std::time::Instant::now();
    let DgpOutcome {
        solutions: sols,
        subsets: reports,
        ..
    } = solve(&robot, &DgpOptions::default(), &RunContext::unbounded()).unwrap();
    eprintln!("Table III: {:.3} s", start.elapsed().as_secs_f64());
    for r in &reports {
        eprintln!("{r:?}");
    }
    check_reports(&reports, 3);
    let full = reports.iter().find(|r| r.taut.len() == 3).unwrap();
    assert_eq!(full.counts.paths, 156);
    let feasible: Vec<&DgpSolution> = sols.iter().filter(|s| s.feasible()).collect();
    assert!(
        feasible.iter().all(|s| s.taut == vec![0, 1, 2]),
        "feasible equilibria with slack cables: {:#?}",
        summary(&sols)
    );
    let rows = t["table3"]["rows"].as_array().unwrap();
    assert_eq!(feasible.len(), rows.len(), "{:#?}", summary(&sols));
    let found = find_rows(&sols, rows, 3);
    for (k, s) in found.iter().enumerate() {
        assert!(s.feasible());
        assert_eq!(s.stable(), k == 0, "row {}: {:?}", k + 1, s.report.spatial);
        assert_eq!(s.multiplicity, 1);
        assert!(s.family.is_none());
        assert_eq!(s.certified, Some(true), "row {}", k + 1);
    }
    // Every isolated real equilibrium of a subset of two or more cables is certified, and an
    // independent re-check of the certificate at the listed pose agrees.
    for s in sols.iter().filter(|s| s.taut.len() >= 2) {
        assert_eq!(s.certified, Some(true), "{:?}", s.pose);
        assert!(cablestatics_core::certify(&robot, &s.pose, &s.taut).certified);
    }
}

#[test]
fn paper_table_four_from_lengths() {
    let t = tables();
    let robot = robot(&t, "table4_robot");
    let start = std::time::Instant::now();
    let DgpOutcome {
        solutions: sols,
        subsets: reports,
        ..
    } = solve(&robot, &DgpOptions::default(), &RunContext::unbounded()).unwrap();
    eprintln!("Table IV: {:.3} s", start.elapsed().as_secs_f64());
    for r in &reports {
        eprintln!("{r:?}");
    }
    check_reports(&reports, 4);
    let feasible: Vec<&DgpSolution> = sols.iter().filter(|s| s.feasible()).collect();
    let rows = t["table4"]["rows"].as_array().unwrap();
    assert_eq!(feasible.len(), rows.len(), "{:#?}", summary(&sols));
    let found = find_rows(&sols, rows, 4);
    let taut: [&[usize]; 3] = [&[0, 1, 2, 3], &[0, 1, 2, 3], &[0, 2]];
    for (k, s) in found.iter().enumerate() {
        assert!(s.feasible());
        assert_eq!(s.taut, taut[k], "row {}", k + 1);
        assert_eq!(s.stable(), k == 2, "row {}: {:?}", k + 1, s.report.spatial);
        assert_eq!(s.certified, Some(true), "row {}", k + 1);
    }
}

#[test]
fn two_cable_robot_agrees_with_the_closed_form() {
    let t = tables();
    let robot = robot(&t, "fig4_robot");
    let DgpOutcome {
        solutions: sols,
        subsets: reports,
        ..
    } = solve(&robot, &DgpOptions::default(), &RunContext::unbounded()).unwrap();
    check_reports(&reports, 2);
    let two = reports.iter().find(|r| r.taut.len() == 2).unwrap();
    assert_eq!(two.counts.paths, 24);
    let (closed, _) = twocable::solve(&robot, 0).unwrap();
    let frame = PlanarFrame::new(&robot).unwrap();
    let mut both = 0;
    for c in closed.iter().filter(|c| c.taut == vec![0, 1]) {
        both += 1;
        let hit = sols.iter().filter(|s| s.taut == vec![0, 1]).any(|s| {
            let Ok(Some((mode, theta, x, z))) = frame.planar_coordinates(&s.pose, 1e-6) else {
                return false;
            };
            let dtheta = (theta - c.theta + std::f64::consts::PI).rem_euclid(std::f64::consts::TAU)
                - std::f64::consts::PI;
            mode == c.mode
                && (s.pose.position - c.pose.position).norm() < 1e-6
                && (x - c.x).abs() < 1e-6
                && (z - c.z).abs() < 1e-6
                && dtheta.abs() < 1e-6
        });
        assert!(hit, "closed-form solution {c:?} not found by homotopy");
    }
    assert_eq!(both, 12);
    // The one single-cable configuration of the closed form is a family here.
    assert!(sols
        .iter()
        .filter(|s| s.taut.len() == 1)
        .all(|s| s.family.is_some()));
}

/// Random 2-cable robots: the homotopy (24 paths) and the closed form (eq. 29) give the same
/// configurations with both cables taut, each found by the other.
#[test]
fn random_two_cable_robots_agree_with_the_closed_form() {
    use cablestatics_core::{Cable, Pose, Robot};
    use rand_chacha::rand_core::{Rng, SeedableRng};
    for seed in 0..6u64 {
        let mut rng = rand_chacha::ChaCha20Rng::seed_from_u64(100 + seed);
        let mut u = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
        let anchors = [
            Vector3::new(-4.0 + u(), u(), 0.3 * u()),
            Vector3::new(4.0 + u(), u(), 0.3 * u()),
        ];
        let attach = [Vector3::new(u(), u(), u()), Vector3::new(u(), u(), u())];
        let pose = Pose::new(
            Vector3::new(u(), 0.5 * u(), -5.0 + u()),
            [1.0, 0.3 * u(), 0.3 * u(), 0.3 * u()],
        )
        .unwrap();
        let r = pose.rotation_matrix();
        let cables = (0..2)
            .map(|i| {
                let l = (pose.position + r * attach[i] - anchors[i]).norm();
                Cable::new((i + 1).to_string(), anchors[i], attach[i], Some(l))
            })
            .collect();
        let robot = Robot::new("random", cables, 10.0, Vector3::z(), Vector3::zeros()).unwrap();
        let shared = closed_form_agrees_with_homotopy(&robot, seed);
        assert!(
            shared > 0,
            "seed {seed}: the constructed configuration is missing"
        );
    }
}

/// The homotopy (24 paths, all finite) and the closed form give the same configurations with
/// both cables taut, each found by the other; returns how many there are.
fn closed_form_agrees_with_homotopy(robot: &cablestatics_core::Robot, seed: u64) -> usize {
    use cablestatics_core::{configuration_points, Pose};
    let DgpOutcome {
        solutions: sols,
        subsets: reports,
        ..
    } = solve(
        robot,
        &DgpOptions {
            seed,
            ..DgpOptions::default()
        },
        &RunContext::unbounded(),
    )
    .unwrap();
    check_reports(&reports, 2);
    let two = reports.iter().find(|r| r.taut.len() == 2).unwrap();
    assert_eq!(
        (two.counts.paths, two.counts.success),
        (24, 24),
        "seed {seed}: {two:?}"
    );
    let (closed, _) = twocable::solve(robot, seed).unwrap();
    let points = |p: &Pose| configuration_points(robot, p);
    let same = |a: &Pose, b: &Pose| {
        points(a)
            .iter()
            .zip(points(b))
            .all(|(x, y)| (x - y).norm() < 1e-6)
    };
    let homotopy: Vec<_> = sols.iter().filter(|s| s.taut.len() == 2).collect();
    let closed: Vec<_> = closed.iter().filter(|c| c.taut.len() == 2).collect();
    for c in &closed {
        assert!(
            homotopy.iter().any(|h| same(&h.pose, &c.pose)),
            "seed {seed}: closed-form {:?} not found by homotopy",
            c.pose
        );
    }
    for h in &homotopy {
        assert!(
            closed.iter().any(|c| same(&h.pose, &c.pose)),
            "seed {seed}: homotopy {:?} not in the closed form",
            h.pose
        );
    }
    closed.len()
}

/// A 2-cable robot (found by a random search over designs) whose degree-12 eliminant has a
/// companion matrix on which the unbounded QR iteration cycled forever: the closed form must
/// return, and agree with the homotopy.
#[test]
fn an_eliminant_whose_qr_iteration_cycles_still_gives_every_configuration() {
    use cablestatics_core::{Cable, Robot};
    let robot = Robot::new(
        "cycling QR",
        vec![
            Cable::new(
                "1",
                Vector3::zeros(),
                Vector3::new(1.836662634763441, 0.0, -1.4763391329703737),
                Some(7.924677656643639),
            ),
            Cable::new(
                "2",
                Vector3::new(5.0, 0.0, 0.5448078448638971),
                Vector3::new(2.119939953648911, 0.0, -1.784004107142184),
                Some(1.9196196141197865),
            ),
        ],
        10.0,
        Vector3::z(),
        Vector3::zeros(),
    )
    .unwrap();
    for seed in 0..3 {
        closed_form_agrees_with_homotopy(&robot, seed);
        // Every root of both eliminants was examined (degree 12 in each mode).
        let (_, report) = twocable::solve(&robot, seed).unwrap();
        assert!(report.modes.iter().all(|m| m.degree == 12), "{report:?}");
    }
}

#[test]
fn one_cable_robot_hangs_in_two_families() {
    use cablestatics_core::{Cable, Robot};
    let cable = Cable::new(
        "1",
        Vector3::new(1.0, 2.0, 3.0),
        Vector3::new(0.3, -0.2, 0.5),
        Some(4.0),
    );
    let robot = Robot::new("one", vec![cable], 5.0, -Vector3::z(), Vector3::zeros()).unwrap();
    let DgpOutcome {
        solutions: sols,
        subsets: reports,
        ..
    } = solve(&robot, &DgpOptions::default(), &RunContext::unbounded()).unwrap();
    check_reports(&reports, 1);
    assert_eq!(sols.len(), 2);
    let norm_b: f64 = Vector3::new(0.3, -0.2, 0.5).norm();
    for s in &sols {
        assert_eq!(s.taut, vec![0]);
        assert!(s.feasible() && s.report.equilibrium);
        assert!((s.report.statics.tensions[0] - 5.0).abs() < 1e-9);
        let g = s.pose.position;
        assert!((g.x - 1.0).abs() < 1e-12 && (g.y - 2.0).abs() < 1e-12);
        let family = s.family.as_ref().unwrap();
        assert_eq!(
            family.description,
            "rotation about the vertical through cable 1"
        );
        // One cable: nothing can be stretched, every member is feasible.
        assert_eq!(
            family.feasible_arcs,
            vec![[-std::f64::consts::PI, std::f64::consts::PI]]
        );
        assert!((family.axis.unwrap() + Vector3::z()).norm() < 1e-15);
        // G hangs |b| below B = A - 4 z (stable at best marginally: free rotation) or sits
        // |b| above it (unstable).
        let below = (g.z - (3.0 - 4.0 - norm_b)).abs() < 1e-12;
        let above = (g.z - (3.0 - 4.0 + norm_b)).abs() < 1e-12;
        assert!(below || above, "{g:?}");
        assert!(!(above && s.stable()));
    }
}
