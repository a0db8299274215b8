//! The closed-form direct problem of the 2-2 robot (section IV-C) from cable lengths alone:
//! Tables I and II, the perturbed Fig. 5 robot with 24 real solutions.

mod common;

use cablestatics_core::twocable::{solve, Mode, PlanarSolution};
use cablestatics_core::{check, Cable, Robot, Tolerances};
use common::*;
use nalgebra::Vector3;

fn find(sols: &[PlanarSolution], x: f64, z: f64) -> &PlanarSolution {
    sols.iter()
        .min_by(|a, b| {
            let da = (a.x - x).hypot(a.z - z);
            let db = (b.x - x).hypot(b.z - z);
            da.total_cmp(&db)
        })
        .unwrap()
}

#[test]
fn table_one_from_lengths() {
    let t = tables();
    let robot = robot(&t, "fig4_robot");
    let (sols, report) = solve(&robot, 0).unwrap();
    for m in &report.modes {
        assert_eq!(m.degree, 12, "{m:?}");
        assert_eq!(m.real_roots, 6);
        assert_eq!((m.solutions, m.failed), (6, 0));
        assert!(m.degree_check < 1e-12);
    }
    assert_eq!(report.single_kept, 1);
    assert_eq!(sols.len(), 13);
    let tol = Tolerances::default();
    for (k, row) in t["table1"]["rows"].as_array().unwrap().iter().enumerate() {
        let (gx, gz, theta) = (row_f64(row, 1), row_f64(row, 2), row_f64(row, 3));
        let s = find(&sols, gx, gz);
        let id = format!("Table I row {}", k + 1);
        assert!(
            (s.x - gx).abs() < 1e-4 && (s.z - gz).abs() < 1e-4,
            "{id}: {s:?}"
        );
        assert!((s.theta - theta).abs() < 1e-4, "{id}: theta {}", s.theta);
        let mode = if k == 12 {
            "II"
        } else {
            row[0].as_str().unwrap()
        };
        assert_eq!(s.mode, Mode::parse(mode).unwrap(), "{id}");
        let rep = check(&robot, &s.pose, Some(&s.taut), &tol).unwrap();
        assert!(
            (rep.statics.tensions[0] - row_f64(row, 4)).abs() < 0.01,
            "{id}"
        );
        assert!(
            (rep.statics.tensions[1] - row_f64(row, 5)).abs() < 0.01,
            "{id}"
        );
        assert_eq!(rep.spatial.class.symbol(), row_str(row, 7), "{id}");
        let planar = if k == 12 {
            "<>".to_string()
        } else {
            row_str(row, 6)
        };
        assert_eq!(rep.planar.unwrap().class.symbol(), planar, "{id}");
        assert_eq!(s.multiplicity, 1);
    }
}

#[test]
fn table_two_from_lengths_with_mirror_images_and_multiplicity_two() {
    let t = tables();
    let robot = robot(&t, "fig5_robot");
    let (sols, report) = solve(&robot, 0).unwrap();
    assert!(report.collinear);
    assert_eq!(sols.len(), 12, "{report:#?}");
    for m in &report.modes {
        // Six double roots per mode, each carrying a configuration and its mirror image.
        assert_eq!((m.real_roots, m.failed), (12, 0), "{m:?}");
    }
    assert!(sols
        .iter()
        .all(|s| s.multiplicity == 2 && s.taut.len() == 2));
    let tol = Tolerances::default();
    for (k, row) in t["table2"]["rows"].as_array().unwrap().iter().enumerate() {
        let (gx, gz) = (row_f64(row, 0), row_f64(row, 1));
        for mirror in [1.0, -1.0] {
            let s = find(&sols, gx, mirror * gz);
            let id = format!("Table II row {} (z sign {mirror})", k + 1);
            assert!(
                (s.x - gx).abs() < 1e-4 && (s.z - mirror * gz).abs() < 1e-4,
                "{id}: {s:?}"
            );
            let rep = check(&robot, &s.pose, Some(&[0, 1]), &tol).unwrap();
            let tau = [rep.statics.tensions[0], rep.statics.tensions[1]];
            assert!(
                (tau[0] - mirror * row_f64(row, 3)).abs() < 0.01,
                "{id}: {tau:?}"
            );
            assert!(
                (tau[1] - mirror * row_f64(row, 4)).abs() < 0.01,
                "{id}: {tau:?}"
            );
            if mirror > 0.0 {
                assert_eq!(rep.spatial.class.symbol(), row_str(row, 6), "{id}");
            }
        }
    }
    // theta = pi (row 4) is found although tan(theta / 2) is infinite there.
    let row4 = find(&sols, 2.5, 5.47723);
    let on_pi = (row4.theta - std::f64::consts::PI).abs() < 1e-6 || row4.theta.abs() < 1e-6;
    assert!(on_pi, "{row4:?}");
}

#[test]
fn perturbed_fig5_robot_has_24_real_distinct_solutions_for_any_seed() {
    let eps = 0.002;
    let robot = Robot::new(
        "perturbed fig5",
        vec![
            Cable::new(
                "1",
                Vector3::zeros(),
                Vector3::new(-1.0, 0.0, 0.0),
                Some(6.5),
            ),
            Cable::new(
                "2",
                Vector3::new(5.0, 0.0, eps),
                Vector3::new(1.0 + eps, 0.0, eps),
                Some(6.5),
            ),
        ],
        10.0,
        Vector3::z(),
        Vector3::zeros(),
    )
    .unwrap();
    for seed in 0..20 {
        let (sols, report) = solve(&robot, seed).unwrap();
        let two: Vec<_> = sols.iter().filter(|s| s.taut.len() == 2).collect();
        assert_eq!(two.len(), 24, "seed {seed}: {report:?}");
        assert!(two.iter().all(|s| s.multiplicity == 1));
        assert!(report
            .modes
            .iter()
            .all(|m| m.real_roots == 12 && m.failed == 0));
    }
}

#[test]
fn the_seed_changes_the_angle_origin_but_not_the_solutions() {
    let t = tables();
    let robot = robot(&t, "fig4_robot");
    let (a, ra) = solve(&robot, 1).unwrap();
    let (b, rb) = solve(&robot, 2).unwrap();
    assert_ne!(ra.theta0, rb.theta0);
    assert_eq!(a.len(), b.len());
    for s in &a {
        let o = find(&b, s.x, s.z);
        assert!((o.x - s.x).abs() < 1e-9 && (o.theta - s.theta).abs() < 1e-9);
    }
}

#[test]
fn fig5_double_roots_each_carry_a_configuration_and_its_mirror() {
    let t = tables();
    let robot = robot(&t, "fig5_robot");
    for seed in 0..20 {
        let (sols, report) = solve(&robot, seed).unwrap();
        assert_eq!(sols.len(), 12, "seed {seed}: {report:#?}");
        assert!(sols.iter().all(|s| s.multiplicity == 2), "seed {seed}");
        for m in &report.modes {
            assert_eq!(
                (m.real_roots, m.solutions, m.failed),
                (12, 12, 0),
                "seed {seed}: {m:?}"
            );
        }
    }
}

#[test]
fn solution_counts_do_not_depend_on_the_seed() {
    let t = tables();
    let fig4 = robot(&t, "fig4_robot");
    for seed in 0..50 {
        let (sols, report) = solve(&fig4, seed).unwrap();
        assert_eq!(sols.len(), 13, "seed {seed}: {report:?}");
        assert!(report.modes.iter().all(|m| m.failed == 0 && m.degree == 12));
    }
}
