//! Small dense linear algebra on the stack, sized for twists (at most 6 rows).
//!
//! Two routines are needed by statics and stability, and both must run millions of times a second
//! without allocating: a rank-revealing QR factorisation with column pivoting of a `rows x cols`
//! matrix (`rows <= 6`; it gives the least-squares tensions, the rank of the constraint Jacobian
//! and an orthonormal basis of its null space) and the eigenvalues of a small symmetric matrix
//! (cyclic Jacobi, accurate to machine precision relative to the matrix norm).

/// Maximum number of rows handled (the dimension of the twist space).
pub const MAX_ROWS: usize = 6;

/// A small symmetric or square matrix stored on the stack; only the leading `k x k` block is used.
pub type Small = [[f64; MAX_ROWS]; MAX_ROWS];

/// Householder QR with column pivoting: `A P = Q R`.
///
/// Columns are stored as `[f64; 6]`; only the first `rows` entries are used. The buffers are kept
/// between calls so that a reused factorisation does not allocate.
#[derive(Debug, Clone, Default)]
pub struct PivotedQr {
    rows: usize,
    /// Factored columns: R above the diagonal, Householder vectors on and below it.
    cols: Vec<[f64; MAX_ROWS]>,
    /// Householder vectors (full length, zero above their pivot row) and their `beta`.
    reflectors: [([f64; MAX_ROWS], f64); MAX_ROWS],
    n_reflectors: usize,
    diag: [f64; MAX_ROWS],
    perm: Vec<usize>,
    norms: Vec<f64>,
    rank: usize,
}

impl PivotedQr {
    /// An empty factorisation (call [`PivotedQr::factor`]).
    pub fn new() -> Self {
        Self::default()
    }

    /// Factor the matrix whose columns are `columns` (each of length `rows`).
    ///
    /// A pivot `|R_kk|` at or below `rank_tol * |R_00|` ends the factorisation: the numerical rank
    /// is the number of pivots above it.
    pub fn factor(&mut self, rows: usize, columns: &[[f64; MAX_ROWS]], rank_tol: f64) {
        assert!(rows <= MAX_ROWS);
        self.rows = rows;
        self.cols.clear();
        self.cols.extend_from_slice(columns);
        let ncols = columns.len();
        self.perm.clear();
        self.perm.extend(0..ncols);
        self.norms.clear();
        self.norms.resize(ncols, 0.0);
        self.n_reflectors = 0;
        self.rank = 0;
        let steps = rows.min(ncols);
        let mut first_pivot = 0.0;
        for p in 0..steps {
            for j in p..ncols {
                self.norms[j] = self.cols[j][p..rows].iter().map(|v| v * v).sum();
            }
            let (best, best_norm) = (p..ncols)
                .map(|j| (j, self.norms[j]))
                .fold((p, -1.0), |acc, x| if x.1 > acc.1 { x } else { acc });
            self.cols.swap(p, best);
            self.perm.swap(p, best);
            let alpha_mag = best_norm.sqrt();
            if p == 0 {
                first_pivot = alpha_mag;
            }
            if alpha_mag.is_nan() || alpha_mag <= rank_tol * first_pivot || alpha_mag == 0.0 {
                break;
            }
            let x0 = self.cols[p][p];
            let alpha = if x0 >= 0.0 { -alpha_mag } else { alpha_mag };
            let mut v = [0.0; MAX_ROWS];
            v[p..rows].copy_from_slice(&self.cols[p][p..rows]);
            v[p] -= alpha;
            let vv: f64 = v[p..rows].iter().map(|c| c * c).sum();
            let beta = if vv > 0.0 { 2.0 / vv } else { 0.0 };
            for j in p + 1..ncols {
                let col = &mut self.cols[j];
                let d: f64 = (p..rows).map(|r| v[r] * col[r]).sum::<f64>() * beta;
                for r in p..rows {
                    col[r] -= d * v[r];
                }
            }
            self.cols[p][p] = alpha;
            for r in p + 1..rows {
                self.cols[p][r] = 0.0;
            }
            self.diag[p] = alpha;
            self.reflectors[p] = (v, beta);
            self.n_reflectors = p + 1;
            self.rank = p + 1;
        }
    }

    /// Numerical rank.
    pub fn rank(&self) -> usize {
        self.rank
    }

    /// Apply `Q^T` to a vector of length `rows`, in place.
    pub fn apply_qt(&self, y: &mut [f64; MAX_ROWS]) {
        for (v, beta) in &self.reflectors[..self.n_reflectors] {
            let d: f64 = (0..self.rows).map(|r| v[r] * y[r]).sum::<f64>() * beta;
            for r in 0..self.rows {
                y[r] -= d * v[r];
            }
        }
    }

    /// Apply `Q` to a vector of length `rows`, in place.
    pub fn apply_q(&self, y: &mut [f64; MAX_ROWS]) {
        for (v, beta) in self.reflectors[..self.n_reflectors].iter().rev() {
            let d: f64 = (0..self.rows).map(|r| v[r] * y[r]).sum::<f64>() * beta;
            for r in 0..self.rows {
                y[r] -= d * v[r];
            }
        }
    }

    /// Column `j` of `Q` (`j < rows`).
    pub fn q_column(&self, j: usize) -> [f64; MAX_ROWS] {
        let mut e = [0.0; MAX_ROWS];
        e[j] = 1.0;
        self.apply_q(&mut e);
        e
    }

    /// A least-squares solution of `A x = b`: the basic solution with the free variables of a
    /// rank-deficient `A` set to zero. `x` has one entry per column.
    pub fn solve_least_squares(&self, b: &[f64; MAX_ROWS], x: &mut Vec<f64>) {
        let mut y = *b;
        self.apply_qt(&mut y);
        let k = self.rank;
        let mut z = [0.0; MAX_ROWS];
        for i in (0..k).rev() {
            let mut acc = y[i];
            for (j, zj) in z.iter().enumerate().take(k).skip(i + 1) {
                acc -= self.cols[j][i] * zj;
            }
            z[i] = acc / self.diag[i];
        }
        x.clear();
        x.resize(self.cols.len(), 0.0);
        for i in 0..k {
            x[self.perm[i]] = z[i];
        }
    }
}

/// Eigenvalues of the leading `k x k` block of a symmetric matrix, ascending, by cyclic Jacobi.
#[allow(clippy::needless_range_loop)] // index notation follows the textbook rotation formulas
pub fn symmetric_eigenvalues(a: &Small, k: usize) -> [f64; MAX_ROWS] {
    let mut m = *a;
    let total: f64 = (0..k)
        .flat_map(|i| (0..k).map(move |j| (i, j)))
        .map(|(i, j)| m[i][j] * m[i][j])
        .sum();
    for _sweep in 0..60 {
        let off: f64 = (0..k)
            .flat_map(|i| (i + 1..k).map(move |j| (i, j)))
            .map(|(i, j)| m[i][j] * m[i][j])
            .sum();
        // Off-diagonal mass below (1e-15)^2 of the total: the diagonal holds the eigenvalues to
        // machine precision (the error is quadratic in the off-diagonal part).
        if off <= 1e-30 * total || off == 0.0 {
            break;
        }
        for p in 0..k {
            for q in p + 1..k {
                let apq = m[p][q];
                if apq * apq <= 1e-34 * total {
                    continue;
                }
                let theta = (m[q][q] - m[p][p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for r in 0..k {
                    let arp = m[r][p];
                    let arq = m[r][q];
                    m[r][p] = c * arp - s * arq;
                    m[r][q] = s * arp + c * arq;
                }
                for r in 0..k {
                    let apr = m[p][r];
                    let aqr = m[q][r];
                    m[p][r] = c * apr - s * aqr;
                    m[q][r] = s * apr + c * aqr;
                }
                m[p][q] = 0.0;
                m[q][p] = 0.0;
            }
        }
    }
    let mut ev = [0.0; MAX_ROWS];
    for (i, e) in ev.iter_mut().enumerate().take(k) {
        *e = m[i][i];
    }
    ev[..k].sort_by(|x, y| x.total_cmp(y));
    ev
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn least_squares_and_null_space() {
        // A 6x3 matrix of rank 3; columns are generic.
        let cols = [
            [1.0, 2.0, 0.5, -1.0, 0.0, 3.0],
            [0.0, 1.0, -2.0, 1.0, 4.0, 1.0],
            [2.0, -1.0, 1.0, 0.0, 1.0, -1.0],
        ];
        let x_true = [0.3, -1.2, 2.0];
        let mut b = [0.0; 6];
        for (c, x) in cols.iter().zip(x_true) {
            for r in 0..6 {
                b[r] += c[r] * x;
            }
        }
        let mut qr = PivotedQr::new();
        qr.factor(6, &cols, 1e-12);
        assert_eq!(qr.rank(), 3);
        let mut x = Vec::new();
        qr.solve_least_squares(&b, &mut x);
        for (a, e) in x.iter().zip(x_true) {
            assert!((a - e).abs() < 1e-12);
        }
        // The last three columns of Q are orthogonal to every column of A.
        for j in 3..6 {
            let q = qr.q_column(j);
            for c in &cols {
                let d: f64 = (0..6).map(|r| q[r] * c[r]).sum();
                assert!(d.abs() < 1e-12);
            }
        }
    }

    #[test]
    fn rank_deficient() {
        let cols = [[1.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 1.0, 0.0]].map(|c| {
            let mut f = [0.0; 6];
            f[..3].copy_from_slice(&c);
            f
        });
        let mut qr = PivotedQr::new();
        qr.factor(3, &cols, 1e-12);
        assert_eq!(qr.rank(), 2);
    }

    #[test]
    fn jacobi_eigenvalues() {
        let mut a: Small = [[0.0; 6]; 6];
        let vals = [[4.0, 1.0, 0.5], [1.0, -2.0, 0.3], [0.5, 0.3, 1.0]];
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] = vals[i][j];
            }
        }
        let ev = symmetric_eigenvalues(&a, 3);
        let trace: f64 = ev[..3].iter().sum();
        assert!((trace - 3.0).abs() < 1e-12);
        // Characteristic polynomial vanishes at each eigenvalue.
        for &l in &ev[..3] {
            let m =
                nalgebra::Matrix3::new(4.0 - l, 1.0, 0.5, 1.0, -2.0 - l, 0.3, 0.5, 0.3, 1.0 - l);
            assert!(m.determinant().abs() < 1e-10);
        }
        assert!(ev[0] < ev[1] && ev[1] < ev[2]);
    }
}
