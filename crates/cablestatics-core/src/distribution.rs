//! Tension distributions of a statically indeterminate pose, and their stability.
//!
//! When the wrenches of the `t` taut cables are dependent (rank `r < t`), the equilibrium
//! `W lambda = (g, 0)` leaves `d = t - r` multipliers free. The **admissible distributions** are
//! its solutions with every `lambda_i >= 0`: a convex polytope of dimension at most `d`.
//!
//! **Vertices.** A vertex is a basic solution: `r` cables with independent wrenches (a *basis*)
//! carry the load and the others carry nothing. Every basis is tried: its square system is solved
//! by the pivoted QR factorisation of the statics ([`crate::linalg::PivotedQr`]), and the
//! solution is a vertex when it balances the load and no multiplier is negative. A degenerate
//! vertex, where more multipliers vanish than the `d` free ones (the square platform hanging
//! level: two zero tensions out of four with `d = 1`), is the solution of several bases and is kept
//! once. Enumerating bases needs no basis of `null(W)`: each vertex comes from a well-conditioned
//! square solve, exact to round-off, whatever the degeneracy. (A singular value decomposition of
//! `W` is avoided on purpose: nalgebra's returned a factorisation with a reconstruction error of
//! 0.2 on the square platform's 6 x 4 wrench matrix, which put the tensions 1 % off.)
//!
//! **Range.** The polytope is the convex hull of its vertices plus its recession cone
//! `{W mu = 0, mu >= 0}`, whose extreme rays are the basic solutions of the homogeneous system (a
//! basis and one more cable), found the same way. A cable that grows along a ray has no upper
//! bound (`f64::INFINITY`). A suspended robot whose taut cables all pull the platform against
//! gravity has no ray: the polytope is bounded and each tension ranges over its vertices.
//!
//! **Listed distribution.** The mean of the vertices: admissible (a convex combination of
//! admissible distributions), and balanced to round-off because every vertex is.
//!
//! **Stability.** The constraints of the stability test are the taut cables that carry a tension
//! in some admissible distribution ([`TensionRange::loaded`]); a cable at its length with zero
//! tension in every one adds no constraint (see [`crate::check()`]). With a fixed basis `N` of the
//! motions those cables allow, the pseudo-Hessian of eq. 18, hence `H_r = N^T H N`, is linear in
//! the multipliers: if `H_r` is positive definite at every vertex, it is at every admissible
//! distribution (a convex combination of positive definite matrices). One admissible
//! distribution with `H_r` positive definite already proves a strict minimum of the potential
//! energy among the motions that keep the loaded cables at their lengths, whichever distribution
//! the cables really take: [`TensionRange::stable`] says for which ones that was found.

use crate::linalg::{PivotedQr, MAX_ROWS};
use crate::pose::Pose;
use crate::robot::Robot;
use crate::stability::StabilityClass;
use crate::statics::{Workspace, RANK_TOL};
use crate::tolerance::Tolerances;

/// Tensions below this times the weight at a vertex are round-off of a zero: set to zero.
const ROUND_OFF: f64 = 1e-12;
/// A basic solution that leaves more than this fraction of the weight unbalanced does not solve
/// the equilibrium (its basis does not span the load).
const BALANCE_TOL: f64 = 1e-9;
/// Tensions above `-ZERO_TOL` times the weight count as nonnegative (round-off), and two
/// distributions whose tensions agree to this times the weight are one.
const ZERO_TOL: f64 = 1e-9;

/// For which admissible tension distributions the reduced Hessian is positive definite.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StableDistributions {
    /// At every vertex of the polytope, hence at every admissible distribution.
    Every,
    /// At some vertex or at the listed (mean) distribution, not at every vertex.
    Some,
    /// At no vertex and not at the listed distribution.
    None,
}

impl StableDistributions {
    /// `every`, `some` or `none`.
    pub fn name(self) -> &'static str {
        match self {
            StableDistributions::Every => "every",
            StableDistributions::Some => "some",
            StableDistributions::None => "none",
        }
    }
}

/// The admissible tension distributions of a statically indeterminate pose.
#[derive(Debug, Clone, PartialEq)]
pub struct TensionRange {
    /// Taut cables, ascending.
    pub taut: Vec<usize>,
    /// Number of free multipliers `d` (taut cables minus the rank of their wrenches).
    pub free: usize,
    /// Smallest tension of every cable over the admissible distributions (0 for slack cables).
    pub low: Vec<f64>,
    /// Largest tension of every cable over the admissible distributions (`f64::INFINITY` when
    /// unbounded, 0 for slack cables).
    pub high: Vec<f64>,
    /// The vertices of the polytope: the tension of every cable (0 for slack ones) at each.
    pub vertices: Vec<Vec<f64>>,
    /// Multipliers `lambda_i = tau_i / |s_i|` of the mean of the vertices (order of `taut`): the
    /// listed distribution.
    pub mean_lambda: Vec<f64>,
    /// Whether the polytope is bounded (it has no ray).
    pub bounded: bool,
    /// Taut cables with a tension above `Tolerances::tension * Q` in some admissible
    /// distribution: the constraints of the stability test. The others are at their length with
    /// no tension in every distribution.
    pub loaded: Vec<usize>,
    /// The class of the reduced Hessian at each vertex (order of `vertices`).
    pub vertex_classes: Vec<StabilityClass>,
    /// The class at the listed (mean) distribution.
    pub mean_class: StabilityClass,
    /// For which distributions the reduced Hessian was found positive definite (or rigid).
    pub stable: StableDistributions,
}

impl TensionRange {
    /// The tension of every cable at the listed (mean) distribution.
    pub fn mean_tensions(&self) -> Vec<f64> {
        let n = self.low.len();
        let count = self.vertices.len().max(1) as f64;
        (0..n)
            .map(|i| self.vertices.iter().map(|v| v[i]).sum::<f64>() / count)
            .collect()
    }
}

/// The admissible distributions of the taut cables `taut` (ascending, distinct) at `pose`, with
/// the stability class at each vertex; `None` when the tensions are unique (independent
/// wrenches, by the rank decision of the statics) or when no distribution has every tension
/// nonnegative.
///
/// ```
/// use cablestatics_core::{tension_range, Cable, Pose, Robot, Tolerances};
/// use nalgebra::Vector3;
/// // A point mass under three anchors on a line: the middle cable vertical, the others at 45
/// // degrees. One free multiplier: the vertical cable carries anywhere between 0 and Q.
/// let c = |x: f64, l: f64| Cable::new(format!("{x}"), Vector3::new(x, 0.0, 0.0),
///                                     Vector3::zeros(), Some(l));
/// let robot = Robot::new("fan", vec![c(-1.0, 2f64.sqrt()), c(0.0, 1.0), c(1.0, 2f64.sqrt())],
///                        10.0, Vector3::z(), Vector3::zeros()).unwrap();
/// let pose = Pose::new(Vector3::new(0.0, 0.0, 1.0), [1.0, 0.0, 0.0, 0.0]).unwrap();
/// let r = tension_range(&robot, &pose, &[0, 1, 2], &Tolerances::default()).unwrap();
/// assert_eq!((r.free, r.vertices.len()), (1, 2));
/// assert!(r.low[1].abs() < 1e-12 && (r.high[1] - 10.0).abs() < 1e-12);
/// ```
pub fn tension_range(
    robot: &Robot,
    pose: &Pose,
    taut: &[usize],
    tol: &Tolerances,
) -> Option<TensionRange> {
    let t = taut.len();
    if t == 0 {
        return None;
    }
    let mut ws = Workspace::new();
    ws.set_pose(robot, pose);
    ws.solve_tensions(robot, taut);
    let rank = ws.qr.rank();
    if rank >= t {
        return None;
    }
    let columns = ws.columns.clone();
    let distance: Vec<f64> = taut.iter().map(|&i| ws.cables()[i].distance).collect();
    let q = robot.weight();
    let g = robot.load();
    let load = [g[0], g[1], g[2], 0.0, 0.0, 0.0];
    let bases = Bases::new(&columns, rank);

    let mut vertices: Vec<Vec<f64>> = Vec::new();
    for (basis, lambda_b) in bases.solutions(&load) {
        let mut lambda = vec![0.0; t];
        for (&k, &v) in basis.iter().zip(&lambda_b) {
            lambda[k] = v;
        }
        if imbalance(&columns, &lambda, &load) > BALANCE_TOL * q {
            continue;
        }
        if (0..t).any(|k| lambda[k] * distance[k] < -ZERO_TOL * q) {
            continue;
        }
        // Round-off: a basic multiplier of a degenerate vertex comes out as +-1e-16.
        for (v, d) in lambda.iter_mut().zip(&distance) {
            if *v * d <= ROUND_OFF * q {
                *v = 0.0;
            }
        }
        let same =
            |v: &Vec<f64>| (0..t).all(|k| (v[k] - lambda[k]).abs() * distance[k] <= ZERO_TOL * q);
        if !vertices.iter().any(same) {
            vertices.push(lambda);
        }
    }
    if vertices.is_empty() {
        return None;
    }
    let rays = bases.rays(&columns);

    let n = robot.n_cables();
    let (mut low, mut high) = (vec![0.0; n], vec![0.0; n]);
    let mut tensions = vec![vec![0.0; n]; vertices.len()];
    for (k, &i) in taut.iter().enumerate() {
        for (v, lambda) in vertices.iter().enumerate() {
            tensions[v][i] = lambda[k] * distance[k];
        }
        low[i] = tensions.iter().map(|v| v[i]).fold(f64::INFINITY, f64::min);
        high[i] = tensions
            .iter()
            .map(|v| v[i])
            .fold(f64::NEG_INFINITY, f64::max);
        if rays.iter().any(|mu| mu[k] > ZERO_TOL) {
            high[i] = f64::INFINITY;
        }
    }
    let count = vertices.len() as f64;
    let mean_lambda: Vec<f64> = (0..t)
        .map(|k| vertices.iter().map(|v| v[k]).sum::<f64>() / count)
        .collect();
    let loaded: Vec<usize> = taut
        .iter()
        .copied()
        .filter(|&i| high[i] > tol.tension * q)
        .collect();
    let mut class_at = |lambda: &[f64]| class_with(robot, &mut ws, taut, &loaded, lambda, tol);
    let vertex_classes: Vec<StabilityClass> = vertices.iter().map(|v| class_at(v)).collect();
    let mean_class = class_at(&mean_lambda);
    let stable = if vertex_classes.iter().all(|c| c.is_stable()) {
        StableDistributions::Every
    } else if mean_class.is_stable() || vertex_classes.iter().any(|c| c.is_stable()) {
        StableDistributions::Some
    } else {
        StableDistributions::None
    };
    Some(TensionRange {
        taut: taut.to_vec(),
        free: t - rank,
        low,
        high,
        vertices: tensions,
        mean_lambda,
        bounded: rays.is_empty(),
        loaded,
        vertex_classes,
        mean_class,
        stable,
    })
}

/// The class of the reduced Hessian at `ws`'s pose with the cables `loaded` (a subset of
/// `taut`) as constraints and the multipliers `lambda` of `taut` (those of `loaded` kept).
fn class_with(
    robot: &Robot,
    ws: &mut Workspace,
    taut: &[usize],
    loaded: &[usize],
    lambda: &[f64],
    tol: &Tolerances,
) -> StabilityClass {
    let kept: Vec<f64> = taut
        .iter()
        .zip(lambda)
        .filter(|(i, _)| loaded.contains(i))
        .map(|(_, &v)| v)
        .collect();
    ws.solve_tensions(robot, loaded);
    ws.set_multipliers(robot, &kept);
    ws.spatial_definiteness(tol.eigenvalue).class
}

/// `max |W lambda - load|` over the six rows (force, and moment divided by the length scale).
fn imbalance(columns: &[[f64; MAX_ROWS]], lambda: &[f64], load: &[f64; MAX_ROWS]) -> f64 {
    (0..MAX_ROWS)
        .map(|row| {
            let w: f64 = columns.iter().zip(lambda).map(|(c, l)| c[row] * l).sum();
            (w - load[row]).abs()
        })
        .fold(0.0, f64::max)
}

/// The bases of a set of wrench columns: every choice of `rank` columns with independent
/// wrenches, each with its pivoted QR factorisation.
struct Bases {
    /// Each basis (column indices, ascending) and its factorisation.
    factored: Vec<(Vec<usize>, PivotedQr)>,
}

impl Bases {
    fn new(columns: &[[f64; MAX_ROWS]], rank: usize) -> Bases {
        let mut factored = Vec::new();
        for basis in combinations(columns.len(), rank) {
            let cols: Vec<[f64; MAX_ROWS]> = basis.iter().map(|&k| columns[k]).collect();
            let mut qr = PivotedQr::new();
            qr.factor(MAX_ROWS, &cols, RANK_TOL);
            if qr.rank() == rank {
                factored.push((basis, qr));
            }
        }
        Bases { factored }
    }

    /// The solution of every basis for the right-hand side `rhs`, with the basis.
    fn solutions<'a>(
        &'a self,
        rhs: &'a [f64; MAX_ROWS],
    ) -> impl Iterator<Item = (&'a [usize], Vec<f64>)> + 'a {
        self.factored.iter().map(move |(basis, qr)| {
            let mut x = Vec::new();
            qr.solve_least_squares(rhs, &mut x);
            (basis.as_slice(), x)
        })
    }

    /// The extreme rays of `{W mu = 0, mu >= 0}`, each scaled to a largest entry of 1: for a
    /// basis and a column `j` outside it, `mu_j = 1` and the basis solves `W_B mu_B = -w_j`.
    fn rays(&self, columns: &[[f64; MAX_ROWS]]) -> Vec<Vec<f64>> {
        let t = columns.len();
        let mut rays: Vec<Vec<f64>> = Vec::new();
        for (basis, qr) in &self.factored {
            for j in (0..t).filter(|j| !basis.contains(j)) {
                let rhs = columns[j].map(|v| -v);
                let mut x = Vec::new();
                qr.solve_least_squares(&rhs, &mut x);
                let mut mu = vec![0.0; t];
                mu[j] = 1.0;
                for (&k, &v) in basis.iter().zip(&x) {
                    mu[k] = v;
                }
                let size = columns[j].iter().fold(0.0f64, |m, v| m.max(v.abs()));
                if imbalance(columns, &mu, &[0.0; MAX_ROWS]) > BALANCE_TOL * size.max(1e-300) {
                    continue;
                }
                let top = mu.iter().fold(0.0f64, |m, v| m.max(v.abs()));
                let mu: Vec<f64> = mu.iter().map(|v| v / top).collect();
                if mu.iter().all(|&v| v >= -ZERO_TOL) {
                    rays.push(mu);
                }
            }
        }
        rays
    }
}

/// The subsets of `0..n` of size `k`, in lexicographic order.
pub(crate) fn combinations(n: usize, k: usize) -> Vec<Vec<usize>> {
    let mut out = Vec::new();
    if k > n {
        return out;
    }
    let mut cur: Vec<usize> = (0..k).collect();
    loop {
        out.push(cur.clone());
        let mut j = k;
        while j > 0 && cur[j - 1] == n - k + j - 1 {
            j -= 1;
        }
        if j == 0 {
            return out;
        }
        cur[j - 1] += 1;
        for i in j..k {
            cur[i] = cur[i - 1] + 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Cable;
    use nalgebra::Vector3;

    #[test]
    fn combinations_are_all_subsets() {
        assert_eq!(combinations(4, 2).len(), 6);
        assert_eq!(combinations(8, 6).len(), 28);
        assert_eq!(combinations(3, 3), vec![vec![0, 1, 2]]);
        assert!(combinations(2, 3).is_empty());
        assert_eq!(combinations(3, 0), vec![Vec::<usize>::new()]);
    }

    fn point_mass(anchors: &[[f64; 3]], g: Vector3<f64>) -> Robot {
        let cables = anchors
            .iter()
            .enumerate()
            .map(|(i, a)| {
                let l = (g - Vector3::from(*a)).norm();
                Cable::new(format!("{i}"), Vector3::from(*a), Vector3::zeros(), Some(l))
            })
            .collect();
        Robot::new("point", cables, 10.0, Vector3::z(), Vector3::zeros()).unwrap()
    }

    /// A point mass hanging from three cables in one vertical plane: two symmetric slanted cables
    /// and a vertical one. One free multiplier; the vertical cable carries between 0 and Q.
    #[test]
    fn coplanar_point_mass_has_a_segment_of_distributions() {
        let robot = point_mass(
            &[[-1.0, 0.0, 0.0], [0.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
            Vector3::new(0.0, 0.0, 1.0),
        );
        let pose = Pose::new(Vector3::new(0.0, 0.0, 1.0), [1.0, 0.0, 0.0, 0.0]).unwrap();
        let tol = Tolerances::default();
        let r = tension_range(&robot, &pose, &[0, 1, 2], &tol).unwrap();
        assert_eq!((r.free, r.vertices.len()), (1, 2));
        assert!(r.bounded);
        assert!(r.low[1].abs() < 1e-12 && (r.high[1] - 10.0).abs() < 1e-12);
        // Slanted cables: 0 when the vertical one carries everything, Q / sqrt(2) otherwise.
        let half = 10.0 / 2f64.sqrt();
        assert!(r.low[0].abs() < 1e-12 && (r.high[0] - half).abs() < 1e-12);
        assert!((r.high[2] - half).abs() < 1e-12);
        // Two cables: the tensions are unique.
        assert!(tension_range(&robot, &pose, &[0, 2], &tol).is_none());
    }

    /// Cables pulling against each other (two horizontal, opposite) admit any added pretension:
    /// the polytope has a ray, and their tensions no upper bound.
    #[test]
    fn opposed_horizontal_cables_make_an_unbounded_polytope() {
        let robot = point_mass(
            &[[-1.0, 0.0, 1.0], [0.0, 0.0, 0.0], [1.0, 0.0, 1.0]],
            Vector3::new(0.0, 0.0, 1.0),
        );
        let pose = Pose::new(Vector3::new(0.0, 0.0, 1.0), [1.0, 0.0, 0.0, 0.0]).unwrap();
        let r = tension_range(&robot, &pose, &[0, 1, 2], &Tolerances::default()).unwrap();
        assert!(!r.bounded);
        assert_eq!(r.vertices.len(), 1);
        assert!(r.high[0].is_infinite() && r.high[2].is_infinite());
        assert!((r.low[1] - 10.0).abs() < 1e-12 && (r.high[1] - 10.0).abs() < 1e-12);
    }
}
