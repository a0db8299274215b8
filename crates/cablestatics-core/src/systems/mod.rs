//! The polynomial system of the direct problem and its parameter homotopy.
//!
//! - [`mm`]: the m-m equilibrium system `F(z; p)` of `m` taut cables, its Jacobian and its
//!   parameter derivative; it is a [`ParameterPoint`], so [`MmHomotopy`] is its straight-line
//!   parameter homotopy and [`solve_mm`] its complete solve with retries (the generic machinery
//!   is in [`crate::homotopy::parameter`]);
//! - [`Scaling`]: the translation and scaling of a real robot to unit size and unit weight before
//!   solving (docs/design.md, "Solving"), and back.

pub mod mm;

use nalgebra::{DMatrix, Vector3, Vector4};

use crate::double_double::DdComplex;
use crate::error::{model_err, ModelError};
use crate::homotopy::{
    solve_from_start, ParameterHomotopy, ParameterPoint, PathResult, Retries, TrackerOptions,
};
use crate::linalg::{CVector3, C64};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::run::RunContext;
use mm::MmParams;

/// `H(z, s) = F(z; p0 + s (p1 - p0))`: the m-m system along the segment from `start` to `target`.
pub type MmHomotopy = ParameterHomotopy<MmParams>;

impl ParameterPoint for MmParams {
    fn dim(&self) -> usize {
        MmParams::dim(self)
    }

    fn to_flat(&self) -> Vec<C64> {
        MmParams::to_flat(self)
    }

    fn with_flat(&self, flat: &[C64]) -> Self {
        MmParams::from_flat(self.m(), flat).expect("same length")
    }

    fn axpy(&self, t: C64, dir: &Self) -> Self {
        MmParams::axpy(self, t, dir)
    }

    fn residual(&self, z: &[C64], out: &mut [C64]) {
        MmParams::residual(self, z, out)
    }

    fn residual_and_jacobian(&self, z: &[C64], out: &mut [C64], jac: &mut DMatrix<C64>) {
        MmParams::residual_and_jacobian(self, z, out, jac)
    }

    fn parameter_derivative(&self, z: &[C64], dir: &Self, out: &mut [C64]) {
        MmParams::parameter_derivative(self, z, dir, out)
    }

    fn residual_extended(&self, z: &[DdComplex], out: &mut [C64]) -> bool {
        let mut exact = [DdComplex::default(); 7 + mm::MAX_TAUT];
        let n = self.dim();
        MmParams::residual_extended(self, z, &mut exact[..n]);
        for (o, e) in out.iter_mut().zip(&exact[..n]) {
            *o = e.to_c64();
        }
        true
    }

    fn pole_distance(&self, z: &[C64]) -> f64 {
        mm::quaternion_isotropy(z)
    }
}

/// Translation and scaling of a robot to unit size and unit weight.
///
/// Scaled quantities: `a' = (a - center) / L`, `b' = b / L`, `rho' = rho / L`, `x' = (x - center) / L`,
/// load `g' = gravity` (unit vector, `Q' = 1`) and `lambda' = lambda L / Q`, with `center` the
/// centroid of the anchors and `L` = [`Robot::size`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scaling {
    /// Centroid of the robot's anchors.
    pub center: Vector3<f64>,
    /// Length unit `L`.
    pub length: f64,
    /// Weight `Q`.
    pub weight: f64,
}

impl Scaling {
    /// The scaling of `robot`.
    pub fn of_robot(robot: &Robot) -> Scaling {
        let n = robot.n_cables();
        let center = (0..n).map(|i| robot.anchor(i)).sum::<Vector3<f64>>() / n as f64;
        Scaling {
            center,
            length: robot.size(),
            weight: robot.weight(),
        }
    }

    /// Scaled real parameters of the m-m system of the taut cables `taut` (2 to 6 distinct indices)
    /// with the complex chart `chart`. Errors if the robot has no lengths.
    pub fn params(
        &self,
        robot: &Robot,
        taut: &[usize],
        chart: Vector4<C64>,
    ) -> Result<MmParams, ModelError> {
        let real = |v: Vector3<f64>| v.map(|c| C64::new(c, 0.0));
        let mut anchors = Vec::with_capacity(taut.len());
        let mut attach = Vec::with_capacity(taut.len());
        let mut rho2 = Vec::with_capacity(taut.len());
        for &i in taut {
            let rho = robot
                .length(i)
                .ok_or_else(|| model_err("the robot has no cable lengths"))?;
            anchors.push(real((robot.anchor(i) - self.center) / self.length));
            attach.push(real(robot.attach_from_g(i) / self.length));
            rho2.push(C64::new((rho / self.length).powi(2), 0.0));
        }
        let load: CVector3 = real(robot.gravity());
        Ok(MmParams::new(&anchors, &attach, &rho2, load, chart))
    }

    /// The real pose and multipliers `lambda_i` (physical units) of a scaled solution `z`, if it is
    /// real to `tol` (see [`mm::real_point`]).
    pub fn real_solution(&self, z: &[C64], tol: f64) -> Option<(Pose, Vec<f64>)> {
        let p = mm::real_point(z, tol)?;
        let x = Vector3::from(p.position) * self.length + self.center;
        let pose = Pose::new(x, p.quaternion).ok()?;
        let lambda = p
            .lambda
            .iter()
            .map(|l| l * self.weight / self.length)
            .collect();
        Some((pose, lambda))
    }
}

/// Solve the m-m system at `target` from a complete start system (`start_params`,
/// `start_solutions`) by the straight parameter homotopy, one result per start point.
///
/// If some paths fail (a straight segment can pass close to the discriminant, or close to a
/// parameter point with a solution at infinity, where a path makes a huge excursion), every start
/// point is tracked again along a detour `p* -> p_mid -> target` through a complex point off the
/// segment; each failed straight path is then replaced by a detour endpoint that no straight path
/// reached. (Both routes map the start solutions bijectively onto the target solutions, by
/// different permutations.) Up to three detours are tried, through different points, while
/// failures remain. A path that still fails is tracked once more along the straight segment with
/// [`TrackerOptions::careful`] options; what then fails is reported as failed.
///
/// Each straight path counts one step of `run`, and no path starts once `run` is stopped (see
/// [`crate::homotopy::track_paths`]). Also returns whether the solve ran to its end: no path of
/// the straight segment, of a detour or of the careful re-tracking was left unstarted. When it
/// did not, straight paths never tracked are [`PathStatus::Untracked`] and failed paths whose
/// retries were cut short stay failed.
///
/// [`PathStatus::Untracked`]: crate::homotopy::PathStatus::Untracked
pub fn solve_mm(
    start_params: &MmParams,
    start_solutions: &[Vec<C64>],
    target: &MmParams,
    options: &TrackerOptions,
    run: &RunContext,
) -> (Vec<PathResult>, bool) {
    solve_from_start(
        start_params,
        start_solutions,
        target,
        options,
        &Retries::default(),
        run,
    )
}
