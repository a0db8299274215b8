//! The paper's stability test (section III, eqs. 18-20) and its planar variant (eqs. 30-32).
//!
//! At an equilibrium with taut set `S`, the pseudo-Hessian of the Lagrangian is (eq. 18)
//!
//! ```text
//! H = sum_i lambda_i [ I3      -~r_i                                 ]
//!                    [ ~r_i    (~r_i (~x - ~a_i) + (~x - ~a_i) ~r_i)/2 ]
//! ```
//!
//! (`~v` is the cross-product matrix of `v`), the constraint pseudo-Jacobian `J` has rows
//! `[s_i^T, (r_i x s_i)^T]` (eq. 19), and the reduced Hessian is `H_r = N^T H N` for a basis `N` of
//! `null(J)` (eq. 20). Its inertia gives the class: `>` (positive definite: stable), `>=`, `<`, `<=`,
//! `<>` (indefinite), or `rigid` when the taut cables leave no motion.
//!
//! **Scaling and the zero threshold.** By Sylvester's law of inertia the class does not depend on
//! `N`, but eigenvalue magnitudes do. We use `N = S N_s`, where `S = diag(I3, I3 / L)`, `L` is
//! [`Robot::length_scale`] and `N_s` has orthonormal columns in the scaled twist coordinates
//! `(dx, L dTheta)`. The eigenvalues of `H_r` are then stiffnesses in N/m (force per unit length, a
//! rotation counted by the arc it makes at distance `L`). An eigenvalue `mu` counts as zero when
//! `|mu| <= eigenvalue_tol * ||S H S||_F`.

use nalgebra::{DMatrix, Vector3};

use crate::linalg::{symmetric_eigenvalues, PivotedQr, Small, MAX_ROWS};
use crate::robot::Robot;
use crate::statics::{Workspace, RANK_TOL};

/// Definiteness class of a reduced Hessian.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum StabilityClass {
    /// `>`: positive definite (a strict local minimum of the potential energy: stable).
    PositiveDefinite,
    /// `>=`: positive semidefinite with zero eigenvalues (marginal, e.g. a free rotation).
    PositiveSemidefinite,
    /// `<`: negative definite.
    NegativeDefinite,
    /// `<=`: negative semidefinite with zero eigenvalues.
    NegativeSemidefinite,
    /// `<>`: indefinite.
    Indefinite,
    /// `rigid`: the taut cables leave the platform no motion (six independent cables).
    Rigid,
}

impl StabilityClass {
    /// All classes, in the order of their numeric codes.
    pub const ALL: [StabilityClass; 6] = [
        StabilityClass::PositiveDefinite,
        StabilityClass::PositiveSemidefinite,
        StabilityClass::NegativeDefinite,
        StabilityClass::NegativeSemidefinite,
        StabilityClass::Indefinite,
        StabilityClass::Rigid,
    ];

    /// The paper's symbol: `>`, `>=`, `<`, `<=`, `<>` or `rigid`.
    pub fn symbol(self) -> &'static str {
        match self {
            StabilityClass::PositiveDefinite => ">",
            StabilityClass::PositiveSemidefinite => ">=",
            StabilityClass::NegativeDefinite => "<",
            StabilityClass::NegativeSemidefinite => "<=",
            StabilityClass::Indefinite => "<>",
            StabilityClass::Rigid => "rigid",
        }
    }

    /// Numeric code: the index in [`StabilityClass::ALL`].
    pub fn code(self) -> u8 {
        StabilityClass::ALL.iter().position(|&c| c == self).unwrap() as u8
    }

    /// Whether this class proves stability (positive definite, or rigid).
    pub fn is_stable(self) -> bool {
        matches!(
            self,
            StabilityClass::PositiveDefinite | StabilityClass::Rigid
        )
    }

    /// Class of a symmetric matrix from its eigenvalues; `|mu| <= zero` counts as zero.
    /// An empty matrix is `rigid`; an all-zero one is `>=`.
    ///
    /// ```
    /// use cablestatics_core::StabilityClass;
    /// assert_eq!(StabilityClass::from_eigenvalues(&[1.0, 2.0], 1e-9).symbol(), ">");
    /// assert_eq!(StabilityClass::from_eigenvalues(&[0.0, 2.0], 1e-9).symbol(), ">=");
    /// assert_eq!(StabilityClass::from_eigenvalues(&[-1.0, 2.0], 1e-9).symbol(), "<>");
    /// ```
    pub fn from_eigenvalues(eigenvalues: &[f64], zero: f64) -> StabilityClass {
        if eigenvalues.is_empty() {
            return StabilityClass::Rigid;
        }
        let pos = eigenvalues.iter().filter(|&&e| e > zero).count();
        let neg = eigenvalues.iter().filter(|&&e| e < -zero).count();
        let k = eigenvalues.len();
        match (pos, neg) {
            (p, 0) if p == k => StabilityClass::PositiveDefinite,
            (0, n) if n == k => StabilityClass::NegativeDefinite,
            (_, 0) => StabilityClass::PositiveSemidefinite,
            (0, _) => StabilityClass::NegativeSemidefinite,
            _ => StabilityClass::Indefinite,
        }
    }
}

impl std::fmt::Display for StabilityClass {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.symbol())
    }
}

/// Eigenvalues and class of a reduced Hessian, on the stack.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Definiteness {
    /// Class.
    pub class: StabilityClass,
    /// Eigenvalues, ascending; only the first `dim` are meaningful.
    pub eigenvalues: [f64; MAX_ROWS],
    /// Dimension of the reduced Hessian (the platform's freedoms left by the taut cables).
    pub dim: usize,
}

impl Definiteness {
    /// The meaningful eigenvalues.
    pub fn eigenvalues(&self) -> &[f64] {
        &self.eigenvalues[..self.dim]
    }
}

fn skew_mul_add(h: &mut Small, r0: usize, c0: usize, v: &Vector3<f64>, scale: f64) {
    // h[r0.., c0..] += scale * ~v
    h[r0][c0 + 1] += -scale * v[2];
    h[r0][c0 + 2] += scale * v[1];
    h[r0 + 1][c0] += scale * v[2];
    h[r0 + 1][c0 + 2] += -scale * v[0];
    h[r0 + 2][c0] += -scale * v[1];
    h[r0 + 2][c0 + 1] += scale * v[0];
}

impl Workspace {
    /// The pseudo-Hessian of eq. 18 in the scaled coordinates `(dx, L dTheta)`: `S H S`.
    pub(crate) fn scaled_hessian(&self) -> Small {
        let l = self.length_scale;
        let mut h: Small = [[0.0; MAX_ROWS]; MAX_ROWS];
        let mut lam_sum = 0.0;
        let mut lam_r = Vector3::zeros();
        let mut rot = nalgebra::Matrix3::zeros();
        for (&i, &lam) in self.taut.iter().zip(&self.lambda) {
            let c = &self.cables[i];
            let u = c.s - c.r; // x - a_i
            lam_sum += lam;
            lam_r += lam * c.r;
            rot += lam
                * (0.5 * (u * c.r.transpose() + c.r * u.transpose())
                    - c.r.dot(&u) * nalgebra::Matrix3::identity());
        }
        for (d, row) in h.iter_mut().enumerate().take(3) {
            row[d] = lam_sum;
        }
        skew_mul_add(&mut h, 0, 3, &lam_r, -1.0 / l);
        skew_mul_add(&mut h, 3, 0, &lam_r, 1.0 / l);
        for a in 0..3 {
            for b in 0..3 {
                h[3 + a][3 + b] = rot[(a, b)] / (l * l);
            }
        }
        h
    }

    /// Basis of the admissible motions for the last tension solve, as columns, and their number
    /// `k`: the trailing columns of the QR factor (the null space of the taut cables' scaled
    /// wrenches). For a point-mass platform the rotations, which move nothing, are left out:
    /// the wrenches have no moment rows there, so the Householder factor keeps the rotation
    /// directions as separate unit columns.
    pub(crate) fn null_basis(&self) -> (Small, usize) {
        let rank = self.qr.rank();
        let mut basis = [[0.0; MAX_ROWS]; MAX_ROWS];
        let mut k = 0;
        for j in rank..MAX_ROWS {
            let col = self.qr.q_column(j);
            let rotation: f64 = col[3..].iter().map(|v| v * v).sum();
            if self.point_mass && rotation > 0.5 {
                continue;
            }
            basis[k] = col;
            k += 1;
        }
        (basis, k)
    }

    /// Reduced Hessian `N_s^T (S H S) N_s` (dimension `k`) with `N_s` the basis of
    /// [`Workspace::null_basis`].
    pub(crate) fn reduced_hessian(&self, h: &Small) -> (Small, usize) {
        let (basis, k) = self.null_basis();
        (congruence(h, &basis, MAX_ROWS, k), k)
    }

    /// Class and eigenvalues of the spatial reduced Hessian for the last tension solve.
    pub fn spatial_definiteness(&self, eigenvalue_tol: f64) -> Definiteness {
        let h = self.scaled_hessian();
        let (hr, k) = self.reduced_hessian(&h);
        definiteness(&hr, k, eigenvalue_tol * frobenius(&h, MAX_ROWS))
    }

    /// The vertical plane of the configuration for the planar variant, as `(u, n)`: `u` horizontal
    /// in the plane, `n` its horizontal normal. It must contain `G` and the anchors and attach
    /// points of the taut cables; when those all lie on one vertical line, the slack cables'
    /// points fix the plane. `None` when no such plane exists or it is not determined.
    pub fn vertical_plane(&self, robot: &Robot, tol: f64) -> Option<(Vector3<f64>, Vector3<f64>)> {
        let k = robot.gravity();
        let horizontal = |p: Vector3<f64>| p - k * k.dot(&p);
        let origin = horizontal(self.position);
        let points = |cables: &mut dyn Iterator<Item = usize>| -> Vec<Vector3<f64>> {
            cables
                .flat_map(|i| {
                    let a = robot.anchor(i);
                    let b = self.position + self.cables[i].r;
                    [horizontal(a) - origin, horizontal(b) - origin]
                })
                .collect()
        };
        let taut_pts = points(&mut self.taut.iter().copied());
        let slack_pts = points(&mut (0..robot.n_cables()).filter(|i| !self.taut.contains(i)));
        let eps = tol * robot.size();
        let far = |pts: &[Vector3<f64>]| {
            pts.iter()
                .copied()
                .max_by(|a, b| a.norm().total_cmp(&b.norm()))
                .filter(|p| p.norm() > eps)
        };
        let u = far(&taut_pts).or_else(|| far(&slack_pts))?.normalize();
        let n = u.cross(&k);
        if taut_pts.iter().any(|p| n.dot(p).abs() > eps) {
            return None;
        }
        Some((u, n))
    }

    /// Class and eigenvalues of the planar reduced Hessian (eqs. 30-32), restricted to the
    /// motions in the vertical plane `(u, n)`: `dx` along `u` and gravity, rotation about `n`.
    pub fn planar_definiteness(
        &self,
        plane: (Vector3<f64>, Vector3<f64>),
        eigenvalue_tol: f64,
    ) -> Definiteness {
        let (u, n) = plane;
        let k = n.cross(&u); // (u, k, n) is right-handed with n = u x k
                             // A point mass has no rotation to test: only the two translations in the plane.
        let dims = if self.point_mass { 2 } else { 3 };
        let p: [[f64; MAX_ROWS]; 3] = [
            [u[0], u[1], u[2], 0.0, 0.0, 0.0],
            [k[0], k[1], k[2], 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, n[0], n[1], n[2]],
        ];
        let h = self.scaled_hessian();
        let mut basis = [[0.0; MAX_ROWS]; MAX_ROWS];
        basis[..dims].copy_from_slice(&p[..dims]);
        let hp = congruence(&h, &basis, MAX_ROWS, dims);
        let cols: Vec<[f64; MAX_ROWS]> = self
            .columns
            .iter()
            .map(|c| {
                let mut out = [0.0; MAX_ROWS];
                for (a, pa) in p.iter().enumerate().take(dims) {
                    out[a] = (0..MAX_ROWS).map(|r| pa[r] * c[r]).sum();
                }
                out
            })
            .collect();
        let mut qr = PivotedQr::new();
        qr.factor(dims, &cols, RANK_TOL);
        let kp = dims - qr.rank();
        let mut nb = [[0.0; MAX_ROWS]; MAX_ROWS];
        for (j, col) in nb.iter_mut().enumerate().take(kp) {
            *col = qr.q_column(qr.rank() + j);
        }
        let hr = congruence(&hp, &nb, dims, kp);
        definiteness(&hr, kp, eigenvalue_tol * frobenius(&h, MAX_ROWS))
    }
}

/// `B^T A B` for the leading `dim x dim` block of `a` and `k` basis columns of length `dim`.
pub(crate) fn congruence(a: &Small, basis: &Small, dim: usize, k: usize) -> Small {
    let mut ab = [[0.0; MAX_ROWS]; MAX_ROWS]; // ab[j] = A * basis[j]
    for j in 0..k {
        for r in 0..dim {
            ab[j][r] = (0..dim).map(|c| a[r][c] * basis[j][c]).sum();
        }
    }
    let mut out = [[0.0; MAX_ROWS]; MAX_ROWS];
    for i in 0..k {
        for j in i..k {
            let v: f64 = (0..dim).map(|r| basis[i][r] * ab[j][r]).sum();
            out[i][j] = v;
            out[j][i] = v;
        }
    }
    out
}

pub(crate) fn frobenius(a: &Small, dim: usize) -> f64 {
    (0..dim)
        .flat_map(|i| (0..dim).map(move |j| (i, j)))
        .map(|(i, j)| a[i][j] * a[i][j])
        .sum::<f64>()
        .sqrt()
}

fn definiteness(hr: &Small, k: usize, zero: f64) -> Definiteness {
    let eigenvalues = symmetric_eigenvalues(hr, k);
    Definiteness {
        class: StabilityClass::from_eigenvalues(&eigenvalues[..k], zero),
        eigenvalues,
        dim: k,
    }
}

/// Convert a stack matrix block to a `DMatrix`.
pub(crate) fn to_dmatrix(a: &Small, rows: usize, cols: usize) -> DMatrix<f64> {
    DMatrix::from_fn(rows, cols, |i, j| a[i][j])
}
