//! The equilibria of one taut subset `S`: by homotopy for `|S| >= 2`, analytically for one cable
//! and for cables that all attach at `G`.
//!
//! The subset's design decides the method ([`SubsetKind`]):
//!
//! - **generic**: the stored start solutions of the m-m system are tracked to the robot's scaled
//!   parameters; every real endpoint is polished on the full equations and kept if it is an
//!   equilibrium;
//! - **collinear** (the attach points of `S` and `G` on one line, not all at `G`): the platform is
//!   free to turn about that line, so the m-m system has curves of solutions and every path ends
//!   at a singular point of a curve, in general a complex member of a real family. Reality is
//!   decided on what the free rotation leaves unchanged: `G`, the direction `w = R u` of the line
//!   and the multipliers. A real family is listed once, through the representative member of
//!   [`super::family::representative`]. A collinear pair of cables is solved in closed form
//!   instead, by the 2-2 elimination of [`crate::twocable`], since tracking to curves of
//!   solutions can lose some of them;
//! - **point mass** (every attach point of `S` at `G`): the orientation does not enter the
//!   equations of `S`. With two cables `G` lies in the vertical plane of the anchors, on the circle
//!   where the two spheres meet; with three, where the three spheres meet. More than three cables
//!   at `G` over-determine `G`; such a pose also solves every 3-cable subset and is listed from
//!   those with all its cables taut (see the DGP's merging).

use std::time::Instant;

use nalgebra::{UnitQuaternion, Vector3, Vector4};

use super::family::{representative, slack_stretch, Family};
use super::start_system::{StartKind, StartSystem, SubsetStart};
use super::warm::WarmSubset;
use super::{DgpSolution, SubsetReport, ACCEPT_TOL, MERGE_TOL, POLISH_TOL, REAL_TOL};
use crate::homotopy::warm::WarmSet;

/// Reality tolerance of a singular endpoint (relative imaginary part), looser than
/// [`REAL_TOL`]: such an endpoint has about half the digits of a regular one.
const SINGULAR_REAL_TOL: f64 = 1e-4;
use crate::certify::certify;
use crate::check::check;
use crate::error::{model_err, Error};
use crate::homotopy::{PathCounts, PathStatus, TrackerOptions};
use crate::linalg::{CVector3, C64};
use crate::polish::polish;
use crate::pose::Pose;
use crate::robot::Robot;
use crate::run::RunContext;
use crate::start::stored_start;
use crate::statics::{configuration_points, same_configuration};
use crate::systems::mm::rotate_unnormalized;
use crate::systems::{solve_mm, Scaling};
use crate::tolerance::Tolerances;

/// Attach points closer than this times the robot's size to a line (or to `G`) are on it.
const COLLINEAR_TOL: f64 = 1e-9;
/// Reality of the invariants of a collinear endpoint (relative); the polish decides.
const LINE_REAL_TOL: f64 = 1e-5;

/// How the equilibria of a taut subset are found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SubsetKind {
    /// Isolated solutions: homotopy.
    Generic,
    /// The attach points and `G` on one line, of unit direction `axis` in the platform frame.
    Collinear {
        /// Direction of the line, platform frame.
        axis: Vector3<f64>,
    },
    /// Every attach point at `G`.
    PointMass,
    /// Every cable leaves from one anchor, at `anchor` (base frame): `G` hangs on the vertical
    /// through it ([`super::pendulum`]).
    Pendulum {
        /// The shared anchor.
        anchor: Vector3<f64>,
    },
}

/// The kind of the subset `taut` of `robot`.
pub fn subset_kind(robot: &Robot, taut: &[usize]) -> SubsetKind {
    let eps = COLLINEAR_TOL * robot.size();
    let b: Vec<Vector3<f64>> = taut.iter().map(|&i| robot.attach_from_g(i)).collect();
    let Some(far) = b
        .iter()
        .copied()
        .max_by(|p, q| p.norm().total_cmp(&q.norm()))
    else {
        return SubsetKind::PointMass;
    };
    if far.norm() <= eps {
        return SubsetKind::PointMass;
    }
    let axis = far.normalize();
    if b.iter().all(|p| p.cross(&axis).norm() <= eps) {
        return SubsetKind::Collinear { axis };
    }
    let anchor = robot.anchor(taut[0]);
    if taut.len() >= 2
        && taut
            .iter()
            .all(|&i| (robot.anchor(i) - anchor).norm() <= eps)
    {
        SubsetKind::Pendulum { anchor }
    } else {
        SubsetKind::Generic
    }
}

/// A new report for `taut` with `paths` paths and nothing counted yet.
pub(crate) fn empty_report(taut: &[usize], paths: usize) -> SubsetReport {
    SubsetReport {
        taut: taut.to_vec(),
        counts: PathCounts {
            paths,
            ..PathCounts::default()
        },
        real: 0,
        done: true,
        statuses: Vec::new(),
        analytic: 0,
        start: None,
        seconds: 0.0,
    }
}

/// How a subset is solved.
pub(crate) struct Method<'a> {
    /// The random complex quaternion chart of the homotopy.
    pub(crate) chart: Vector4<C64>,
    /// The subset is a collinear pair, to be solved in closed form.
    pub(crate) closed_form_pair: bool,
    /// The subset's start in the robot's own start system, and that system, if it has one.
    pub(crate) start: Option<(&'a SubsetStart, &'a StartSystem)>,
    /// The subset's complete solution set at nearby lengths, to start from first
    /// ([`super::warm`]); only with `start`, which stays the fallback.
    pub(crate) warm: Option<&'a WarmSubset>,
    /// Return the subset's complete solution set, if the paths end at one (with `start`).
    pub(crate) keep_warm: bool,
}

/// What a subset solve returns.
pub(crate) type SubsetOutcome = Result<(Vec<DgpSolution>, SubsetReport), Error>;

/// What a subset solve by [`homotopy_subset`] returns: also the complete solution set of its
/// paths, when asked for and they end at one.
pub(crate) type HomotopyOutcome =
    Result<(Vec<DgpSolution>, SubsetReport, Option<WarmSubset>), Error>;

/// Keep `cand` unless a configuration with the same `points` is already in `found` (then count
/// one more root for it).
fn keep(
    found: &mut Vec<(Vec<Vector3<f64>>, DgpSolution)>,
    points: Vec<Vector3<f64>>,
    cand: DgpSolution,
    eps: f64,
) {
    if let Some((_, c)) = found
        .iter_mut()
        .find(|(q, _)| same_configuration(q, &points, eps))
    {
        c.multiplicity += 1;
    } else {
        found.push((points, cand));
    }
}

/// The equilibria of the subset `taut` (2 to 6 cables) by homotopy on the complex chart `chart`,
/// counting each tracked path in `run` and starting no path once it is stopped (the report is
/// then not `done`). Subsets solved in closed form are always solved.
pub(crate) fn homotopy_subset(
    robot: &Robot,
    scaling: &Scaling,
    taut: &[usize],
    how: &Method<'_>,
    tol: &Tolerances,
    run: &RunContext,
) -> HomotopyOutcome {
    let chart = how.chart;
    let start = Instant::now();
    let m = taut.len();
    let kind = subset_kind(robot, taut);
    if kind == SubsetKind::PointMass {
        let mut out = point_mass_subset(robot, taut, tol)?;
        out.1.seconds = start.elapsed().as_secs_f64();
        return Ok((out.0, out.1, None));
    }
    if let SubsetKind::Pendulum { anchor } = kind {
        let found = super::pendulum::pendulum_subset(robot, taut, &anchor, tol)?;
        let mut report = empty_report(taut, 0);
        report.analytic = found.len();
        report.seconds = start.elapsed().as_secs_f64();
        return Ok((found, report, None));
    }
    if let SubsetKind::Collinear { axis } = kind {
        if how.closed_form_pair {
            if let Some(mut out) = collinear_pair(robot, taut, &axis, tol)? {
                out.1.seconds = start.elapsed().as_secs_f64();
                return Ok((out.0, out.1, None));
            }
        }
    }
    let generic;
    let (data, target, scaling, start_kind) = match how.start {
        Some((sub, system)) => {
            let lengths = robot
                .lengths()
                .ok_or_else(|| model_err("the robot has no cable lengths"))?;
            let target = sub.target(&lengths, system.length);
            (&sub.start, target, system.scaling(robot), StartKind::Robot)
        }
        None => {
            generic =
                stored_start(m).ok_or_else(|| model_err(format!("no start system for m = {m}")))?;
            let target = scaling.params(robot, taut, chart)?;
            (&generic, target, *scaling, StartKind::Generic)
        }
    };
    let scaling = &scaling;
    // The curves of solutions of a collinear subset (complex rotations about its line) reach
    // `e . e = 0`: there a pole is not infinity.
    let tracker = TrackerOptions {
        poles: !matches!(kind, SubsetKind::Collinear { .. }),
        ..TrackerOptions::default()
    };
    let robot_start = how.start.map(|(sub, _)| sub);
    let warm = match (how.warm, robot_start) {
        (Some(w), Some(_)) => w.set.track_to(&target, &tracker, run),
        _ => None,
    };
    let (results, finished, start_kind) = match warm {
        Some(results) => (results, true, StartKind::Warm),
        None => {
            let (r, f) = solve_mm(&data.params, &data.solutions, &target, &tracker, run);
            (r, f, start_kind)
        }
    };
    let complete = match robot_start {
        Some(sub) if how.keep_warm => WarmSet::of(&target, &results, sub.start.solutions.len())
            .map(|set| WarmSubset {
                taut: taut.to_vec(),
                set,
            }),
        _ => None,
    };
    let mut report = empty_report(taut, 0);
    report.counts = PathCounts::of(results.iter().map(|r| &r.status));
    report.start = Some(start_kind);
    report.done = finished;
    report.statuses = results.iter().map(|r| r.status).collect();
    let eps = MERGE_TOL * robot.size();
    let mut found: Vec<(Vec<Vector3<f64>>, DgpSolution)> = Vec::new();
    for r in &results {
        if !matches!(r.status, PathStatus::Success | PathStatus::Singular) {
            continue;
        }
        // A singular endpoint has about half the digits (a cluster of close roots, or a
        // multiple one): it is tested for reality more loosely, and the polish decides.
        let real_tol = if r.status == PathStatus::Singular {
            SINGULAR_REAL_TOL
        } else {
            REAL_TOL
        };
        let guess = match kind {
            SubsetKind::Collinear { axis } => {
                let pose = line_pose(scaling, &r.endpoint, &axis, LINE_REAL_TOL);
                if pose.is_none()
                    && r.status == PathStatus::Singular
                    && line_pose(scaling, &r.endpoint, &axis, SINGULAR_REAL_TOL).is_some()
                {
                    // Nearly real invariants, but not to the digits of a point on a curve of
                    // solutions: perhaps a real family (or, on a robot within rounding of a
                    // collinear one, real isolated equilibria) that the path did not reach.
                    report.counts.singular -= 1;
                    report.counts.failed += 1;
                }
                pose
            }
            _ => scaling.real_solution(&r.endpoint, real_tol).map(|(p, _)| p),
        };
        let Some(guess) = guess else {
            continue;
        };
        if r.status == PathStatus::Success || matches!(kind, SubsetKind::Collinear { .. }) {
            report.real += 1;
        }
        let p = polish(robot, &guess, taut, POLISH_TOL, 30);
        let polished = p.converged || p.residual <= ACCEPT_TOL;
        if !polished
            && r.status == PathStatus::Singular
            && !matches!(kind, SubsetKind::Collinear { .. })
        {
            // A nearly real singular endpoint that does not polish to an equilibrium may stand
            // for real equilibria that the tracker could not separate: the path is counted as
            // failed, so that the report says the subset may be incomplete.
            report.counts.singular -= 1;
            report.counts.failed += 1;
            continue;
        }
        if !polished {
            continue;
        }
        let cand = match kind {
            SubsetKind::Collinear { axis } => {
                let Some(c) = line_family(robot, &p.pose, taut, &axis, p.residual, tol)? else {
                    continue;
                };
                c
            }
            _ => {
                let rep = check(robot, &p.pose, Some(taut), tol)?;
                if !rep.equilibrium || !rep.short.is_empty() {
                    continue;
                }
                let mut c = DgpSolution::new(taut, p.pose, rep, p.residual, None);
                c.certified = Some(certify(robot, &c.pose, taut).certified);
                c
            }
        };
        let points = match kind {
            SubsetKind::Collinear { .. } => axis_points(robot, &cand.pose, taut),
            _ => configuration_points(robot, &cand.pose),
        };
        keep(&mut found, points, cand, eps);
    }
    report.seconds = start.elapsed().as_secs_f64();
    Ok((
        found.into_iter().map(|(_, c)| c).collect(),
        report,
        complete,
    ))
}

/// `G` and the attach points of `taut`: what a rotation about the line through them leaves fixed.
fn axis_points(robot: &Robot, pose: &Pose, taut: &[usize]) -> Vec<Vector3<f64>> {
    let all = configuration_points(robot, pose);
    std::iter::once(all[0])
        .chain(taut.iter().map(|&i| all[1 + i]))
        .collect()
}

/// The shortest rotation taking `from` to `to` (unit vectors); a half-turn about an axis
/// orthogonal to `from` when they are opposite.
pub(crate) fn rotation_between(from: &Vector3<f64>, to: &Vector3<f64>) -> UnitQuaternion<f64> {
    UnitQuaternion::rotation_between(from, to).unwrap_or_else(|| {
        let axis = from
            .cross(&Vector3::x())
            .try_normalize(1e-6)
            .unwrap_or_else(|| from.cross(&Vector3::y()).normalize());
        UnitQuaternion::from_scaled_axis(axis * std::f64::consts::PI)
    })
}

/// A real pose for an endpoint `z` of a collinear subset whose invariants (`G`, the line's
/// direction `w = R(e) u` and the multipliers) are real, with the platform turned by the shortest
/// rotation taking `u` to `w`.
fn line_pose(scaling: &Scaling, z: &[C64], axis: &Vector3<f64>, tol: f64) -> Option<Pose> {
    let e = Vector4::new(z[3], z[4], z[5], z[6]);
    let u = axis.map(|c| C64::new(c, 0.0));
    let ee = e.dot(&e);
    if ee.norm() == 0.0 {
        return None;
    }
    let w: CVector3 = rotate_unnormalized(&e, &u) / ee;
    let size = |v: &[C64]| v.iter().map(|c| c.norm()).fold(1.0, f64::max);
    let real = |v: &[C64]| v.iter().all(|c| c.im.abs() <= tol * size(v));
    let x = [z[0], z[1], z[2]];
    if !real(&x) || !real(&z[7..]) || !real(w.as_slice()) {
        return None;
    }
    let w = Vector3::new(w[0].re, w[1].re, w[2].re).try_normalize(1e-12)?;
    let position = Vector3::new(x[0].re, x[1].re, x[2].re) * scaling.length + scaling.center;
    Some(Pose {
        position,
        orientation: rotation_between(axis, &w),
    })
}

/// The family of the collinear subset `taut` through the polished `pose`: its representative,
/// checked; `None` if it is not an equilibrium.
fn line_family(
    robot: &Robot,
    pose: &Pose,
    taut: &[usize],
    axis_body: &Vector3<f64>,
    residual: f64,
    tol: &Tolerances,
) -> Result<Option<DgpSolution>, Error> {
    let axis = pose.orientation * axis_body;
    let names: Vec<String> = taut
        .iter()
        .map(|&i| format!("B{}", robot.cables()[i].name))
        .collect();
    let description = format!("rotation about the line {} through G", names.join(""));
    let (rep, arcs) = representative(robot, pose, &axis, &pose.position, taut, tol.length);
    let report = check(robot, &rep, Some(taut), tol)?;
    if !report.equilibrium || !report.short.is_empty() {
        return Ok(None);
    }
    let family = Family {
        description,
        axis: Some(axis),
        point: rep.position,
        feasible_arcs: arcs,
    };
    let mut c = DgpSolution::new(taut, rep, report, residual, Some(family));
    // A point of a curve of solutions is not isolated: never certified.
    c.certified = Some(false);
    Ok(Some(c))
}

/// The families of a collinear pair of taut cables `taut`, from the closed form of the 2-2 robot
/// ([`crate::twocable`]) on the robot of those two cables: with `G` on the line `B_i B_j`, the
/// configuration does not depend on the rotation about it, and the closed form gives every
/// configuration where both cables are taut. `None` when the closed form does not apply: the
/// pair breaks the paper's assumption A (`|B_i B_j|` not shorter than the horizontal distance
/// between the anchors, e.g. both anchors on one vertical); the homotopy then decides, and its
/// paths end on the curves of solutions (singular or failed, and reported as such).
fn collinear_pair(
    robot: &Robot,
    taut: &[usize],
    axis: &Vector3<f64>,
    tol: &Tolerances,
) -> Result<Option<(Vec<DgpSolution>, SubsetReport)>, Error> {
    let cables = taut.iter().map(|&i| robot.cables()[i].clone()).collect();
    let pair = Robot::new(
        robot.name(),
        cables,
        robot.weight(),
        robot.gravity(),
        robot.center_of_mass(),
    )?;
    // The seed only moves the origin of the eliminant's angle; any fixed value does.
    let Ok((solutions, _)) = crate::twocable::solve(&pair, 0x2C0_11AE) else {
        return Ok(None);
    };
    let mut report = empty_report(taut, 0);
    let eps = MERGE_TOL * robot.size();
    let mut found: Vec<(Vec<Vector3<f64>>, DgpSolution)> = Vec::new();
    for sol in solutions.iter().filter(|s| s.taut.len() == 2) {
        report.analytic += 1;
        let Some(cand) = line_family(robot, &sol.pose, taut, axis, sol.residual, tol)? else {
            continue;
        };
        let points = axis_points(robot, &cand.pose, taut);
        keep(&mut found, points, cand, eps);
    }
    Ok(Some((found.into_iter().map(|(_, c)| c).collect(), report)))
}

/// The configurations with the single taut cable `i`: the cable hangs vertically,
/// `B_i = A_i + rho_i k` (`k` the direction of gravity; `B_i = A_i - rho_i k` would push), and
/// `G = B_i - r_i` with `r_i = +-|b_i| k`, each a family of rotations about the vertical through
/// `B_i` (one configuration when `b_i = 0`).
pub(crate) fn single_cable(
    robot: &Robot,
    i: usize,
    tol: &Tolerances,
) -> Result<Vec<DgpSolution>, Error> {
    let k = robot.gravity();
    let rho = robot
        .length(i)
        .ok_or_else(|| model_err("the robot has no cable lengths"))?;
    let bi = robot.anchor(i) + rho * k;
    let b = robot.attach_from_g(i);
    let norm_b = b.norm();
    let point_attach = norm_b <= COLLINEAR_TOL * robot.size();
    let signs: &[f64] = if point_attach { &[1.0] } else { &[1.0, -1.0] };
    let description = format!(
        "rotation about the vertical through cable {}",
        robot.cables()[i].name
    );
    let mut out = Vec::new();
    for &sign in signs {
        let r = sign * norm_b * k;
        let base = Pose {
            position: bi - r,
            orientation: if point_attach {
                UnitQuaternion::identity()
            } else {
                rotation_between(&b.normalize(), &k.scale(sign))
            },
        };
        let (pose, family) = if robot.is_point_mass() {
            (base, None)
        } else {
            let (rep, arcs) = representative(robot, &base, &k, &bi, &[i], tol.length);
            let fam = Family {
                description: description.clone(),
                axis: Some(k),
                point: bi,
                feasible_arcs: arcs,
            };
            (rep, Some(fam))
        };
        let rep = check(robot, &pose, Some(&[i]), tol)?;
        if !rep.equilibrium {
            continue;
        }
        let residual = rep.statics.relative_residual;
        out.push(DgpSolution::new(&[i], pose, rep, residual, family));
    }
    Ok(out)
}

/// The positions of `G` with the cables `taut` (2 or 3, all attached at `G`) at their lengths and
/// in equilibrium; an empty list for more cables (see the module documentation).
fn point_mass_positions(robot: &Robot, taut: &[usize]) -> Vec<Vector3<f64>> {
    let a: Vec<Vector3<f64>> = taut.iter().map(|&i| robot.anchor(i)).collect();
    let rho: Vec<f64> = taut
        .iter()
        .map(|&i| robot.length(i).unwrap_or(0.0))
        .collect();
    let k = robot.gravity();
    match taut.len() {
        2 => {
            // In the vertical plane of the anchors: coordinates along the horizontal direction
            // `h` from A_0 to A_1 and along gravity.
            let d = a[1] - a[0];
            let dh = d - k * k.dot(&d);
            let Some(h) = dh.try_normalize(COLLINEAR_TOL) else {
                return Vec::new();
            };
            let (p1, q1) = (d.dot(&h), d.dot(&k));
            circle_intersections(p1, q1, rho[0], rho[1])
                .into_iter()
                .map(|(p, q)| a[0] + h * p + k * q)
                .collect()
        }
        3 => sphere_intersections(&a, &rho),
        _ => Vec::new(),
    }
}

/// Points `(p, q)` at distance `r0` from the origin and `r1` from `(p1, q1)`.
fn circle_intersections(p1: f64, q1: f64, r0: f64, r1: f64) -> Vec<(f64, f64)> {
    let d2 = p1 * p1 + q1 * q1;
    let d = d2.sqrt();
    if d == 0.0 {
        return Vec::new();
    }
    let along = (d2 + r0 * r0 - r1 * r1) / (2.0 * d);
    let h2 = r0 * r0 - along * along;
    if h2 < 0.0 {
        return Vec::new();
    }
    let (ux, uy) = (p1 / d, q1 / d);
    let h = h2.sqrt();
    let mut out = vec![(along * ux - h * uy, along * uy + h * ux)];
    if h > 0.0 {
        out.push((along * ux + h * uy, along * uy - h * ux));
    }
    out
}

/// Points at distances `rho` from the three points `a` (trilateration).
pub(crate) fn sphere_intersections(a: &[Vector3<f64>], rho: &[f64]) -> Vec<Vector3<f64>> {
    let ex = a[1] - a[0];
    let d = ex.norm();
    let Some(ex) = ex.try_normalize(0.0) else {
        return Vec::new();
    };
    let t = a[2] - a[0];
    let i = ex.dot(&t);
    let Some(ey) = (t - ex * i).try_normalize(COLLINEAR_TOL * d) else {
        return Vec::new();
    };
    let ez = ex.cross(&ey);
    let j = ey.dot(&t);
    let x = (rho[0].powi(2) - rho[1].powi(2) + d * d) / (2.0 * d);
    let y = (rho[0].powi(2) - rho[2].powi(2) + i * i + j * j - 2.0 * i * x) / (2.0 * j);
    let z2 = rho[0].powi(2) - x * x - y * y;
    if z2 < 0.0 {
        return Vec::new();
    }
    let z = z2.sqrt();
    let base = a[0] + ex * x + ey * y;
    if z == 0.0 {
        vec![base]
    } else {
        vec![base + ez * z, base - ez * z]
    }
}

/// The equilibria of a subset whose cables all attach at `G`.
fn point_mass_subset(robot: &Robot, taut: &[usize], tol: &Tolerances) -> SubsetOutcome {
    let mut report = empty_report(taut, 0);
    let mut out = Vec::new();
    for g in point_mass_positions(robot, taut) {
        report.analytic += 1;
        let base = Pose {
            position: g,
            orientation: UnitQuaternion::identity(),
        };
        let (pose, family) = if robot.is_point_mass() {
            (base, None)
        } else {
            (
                free_orientation(robot, &base, taut),
                Some(Family {
                    description: "free orientation about G (every taut cable attached at G)"
                        .to_string(),
                    axis: None,
                    point: g,
                    feasible_arcs: Vec::new(),
                }),
            )
        };
        let rep = check(robot, &pose, Some(taut), tol)?;
        if !rep.equilibrium || !rep.short.is_empty() {
            continue;
        }
        let residual = rep.statics.relative_residual;
        out.push(DgpSolution::new(taut, pose, rep, residual, family));
    }
    Ok((out, report))
}

/// The orientation, among a fixed set of sampled ones, that stretches the slack cables least,
/// for a platform whose taut cables all attach at `G`.
fn free_orientation(robot: &Robot, base: &Pose, taut: &[usize]) -> Pose {
    let Some(lengths) = robot.lengths() else {
        return *base;
    };
    // Rotations about the three axes on a grid of 24 angles each (deterministic).
    let h = std::f64::consts::TAU / 24.0;
    let mut best = (*base, f64::INFINITY);
    for a in 0..24 {
        for b in 0..12 {
            for c in 0..24 {
                let q = UnitQuaternion::from_euler_angles(a as f64 * h, b as f64 * h, c as f64 * h);
                let pose = Pose {
                    position: base.position,
                    orientation: q,
                };
                let s = slack_stretch(robot, &pose, taut, &lengths);
                if s < best.1 {
                    best = (pose, s);
                }
            }
        }
    }
    best.0
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn circles_and_spheres_meet_where_expected() {
        let pts = circle_intersections(2.0, 0.0, 2f64.sqrt(), 2f64.sqrt());
        assert_eq!(pts.len(), 2);
        for (p, q) in pts {
            assert!((p - 1.0).abs() < 1e-12 && (q.abs() - 1.0).abs() < 1e-12);
        }
        assert!(circle_intersections(10.0, 0.0, 1.0, 1.0).is_empty());
        let a = [Vector3::zeros(), Vector3::x() * 2.0, Vector3::y() * 2.0];
        let x = Vector3::new(1.0, 1.0, 3.0);
        let rho: Vec<f64> = a.iter().map(|p| (x - p).norm()).collect();
        let pts = sphere_intersections(&a, &rho);
        assert_eq!(pts.len(), 2);
        assert!(pts.iter().any(|p| (p - x).norm() < 1e-12));
        assert!(pts
            .iter()
            .any(|p| (p - Vector3::new(1.0, 1.0, -3.0)).norm() < 1e-12));
    }
}
