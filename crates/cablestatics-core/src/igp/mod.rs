//! The inverse geometrico-static problem (IGP) of 3, 4 and 5 taut cables: the position of `G`
//! assigned (and, for 4 and 5 cables, `m - 3` linear conditions on the quaternion), find every
//! orientation, the cable lengths that put the platform there and the tensions.
//!
//! - [`system`]: the polynomial system in `(e, lambda)` ([`system::IgpParams`]);
//! - [`crate::start`]: its stored start systems, computed by monodromy;
//! - [`pencil`]: for 5 cables, the independent univariate determinant method;
//! - [`solve`]: the parameter homotopy from the stored start solutions to the robot's
//!   parameters, then, at each real solution, the direct problem's check (statics, stability
//!   class, feasibility) and Krawczyk certification on the direct system with the computed
//!   lengths.
//!
//! The generic numbers of complex solutions are 24, 16 and 6 for `m = 3, 4, 5`
//! ([`crate::start::igp_generic_count`]).

pub mod pencil;
pub mod system;

use std::time::Instant;

use nalgebra::{Vector3, Vector4};
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha20Rng;

use crate::certify::certify;
use crate::check::{check, validate_taut, CheckReport};
use crate::dgp::subset::{subset_kind, SubsetKind};
use crate::error::{method_err, pose_err, Error};
use crate::homotopy::monodromy::complex_normal;
use crate::homotopy::warm::WarmSet;
use crate::homotopy::{solve_from_start, Retries};
use crate::homotopy::{PathCounts, PathStatus, TrackerOptions};
use crate::linalg::{CVector3, C64};
use crate::pose::{check_position, Pose};
use crate::robot::Robot;
use crate::run::RunContext;
use crate::start::stored_igp_start;
use crate::systems::Scaling;
use crate::tolerance::Tolerances;
use system::{real_point, real_quaternion, IgpParams, MAX_IGP_TAUT, MIN_IGP_TAUT};

/// Imaginary parts up to this (relative) make an endpoint real.
const REAL_TOL: f64 = 1e-7;
/// Two real solutions whose quaternions differ by less than this are one (counted twice).
const SAME_TOL: f64 = 1e-7;
/// Reality of the orientation of a singular endpoint (relative).
const SINGULAR_REAL_TOL: f64 = 1e-5;
/// A singular endpoint within this of a listed solution's quaternion is that solution.
const SINGULAR_SAME_TOL: f64 = 1e-4;

/// A linear condition on the quaternion: `e[numerator] / e[denominator] = ratio`, that is
/// `e[numerator] - ratio * e[denominator] = 0`. The linear form also admits the orientations with
/// `e[numerator] = e[denominator] = 0` (half-turns about axes orthogonal to both components,
/// when one of them is `e0`), which the ratio does not describe; they are solutions too.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Condition {
    /// Index (0..4) of the component in the numerator (`w, x, y, z` = `e0..e3`).
    pub numerator: usize,
    /// Index (0..4) of the component in the denominator.
    pub denominator: usize,
    /// The assigned ratio.
    pub ratio: f64,
}

impl Condition {
    /// `e[numerator] / e[denominator] = ratio`; errors if an index is out of range, the two are
    /// equal or the ratio is not finite.
    pub fn new(numerator: usize, denominator: usize, ratio: f64) -> Result<Condition, Error> {
        if numerator > 3 || denominator > 3 {
            return Err(pose_err("a quaternion condition names components e0..e3 only").into());
        }
        if numerator == denominator {
            return Err(pose_err(format!(
                "the condition e{numerator}/e{denominator} compares a component with itself"
            ))
            .into());
        }
        if !ratio.is_finite() {
            return Err(pose_err(format!(
                "the ratio of e{numerator}/e{denominator} must be finite, got {ratio}"
            ))
            .into());
        }
        Ok(Condition {
            numerator,
            denominator,
            ratio,
        })
    }

    /// The linear form `f` with `f . e = 0`, scaled to unit length.
    pub fn form(&self) -> [f64; 4] {
        let mut f = [0.0; 4];
        f[self.numerator] = 1.0;
        f[self.denominator] = -self.ratio;
        let n = (1.0 + self.ratio * self.ratio).sqrt();
        f.map(|v| v / n)
    }

    /// Whether the unit quaternion `q` satisfies the condition to `tol`.
    pub fn holds(&self, q: &[f64; 4], tol: f64) -> bool {
        let f = self.form();
        (0..4).map(|k| f[k] * q[k]).sum::<f64>().abs() <= tol
    }
}

/// Options of [`solve`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct IgpOptions {
    /// Seed of the random complex quaternion chart.
    pub seed: u64,
    /// Tolerances of the check at each solution.
    pub tolerances: Tolerances,
    /// The complete solution set of a solve with the same taut set and conditions at a nearby
    /// position ([`IgpOutcome::warm`]): tracked from there first, from the stored start
    /// solutions where its checks fail ([`crate::homotopy::warm`]).
    pub warm: Option<WarmSet<IgpParams>>,
    /// Return this solve's complete solution set in [`IgpOutcome::warm`], if its paths end at
    /// one.
    pub keep_warm: bool,
}

/// One real solution of the inverse problem.
#[derive(Debug, Clone, PartialEq)]
pub struct IgpSolution {
    /// The pose (position as assigned).
    pub pose: Pose,
    /// The taut cables (sorted).
    pub taut: Vec<usize>,
    /// Cable lengths for every cable of the robot: `rho_i = |B_i - A_i|` for the taut ones;
    /// for the others the distance too (the shortest length that leaves them slack).
    pub lengths: Vec<f64>,
    /// The check of the pose on the robot with those lengths: tensions, stability class and
    /// eigenvalues of the reduced Hessian, feasibility.
    pub report: CheckReport,
    /// Krawczyk certificate on the direct system with the computed lengths.
    pub certified: bool,
    /// Number of path endpoints at this solution (2 or more: a multiple root).
    pub multiplicity: usize,
    /// Largest residual of the inverse-problem equations at the solution (scaled units).
    pub residual: f64,
}

/// What a solve did: every path has a status and is counted once.
#[derive(Debug, Clone, PartialEq)]
pub struct IgpReport {
    /// The taut cables.
    pub taut: Vec<usize>,
    /// How the paths ended, from their statuses (`paths`: the generic number of solutions;
    /// `success`: the nonsingular solutions).
    pub counts: PathCounts,
    /// Of the nonsingular solutions, the real ones.
    pub real: usize,
    /// Whether the paths started from a warm set ([`IgpOptions::warm`]) rather than the
    /// stored start solutions.
    pub warm: bool,
    /// Seed of the chart.
    pub seed: u64,
    /// Wall time, seconds.
    pub seconds: f64,
}

/// Solutions and report of [`solve`].
#[derive(Debug, Clone, PartialEq)]
pub struct IgpOutcome {
    /// The real solutions, whatever the sign of their tensions.
    pub solutions: Vec<IgpSolution>,
    /// The path counts.
    pub report: IgpReport,
    /// With [`IgpOptions::keep_warm`]: the complete solution set of the paths, if they ended at
    /// one, to start a solve at a nearby position from.
    pub warm: Option<WarmSet<IgpParams>>,
}

/// The random complex chart of `seed` (unit length).
fn random_chart(seed: u64) -> Vector4<C64> {
    let mut rng = ChaCha20Rng::seed_from_u64(seed ^ 0x1f9_0000);
    let c = Vector4::from_fn(|_, _| complex_normal(&mut rng));
    let n = c.iter().map(|v| v.norm_sqr()).sum::<f64>().sqrt();
    c / C64::new(n, 0.0)
}

/// Reject what the method cannot solve, with a message naming the problem.
fn validate(
    robot: &Robot,
    taut: &[usize],
    position: &Vector3<f64>,
    conditions: &[Condition],
) -> Result<Vec<usize>, Error> {
    let taut = validate_taut(robot, taut)?;
    let m = taut.len();
    if !(MIN_IGP_TAUT..=MAX_IGP_TAUT).contains(&m) {
        return Err(method_err(format!(
            "the general inverse problem needs 3, 4 or 5 taut cables, got {m} (two cables: \
             use the closed form of the 2-cable inverse problem)"
        ))
        .into());
    }
    if conditions.len() != m - 3 {
        return Err(pose_err(format!(
            "with {m} taut cables give exactly {} condition{} on the quaternion, got {}",
            m - 3,
            if m == 4 { "" } else { "s" },
            conditions.len()
        ))
        .into());
    }
    if position.iter().any(|v| !v.is_finite()) {
        return Err(pose_err("position: every coordinate must be finite").into());
    }
    check_position("position", position.as_slice())?;
    for (k, a) in conditions.iter().enumerate() {
        for b in &conditions[..k] {
            let (fa, fb) = (a.form(), b.form());
            let dot: f64 = (0..4).map(|i| fa[i] * fb[i]).sum();
            if (dot.abs() - 1.0).abs() <= 1e-12 {
                return Err(pose_err("the two quaternion conditions are the same").into());
            }
        }
    }
    match subset_kind(robot, &taut) {
        SubsetKind::PointMass => Err(method_err(
            "the taut cables all attach at G (a point mass): the orientation is free and the \
             position alone decides the statics",
        )
        .into()),
        SubsetKind::Collinear { .. } => Err(method_err(
            "the attach points of the taut cables are collinear with G: the platform is free to \
             turn about that line, so the orientation is not isolated",
        )
        .into()),
        SubsetKind::Pendulum { .. } => Err(method_err(
            "the taut cables all leave from one anchor: G hangs on the vertical through it and the \
             platform is free to turn about that vertical, so the orientation is not isolated",
        )
        .into()),
        SubsetKind::Generic => Ok(taut),
    }
}

/// Every real solution of the inverse problem of `robot` with the cables `taut` taut (3 to 5),
/// `G` at `position` (base frame) and, for 4 and 5 cables, the `m - 3` quaternion
/// `conditions`. The robot's own cable lengths, if any, play no role.
///
/// `run` counts the paths (its total is set as the solve starts); once it is stopped no path
/// starts, and the paths not tracked are `untracked` in the report.
///
/// # Errors
/// A [`crate::PoseError`] for a bad taut set, a non-finite position, or a wrong number of
/// conditions; a [`crate::MethodError`] for a taut set of the wrong size, a point-mass platform
/// or attach points collinear with `G` (the orientation is not isolated then).
///
/// ```
/// use cablestatics_core::igp::{solve, IgpOptions};
/// use cablestatics_core::{Cable, Robot, RunContext};
/// use nalgebra::Vector3;
/// let cable = |n: &str, a: [f64; 3], b: [f64; 3]| {
///     Cable::new(n, Vector3::from(a), Vector3::from(b), None)
/// };
/// let cables = vec![
///     cable("1", [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]),
///     cable("2", [10.0, 0.0, 0.0], [0.0, 1.0, 0.0]),
///     cable("3", [0.0, 12.0, 0.0], [0.0, 0.0, 1.0]),
/// ];
/// let robot = Robot::new("3-3", cables, 10.0, Vector3::z(), Vector3::zeros()).unwrap();
/// let x = Vector3::new(3.0, 4.0, 6.0);
/// let run = RunContext::unbounded();
/// let out = solve(&robot, &[0, 1, 2], &x, &[], &IgpOptions::default(), &run).unwrap();
/// assert_eq!(out.report.counts.paths, 24);
/// assert_eq!(out.report.counts.failed, 0);
/// assert!(!out.solutions.is_empty());
/// for s in &out.solutions {
///     assert!(s.report.equilibrium);
///     assert!((s.pose.position - Vector3::new(3.0, 4.0, 6.0)).norm() < 1e-9);
/// }
/// ```
pub fn solve(
    robot: &Robot,
    taut: &[usize],
    position: &Vector3<f64>,
    conditions: &[Condition],
    options: &IgpOptions,
    run: &RunContext,
) -> Result<IgpOutcome, Error> {
    let start = Instant::now();
    let taut = validate(robot, taut, position, conditions)?;
    let m = taut.len();
    let data = stored_igp_start(m).expect("stored data for m = 3..=5");
    let sc = Scaling::of_robot(robot);
    let target = scaled_params(robot, &sc, &taut, position, conditions, options.seed);
    run.set_total(data.solutions.len());
    let tracker = TrackerOptions::default();
    let warm = options
        .warm
        .as_ref()
        .filter(|w| w.params.dim() == target.dim())
        .and_then(|w| w.track_to(&target, &tracker, run));
    let started_warm = warm.is_some();
    let results = match warm {
        Some(results) => results,
        None => {
            let retries = Retries::default();
            solve_from_start(
                &data.params,
                &data.solutions,
                &target,
                &tracker,
                &retries,
                run,
            )
            .0
        }
    };
    let kept = if options.keep_warm {
        WarmSet::of(&target, &results, data.solutions.len())
    } else {
        None
    };
    let mut report = IgpReport {
        taut: taut.clone(),
        counts: PathCounts::of(results.iter().map(|r| &r.status)),
        real: 0,
        warm: started_warm,
        seed: options.seed,
        seconds: 0.0,
    };
    let mut solutions: Vec<IgpSolution> = Vec::new();
    for r in &results {
        if !matches!(r.status, PathStatus::Success | PathStatus::Singular) {
            continue;
        }
        // At a singular endpoint the multipliers may be indeterminate (several cables able to
        // share the load in many ways) and the point is less accurate: only the orientation
        // has to be real there, to a looser tolerance, and the check decides.
        let singular = r.status == PathStatus::Singular;
        let q = if singular {
            real_quaternion(&r.endpoint, SINGULAR_REAL_TOL)
        } else {
            real_point(&r.endpoint, REAL_TOL).map(|(q, _)| q)
        };
        let Some(q) = q else {
            continue;
        };
        if !singular {
            report.real += 1;
        }
        let same = if singular {
            SINGULAR_SAME_TOL
        } else {
            SAME_TOL
        };
        if let Some(s) = solutions.iter_mut().find(|s| {
            let p = s.pose.quaternion();
            (0..4).map(|k| (p[k] - q[k]).abs()).fold(0.0, f64::max) <= same
        }) {
            s.multiplicity += 1;
            continue;
        }
        let residual = target.residual_norm(&r.endpoint);
        if let Some(s) = real_solution(robot, &taut, position, q, residual, options)? {
            solutions.push(IgpSolution {
                certified: s.certified && r.status == PathStatus::Success,
                ..s
            });
        }
    }
    // An order that depends on the solutions alone, not on the order of the paths (which a
    // warm start permutes): stable first, then feasible, then the rest; within each, the
    // shortest taut cables first, then by the orientation's components.
    solutions.sort_by(|a, b| {
        let key = |s: &IgpSolution| (!s.report.stable, !s.report.feasible);
        let reach = |s: &IgpSolution| s.taut.iter().map(|&i| s.lengths[i]).sum::<f64>();
        key(a)
            .cmp(&key(b))
            .then_with(|| reach(a).total_cmp(&reach(b)))
            .then_with(|| {
                let (p, q) = (a.pose.quaternion(), b.pose.quaternion());
                (0..4)
                    .map(|k| p[k].total_cmp(&q[k]))
                    .find(|o| o.is_ne())
                    .unwrap_or(std::cmp::Ordering::Equal)
            })
    });
    report.seconds = start.elapsed().as_secs_f64();
    Ok(IgpOutcome {
        solutions,
        report,
        warm: kept,
    })
}

/// The scaled parameters of the robot's inverse problem, on the chart of `seed`.
fn scaled_params(
    robot: &Robot,
    sc: &Scaling,
    taut: &[usize],
    position: &Vector3<f64>,
    conditions: &[Condition],
    seed: u64,
) -> IgpParams {
    let real = |v: Vector3<f64>| v.map(|c| C64::new(c, 0.0));
    let offsets: Vec<CVector3> = taut
        .iter()
        .map(|&i| real((position - robot.anchor(i)) / sc.length))
        .collect();
    let attach: Vec<CVector3> = taut
        .iter()
        .map(|&i| real(robot.attach_from_g(i) / sc.length))
        .collect();
    let forms: Vec<Vector4<C64>> = conditions
        .iter()
        .map(|c| Vector4::from(c.form()).map(|v| C64::new(v, 0.0)))
        .collect();
    IgpParams::new(
        &offsets,
        &attach,
        real(robot.gravity()),
        random_chart(seed),
        &forms,
    )
}

/// The solution at the real orientation `q`: lengths, check and certificate; `None` if the check
/// does not find an equilibrium there.
fn real_solution(
    robot: &Robot,
    taut: &[usize],
    position: &Vector3<f64>,
    q: [f64; 4],
    residual: f64,
    options: &IgpOptions,
) -> Result<Option<IgpSolution>, Error> {
    let pose = Pose::new(*position, q)?;
    let lengths: Vec<f64> = (0..robot.n_cables())
        .map(|i| (position + pose.orientation * robot.attach_from_g(i) - robot.anchor(i)).norm())
        .collect();
    if lengths.iter().any(|&l| l.is_nan() || l <= 0.0) {
        return Ok(None);
    }
    let with = robot.with_lengths(&lengths)?;
    let report = check(&with, &pose, Some(taut), &options.tolerances)?;
    if !report.equilibrium {
        return Ok(None);
    }
    let certified = certify(&with, &pose, taut).certified;
    Ok(Some(IgpSolution {
        pose,
        taut: taut.to_vec(),
        lengths,
        report,
        certified,
        multiplicity: 1,
        residual,
    }))
}
