//! Taut cables that all leave from one anchor: the platform hangs from that point like a
//! pendulum.
//!
//! Two cables from one pulley, or the two cables of each overhead point of an octahedral crane
//! (the NIST RoboCrane), are the usual examples. With every taut cable pulling towards the same
//! point `A`, the cable forces meet at `A`, so their resultant passes through `A`. It balances
//! the weight, which passes through `G`: hence **`G` is on the vertical through `A`**, below it
//! (the cables pull) or above it (they push), and the platform is free to turn about that
//! vertical. The solutions are curves, so the homotopy cannot enumerate them; they are found in
//! closed form, in the platform frame, where `A` is a point `p` (relative to `G`):
//!
//! - `|p - b_i| = rho_i` for every taut cable;
//! - the cable directions `b_i - p` must span the direction of gravity, which in the platform
//!   frame is along `p` (`G` and `A` on one vertical): with two cables, `p` lies in the plane of
//!   `G`, `b_1` and `b_2`; with three, the directions span space and this holds always.
//!
//! With two cables `p` is one of the two points where the circle `|p - b_1| = rho_1`,
//! `|p - b_2| = rho_2` meets the plane through `G` containing its axis; with three, one of the
//! two points of the trilateration. For each, `G = A -+ |p| k` (`k` the direction of gravity):
//! four configurations at most, each a family of rotations about the vertical through `A`. More
//! than three cables from one anchor over-determine `p`: such a configuration also solves the
//! three-cable subsets, and is listed from those.

use nalgebra::Vector3;

use super::family::{representative, Family};
use super::subset::rotation_between;
use super::DgpSolution;
use crate::check::check;
use crate::error::Error;
use crate::pose::Pose;
use crate::robot::Robot;
use crate::tolerance::Tolerances;

/// Configurations whose distance from `A` differs from zero by less than this times the robot's
/// size have `G` at the anchor: there is no vertical to hang on.
const AT_ANCHOR_TOL: f64 = 1e-12;

/// The position `p` of the shared anchor in the platform frame (relative to `G`), for every
/// solution of the distance conditions and the spanning condition (see the module
/// documentation). `b` are the attach points relative to `G`, `rho` the lengths; two or three
/// cables, otherwise no point.
pub(crate) fn anchor_in_platform(b: &[Vector3<f64>], rho: &[f64], eps: f64) -> Vec<Vector3<f64>> {
    match b.len() {
        2 => {
            let axis = b[1] - b[0];
            let d = axis.norm();
            if d <= eps {
                return Vec::new();
            }
            let u = axis / d;
            // Distance along the axis from b_0 to the centre of the circle, and its radius.
            let along = (rho[0] * rho[0] - rho[1] * rho[1] + d * d) / (2.0 * d);
            let r2 = rho[0] * rho[0] - along * along;
            if r2 < 0.0 {
                return Vec::new();
            }
            let centre = b[0] + u * along;
            // The plane through G containing the axis: its in-plane direction normal to the axis.
            let Some(w) = (-centre + u * u.dot(&centre)).try_normalize(eps) else {
                // G on the line of the attach points: collinear, handled elsewhere.
                return Vec::new();
            };
            let r = r2.sqrt();
            if r == 0.0 {
                vec![centre]
            } else {
                vec![centre + w * r, centre - w * r]
            }
        }
        3 => super::subset::sphere_intersections(b, rho),
        _ => Vec::new(),
    }
}

/// The equilibria of the subset `taut` whose cables all leave from the anchor `anchor`: each a
/// family of rotations about the vertical through it, checked with `taut` taut; those that are
/// not equilibria of the subset (a slack cable too short, a residual) are left out.
pub(crate) fn pendulum_subset(
    robot: &Robot,
    taut: &[usize],
    anchor: &Vector3<f64>,
    tol: &Tolerances,
) -> Result<Vec<DgpSolution>, Error> {
    let k = robot.gravity();
    let eps = 1e-12 * robot.size();
    let b: Vec<Vector3<f64>> = taut.iter().map(|&i| robot.attach_from_g(i)).collect();
    let rho: Vec<f64> = taut
        .iter()
        .map(|&i| robot.length(i).unwrap_or(0.0))
        .collect();
    let names: Vec<&str> = taut
        .iter()
        .map(|&i| robot.cables()[i].name.as_str())
        .collect();
    let description = format!(
        "rotation about the vertical through the shared anchor of cables {}",
        names.join(", ")
    );
    let mut out = Vec::new();
    for p in anchor_in_platform(&b, &rho, eps) {
        let h = p.norm();
        if h <= AT_ANCHOR_TOL * robot.size() {
            continue;
        }
        // G below A (delta > 0, along gravity) or above it; R takes the platform-frame direction
        // from A to G, -p / |p|, to the base-frame one, delta k / |delta|.
        for delta in [h, -h] {
            let down = k * delta.signum();
            let base = Pose {
                position: anchor + k * delta,
                orientation: rotation_between(&(-p / h), &down),
            };
            let (pose, arcs) = representative(robot, &base, &k, anchor, taut, tol.length);
            let report = check(robot, &pose, Some(taut), tol)?;
            if !report.equilibrium || !report.short.is_empty() {
                continue;
            }
            let family = Family {
                description: description.clone(),
                axis: Some(k),
                point: *anchor,
                feasible_arcs: arcs,
            };
            let residual = report.statics.relative_residual;
            let mut c = DgpSolution::new(taut, pose, report, residual, Some(family));
            // A point of a curve of solutions is not isolated: never certified.
            c.certified = Some(false);
            out.push(c);
        }
    }
    Ok(out)
}

/// The multipliers `lambda_i` that balance the weight `Q k` of a pendulum configuration, from
/// the platform-frame directions `b_i - p` and the platform-frame gravity (least squares; exact
/// for the configurations of [`anchor_in_platform`]). Used by the tests.
#[cfg(test)]
fn multipliers(b: &[Vector3<f64>], p: &Vector3<f64>, gravity_body: &Vector3<f64>) -> Vec<f64> {
    use nalgebra::{DMatrix, DVector};
    let a = DMatrix::from_fn(3, b.len(), |r, c| (b[c] - p)[r]);
    let rhs = DVector::from_column_slice(gravity_body.as_slice());
    let svd = a.svd(true, true);
    svd.solve(&rhs, 1e-14)
        .map(|x| x.iter().copied().collect())
        .unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn two_cables_hang_with_g_on_the_vertical_through_the_anchor() {
        let b = [Vector3::new(-0.4, 0.2, 0.1), Vector3::new(0.4, 0.25, 0.0)];
        let rho = [4.2, 4.4];
        let points = anchor_in_platform(&b, &rho, 1e-12);
        assert_eq!(points.len(), 2);
        for p in &points {
            for i in 0..2 {
                assert!(((p - b[i]).norm() - rho[i]).abs() < 1e-12);
            }
            // Coplanar with G, b_0 and b_1.
            assert!(p.dot(&b[0].cross(&b[1])).abs() < 1e-12);
            // Hanging below A: gravity in the platform frame is along -p / |p|, and the
            // multipliers of both cables balance it.
            let g = -p / p.norm();
            let lam = multipliers(&b, p, &g);
            let back: Vector3<f64> = (0..2).map(|i| (b[i] - p) * lam[i]).sum();
            assert!((back - g).norm() < 1e-12);
        }
    }

    #[test]
    fn three_cables_give_the_two_trilateration_points() {
        let b = [
            Vector3::new(-0.4, 0.2, 0.1),
            Vector3::new(0.4, 0.25, 0.0),
            Vector3::new(0.05, -0.4, 0.05),
        ];
        let p0 = Vector3::new(0.3, -0.2, 3.0);
        let rho: Vec<f64> = b.iter().map(|bi| (p0 - bi).norm()).collect();
        let points = anchor_in_platform(&b, &rho, 1e-12);
        assert_eq!(points.len(), 2);
        assert!(points.iter().any(|p| (p - p0).norm() < 1e-10));
    }

    #[test]
    fn collinear_attach_points_and_g_give_no_point() {
        let b = [Vector3::new(-0.5, 0.0, 0.0), Vector3::new(0.5, 0.0, 0.0)];
        assert!(anchor_in_platform(&b, &[2.0, 2.0], 1e-12).is_empty());
        // Lengths that cannot meet: no point either.
        let b = [Vector3::new(-0.5, 0.0, 0.3), Vector3::new(0.5, 0.0, 0.3)];
        assert!(anchor_in_platform(&b, &[0.1, 0.1], 1e-12).is_empty());
    }

    #[test]
    fn every_configuration_of_a_pulley_pair_is_a_family_about_the_anchor_vertical() {
        use crate::robot::Cable;
        let a = Vector3::new(0.0, 0.0, 5.0);
        let robot = Robot::new(
            "pulley",
            vec![
                Cable::new("1", a, Vector3::new(-0.4, 0.2, 0.1), Some(4.2)),
                Cable::new("2", a, Vector3::new(0.4, 0.25, 0.0), Some(4.4)),
                Cable::new(
                    "3",
                    Vector3::new(4.0, 3.0, 5.0),
                    Vector3::new(0.05, -0.4, 0.05),
                    Some(4.0),
                ),
            ],
            100.0,
            -Vector3::z(),
            Vector3::zeros(),
        )
        .unwrap();
        let found = pendulum_subset(&robot, &[0, 1], &a, &Tolerances::default()).unwrap();
        // Two positions of A in the platform frame, G below or above A.
        assert_eq!(found.len(), 4);
        let hanging = found.iter().filter(|c| c.report.pushing.is_empty()).count();
        assert_eq!(hanging, 2);
        for c in &found {
            let g = c.pose.position;
            assert!((g.x - a.x).abs() < 1e-9 && (g.y - a.y).abs() < 1e-9);
            assert!(c.report.equilibrium);
            let fam = c.family.as_ref().unwrap();
            assert!((fam.axis.unwrap() - robot.gravity()).norm() < 1e-15);
            // Every member of the family is an equilibrium with the same tensions.
            let turned = super::super::family::member(&c.pose, &robot.gravity(), &a, 0.7);
            let rep = check(&robot, &turned, Some(&[0, 1]), &Tolerances::default()).unwrap();
            assert!(rep.equilibrium);
            for i in 0..2 {
                assert!((rep.statics.tensions[i] - c.report.statics.tensions[i]).abs() < 1e-8);
            }
        }
    }
}
