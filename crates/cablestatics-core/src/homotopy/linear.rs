//! Dense complex LU factorisation with partial pivoting, kept so that one factorisation serves
//! several right-hand sides (the simplified Newton corrector and the path tangent of a step).

use nalgebra::DMatrix;

use crate::linalg::C64;

/// An LU factorisation `P A = L U` of a square complex matrix, factored in place.
#[derive(Debug, Clone)]
pub struct Lu {
    /// `L` (unit diagonal, below) and `U` (on and above the diagonal), column-major.
    factors: DMatrix<C64>,
    /// Row exchanged with row `k` at elimination step `k`.
    pivots: Vec<usize>,
    /// Reciprocals of the diagonal of `U`.
    inv_diag: Vec<C64>,
}

impl Lu {
    /// Workspace for `n x n` matrices.
    pub fn new(n: usize) -> Lu {
        Lu {
            factors: DMatrix::zeros(n, n),
            pivots: vec![0; n],
            inv_diag: vec![C64::new(0.0, 0.0); n],
        }
    }

    /// The matrix to factor: fill it, then call [`Lu::factor`].
    pub fn matrix_mut(&mut self) -> &mut DMatrix<C64> {
        &mut self.factors
    }

    /// Factor the matrix held in place. Returns `false` if a pivot is zero or not finite (the
    /// factors are then unusable).
    pub fn factor(&mut self) -> bool {
        let n = self.pivots.len();
        let data = self.factors.as_mut_slice();
        for k in 0..n {
            let col_k = k * n;
            let mut piv = k;
            let mut best = data[col_k + k].norm_sqr();
            for i in k + 1..n {
                let v = data[col_k + i].norm_sqr();
                if v > best {
                    best = v;
                    piv = i;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return false;
            }
            self.pivots[k] = piv;
            if piv != k {
                for j in 0..n {
                    data.swap(j * n + k, j * n + piv);
                }
            }
            let inv = C64::new(1.0, 0.0) / data[col_k + k];
            self.inv_diag[k] = inv;
            for i in k + 1..n {
                data[col_k + i] *= inv;
            }
            let (left, right) = data.split_at_mut((k + 1) * n);
            let multipliers = &left[col_k + k + 1..col_k + n];
            for j in k + 1..n {
                let col = &mut right[(j - k - 1) * n..(j - k) * n];
                let akj = col[k];
                if akj == C64::new(0.0, 0.0) {
                    continue;
                }
                for (x, l) in col[k + 1..].iter_mut().zip(multipliers) {
                    *x -= l * akj;
                }
            }
        }
        true
    }

    /// Overwrite `b` with the solution `y` of `A y = b`.
    pub fn solve(&self, b: &mut [C64]) {
        let n = self.pivots.len();
        let data = self.factors.as_slice();
        // The row exchanges were applied to whole rows of the factors, so `b` is permuted
        // first, then forward substitution with `L`.
        for k in 0..n {
            let p = self.pivots[k];
            if p != k {
                b.swap(k, p);
            }
        }
        for k in 0..n {
            let bk = b[k];
            if bk != C64::new(0.0, 0.0) {
                let col = &data[k * n + k + 1..(k + 1) * n];
                for (x, l) in b[k + 1..].iter_mut().zip(col) {
                    *x -= l * bk;
                }
            }
        }
        // Back substitution by columns of `U` (contiguous in column-major storage).
        for k in (0..n).rev() {
            let bk = b[k] * self.inv_diag[k];
            b[k] = bk;
            let col = &data[k * n..k * n + k];
            for (x, u) in b[..k].iter_mut().zip(col) {
                *x -= u * bk;
            }
        }
    }
}

/// Solve `a y = b` in place by Gaussian elimination with partial pivoting: `b` becomes `y` and `a`
/// is overwritten by its LU factors. Returns `false` (leaving garbage) if a pivot is zero or not
/// finite.
pub fn solve_in_place(a: &mut DMatrix<C64>, b: &mut [C64]) -> bool {
    let n = b.len();
    assert!(a.nrows() == n && a.ncols() == n);
    let mut lu = Lu {
        factors: std::mem::replace(a, DMatrix::zeros(0, 0)),
        pivots: vec![0; n],
        inv_diag: vec![C64::new(0.0, 0.0); n],
    };
    let ok = lu.factor();
    if ok {
        lu.solve(b);
    }
    *a = lu.factors;
    ok
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A matrix whose elimination exchanges rows at several steps.
    fn test_matrix() -> DMatrix<C64> {
        DMatrix::from_fn(5, 5, |i, j| {
            let big = if (i + 2) % 5 == j { 10.0 } else { 0.0 };
            C64::new(
                (i * 5 + j) as f64 % 7.0 + big,
                (i + 2 * j) as f64 % 3.0 - 1.0,
            )
        })
    }

    #[test]
    fn one_factorisation_solves_several_right_hand_sides() {
        let a = test_matrix();
        let mut lu = Lu::new(5);
        lu.matrix_mut().copy_from(&a);
        assert!(lu.factor());
        assert!(
            lu.pivots
                .iter()
                .enumerate()
                .filter(|(k, &p)| p != *k)
                .count()
                >= 2
        );
        for shift in 0..3 {
            let y: Vec<C64> = (0..5)
                .map(|k| C64::new(k as f64 - shift as f64, 0.5 * shift as f64))
                .collect();
            let mut b: Vec<C64> = (0..5)
                .map(|i| (0..5).map(|j| a[(i, j)] * y[j]).sum())
                .collect();
            lu.solve(&mut b);
            assert!(b.iter().zip(&y).all(|(u, v)| (u - v).norm() < 1e-12));
        }
    }

    #[test]
    fn singular_matrix_is_reported() {
        let mut lu = Lu::new(5);
        lu.matrix_mut().copy_from(&test_matrix());
        for j in 0..5 {
            lu.matrix_mut()[(4, j)] = C64::new(0.0, 0.0);
        }
        assert!(!lu.factor());
    }
}
