//! One physical pose, one entry (docs/dgp.md): the same pose found by several taut subsets, a
//! member of a family, and a statically indeterminate pose with its tension distributions.

use cablestatics_core::dgp::family::member_angle;
use cablestatics_core::dgp::solve;
use cablestatics_core::dgp::{DgpOptions, DgpOutcome};
use cablestatics_core::RunContext;
use cablestatics_core::{
    check, configuration_points, same_configuration, Cable, DgpSolution, Robot,
    StableDistributions, Tolerances,
};
use nalgebra::Vector3;

/// Anchors at the corners of a square of half-side `base` in the plane `z = 0`, a square platform
/// of half-side `platform` with `G` at its centre, hanging under them (gravity `-z`), weight 10.
fn square_robot(base: f64, platform: f64, lengths: [f64; 4]) -> Robot {
    let names = ["NE", "NW", "SW", "SE"];
    let corner = [(1.0, 1.0), (-1.0, 1.0), (-1.0, -1.0), (1.0, -1.0)];
    let cables = (0..4)
        .map(|i| {
            let (x, y) = corner[i];
            Cable::new(
                names[i],
                Vector3::new(base * x, base * y, 0.0),
                Vector3::new(platform * x, platform * y, 0.0),
                Some(lengths[i]),
            )
        })
        .collect();
    Robot::new("square", cables, 10.0, -Vector3::z(), Vector3::zeros()).unwrap()
}

/// Whether `b` is the same physical pose as `a`: the same configuration, or a member of `a`'s
/// family.
fn same_pose(robot: &Robot, a: &DgpSolution, b: &DgpSolution) -> bool {
    let eps = 1e-6 * robot.size();
    let (pa, pb) = (
        configuration_points(robot, &a.pose),
        configuration_points(robot, &b.pose),
    );
    same_configuration(&pa, &pb, eps)
        || a.family.as_ref().is_some_and(|f| match &f.axis {
            Some(axis) => member_angle(robot, &a.pose, axis, &f.point, &b.pose, eps).is_some(),
            None => (a.pose.position - b.pose.position).norm() <= eps,
        })
}

/// Anchors on a 10 m square, a 0.5 m square platform, lengths 8.30, 8.35, 8.32 and 8.31: the
/// platform hangs on the diagonal NE-SW, free to turn about it until SE or NW reaches its length.
/// Where SE does, the pose solves {NE, SW, SE} with SE at 0 N: it is a member of the family of
/// {NE, SW} and must not be listed again. No two entries are the same pose.
#[test]
fn four_cable_robot_lists_each_pose_once() {
    let robot = square_robot(5.0, 0.25, [8.30, 8.35, 8.32, 8.31]);
    let DgpOutcome {
        solutions: sols, ..
    } = solve(&robot, &DgpOptions::default(), &RunContext::unbounded()).unwrap();
    for (i, a) in sols.iter().enumerate() {
        for (j, b) in sols.iter().enumerate() {
            assert!(
                i == j || !same_pose(&robot, a, b),
                "listed twice: {:?} and {:?} at {:?}",
                a.taut,
                b.taut,
                b.pose.position
            );
        }
    }
    // The hanging pose under the diagonal NE-SW: G on the line B_NE B_SW, below the anchors.
    let low: Vec<_> = sols
        .iter()
        .filter(|s| s.feasible() && s.pose.position.z < -4.5)
        .collect();
    assert_eq!(
        low.len(),
        1,
        "{:?}",
        low.iter().map(|s| &s.taut).collect::<Vec<_>>()
    );
    assert_eq!(low[0].taut, vec![0, 2]);
    assert!(low[0].family.is_some());
    // At most one stable entry: the tracker starts from a unique stable equilibrium.
    assert!(sols.iter().filter(|s| s.stable()).count() <= 1);
}

/// A square base of side 8.5, a square platform of side 1, four equal lengths of 7: the level
/// pose has dependent wrenches (all four cables meet the vertical through `G` at one point), and
/// either diagonal pair carries the weight alone, each cable with `Q rho / (2 h)`.
#[test]
fn indeterminate_square_robot_is_a_stable_equilibrium_with_the_exact_range() {
    let (base, platform, rho) = (4.25, 0.5, 7.0);
    let robot = square_robot(base, platform, [rho; 4]);
    let q = robot.weight();
    let d = (base - platform) * 2f64.sqrt();
    let h = (rho * rho - d * d).sqrt();
    let pair = q * rho / (2.0 * h);
    let DgpOutcome {
        solutions: sols, ..
    } = solve(&robot, &DgpOptions::default(), &RunContext::unbounded()).unwrap();
    let level: Vec<_> = sols
        .iter()
        .filter(|s| (s.pose.position - Vector3::new(0.0, 0.0, -h)).norm() < 1e-6)
        .filter(|s| s.pose.orientation.angle() < 1e-6)
        .collect();
    assert_eq!(level.len(), 1, "the level pose is listed once");
    let s = level[0];
    assert_eq!(s.taut, vec![0, 1, 2, 3]);
    assert!(s.report.equilibrium && s.feasible() && s.stable());
    // The listed tensions balance the weight, recomputed here from the geometry.
    let mut force = Vector3::new(0.0, 0.0, -q);
    let mut moment = Vector3::zeros();
    let rot = s.pose.rotation_matrix();
    for i in 0..4 {
        let r = rot * robot.attach_from_g(i);
        let u = (robot.anchor(i) - (s.pose.position + r)).normalize();
        let f = u * s.report.statics.tensions[i];
        force += f;
        moment += r.cross(&f);
    }
    assert!(force.norm() < 1e-12 * q, "{force:?}");
    assert!(moment.norm() < 1e-12 * q * robot.size(), "{moment:?}");
    // The polytope is the segment between the two diagonal pairs.
    let range = s.tension_range().expect("tensions are not unique");
    assert_eq!(range.free, 1);
    assert!(range.bounded);
    assert_eq!(range.vertices.len(), 2);
    for v in &range.vertices {
        let diagonal = if v[0] > 0.0 { [0, 2] } else { [1, 3] };
        for i in 0..4 {
            let expected = if diagonal.contains(&i) { pair } else { 0.0 };
            assert!((v[i] - expected).abs() < 1e-12 * q, "{v:?}, {pair}");
        }
    }
    for i in 0..4 {
        assert!(range.low[i].abs() < 1e-12 * q);
        assert!(
            (range.high[i] - pair).abs() < 1e-12 * q,
            "{} {pair}",
            range.high[i]
        );
    }
    // Positive definite at both vertices, hence at every distribution.
    assert_eq!(range.stable, StableDistributions::Every);
    assert!(range.vertex_classes.iter().all(|c| c.is_stable()));
    // `check` on the pose says the same.
    let rep = check(&robot, &s.pose, Some(&[0, 1, 2, 3]), &Tolerances::default()).unwrap();
    assert!(rep.equilibrium && rep.stable);
    assert_eq!(rep.tension_range.as_ref(), Some(range));
}
