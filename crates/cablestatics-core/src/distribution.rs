//! Tension distributions of a statically indeterminate pose.
//!
//! When the wrenches of the taut cables are dependent (rank `r` below the number `t` of taut
//! cables), the equilibrium `W lambda = (g, 0)` leaves `d = t - r` multipliers free:
//! `lambda = lambda_0 + N y`, `N` a basis of `null(W)`. The admissible distributions are the
//! polytope `lambda >= 0`. Its vertices have `d` multipliers at zero, so they are found by trying
//! every choice of `d` cables (at most a few dozen for the robots of interest); the range of each
//! tension over the polytope is the range over its vertices, and the mean of the vertices is an
//! interior distribution (used for the stability test of such a pose, see [`crate::dgp`]).
//!
//! The polytope is bounded when every taut cable pulls the platform against gravity
//! (`s_i . k > 0`), the usual case of a suspended robot; otherwise the ranges are those of its
//! vertices.

use nalgebra::{DMatrix, DVector};

use crate::pose::Pose;
use crate::robot::Robot;
use crate::statics::Workspace;

/// Singular values below this fraction of the largest one make the wrenches dependent (the same
/// fraction as the rank decision of the statics).
const RANK_TOL: f64 = 1e-10;

/// The admissible tension distributions of a statically indeterminate pose.
#[derive(Debug, Clone, PartialEq)]
pub struct TensionRange {
    /// Taut cables, ascending.
    pub taut: Vec<usize>,
    /// Number of free multipliers `d`.
    pub free: usize,
    /// Smallest tension of every cable over the admissible distributions (0 for slack cables).
    pub low: Vec<f64>,
    /// Largest tension of every cable over the admissible distributions.
    pub high: Vec<f64>,
    /// Multipliers `lambda_i = tau_i / |s_i|` of the mean of the vertices (order of `taut`).
    pub mean_lambda: Vec<f64>,
    /// Number of vertices of the polytope.
    pub vertices: usize,
}

/// The admissible distributions of the taut cables `taut` (ascending) at `pose`; `None` when the
/// tensions are unique (independent wrenches) or when no distribution has every tension
/// nonnegative.
pub fn tension_range(robot: &Robot, pose: &Pose, taut: &[usize]) -> Option<TensionRange> {
    let t = taut.len();
    if t == 0 {
        return None;
    }
    let mut ws = Workspace::new();
    ws.set_pose(robot, pose);
    let l = robot.length_scale();
    // Padded with zero rows to at least `t` rows, so that the SVD has all `t` right singular
    // vectors.
    let rows = t.max(6);
    let w = DMatrix::from_fn(rows, t, |row, k| {
        let c = &ws.cables()[taut[k]];
        match row {
            0..=2 => c.s[row],
            3..=5 => c.r.cross(&c.s)[row - 3] / l,
            _ => 0.0,
        }
    });
    let g = robot.load();
    let mut rhs = DVector::zeros(rows);
    for a in 0..3 {
        rhs[a] = g[a];
    }
    let svd = nalgebra::SVD::try_new(
        w,
        true,
        true,
        crate::linalg::SVD_EPS,
        crate::linalg::DECOMPOSITION_ITERATIONS,
    )?;
    let (u, vt) = (svd.u.as_ref()?, svd.v_t.as_ref()?);
    let sigma = &svd.singular_values;
    let top = sigma.iter().copied().fold(0.0, f64::max);
    let rank = sigma.iter().filter(|&&s| s > RANK_TOL * top).count();
    if rank >= t {
        return None;
    }
    let free = t - rank;
    // Particular solution by the pseudo-inverse, and the null-space basis (the right singular
    // vectors of the zero singular values).
    let mut lambda0 = DVector::zeros(t);
    let order: Vec<usize> = {
        let mut o: Vec<usize> = (0..sigma.len()).collect();
        o.sort_by(|&a, &b| sigma[b].total_cmp(&sigma[a]));
        o
    };
    for &j in &order[..rank] {
        let coef = u.column(j).dot(&rhs) / sigma[j];
        lambda0 += vt.row(j).transpose() * coef;
    }
    let null_rows: Vec<DVector<f64>> = order[rank..]
        .iter()
        .map(|&j| vt.row(j).transpose())
        .collect();
    let n = DMatrix::from_columns(&null_rows);
    let scale = lambda0.amax().max(1e-300);
    let mut vertices: Vec<DVector<f64>> = Vec::new();
    for rows in combinations(t, free) {
        let a = DMatrix::from_fn(free, free, |i, j| n[(rows[i], j)]);
        let b = DVector::from_fn(free, |i, _| -lambda0[rows[i]]);
        let Some(y) = a.lu().solve(&b) else {
            continue;
        };
        let lambda = &lambda0 + &n * y;
        if lambda.iter().all(|&v| v >= -1e-9 * scale)
            && !vertices
                .iter()
                .any(|v| (v - &lambda).amax() <= 1e-9 * scale)
        {
            vertices.push(lambda.map(|v| v.max(0.0)));
        }
    }
    if vertices.is_empty() {
        return None;
    }
    let nc = robot.n_cables();
    let (mut low, mut high) = (vec![0.0; nc], vec![0.0; nc]);
    for (k, &i) in taut.iter().enumerate() {
        let d = ws.cables()[i].distance;
        let vals = vertices.iter().map(|v| v[k] * d);
        low[i] = vals.clone().fold(f64::INFINITY, f64::min);
        high[i] = vals.fold(f64::NEG_INFINITY, f64::max);
    }
    let mean = vertices.iter().fold(DVector::zeros(t), |acc, v| acc + v) / vertices.len() as f64;
    Some(TensionRange {
        taut: taut.to_vec(),
        free,
        low,
        high,
        mean_lambda: mean.iter().copied().collect(),
        vertices: vertices.len(),
    })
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

    /// A point mass hanging from three cables in one vertical plane: two symmetric slanted cables
    /// and a vertical one. One free multiplier; the vertical cable carries between 0 and Q.
    #[test]
    fn coplanar_point_mass_has_a_segment_of_distributions() {
        let c = |a: [f64; 3], l: f64| {
            Cable::new(
                format!("{a:?}"),
                Vector3::from(a),
                Vector3::zeros(),
                Some(l),
            )
        };
        let robot = Robot::new(
            "fan",
            vec![
                c([-1.0, 0.0, 0.0], 2f64.sqrt()),
                c([0.0, 0.0, 0.0], 1.0),
                c([1.0, 0.0, 0.0], 2f64.sqrt()),
            ],
            10.0,
            Vector3::z(),
            Vector3::zeros(),
        )
        .unwrap();
        let pose = Pose::new(Vector3::new(0.0, 0.0, 1.0), [1.0, 0.0, 0.0, 0.0]).unwrap();
        let r = tension_range(&robot, &pose, &[0, 1, 2]).unwrap();
        assert_eq!((r.free, r.vertices), (1, 2));
        assert!(r.low[1].abs() < 1e-9 && (r.high[1] - 10.0).abs() < 1e-9);
        // Slanted cables: 0 when the vertical one carries everything, Q / sqrt(2) otherwise.
        let half = 10.0 / 2f64.sqrt();
        assert!(r.low[0].abs() < 1e-9 && (r.high[0] - half).abs() < 1e-9);
        assert!((r.high[2] - half).abs() < 1e-9);
        // Two cables: the tensions are unique.
        assert!(tension_range(&robot, &pose, &[0, 2]).is_none());
    }
}
