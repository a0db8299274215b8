//! Everything about one pose: statics, both stability classes, feasibility, and the matrices of
//! the paper's test. This is what `cablestatics check` prints.
//!
//! Two rules decide which cables constrain the stability test and with which tensions:
//!
//! - **a taut cable with no tension adds no constraint.** A cable at its length (any cable of a
//!   robot without lengths) whose tension is within `Tolerances::tension * Q` of zero
//!   ([`CheckReport::unloaded`]) is listed taut, with
//!   that tension, and left out of the constraints of the reduced Hessian. It adds no stiffness
//!   (its term of eq. 18 vanishes), and it only forbids the motions that would stretch it: a
//!   closed half-space of the motions the other cables allow. A quadratic form positive on a
//!   closed half-space is positive on the whole space (`v` and `-v` give the same value), so the
//!   cable cannot make the test pass; the class is that of the test without it. (With two such
//!   cables or more the allowed motions form a cone, and the test without them is sufficient,
//!   not necessary, for stability.) The solution of a taut set `S` whose cable `j` carries no
//!   tension is thereby classed as the solution of `S` minus `j` with `j` at its length;
//! - **a statically indeterminate taut set is tested over its tension distributions.** When the
//!   taut cables' wrenches are dependent the tensions are not unique: the report carries the
//!   polytope of admissible distributions ([`crate::distribution::tension_range`]), lists the mean
//!   of its vertices as the tensions, takes as constraints the cables loaded in some
//!   distribution, and calls the pose stable when the reduced Hessian is positive definite at
//!   some vertex or at the listed distribution.
//!
//! [`check_with_multipliers`] tests given multipliers with every taut cable as a constraint.

use nalgebra::{DMatrix, Matrix6, Vector3};

use crate::distribution::{tension_range, StableDistributions, TensionRange};
use crate::error::{model_err, pose_err, Error, PoseError};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::stability::{to_dmatrix, Definiteness, StabilityClass};
use crate::statics::{Statics, Workspace};
use crate::tolerance::Tolerances;

/// The full report of [`check`].
#[derive(Debug, Clone, PartialEq)]
pub struct CheckReport {
    /// The pose (quaternion normalised).
    pub pose: Pose,
    /// `|B_i - A_i|` for every cable.
    pub distances: Vec<f64>,
    /// Tensions, residuals and rank. For a statically indeterminate taut set with an admissible
    /// distribution, the tensions are the listed one: the mean of the vertices of
    /// [`CheckReport::tension_range`].
    pub statics: Statics,
    /// Equilibrium within `Tolerances::residual`.
    pub equilibrium: bool,
    /// Spatial class and eigenvalues of `H_r` (eq. 20).
    pub spatial: Definiteness,
    /// Planar class (eqs. 30-32) when the configuration lies in one vertical plane.
    pub planar: Option<Definiteness>,
    /// Horizontal normal of that vertical plane.
    pub plane_normal: Option<Vector3<f64>>,
    /// Slack cables whose distance exceeds their length, and taut cables longer than their length.
    pub stretched: Vec<usize>,
    /// Taut cables whose distance is shorter than their length (they cannot be taut there).
    pub short: Vec<usize>,
    /// Taut cables with a tension below `-Tolerances::tension * Q`.
    pub pushing: Vec<usize>,
    /// No cable pushes, no cable is stretched or too short.
    pub feasible: bool,
    /// Equilibrium, feasible, and `H_r` positive definite (or rigid); for a statically
    /// indeterminate taut set, positive definite at some admissible distribution
    /// ([`TensionRange::stable`] is not `None`).
    pub stable: bool,
    /// Taut cables at their length with no tension (within `Tolerances::tension * Q`; for a
    /// statically indeterminate taut set, in every admissible distribution), ascending: they are
    /// not constraints of the stability test (see the module documentation).
    pub unloaded: Vec<usize>,
    /// The admissible tension distributions, when the taut cables' wrenches are dependent and
    /// some distribution has every tension nonnegative; `None` otherwise.
    pub tension_range: Option<TensionRange>,
    /// Pseudo-Hessian of eq. 18, in the paper's twist coordinates `(dx, dTheta)`.
    pub hessian: Matrix6<f64>,
    /// Constraint pseudo-Jacobian of eq. 19, one row per constraint of the stability test: the
    /// taut cables not in [`CheckReport::unloaded`], in order.
    pub jacobian: DMatrix<f64>,
    /// Basis `N` of `null(J)` used for `H_r` (6 x k).
    pub null_space: DMatrix<f64>,
    /// `H_r = N^T H N` (k x k).
    pub reduced_hessian: DMatrix<f64>,
    /// The length scale `L` of the scaling (see [`crate::stability`]).
    pub length_scale: f64,
}

/// Cables whose distance equals their length within `tol` (relative).
pub fn taut_from_lengths(robot: &Robot, distances: &[f64], tol: f64) -> Option<Vec<usize>> {
    let lengths = robot.lengths()?;
    Some(
        (0..robot.n_cables())
            .filter(|&i| (distances[i] - lengths[i]).abs() <= tol * lengths[i])
            .collect(),
    )
}

/// Validate a taut set: indices in range, no repeats; returns it sorted.
pub fn validate_taut(robot: &Robot, taut: &[usize]) -> Result<Vec<usize>, PoseError> {
    let n = robot.n_cables();
    let mut t = taut.to_vec();
    t.sort_unstable();
    for w in t.windows(2) {
        if w[0] == w[1] {
            return Err(pose_err(format!("taut: cable index {} given twice", w[0])));
        }
    }
    if let Some(&bad) = t.iter().find(|&&i| i >= n) {
        return Err(pose_err(format!(
            "taut: cable index {bad} out of range (the robot has {n} cables)"
        )));
    }
    Ok(t)
}

/// Statics and stability of `robot` at `pose`.
///
/// `taut = None` takes as taut every cable whose distance equals its length within
/// `tol.length`; that needs cable lengths ([`Error::Model`] otherwise). A taut set with a
/// repeated or out-of-range index is an [`Error::Pose`].
///
/// ```
/// use cablestatics_core::{check, Cable, Pose, Robot, Tolerances};
/// use nalgebra::Vector3;
/// // Table III of the paper, row 1.
/// let c = |a: [f64; 3], b: [f64; 3], l: f64, n: &str|
///     Cable::new(n, Vector3::from(a), Vector3::from(b), Some(l));
/// let robot = Robot::new("t3", vec![
///     c([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 7.5, "1"),
///     c([10.0, 0.0, 0.0], [0.0, 1.0, 0.0], 10.0, "2"),
///     c([0.0, 12.0, 0.0], [0.0, 0.0, 1.0], 9.5, "3"),
/// ], 10.0, Vector3::z(), Vector3::zeros()).unwrap();
/// let pose = Pose::new(Vector3::new(2.931333, 4.076890, 6.045191),
///                      [1.0, -3.355398, 0.542536, 1.711023]).unwrap();
/// let rep = check(&robot, &pose, None, &Tolerances::default()).unwrap();
/// assert_eq!(rep.statics.taut, vec![0, 1, 2]);
/// assert!((rep.statics.tensions[0] - 5.26).abs() < 0.01);
/// assert_eq!(rep.spatial.class.symbol(), ">");
/// assert!(rep.stable);
/// ```
pub fn check(
    robot: &Robot,
    pose: &Pose,
    taut: Option<&[usize]>,
    tol: &Tolerances,
) -> Result<CheckReport, Error> {
    check_inner(robot, pose, taut, Multipliers::Physical, tol)
}

/// [`check`] as a tracked branch needs it: the least-squares tensions, and every cable of
/// `taut` a constraint of the stability test whatever its tension. Along a branch with a fixed
/// taut set, the class where a cable has just joined it (at zero tension) is then the limit of
/// the class along the branch, not the class without that cable.
pub(crate) fn check_on_branch(
    robot: &Robot,
    pose: &Pose,
    taut: &[usize],
    tol: &Tolerances,
) -> Result<CheckReport, Error> {
    check_inner(robot, pose, Some(taut), Multipliers::Branch, tol)
}

/// [`check`] with the multipliers `lambda_i = tau_i / |s_i|` of the taut cables given (in the
/// order of the sorted `taut`) instead of the least-squares ones, and every taut cable a
/// constraint of the stability test: to test one distribution of a statically indeterminate
/// pose (see [`crate::distribution::tension_range`], which tests every vertex).
///
/// # Errors
/// As [`check`]; also [`Error::Pose`] if `lambda` and `taut` differ in length.
pub fn check_with_multipliers(
    robot: &Robot,
    pose: &Pose,
    taut: &[usize],
    lambda: &[f64],
    tol: &Tolerances,
) -> Result<CheckReport, Error> {
    if lambda.len() != taut.len() {
        return Err(pose_err(format!(
            "{} multipliers for {} taut cables",
            lambda.len(),
            taut.len()
        ))
        .into());
    }
    check_inner(robot, pose, Some(taut), Multipliers::Given(lambda), tol)
}

/// Which multipliers [`check_inner`] tests, and with which constraints.
#[derive(Debug, Clone, Copy)]
enum Multipliers<'a> {
    /// The physical rules of the module documentation.
    Physical,
    /// The least-squares multipliers, every taut cable a constraint.
    Branch,
    /// These multipliers, every taut cable a constraint.
    Given(&'a [f64]),
}

fn check_inner(
    robot: &Robot,
    pose: &Pose,
    taut: Option<&[usize]>,
    multipliers: Multipliers,
    tol: &Tolerances,
) -> Result<CheckReport, Error> {
    let mut ws = Workspace::new();
    ws.set_pose(robot, pose);
    let distances: Vec<f64> = ws.cables().iter().map(|c| c.distance).collect();
    let taut = match taut {
        Some(t) => validate_taut(robot, t)?,
        None => taut_from_lengths(robot, &distances, tol.length).ok_or_else(|| {
            model_err("the robot has no cable lengths: give the taut cables or the lengths")
        })?,
    };
    ws.solve_tensions(robot, &taut);
    let q = robot.weight();
    let mut range = None;
    match multipliers {
        Multipliers::Given(lambda) => ws.set_multipliers(robot, lambda),
        Multipliers::Physical if ws.qr.rank() < taut.len() => {
            range = tension_range(robot, pose, &taut, tol);
            if let Some(r) = &range {
                ws.set_multipliers(robot, &r.mean_lambda);
            }
        }
        _ => {}
    }
    let statics = ws.statics(robot);
    let equilibrium = statics.relative_residual <= tol.residual;
    let lengths = robot.lengths();
    let at_length = |i: usize| match &lengths {
        Some(l) => (distances[i] - l[i]).abs() <= tol.length * l[i],
        None => true,
    };
    let constraints: Vec<usize> = match (multipliers, &range) {
        (Multipliers::Physical, Some(r)) => r.loaded.clone(),
        // A cable declared taut away from its length (a hypothesis the caller tests) stays a
        // constraint, whatever its tension.
        (Multipliers::Physical, None) if statics.rank == taut.len() => taut
            .iter()
            .copied()
            .filter(|&i| statics.tensions[i].abs() > tol.tension * q || !at_length(i))
            .collect(),
        _ => taut.clone(),
    };
    let unloaded: Vec<usize> = taut
        .iter()
        .copied()
        .filter(|i| !constraints.contains(i))
        .collect();
    if !unloaded.is_empty() {
        let kept: Vec<f64> = taut
            .iter()
            .zip(&statics.lambda)
            .filter(|(i, _)| constraints.contains(i))
            .map(|(_, &v)| v)
            .collect();
        ws.solve_tensions(robot, &constraints);
        ws.set_multipliers(robot, &kept);
    }
    let spatial = ws.spatial_definiteness(tol.eigenvalue);
    let plane = ws.vertical_plane(robot, tol.planar);
    let planar = plane.map(|p| ws.planar_definiteness(p, tol.eigenvalue));

    let pushing: Vec<usize> = taut
        .iter()
        .copied()
        .filter(|&i| statics.tensions[i] < -tol.tension * q)
        .collect();
    let (mut stretched, mut short) = (Vec::new(), Vec::new());
    if let Some(lengths) = robot.lengths() {
        for i in 0..robot.n_cables() {
            if distances[i] > lengths[i] * (1.0 + tol.length) {
                stretched.push(i);
            } else if taut.contains(&i) && distances[i] < lengths[i] * (1.0 - tol.length) {
                short.push(i);
            }
        }
    }
    let feasible = pushing.is_empty() && stretched.is_empty() && short.is_empty();
    let proved = match &range {
        Some(r) => r.stable != StableDistributions::None,
        None => spatial.class.is_stable(),
    };
    let stable = equilibrium && feasible && proved;

    // Matrices in the paper's coordinates: undo the scaling S = diag(I, I / L).
    let l = ws.length_scale;
    let f = |i: usize| if i < 3 { 1.0 } else { l };
    let hs = ws.scaled_hessian();
    let hessian = Matrix6::from_fn(|i, j| hs[i][j] * f(i) * f(j));
    let jacobian = DMatrix::from_fn(constraints.len(), 6, |k, j| {
        let c = &ws.cables()[constraints[k]];
        if j < 3 {
            c.s[j]
        } else {
            c.r.cross(&c.s)[j - 3]
        }
    });
    let (hr, k) = ws.reduced_hessian(&hs);
    let (basis, _) = ws.null_basis();
    let null_space = DMatrix::from_fn(6, k, |i, j| basis[j][i] / f(i));
    Ok(CheckReport {
        pose: *pose,
        distances,
        statics,
        equilibrium,
        spatial,
        planar,
        plane_normal: plane.map(|p| p.1),
        stretched,
        short,
        pushing,
        feasible,
        stable,
        unloaded,
        tension_range: range,
        hessian,
        jacobian,
        null_space,
        reduced_hessian: to_dmatrix(&hr, k, k),
        length_scale: l,
    })
}

impl CheckReport {
    /// The spatial class.
    pub fn class(&self) -> StabilityClass {
        self.spatial.class
    }
}
