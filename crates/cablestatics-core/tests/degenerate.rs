//! Degenerate designs in the homotopy DGP (docs/design.md, "Solving"): attach points collinear
//! with G (the paper's Fig. 5), point-mass platforms, and the statically indeterminate pose of a
//! square robot.

mod common;

use std::f64::consts::PI;

use cablestatics_core::dgp::DgpOutcome;
use cablestatics_core::dgp::{solve, subset_kind, DgpOptions, SubsetKind};
use cablestatics_core::RunContext;
use cablestatics_core::{
    check, configuration_points, polish, twocable, Cable, Pose, Robot, Tolerances,
};
use common::{robot, tables};
use nalgebra::{UnitQuaternion, Vector3};

fn robot_from(a: &[[f64; 3]], b: &[[f64; 3]], lengths: &[f64], gravity: Vector3<f64>) -> Robot {
    let cables = (0..a.len())
        .map(|i| {
            Cable::new(
                format!("{}", i + 1),
                Vector3::from(a[i]),
                Vector3::from(b[i]),
                Some(lengths[i]),
            )
        })
        .collect();
    Robot::new("test", cables, 10.0, gravity, Vector3::zeros()).unwrap()
}

/// Fig. 5: the homotopy finds the same 12 two-taut configurations as the closed form (G and both
/// attach points), each as a family of rotations about B1B2 whose every member is an equilibrium
/// with the same stability class.
#[test]
fn fig5_families_agree_with_the_closed_form() {
    let t = tables();
    let robot = robot(&t, "fig5_robot");
    assert!(matches!(
        subset_kind(&robot, &[0, 1]),
        SubsetKind::Collinear { .. }
    ));
    // The homotopy, not the closed form that the solver uses by default for a collinear pair.
    let options = DgpOptions {
        seed: 3,
        collinear_pairs_by_homotopy: true,
        ..DgpOptions::default()
    };
    let DgpOutcome {
        solutions: sols,
        subsets: reports,
        ..
    } = solve(&robot, &options, &RunContext::unbounded()).unwrap();
    let two = reports.iter().find(|r| r.taut == vec![0, 1]).unwrap();
    assert_eq!((two.counts.paths, two.counts.failed), (24, 0));
    // By default the pair is solved in closed form, with the same families.
    let DgpOutcome {
        solutions: default,
        subsets: reports,
        ..
    } = solve(
        &robot,
        &DgpOptions {
            seed: 3,
            ..DgpOptions::default()
        },
        &RunContext::unbounded(),
    )
    .unwrap();
    let two = reports.iter().find(|r| r.taut == vec![0, 1]).unwrap();
    assert_eq!((two.counts.paths, two.analytic), (0, 12));
    let same = |a: &Pose, b: &Pose| {
        let (pa, pb) = (
            configuration_points(&robot, a),
            configuration_points(&robot, b),
        );
        pa[0].metric_distance(&pb[0]) < 1e-7
            && (pa[2] - pa[1]).normalize().cross(&(pb[2] - pb[1])).norm() < 1e-7
    };
    let pairs: Vec<_> = default.iter().filter(|s| s.taut == vec![0, 1]).collect();
    assert_eq!(pairs.len(), 12);
    for s in sols.iter().filter(|s| s.taut == vec![0, 1]) {
        assert!(pairs.iter().any(|d| same(&d.pose, &s.pose)), "{:?}", s.pose);
    }
    let (closed, _) = twocable::solve(&robot, 0).unwrap();
    let closed: Vec<_> = closed.iter().filter(|c| c.taut == vec![0, 1]).collect();
    let homotopy: Vec<_> = sols.iter().filter(|s| s.taut == vec![0, 1]).collect();
    assert_eq!(closed.len(), 12);
    assert_eq!(homotopy.len(), 12);
    let tol = Tolerances::default();
    for c in &closed {
        let pc = configuration_points(&robot, &c.pose);
        let s = homotopy
            .iter()
            .find(|s| {
                let ps = configuration_points(&robot, &s.pose);
                ps.iter().zip(&pc).all(|(a, b)| (a - b).norm() < 1e-6)
            })
            .unwrap_or_else(|| panic!("closed-form configuration {:?} missing", c.pose));
        let closed_class = check(&robot, &c.pose, Some(&[0, 1]), &tol).unwrap().class();
        assert_eq!(s.report.class(), closed_class, "{:?}", c.pose);
        let family = s.family.as_ref().expect("a family");
        let axis = family.axis.unwrap();
        let line = (pc[2] - pc[1]).normalize();
        assert!(
            axis.cross(&line).norm() < 1e-9,
            "axis {axis:?} vs B1B2 {line:?}"
        );
        // No slack cable: every member is feasible, an equilibrium, of the same class.
        assert_eq!(family.feasible_arcs, vec![[-PI, PI]]);
        for phi in [0.7, -2.0, 3.0] {
            let q = UnitQuaternion::from_scaled_axis(axis * phi);
            let member = Pose {
                position: s.pose.position,
                orientation: q * s.pose.orientation,
            };
            let rep = check(&robot, &member, Some(&[0, 1]), &tol).unwrap();
            assert!(rep.equilibrium);
            assert_eq!(rep.class(), s.report.class());
        }
    }
}

/// Three attach points on a rod through G: the 3-taut solutions are rotation families about the
/// rod, and each listed member is an equilibrium that the polish leaves where it is.
#[test]
fn rod_platform_with_three_cables_gives_rotation_families() {
    let a = [[0.0, 0.0, 0.0], [0.5, 1.5, 0.0], [4.0, 0.5, 0.0]];
    let b = [[-1.0, 0.0, 0.0], [-0.5, 0.0, 0.0], [1.0, 0.0, 0.0]];
    // Lengths from a chosen pose (the cables reach there; it need not be an equilibrium).
    let pose = Pose::new(Vector3::new(2.0, 0.6, 4.0), [0.96, 0.1, 0.2, 0.15]).unwrap();
    let r = pose.rotation_matrix();
    let lengths: Vec<f64> = (0..3)
        .map(|i| (pose.position + r * Vector3::from(b[i]) - Vector3::from(a[i])).norm())
        .collect();
    let robot = robot_from(&a, &b, &lengths, Vector3::z());
    assert!(matches!(
        subset_kind(&robot, &[0, 1, 2]),
        SubsetKind::Collinear { .. }
    ));
    let DgpOutcome {
        solutions: sols,
        subsets: reports,
        ..
    } = solve(&robot, &DgpOptions::default(), &RunContext::unbounded()).unwrap();
    let three = reports.iter().find(|r| r.taut.len() == 3).unwrap();
    // Every path ends on a curve (singular) and is counted; a failure would be reported.
    assert!(
        three.is_complete() && three.counts.singular > 0,
        "{three:?}"
    );
    let fams: Vec<_> = sols.iter().filter(|s| s.taut.len() == 3).collect();
    assert!(!fams.is_empty());
    for s in &fams {
        assert!(s.family.is_some());
        assert!(s.report.equilibrium && s.residual < 1e-9);
        let p = polish(&robot, &s.pose, &[0, 1, 2], 1e-12, 5);
        assert!(p.converged);
        // The class is at best marginal (the free rotation).
        assert_ne!(s.report.class().symbol(), ">");
    }
    // The axis of each family is the rod.
    for s in &fams {
        let axis = s.family.as_ref().unwrap().axis.unwrap();
        let rod = s.pose.orientation * Vector3::x();
        assert!(axis.cross(&rod).norm() < 1e-9);
    }
}

/// A point mass: positions in closed form, the orientation left at the identity, and stability
/// decided on the translations (a pendulum is stable, not marginal).
#[test]
fn point_mass_robot() {
    let a = [[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 4.0, 0.0]];
    let b = [[0.0; 3]; 3];
    let robot = robot_from(&a, &b, &[3.0, 3.5, 3.2], -Vector3::z());
    assert!(robot.is_point_mass());
    let DgpOutcome {
        solutions: sols,
        subsets: reports,
        ..
    } = solve(&robot, &DgpOptions::default(), &RunContext::unbounded()).unwrap();
    assert!(reports
        .iter()
        .all(|r| r.counts.paths == 0 && r.is_complete()));
    for s in &sols {
        assert!(s.report.equilibrium);
        assert!(s.family.is_none());
        for (i, d) in s.report.distances.iter().enumerate() {
            if s.taut.contains(&i) {
                assert!((d - robot.length(i).unwrap()).abs() < 1e-9);
            }
        }
    }
    // The hanging point under the three anchors is the only feasible equilibrium, and rigid.
    let feasible: Vec<_> = sols.iter().filter(|s| s.feasible()).collect();
    assert_eq!(feasible.len(), 1);
    assert_eq!(feasible[0].taut, vec![0, 1, 2]);
    assert!(feasible[0].stable());
    assert!(feasible[0].pose.position.z < 0.0);
    // Each single cable: a pendulum hanging straight down, stable if the others are slack.
    for s in sols.iter().filter(|s| s.taut.len() == 1) {
        let i = s.taut[0];
        assert!(
            (s.pose.position - robot.anchor(i) + Vector3::z() * robot.length(i).unwrap()).norm()
                < 1e-12
        );
        assert_eq!(s.report.class().symbol(), ">");
    }
}

/// A square platform under a square base with equal lengths hangs level with all four cables
/// at their length; two opposite cables could carry it alone. It is listed once, all four taut,
/// with each tension anywhere between 0 and Q rho / (2 h), and it is stable.
#[test]
fn square_robot_statically_indeterminate_pose() {
    let a = [
        [1.0, 1.0, 0.0],
        [-1.0, 1.0, 0.0],
        [-1.0, -1.0, 0.0],
        [1.0, -1.0, 0.0],
    ];
    let b = [
        [0.5, 0.5, 0.0],
        [-0.5, 0.5, 0.0],
        [-0.5, -0.5, 0.0],
        [0.5, -0.5, 0.0],
    ];
    let robot = robot_from(&a, &b, &[2.0; 4], -Vector3::z());
    assert!(matches!(
        subset_kind(&robot, &[0, 2]),
        SubsetKind::Collinear { .. }
    ));
    let DgpOutcome {
        solutions: sols, ..
    } = solve(&robot, &DgpOptions::default(), &RunContext::unbounded()).unwrap();
    let h = (4.0f64 - 0.5).sqrt();
    let level: Vec<_> = sols
        .iter()
        .filter(|s| (s.pose.position - Vector3::new(0.0, 0.0, -h)).norm() < 1e-6)
        .filter(|s| s.pose.orientation.angle() < 1e-6)
        .collect();
    assert_eq!(level.len(), 1, "the level pose is listed once");
    let s = level[0];
    assert_eq!(s.taut, vec![0, 1, 2, 3]);
    let range = s.tension_range().expect("tensions are not unique");
    assert_eq!(range.free, 1);
    let top = 10.0 * 2.0 / (2.0 * h);
    for i in 0..4 {
        assert!(range.low[i].abs() < 1e-9, "{range:?}");
        assert!((range.high[i] - top).abs() < 1e-9, "{range:?}");
        assert!((s.report.statics.tensions[i] - top / 2.0).abs() < 1e-9);
    }
    assert!(s.feasible() && s.stable());
}

/// Two cables leaving the same anchor (the Table III robot with anchor 2 moved onto anchor 1):
/// the 3-cable subset's system is degenerate, and most paths from the generic start end on its
/// degenerate sets, singular or at a pole (`e . e = 0`, counted at infinity). A path that
/// stalls within 1e-9 of `s = 1`, bounded, at a nearly singular point, has converged there: it
/// is singular or at a pole, never failed; and the equilibria found are certified as usual.
#[test]
fn paths_stalling_at_singular_endpoints_are_singular_not_failed() {
    use cablestatics_core::homotopy::{FailReason, PathStatus};
    use cablestatics_core::{Cable, Robot};
    let t = tables();
    let base = robot(&t, "table3_robot");
    let cables: Vec<Cable> = base
        .cables()
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let mut c = c.clone();
            if i == 1 {
                c.anchor = base.cables()[0].anchor;
            }
            c
        })
        .collect();
    let shared = Robot::new(
        "shared anchor",
        cables,
        base.weight(),
        base.gravity(),
        base.center_of_mass(),
    )
    .unwrap();
    let DgpOutcome {
        solutions: sols,
        subsets,
        ..
    } = solve(&shared, &DgpOptions::default(), &RunContext::unbounded()).unwrap();
    let three = subsets.iter().find(|s| s.taut == [0, 1, 2]).unwrap();
    assert_eq!(three.counts.paths, 156);
    assert!(
        three.counts.singular + three.counts.at_infinity >= 100,
        "{three:?}"
    );
    for status in &three.statuses {
        if let PathStatus::Failed(FailReason::MinStepSize { s }) = status {
            assert!(
                1.0 - s >= 1e-9,
                "a path stalled at 1 - s = {:e} failed",
                1.0 - s
            );
        }
    }
    assert!(!sols.is_empty());
    for s in sols
        .iter()
        .filter(|s| s.family.is_none() && s.taut.len() >= 2)
    {
        assert_eq!(s.certified, Some(true), "{:?}", s.taut);
    }
}
