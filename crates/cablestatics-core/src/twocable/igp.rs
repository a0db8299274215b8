//! The inverse geometrico-static problem (IGP) of the 2-2 robot (section IV-B).
//!
//! Two of the three planar pose coordinates `(theta, x, z)` of an equilibrium (or the
//! orientation and an approximate position) are assigned; the IGP finds the rest, then the cable
//! lengths `rho_i = |s_i|` and the tensions. Everything rests on eq. 26: with `G`, the anchors and
//! the attach points in one vertical plane (the paper's `xz`-plane, see [`PlanarFrame`]), the
//! platform is in equilibrium exactly when the two cable lines and the vertical through `G`
//! belong to one planar pencil, i.e. when
//!
//! ```text
//! p1 = (r21x x + a2x r1x) z - r21z x^2 + k1 x + c1 = 0,
//! k1 = r1z r2x - r1x r2z + a2x r21z - a2z r2x,    c1 = r1x (a2x r2z - a2z r2x),
//! ```
//!
//! where `r_i = R(theta) b'_i` (eqs. 21-22) and `r21 = r2 - r1`. The lengths do not enter `p1`, so
//! any point of `p1 = 0` is an equilibrium for the lengths it defines. The four cases:
//!
//! 1. orientation and `x` ([`IgpInput::OrientationX`]): `p1` is linear in `z`, one solution; when
//!    its coefficient vanishes, either no solution or a vertical line of them
//!    ([`IgpFamily::VerticalLine`], Fig. 3(a));
//! 2. orientation and `z` ([`IgpInput::OrientationZ`]): `p1` is quadratic in `x`, up to two
//!    solutions, or a horizontal line ([`IgpFamily::HorizontalLine`], Fig. 3(b));
//! 3. orientation and an approximate position ([`IgpInput::OrientationTarget`]): the points of the
//!    conic `p1 = 0` nearest to `(xd, zd)`, from the Lagrange conditions, a quartic in the
//!    multiplier;
//! 4. position ([`IgpInput::Position`]): `p1` is a trigonometric polynomial of degree 2 in
//!    `theta`, a quartic in `tan(theta / 2)`: up to 4 solutions per mode, 8 in all.
//!
//! Coordinates are the paper's (those of [`PlanarFrame`]; for robots given as in the paper, the
//! user's): `z` points along the weight and `G = (x, 0, z)`. Tensions may come out negative: the
//! IGP reports every equilibrium and leaves feasibility to the caller.

use std::f64::consts::TAU;

use nalgebra::Complex;

use super::frame::{Mode, PlanarFrame};
use crate::error::{method_err, pose_err, Error};
use crate::poly::{fourier_coefficients, roots, trigonometric_to_tan_half};
use crate::pose::{check_position, Pose};
use crate::robot::Robot;
use crate::statics::Workspace;

/// A dimensionless coefficient (lengths divided by the robot's scale) at or below this counts as
/// zero when deciding whether `p1` degenerates.
const DEGENERATE_TOL: f64 = 1e-10;
/// A root is real when the imaginary part of the multiplier (case 3, dimensionless) or of the
/// angle (case 4, radians) is below this.
const REAL_TOL: f64 = 1e-6;
/// Candidates whose spatial equilibrium residual exceeds this are not equilibria (for example
/// when both cables lie on one line, so that `p1` vanishes without the weight being balanced).
const RESIDUAL_TOL: f64 = 1e-8;
/// Samples of `p1(theta)` in case 4 (more than twice its degree, 2; a multiple of 2).
const SAMPLES: usize = 8;

/// What the IGP is given. All coordinates are in the paper's frame (see [`PlanarFrame`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum IgpInput {
    /// Case 1 of section IV-B: orientation (`mode`, `theta`) and the coordinate `x` of `G`.
    OrientationX {
        /// Operation mode (eqs. 21-22).
        mode: Mode,
        /// Angle of eqs. 21-22, radians.
        theta: f64,
        /// `x` of `G`.
        x: f64,
    },
    /// Case 2: orientation and the coordinate `z` of `G`.
    OrientationZ {
        /// Operation mode (eqs. 21-22).
        mode: Mode,
        /// Angle of eqs. 21-22, radians.
        theta: f64,
        /// `z` of `G` (along the weight).
        z: f64,
    },
    /// Case 3: orientation and an approximate position `(xd, zd)` of `G`; the solutions are the
    /// stationary points of `epsilon = (x - xd)^2 + (z - zd)^2` on `p1 = 0`.
    OrientationTarget {
        /// Operation mode (eqs. 21-22).
        mode: Mode,
        /// Angle of eqs. 21-22, radians.
        theta: f64,
        /// Desired `x` of `G`.
        xd: f64,
        /// Desired `z` of `G`.
        zd: f64,
    },
    /// Case 4: the position of `G`; the orientation is unknown, in one mode or (`None`) both.
    Position {
        /// `x` of `G`.
        x: f64,
        /// `z` of `G`.
        z: f64,
        /// Operation mode to search, or `None` for both.
        mode: Option<Mode>,
    },
}

/// One equilibrium found by the IGP, with the lengths that make it one.
#[derive(Debug, Clone, PartialEq)]
pub struct IgpSolution {
    /// Operation mode.
    pub mode: Mode,
    /// Angle of eqs. 21-22, in `[0, 2 pi)`.
    pub theta: f64,
    /// `G = (x, 0, z)` in the paper's frame.
    pub x: f64,
    /// See `x`.
    pub z: f64,
    /// The pose in the user's frames ([`PlanarFrame::pose`]).
    pub pose: Pose,
    /// Cable lengths `rho_i = |B_i - A_i|` at the pose.
    pub lengths: [f64; 2],
    /// Cable tensions with both cables taut (may be negative: feasibility is the caller's call).
    pub tensions: [f64; 2],
    /// Relative force and moment residual of the spatial equilibrium equations
    /// ([`crate::Statics::relative_residual`]).
    pub residual: f64,
}

/// A one-dimensional set of solutions (Fig. 3): every point of a line in the `xz`-plane is an
/// equilibrium at the given orientation, for its own lengths.
#[derive(Debug, Clone, PartialEq)]
pub enum IgpFamily {
    /// Case 1 with `p1` identically zero in `z`: `G` anywhere on the vertical line at `x`.
    VerticalLine {
        /// Operation mode.
        mode: Mode,
        /// Angle of eqs. 21-22, in `[0, 2 pi)`.
        theta: f64,
        /// `x` of the line.
        x: f64,
        /// Which of the paper's sub-cases this is, in words.
        description: String,
    },
    /// Case 2 with `p1` identically zero in `x`: `G` anywhere on the horizontal line at `z`.
    HorizontalLine {
        /// Operation mode.
        mode: Mode,
        /// Angle of eqs. 21-22, in `[0, 2 pi)`.
        theta: f64,
        /// `z` of the line.
        z: f64,
        /// The geometry of the family, in words.
        description: String,
    },
}

impl IgpFamily {
    /// The member of the family at parameter `t`: `G = (x, t)` on a vertical line, `G = (t, z)`
    /// on a horizontal one.
    pub fn at(&self, robot: &Robot, t: f64) -> Result<IgpSolution, Error> {
        let frame = PlanarFrame::new(robot)?;
        finite(&[t])?;
        Ok(match *self {
            IgpFamily::VerticalLine { mode, theta, x, .. } => {
                solution(robot, &frame, mode, theta, x, t)
            }
            IgpFamily::HorizontalLine { mode, theta, z, .. } => {
                solution(robot, &frame, mode, theta, t, z)
            }
        })
    }
}

/// `p1` of eq. 26 as a conic in `(x, z)`: `xx x^2 + xz x z + x1 x + z1 z + c0` (no `z^2` term).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Conic {
    xx: f64,
    xz: f64,
    x1: f64,
    z1: f64,
    c0: f64,
}

impl Conic {
    fn eval(&self, x: f64, z: f64) -> f64 {
        (self.xx * x + self.xz * z + self.x1) * x + self.z1 * z + self.c0
    }

    fn gradient(&self, x: f64, z: f64) -> [f64; 2] {
        [
            2.0 * self.xx * x + self.xz * z + self.x1,
            self.xz * x + self.z1,
        ]
    }

    fn vanishes(&self) -> bool {
        [self.xx, self.xz, self.x1, self.z1, self.c0]
            .iter()
            .all(|c| c.abs() <= DEGENERATE_TOL)
    }
}

/// `r_1`, `r_2` (their `x` and `z` components) at an orientation (eqs. 21-22).
fn platform_vectors(frame: &PlanarFrame, mode: Mode, theta: f64) -> [[f64; 2]; 2] {
    [
        mode.rotate(theta, frame.b[0]),
        mode.rotate(theta, frame.b[1]),
    ]
}

/// The coefficients of `p1` (eq. 26) at an orientation, with every length divided by `s`: the
/// conic in the dimensionless coordinates `(x / s, z / s)`, divided by `s^3`.
fn p1_conic(frame: &PlanarFrame, mode: Mode, theta: f64, s: f64) -> Conic {
    let [a2x, a2z] = frame.a2.map(|v| v / s);
    let [r1, r2] = platform_vectors(frame, mode, theta).map(|r| r.map(|v| v / s));
    let r21 = [r2[0] - r1[0], r2[1] - r1[1]];
    let k1 = r1[1] * r2[0] - r1[0] * r2[1] + a2x * r21[1] - a2z * r2[0];
    let c1 = r1[0] * (a2x * r2[1] - a2z * r2[0]);
    Conic {
        xx: -r21[1],
        xz: r21[0],
        x1: k1,
        z1: a2x * r1[0],
        c0: c1,
    }
}

/// The robot's length unit for the tolerances: the largest coordinate of the anchors and the
/// attach points in the paper's frame, or of the given position if larger.
fn scale(frame: &PlanarFrame, given: &[f64]) -> f64 {
    let geometry = [frame.a2, frame.b[0], frame.b[1]];
    let all = geometry.iter().flatten().chain(given);
    all.fold(0.0f64, |m, v| m.max(v.abs()))
}

fn finite(values: &[f64]) -> Result<(), Error> {
    match values.iter().find(|v| !v.is_finite()) {
        Some(v) => Err(pose_err(format!("IGP input must be finite (got {v})")).into()),
        None => Ok(()),
    }
}

/// Finite `theta` (if given) and coordinates `named` within [`crate::MAX_POSITION`].
fn checked(theta: Option<f64>, named: &[(&str, f64)]) -> Result<(), Error> {
    let values: Vec<f64> = theta.into_iter().chain(named.iter().map(|n| n.1)).collect();
    finite(&values)?;
    for (name, v) in named {
        check_position(name, &[*v])?;
    }
    Ok(())
}

/// Solve the inverse geometrico-static problem of a 2-cable robot (section IV-B).
///
/// Returns the isolated solutions and, in cases 1 and 2, the one-dimensional families (Fig. 3)
/// when `p1` (eq. 26) vanishes identically on the assigned line. The robot's cable lengths, if
/// any, are ignored: each solution carries the lengths it needs. Only equilibria are returned:
/// a root of `p1` whose spatial residual is not tiny (both cables on one line, unable to balance
/// the weight) is left out.
///
/// Order of the solutions: case 1 has at most one; case 2 by increasing `x`; case 3 by increasing
/// `epsilon = (x - xd)^2 + (z - zd)^2`, so the first is the global minimum; case 4 by mode, then
/// by `theta`.
///
/// Errors: a robot without 2 cables or outside assumption A ([`Error::Method`]); a non-finite
/// input ([`Error::Pose`]); in case 4, a position at which `p1` vanishes for every angle (every
/// orientation of the mode is an equilibrium; [`Error::Method`]).
///
/// ```
/// use cablestatics_core::twocable::{inverse, IgpInput, Mode};
/// use cablestatics_core::{Cable, Robot};
/// use nalgebra::Vector3;
/// // The robot of Fig. 4 and Table I row 1 (mode I, theta = 0.4401, G = (2.8195, 0, 6.2996)).
/// let robot = Robot::new("fig4", vec![
///     Cable::new("1", Vector3::zeros(), Vector3::new(-1.0, 0.0, -0.5), None),
///     Cable::new("2", Vector3::new(5.0, 0.0, -0.5), Vector3::x(), None),
/// ], 10.0, Vector3::z(), Vector3::zeros()).unwrap();
/// // Case 4: which orientations of mode I make G = (2.8195, 0, 6.2996) an equilibrium?
/// let input = IgpInput::Position { x: 2.8195, z: 6.2996, mode: Some(Mode::I) };
/// let (sols, families) = inverse(&robot, &input).unwrap();
/// assert!(families.is_empty() && sols.len() == 2);
/// let row = sols.iter().find(|s| (s.theta - 0.4401).abs() < 1e-4).unwrap();
/// assert!((row.lengths[0] - 6.5).abs() < 1e-4 && (row.lengths[1] - 6.5).abs() < 1e-4);
/// assert!((row.tensions[0] - 4.40).abs() < 0.01 && (row.tensions[1] - 5.87).abs() < 0.01);
/// ```
pub fn inverse(
    robot: &Robot,
    input: &IgpInput,
) -> Result<(Vec<IgpSolution>, Vec<IgpFamily>), Error> {
    let frame = PlanarFrame::new(robot)?;
    match *input {
        IgpInput::OrientationX { mode, theta, x } => {
            checked(Some(theta), &[("x", x)])?;
            Ok(on_line(robot, &frame, (mode, theta), true, x))
        }
        IgpInput::OrientationZ { mode, theta, z } => {
            checked(Some(theta), &[("z", z)])?;
            Ok(on_line(robot, &frame, (mode, theta), false, z))
        }
        IgpInput::OrientationTarget {
            mode,
            theta,
            xd,
            zd,
        } => {
            checked(Some(theta), &[("xd", xd), ("zd", zd)])?;
            Ok((
                orientation_target(robot, &frame, mode, theta, xd, zd),
                Vec::new(),
            ))
        }
        IgpInput::Position { x, z, mode } => {
            checked(None, &[("x", x), ("z", z)])?;
            let modes = mode.map_or(Mode::BOTH.to_vec(), |m| vec![m]);
            let mut out = Vec::new();
            for m in modes {
                out.extend(position(robot, &frame, m, x, z)?);
            }
            Ok((out, Vec::new()))
        }
    }
}

/// The real roots of `a u^2 + b u + c` (dimensionless coefficients), or `None` when all three
/// vanish (every `u` is a root).
fn quadratic_roots(a: f64, b: f64, c: f64) -> Option<Vec<f64>> {
    let zero = |v: f64| v.abs() <= DEGENERATE_TOL;
    if zero(a) && zero(b) && zero(c) {
        return None;
    }
    if zero(a) {
        return Some(if zero(b) { Vec::new() } else { vec![-c / b] });
    }
    let mut disc = b * b - 4.0 * a * c;
    if disc < 0.0 && disc > -1e-12 * (b * b + (4.0 * a * c).abs()) {
        disc = 0.0; // a tangency spoilt by rounding
    }
    if disc < 0.0 {
        return Some(Vec::new());
    }
    if disc == 0.0 {
        return Some(vec![-b / (2.0 * a)]);
    }
    // The stable form: no cancellation between -b and the square root.
    let q = -0.5 * (b + b.signum() * disc.sqrt());
    let (u1, u2) = if q == 0.0 { (0.0, 0.0) } else { (q / a, c / q) };
    Some(if u1 <= u2 { vec![u1, u2] } else { vec![u2, u1] })
}

/// Cases 1 and 2: orientation and `x` (`vertical`, the line of `G` is vertical) or `z`
/// assigned. On that line `p1` is linear in `z` (case 1: `p1` has no `z^2` term) or quadratic in
/// `x` (case 2); when it vanishes identically, the whole line is a family of solutions.
fn on_line(
    robot: &Robot,
    frame: &PlanarFrame,
    (mode, theta): (Mode, f64),
    vertical: bool,
    value: f64,
) -> (Vec<IgpSolution>, Vec<IgpFamily>) {
    let s = scale(frame, &[value]);
    let k = p1_conic(frame, mode, theta, s);
    let v = value / s;
    // p1 as a quadratic a w^2 + b w + c in the free coordinate w.
    let (a, b, c) = if vertical {
        (0.0, k.xz * v + k.z1, (k.xx * v + k.x1) * v + k.c0)
    } else {
        (k.xx, k.xz * v + k.x1, k.z1 * v + k.c0)
    };
    let Some(free) = quadratic_roots(a, b, c) else {
        let theta = theta.rem_euclid(TAU);
        let description = line_description(frame, mode, theta, vertical, value);
        let family = if vertical {
            IgpFamily::VerticalLine {
                mode,
                theta,
                x: value,
                description,
            }
        } else {
            IgpFamily::HorizontalLine {
                mode,
                theta,
                z: value,
                description,
            }
        };
        return (Vec::new(), vec![family]);
    };
    let sols = free.iter().map(|&w| match vertical {
        true => solution(robot, frame, mode, theta, value, w * s),
        false => solution(robot, frame, mode, theta, w * s, value),
    });
    (equilibria(sols), Vec::new())
}

/// The geometry of a line of solutions, in the paper's words (section IV-B-1 and 2).
fn line_description(
    frame: &PlanarFrame,
    mode: Mode,
    theta: f64,
    vertical: bool,
    value: f64,
) -> String {
    let [r1, r2] = platform_vectors(frame, mode, theta);
    let s = scale(frame, &[value]);
    let zero = |v: f64| v.abs() <= 1e-8 * s;
    let anchors = [[0.0, 0.0], frame.a2];
    for (i, r) in [r1, r2].iter().enumerate() {
        let (n, j) = (i + 1, 2 - i);
        if vertical && zero(r[0]) && zero(value - anchors[i][0]) {
            return format!(
                "A{n}, B{n} and G on the vertical x = {value}: cable {n} holds the whole load \
                 like a one-dof crane, the other cable's tension is zero"
            );
        }
        if !vertical && zero(r[0]) && zero(r1[1] - r2[1]) && zero(value + r1[1] - anchors[1 - i][1])
        {
            return format!(
                "B1, B2 and A{j} on the horizontal z = {}, B{n}G vertical: both cable lines and \
                 the vertical through G meet in B{n}",
                value + r1[1]
            );
        }
    }
    let r21 = [r2[0] - r1[0], r2[1] - r1[1]];
    let cross = frame.a2[1] * r21[0] - frame.a2[0] * r21[1];
    if vertical && zero(cross / s) && !zero(r21[0]) {
        return format!(
            "A1A2 parallel to B1B2: G moves along the vertical x = {value} at constant \
             orientation, both cables sharing the load"
        );
    }
    let line = ["horizontal z", "vertical x"][vertical as usize];
    format!("p1 (eq. 26) vanishes identically on the {line} = {value}")
}

/// Keep the candidates that are equilibria of the spatial equations.
fn equilibria(candidates: impl Iterator<Item = IgpSolution>) -> Vec<IgpSolution> {
    candidates.filter(|c| c.residual <= RESIDUAL_TOL).collect()
}

/// Case 3: orientation and an approximate position `(xd, zd)` assigned.
///
/// With `L = epsilon + mu p1`, the stationarity conditions `dL/dx = dL/dz = 0` are linear in
/// `(x, z)` for a given `mu`:
///
/// ```text
/// [2 + 2 xx mu   xz mu] [x]   [2 xd - x1 mu]
/// [xz mu         2    ] [z] = [2 zd - z1 mu]
/// ```
///
/// By Cramer's rule `x = Nx(mu) / D(mu)`, `z = Nz(mu) / D(mu)` with `Nx`, `Nz`, `D` quadratics,
/// and `D^2 p1(x, z) = 0` is the quartic of the paper in `mu`, built here exactly by polynomial
/// products. Each real root gives a stationary point (put back on the conic by a few Newton
/// steps along the gradient). The singular point of the conic, if any (the crossing of a line
/// pair, where `grad p1 = 0`), is a candidate too, since the Lagrange conditions miss it.
fn orientation_target(
    robot: &Robot,
    frame: &PlanarFrame,
    mode: Mode,
    theta: f64,
    xd: f64,
    zd: f64,
) -> Vec<IgpSolution> {
    let s = scale(frame, &[xd, zd]);
    let k = p1_conic(frame, mode, theta, s);
    let (ud, wd) = (xd / s, zd / s);
    let mut points: Vec<[f64; 2]> = Vec::new();
    if k.vanishes() {
        // Every position is an equilibrium at this orientation: the target itself.
        points.push([ud, wd]);
    } else {
        let det = [4.0, 4.0 * k.xx, -k.xz * k.xz];
        let nx = [4.0 * ud, -2.0 * (k.x1 + k.xz * wd), k.xz * k.z1];
        let nz = [
            4.0 * wd,
            4.0 * k.xx * wd - 2.0 * (k.z1 + k.xz * ud),
            k.xz * k.x1 - 2.0 * k.xx * k.z1,
        ];
        // Products of quadratics in mu (coefficients lowest degree first).
        let mul = |a: &[f64; 3], b: &[f64; 3]| {
            let mut out = [0.0; 5];
            for (i, ai) in a.iter().enumerate() {
                for (j, bj) in b.iter().enumerate() {
                    out[i + j] += ai * bj;
                }
            }
            out
        };
        // D^2 p1(Nx / D, Nz / D) = xx Nx^2 + xz Nx Nz + x1 Nx D + z1 Nz D + c0 D^2.
        let terms = [
            (k.xx, mul(&nx, &nx)),
            (k.xz, mul(&nx, &nz)),
            (k.x1, mul(&nx, &det)),
            (k.z1, mul(&nz, &det)),
            (k.c0, mul(&det, &det)),
        ];
        let quartic: Vec<f64> = (0..5)
            .map(|i| terms.iter().map(|(c, p)| c * p[i]).sum())
            .collect();
        let eval = |p: &[f64], m: f64| p.iter().rev().fold(0.0, |acc, c| acc * m + c);
        for mu in roots(&quartic) {
            if mu.im.abs() > REAL_TOL * (1.0 + mu.re.abs()) {
                continue;
            }
            let d = eval(&det, mu.re);
            if d != 0.0 {
                points.extend(onto_conic(&k, [eval(&nx, mu.re) / d, eval(&nz, mu.re) / d]));
            }
        }
        // grad p1 = 0: xz u + z1 = 0 and 2 xx u + xz w + x1 = 0.
        if k.xz.abs() > DEGENERATE_TOL {
            let u = -k.z1 / k.xz;
            let w = -(2.0 * k.xx * u + k.x1) / k.xz;
            if k.eval(u, w).abs() <= 1e-12 * (1.0 + u * u + w * w) {
                points.push([u, w]);
            }
        }
    }
    let error = |p: &[f64; 2]| (p[0] - ud).powi(2) + (p[1] - wd).powi(2);
    points.sort_by(|a, b| error(a).total_cmp(&error(b)));
    let mut kept: Vec<[f64; 2]> = Vec::new();
    for p in points {
        if kept.iter().all(|q| (p[0] - q[0]).hypot(p[1] - q[1]) > 1e-9) {
            kept.push(p);
        }
    }
    let sols = kept
        .iter()
        .map(|p| solution(robot, frame, mode, theta, p[0] * s, p[1] * s));
    equilibria(sols)
}

/// A point near the conic moved onto it by Newton steps along the gradient, if that works.
fn onto_conic(k: &Conic, mut p: [f64; 2]) -> Option<[f64; 2]> {
    for _ in 0..4 {
        let v = k.eval(p[0], p[1]);
        let g = k.gradient(p[0], p[1]);
        let gg = g[0] * g[0] + g[1] * g[1];
        if v == 0.0 || gg == 0.0 {
            break;
        }
        p = [p[0] - v * g[0] / gg, p[1] - v * g[1] / gg];
    }
    let ok = p.iter().all(|c| c.is_finite()) && k.eval(p[0], p[1]).abs() <= 1e-9;
    ok.then_some(p)
}

/// Value and derivative at `phi` of the real trigonometric polynomial
/// `sum_j c_j e^{i j phi}`, `j = -d..=d`.
fn trig_eval(c: &[Complex<f64>], phi: f64) -> (f64, f64) {
    let d = (c.len() - 1) / 2;
    let (mut f, mut df) = (0.0, 0.0);
    for (idx, cj) in c.iter().enumerate() {
        let j = idx as f64 - d as f64;
        let term = cj * Complex::from_polar(1.0, j * phi);
        f += term.re;
        df -= j * term.im;
    }
    (f, df)
}

/// Case 4: position assigned, one mode.
///
/// `p1(theta)` at the given `(x, z)` is a trigonometric polynomial of degree 2 (`p1` is
/// quadratic in `s_theta`, `c_theta`). We sample it on [`SAMPLES`] equispaced angles and take
/// its Fourier coefficients with the angle origin `theta0` moved so that `theta0 + pi` is the
/// sample where `|p1|` is largest; in `t = tan((theta - theta0) / 2)`, `(1 + t^2)^2 p1` is then a
/// quartic whose leading coefficient, `p1(theta0 + pi)`, is as far from zero as the samples
/// allow, so no root hides at `t = infinity` (`theta = theta0 + pi`). Real roots are refined by
/// Newton's method on the trigonometric form.
fn position(
    robot: &Robot,
    frame: &PlanarFrame,
    mode: Mode,
    x: f64,
    z: f64,
) -> Result<Vec<IgpSolution>, Error> {
    let s = scale(frame, &[x, z]);
    let (u, w) = (x / s, z / s);
    let step = TAU / SAMPLES as f64;
    let f = |theta: f64| p1_conic(frame, mode, theta, s).eval(u, w);
    let samples: Vec<f64> = (0..SAMPLES).map(|k| f(k as f64 * step)).collect();
    let kmax = (0..SAMPLES)
        .max_by(|&a, &b| samples[a].abs().total_cmp(&samples[b].abs()))
        .unwrap();
    if samples[kmax].abs() <= DEGENERATE_TOL {
        return Err(method_err(format!(
            "at G = ({x}, {z}) every orientation of mode {} is an equilibrium (p1 of eq. 26 \
             vanishes for every angle): the position does not determine the orientation",
            mode.name()
        ))
        .into());
    }
    let shift = (kmax + SAMPLES / 2) % SAMPLES;
    let theta0 = shift as f64 * step;
    let shifted: Vec<f64> = (0..SAMPLES)
        .map(|k| samples[(shift + k) % SAMPLES])
        .collect();
    let (coef, _) = fourier_coefficients(&shifted, 2);
    let quartic = trigonometric_to_tan_half(&coef);
    let mut angles: Vec<f64> = Vec::new();
    for t in roots(&quartic) {
        let phi = 2.0 * t.atan();
        if phi.im.abs() > REAL_TOL {
            continue;
        }
        let mut phi = phi.re;
        for _ in 0..4 {
            let (v, dv) = trig_eval(&coef, phi);
            let next = phi - v / dv;
            let better = trig_eval(&coef, next).0.abs() < v.abs(); // false for NaN too
            if !better {
                break;
            }
            phi = next;
        }
        let theta = (theta0 + phi).rem_euclid(TAU);
        let gap = |a: f64| (a - theta).rem_euclid(TAU).min((theta - a).rem_euclid(TAU));
        if angles.iter().all(|&a| gap(a) > 1e-9) {
            angles.push(theta);
        }
    }
    angles.sort_by(f64::total_cmp);
    let sols = angles
        .iter()
        .map(|&t| solution(robot, frame, mode, t, x, z));
    Ok(equilibria(sols))
}

/// The configuration `(mode, theta, x, z)` with its lengths, tensions and residual.
fn solution(
    robot: &Robot,
    frame: &PlanarFrame,
    mode: Mode,
    theta: f64,
    x: f64,
    z: f64,
) -> IgpSolution {
    let theta = theta.rem_euclid(TAU);
    let pose = frame.pose(mode, theta, x, z);
    let mut ws = Workspace::new();
    ws.set_pose(robot, &pose);
    let lengths = [ws.cables()[0].distance, ws.cables()[1].distance];
    ws.solve_tensions(robot, &[0, 1]);
    let st = ws.statics(robot);
    IgpSolution {
        mode,
        theta,
        x,
        z,
        pose,
        lengths,
        tensions: [st.tensions[0], st.tensions[1]],
        residual: st.relative_residual,
    }
}
