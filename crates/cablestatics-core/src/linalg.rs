//! Small dense linear algebra on the stack, sized for twists (at most 6 rows).
//!
//! Two routines are needed by statics and stability, and both must run millions of times a second
//! without allocating: a rank-revealing QR factorisation with column pivoting of a `rows x cols`
//! matrix (`rows <= 6`; it gives the least-squares tensions, the rank of the constraint Jacobian
//! and an orthonormal basis of its null space) and the eigenvalues of a small symmetric matrix
//! (cyclic Jacobi, accurate to machine precision relative to the matrix norm).
//!
//! It also names the complex scalar and vector types of the polynomial systems and of the
//! generic path tracker ([`C64`], [`CVector3`]).

use nalgebra::{Complex, Vector3};

/// Complex double: the scalar of the polynomial systems, their homotopies and the tracker.
pub type C64 = Complex<f64>;
/// Complex 3-vector.
pub type CVector3 = Vector3<C64>;

/// Maximum number of rows handled (the dimension of the twist space).
pub const MAX_ROWS: usize = 6;

/// Iteration budget of every nalgebra SVD and symmetric eigen-decomposition in the crate
/// (`try_new` with this budget, never the unbounded `new`). These iterations converge in a few
/// dozen sweeps on the small matrices used here; an unbounded QR iteration was seen to cycle
/// forever on a companion matrix ([`crate::poly::roots`]), so no decomposition is left without
/// a bound: when the budget runs out the caller treats the matrix as unusable (a failed
/// Newton step, an infinite condition number) instead of hanging.
pub const DECOMPOSITION_ITERATIONS: usize = 10_000;

/// Convergence tolerance of those SVDs: nalgebra's own default (`5 eps`), which the unbounded
/// `svd()` uses, so that bounding the iteration changes nothing else.
pub const SVD_EPS: f64 = 5.0 * f64::EPSILON;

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

/// Eigenvalues of the leading `k x k` block of a symmetric matrix, ascending.
///
/// Orders 1 and 2 are solved in closed form and order 3 by the trigonometric solution of the
/// characteristic cubic when its roots are well separated; otherwise, and for orders 4 to 6,
/// by cyclic Jacobi ([`jacobi_eigenvalues`]).
pub fn symmetric_eigenvalues(a: &Small, k: usize) -> [f64; MAX_ROWS] {
    let mut ev = [0.0; MAX_ROWS];
    match k {
        0 => {}
        1 => ev[0] = a[0][0],
        2 => {
            let mean = 0.5 * (a[0][0] + a[1][1]);
            let half = 0.5 * (a[0][0] - a[1][1]);
            let rad = half.hypot(a[0][1]);
            ev[0] = mean - rad;
            ev[1] = mean + rad;
        }
        3 => match trigonometric_eigenvalues(a) {
            Some(e) => ev[..3].copy_from_slice(&e),
            None => return jacobi_eigenvalues(a, 3),
        },
        _ => return jacobi_eigenvalues(a, k),
    }
    ev
}

/// Eigenvalues of a symmetric 3x3 matrix from the trigonometric solution of its characteristic
/// cubic, ascending; `None` when two roots are so close that the arc cosine is ill-conditioned.
fn trigonometric_eigenvalues(a: &Small) -> Option<[f64; 3]> {
    let q = (a[0][0] + a[1][1] + a[2][2]) / 3.0;
    let (b00, b11, b22) = (a[0][0] - q, a[1][1] - q, a[2][2] - q);
    let (b01, b02, b12) = (a[0][1], a[0][2], a[1][2]);
    let p2 = (b00 * b00 + b11 * b11 + b22 * b22 + 2.0 * (b01 * b01 + b02 * b02 + b12 * b12)) / 6.0;
    if p2 == 0.0 {
        return Some([q; 3]);
    }
    let p = p2.sqrt();
    let det = b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02)
        + b02 * (b01 * b12 - b11 * b02);
    let r = det / (2.0 * p2 * p);
    // d acos(r) / dr = 1 / sqrt(1 - r^2): keep it below about 700.
    if r.abs() > 1.0 - 1e-6 {
        return None;
    }
    let phi = r.acos() / 3.0;
    let hi = q + 2.0 * p * phi.cos();
    let lo = q + 2.0 * p * (phi + 2.0 * std::f64::consts::FRAC_PI_3).cos();
    let mid = 3.0 * q - hi - lo;
    Some([lo, mid, hi])
}

/// Eigenvalues of the leading `k x k` block of a symmetric matrix, ascending, by cyclic Jacobi.
///
/// Each rotation zeroes one off-diagonal pair and updates the rest of rows and columns `p`, `q`
/// (the diagonal by the stable formulas `a_pp - t a_pq`, `a_qq + t a_pq`). Sweeps stop when the
/// off-diagonal part has Frobenius norm below `1e-12 ||A||_F`: by Weyl's inequality the diagonal
/// is then within that of the eigenvalues (in practice far closer, the convergence being
/// quadratic), four orders of magnitude below the smallest zero threshold in use.
#[allow(clippy::needless_range_loop)] // index notation follows the textbook rotation formulas
pub fn jacobi_eigenvalues(a: &Small, k: usize) -> [f64; MAX_ROWS] {
    let mut m = *a;
    let mut total = 0.0;
    for i in 0..k {
        for j in 0..k {
            total += m[i][j] * m[i][j];
        }
    }
    for _sweep in 0..60 {
        let mut off = 0.0;
        for i in 0..k {
            for j in i + 1..k {
                off += m[i][j] * m[i][j];
            }
        }
        if off <= 1e-24 * total {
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
                m[p][p] -= t * apq;
                m[q][q] += t * apq;
                m[p][q] = 0.0;
                m[q][p] = 0.0;
                for r in 0..k {
                    if r == p || r == q {
                        continue;
                    }
                    let arp = m[r][p];
                    let arq = m[r][q];
                    let np = c * arp - s * arq;
                    let nq = s * arp + c * arq;
                    m[r][p] = np;
                    m[p][r] = np;
                    m[r][q] = nq;
                    m[q][r] = nq;
                }
            }
        }
    }
    let mut ev = [0.0; MAX_ROWS];
    for i in 0..k {
        ev[i] = m[i][i];
    }
    ev[..k].sort_by(|x, y| x.total_cmp(y));
    ev
}

#[cfg(test)]
#[allow(clippy::needless_range_loop)]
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
    fn eigenvalues_of_a_3x3() {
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
        let jac = jacobi_eigenvalues(&a, 3);
        for i in 0..3 {
            assert!((jac[i] - ev[i]).abs() < 1e-12);
        }
    }

    #[test]
    fn closed_forms_agree_with_jacobi_including_near_repeated_roots() {
        let mut state: u64 = 7;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((state >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for case in 0..2000 {
            let k = 2 + case % 2;
            let mut a: Small = [[0.0; 6]; 6];
            for i in 0..k {
                for j in i..k {
                    let v = next();
                    a[i][j] = v;
                    a[j][i] = v;
                }
            }
            if case % 5 == 0 {
                // Nearly repeated roots: a multiple of the identity plus a tiny perturbation.
                for i in 0..k {
                    for j in 0..k {
                        a[i][j] = if i == j { 2.0 } else { 0.0 } + 1e-9 * a[i][j];
                    }
                }
            }
            let fast = symmetric_eigenvalues(&a, k);
            let slow = jacobi_eigenvalues(&a, k);
            for i in 0..k {
                assert!(
                    (fast[i] - slow[i]).abs() < 1e-12,
                    "case {case}: {fast:?} {slow:?}"
                );
            }
        }
    }
}
