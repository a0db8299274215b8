//! Continuous families of equilibria: a free rotation of the platform about a fixed line.
//!
//! Two designs give them. A single taut cable hangs vertically and lets the platform turn about
//! the vertical through its attach point; taut attach points all collinear with `G` (the paper's
//! Fig. 5) let it turn about that line. In both cases every member satisfies the equations of the
//! taut cables, and the slack cables decide which members are feasible: the **feasible arc** is
//! the set of angles at which no slack cable is stretched. A family is listed once, through a
//! representative member: the middle of its longest feasible arc, or, if no member is feasible, the
//! member that stretches the slack cables least.
//!
//! Feasible arcs are computed with the length tolerance, so a family whose members all stretch
//! a slack cable but one (where it touches the length of two slack cables stretched on opposite
//! sides, say) still shows an arc as wide as the tolerance allows. [`arc_core`] tells such a
//! *point arc* from a true one, and [`member_angle`] finds whether a configuration is a member
//! of a family, and at which angle.

use std::f64::consts::PI;

use nalgebra::{UnitQuaternion, Vector3};

use crate::pose::Pose;
use crate::robot::Robot;
use crate::statics::{configuration_points, same_configuration};

/// Angles sampled around a family to find its feasible arcs.
const SAMPLES: usize = 720;
/// Bisection steps refining each end of a feasible arc.
const BISECTIONS: usize = 40;

/// A one-parameter family of equilibria: the listed pose turned by an angle `phi` about `axis`
/// through `point`.
#[derive(Debug, Clone, PartialEq)]
pub struct Family {
    /// What is free, in words, e.g. "rotation about the vertical through cable 1".
    pub description: String,
    /// Unit direction of the rotation axis, base frame. `None` when the whole orientation is free
    /// (a platform whose taut cables all attach at `G`).
    pub axis: Option<Vector3<f64>>,
    /// A point of the axis, base frame.
    pub point: Vector3<f64>,
    /// Intervals `[lo, hi]` of `phi` (radians, relative to the listed pose, `-pi <= lo < hi <= pi`)
    /// on which no slack cable is stretched; `[[-pi, pi]]` when every member is feasible, empty
    /// when none is. Empty as well when `axis` is `None` (not computed).
    pub feasible_arcs: Vec<[f64; 2]>,
}

/// The member of the family through `base` at angle `phi`.
pub fn member(base: &Pose, axis: &Vector3<f64>, point: &Vector3<f64>, phi: f64) -> Pose {
    let q = UnitQuaternion::from_scaled_axis(axis * phi);
    Pose {
        position: point + q * (base.position - point),
        orientation: q * base.orientation,
    }
}

/// The angle `phi` (in `(-pi, pi]`) at which the member of the family through `base`, about
/// `axis` (unit) through `point`, is the configuration `pose`: the same `G` and attach points to
/// `eps` ([`configuration_points`]); `None` if no member is.
///
/// The angle is that of the relative rotation `R(pose) R(base)^T` about `axis`; the member at that
/// angle is then compared point by point, so a relative rotation about another axis is no
/// member, and a platform whose points all lie on the axis is a member at any angle.
///
/// ```
/// use cablestatics_core::dgp::family::{member, member_angle};
/// use cablestatics_core::{Cable, Pose, Robot};
/// use nalgebra::Vector3;
/// let c = |n: &str, a: [f64; 3], b: [f64; 3]|
///     Cable::new(n, Vector3::from(a), Vector3::from(b), None);
/// let robot = Robot::new("rod", vec![c("1", [0.0, 0.0, 0.0], [0.0, 0.0, 0.0]),
///                                    c("2", [3.0, 0.0, 0.0], [1.0, 0.0, 0.0])],
///                        1.0, Vector3::z(), Vector3::zeros()).unwrap();
/// let base = Pose::new(Vector3::new(0.0, 0.0, 1.0), [1.0, 0.0, 0.0, 0.0]).unwrap();
/// let (axis, point) = (Vector3::z(), Vector3::zeros());
/// let turned = member(&base, &axis, &point, 0.3);
/// let phi = member_angle(&robot, &base, &axis, &point, &turned, 1e-9).unwrap();
/// assert!((phi - 0.3).abs() < 1e-12);
/// // The same turn about another axis is not a member.
/// let tilted = member(&base, &Vector3::x(), &point, 0.3);
/// assert!(member_angle(&robot, &base, &axis, &point, &tilted, 1e-9).is_none());
/// ```
pub fn member_angle(
    robot: &Robot,
    base: &Pose,
    axis: &Vector3<f64>,
    point: &Vector3<f64>,
    pose: &Pose,
    eps: f64,
) -> Option<f64> {
    let rel = pose.orientation * base.orientation.inverse();
    let along = rel.imag().dot(axis);
    let phi = wrap_half_open(2.0 * along.atan2(rel.w));
    let m = member(base, axis, point, phi);
    same_configuration(
        &configuration_points(robot, &m),
        &configuration_points(robot, pose),
        eps,
    )
    .then_some(phi)
}

/// `phi` wrapped to `(-pi, pi]`.
fn wrap_half_open(phi: f64) -> f64 {
    let w = wrap(phi);
    if w <= -PI {
        PI
    } else {
        w
    }
}

/// The member of the feasible arc `[lo, hi]` (angles from `base`) that stretches the slack
/// cables (those not in `taut`) least, as `(phi, stretch)`: the largest relative stretch
/// `(|s_j| - rho_j) / rho_j` there, negative when every slack cable is shorter than its length.
///
/// An arc whose least stretch is not clearly negative (`stretch >= -tol`) is a **point arc**: no
/// member has every slack cable shorter than its length by more than `tol`, and the arc is as
/// wide as it is only because feasibility allows the length tolerance; its one feasible
/// configuration is the member at `phi`, with the cables of least stretch at their length.
/// `None` without cable lengths.
pub fn arc_core(
    robot: &Robot,
    base: &Pose,
    axis: &Vector3<f64>,
    point: &Vector3<f64>,
    taut: &[usize],
    arc: [f64; 2],
) -> Option<(f64, f64)> {
    let lengths = robot.lengths()?;
    let stretch = |phi: f64| slack_stretch(robot, &member(base, axis, point, phi), taut, &lengths);
    let [lo, hi] = arc;
    // A true arc has interior members well inside: a coarse scan finds one at once. The stretch
    // is the largest of smooth functions of the angle, so on a point arc (as narrow as the
    // tolerance) it is unimodal and the golden section finds its least value.
    let samples = 16;
    let scan = (0..=samples)
        .map(|k| lo + (hi - lo) * k as f64 / samples as f64)
        .map(|phi| (phi, stretch(phi)))
        .min_by(|a, b| a.1.total_cmp(&b.1))?;
    let phi = golden_min(&stretch, lo, hi);
    let refined = (phi, stretch(phi));
    Some(if refined.1 < scan.1 { refined } else { scan })
}

/// Largest relative stretch `(|s_j| - rho_j) / rho_j` of the cables not in `taut` at `pose`
/// (`-inf` when every cable is taut).
pub fn slack_stretch(robot: &Robot, pose: &Pose, taut: &[usize], lengths: &[f64]) -> f64 {
    let rot = pose.rotation_matrix();
    (0..robot.n_cables())
        .filter(|j| !taut.contains(j))
        .map(|j| {
            let d = (pose.position + rot * robot.attach_from_g(j) - robot.anchor(j)).norm();
            (d - lengths[j]) / lengths[j]
        })
        .fold(f64::NEG_INFINITY, f64::max)
}

/// The representative member of the family through `base` about `axis` (unit) through `point`,
/// and the feasible arcs relative to it. `length_tol` is the relative stretch a slack cable may
/// have (see [`crate::Tolerances::length`]).
pub fn representative(
    robot: &Robot,
    base: &Pose,
    axis: &Vector3<f64>,
    point: &Vector3<f64>,
    taut: &[usize],
    length_tol: f64,
) -> (Pose, Vec<[f64; 2]>) {
    match representative_angle(robot, base, axis, point, taut, length_tol) {
        Some((phi, arcs)) => (member(base, axis, point, phi), arcs),
        None => (*base, Vec::new()),
    }
}

/// The feasible arcs of the family through `base` about `axis` (unit) through `point`, as angles
/// from `base` itself (which is not moved), in `[-pi, pi]`, sorted; `[[-pi, pi]]` when every
/// member is feasible, empty when none is (or the robot has no lengths).
pub fn feasible_arcs(
    robot: &Robot,
    base: &Pose,
    axis: &Vector3<f64>,
    point: &Vector3<f64>,
    taut: &[usize],
    length_tol: f64,
) -> Vec<[f64; 2]> {
    match representative_angle(robot, base, axis, point, taut, length_tol) {
        Some((phi, arcs)) if arcs != [[-PI, PI]] => shifted(&arcs, phi),
        Some((_, arcs)) => arcs,
        None => Vec::new(),
    }
}

/// The arcs `[lo, hi]` (`lo <= hi`, lengths below a turn) moved by `by`, wrapped to `[-pi, pi]`
/// and split where one crosses `+-pi`, sorted.
pub(crate) fn shifted(arcs: &[[f64; 2]], by: f64) -> Vec<[f64; 2]> {
    let mut out: Vec<[f64; 2]> = Vec::new();
    for &[lo, hi] in arcs {
        let start = wrap(lo + by);
        let end = start + (hi - lo);
        if end > PI {
            out.push([start, PI]);
            out.push([-PI, end - 2.0 * PI]);
        } else {
            out.push([start, end]);
        }
    }
    out.sort_by(|a, b| a[0].total_cmp(&b[0]));
    out
}

/// The angle of the representative member from `base` and the feasible arcs relative to it;
/// `None` without cable lengths.
fn representative_angle(
    robot: &Robot,
    base: &Pose,
    axis: &Vector3<f64>,
    point: &Vector3<f64>,
    taut: &[usize],
    length_tol: f64,
) -> Option<(f64, Vec<[f64; 2]>)> {
    let lengths = robot.lengths()?;
    let stretch = |phi: f64| slack_stretch(robot, &member(base, axis, point, phi), taut, &lengths);
    let ok = |phi: f64| stretch(phi) <= length_tol;
    let h = 2.0 * PI / SAMPLES as f64;
    let angle = |k: usize| -PI + k as f64 * h;
    let flags: Vec<bool> = (0..SAMPLES).map(|k| ok(angle(k))).collect();
    if flags.iter().all(|&f| f) {
        return Some((0.0, vec![[-PI, PI]]));
    }
    if !flags.iter().any(|&f| f) {
        let best = (0..SAMPLES)
            .map(angle)
            .min_by(|a, b| stretch(*a).total_cmp(&stretch(*b)))
            .unwrap_or(0.0);
        let phi = golden_min(&stretch, best - h, best + h);
        // A feasible sliver narrower than the sampling can still be found by the refinement.
        let arcs = if ok(phi) {
            vec![[0.0, 0.0]]
        } else {
            Vec::new()
        };
        return Some((phi, arcs));
    }
    // Runs of feasible samples around the circle, as (first, count), starting after a gap.
    let start = (0..SAMPLES).find(|&k| !flags[k]).unwrap_or(0);
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for step in 1..=SAMPLES {
        let k = (start + step) % SAMPLES;
        if flags[k] {
            match runs.last_mut() {
                Some((first, count)) if (first.wrapping_add(*count)) % SAMPLES == k => *count += 1,
                _ => runs.push((k, 1)),
            }
        }
    }
    // Refine each end between its last feasible and first infeasible sample.
    let refine = |inside: f64, outside: f64| -> f64 {
        let (mut a, mut b) = (inside, outside);
        for _ in 0..BISECTIONS {
            let c = 0.5 * (a + b);
            if ok(c) {
                a = c;
            } else {
                b = c;
            }
        }
        a
    };
    let arcs_abs: Vec<[f64; 2]> = runs
        .iter()
        .map(|&(first, count)| {
            let lo = angle(first);
            let hi = lo + (count - 1) as f64 * h;
            [refine(lo, lo - h), refine(hi, hi + h)]
        })
        .collect();
    let longest = arcs_abs
        .iter()
        .max_by(|a, b| (a[1] - a[0]).total_cmp(&(b[1] - b[0])))
        .copied()
        .unwrap_or([0.0, 0.0]);
    let mid = 0.5 * (longest[0] + longest[1]);
    // Relative to the representative.
    Some((mid, shifted(&arcs_abs, -mid)))
}

/// `phi` wrapped to `[-pi, pi)`.
fn wrap(phi: f64) -> f64 {
    (phi + PI).rem_euclid(2.0 * PI) - PI
}

/// Golden-section search for a minimum of `f` on `[a, b]`.
pub(crate) fn golden_min(f: &dyn Fn(f64) -> f64, mut a: f64, mut b: f64) -> f64 {
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let mut c = b - g * (b - a);
    let mut d = a + g * (b - a);
    for _ in 0..60 {
        if f(c) < f(d) {
            b = d;
        } else {
            a = c;
        }
        c = b - g * (b - a);
        d = a + g * (b - a);
    }
    (a + b) / 2.0
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Cable;

    /// A rod hanging from cable 0 at its end; cable 1 is slack and limits the swing.
    fn pendulum(l1: f64) -> Robot {
        let c = Cable::at;
        Robot::new(
            "rod",
            vec![
                c([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 1.0),
                c([3.0, 0.0, 0.0], [1.0, 0.0, 0.0], l1),
            ],
            1.0,
            Vector3::z(),
            Vector3::zeros(),
        )
        .unwrap()
    }

    #[test]
    fn arcs_are_where_the_slack_cable_is_not_stretched() {
        // G hangs at (0, 0, 1) under anchor 0; B_1 = G + (cos phi, sin phi, 0) is at distance
        // sqrt((3 - cos)^2 + sin^2 + 1) = sqrt(11 - 6 cos phi) from anchor 1.
        let robot = pendulum(3.0);
        let base = Pose::new(Vector3::new(0.0, 0.0, 1.0), [1.0, 0.0, 0.0, 0.0]).unwrap();
        let (rep, arcs) =
            representative(&robot, &base, &Vector3::z(), &Vector3::zeros(), &[0], 1e-12);
        // Feasible where 11 - 6 cos phi <= 9: |phi| <= acos(1/3), centred on phi = 0.
        let half = (1.0f64 / 3.0).acos();
        assert_eq!(arcs.len(), 1, "{arcs:?}");
        assert!((arcs[0][0] + half).abs() < 1e-9 && (arcs[0][1] - half).abs() < 1e-9);
        assert!((rep.orientation.angle()).abs() < 1e-9);
        // Too short everywhere: no arc, the least stretched member (phi = 0) represents.
        let (rep, arcs) = representative(
            &pendulum(1.5),
            &base,
            &Vector3::z(),
            &Vector3::zeros(),
            &[0],
            1e-12,
        );
        assert!(arcs.is_empty());
        assert!(rep.orientation.angle() < 1e-6);
        // Long enough everywhere: the whole circle.
        let (_, arcs) = representative(
            &pendulum(5.0),
            &base,
            &Vector3::z(),
            &Vector3::zeros(),
            &[0],
            0.0,
        );
        assert_eq!(arcs, vec![[-PI, PI]]);
    }

    #[test]
    fn arc_crossing_the_half_turn_is_split_relative_to_the_representative() {
        // Anchor 1 on the other side: the feasible arc is centred on phi = pi.
        let c = Cable::at;
        let robot = Robot::new(
            "rod",
            vec![
                c([0.0, 0.0, 0.0], [0.0, 0.0, 0.0], 1.0),
                c([-3.0, 0.0, 0.0], [1.0, 0.0, 0.0], 3.0),
            ],
            1.0,
            Vector3::z(),
            Vector3::zeros(),
        )
        .unwrap();
        let base = Pose::new(Vector3::new(0.0, 0.0, 1.0), [1.0, 0.0, 0.0, 0.0]).unwrap();
        let (rep, arcs) =
            representative(&robot, &base, &Vector3::z(), &Vector3::zeros(), &[0], 1e-12);
        let half = (1.0f64 / 3.0).acos();
        assert_eq!(arcs.len(), 1, "{arcs:?}");
        assert!((arcs[0][0] + half).abs() < 1e-9 && (arcs[0][1] - half).abs() < 1e-9);
        assert!((rep.orientation.angle() - PI).abs() < 1e-9);
    }
}
