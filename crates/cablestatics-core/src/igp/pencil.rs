//! An independent method for 5 taut cables: a univariate determinant.
//!
//! With two linear conditions `f_1 . e = f_2 . e = 0` the quaternion lies on a projective line,
//! `e(t) = u + t v`. The force and moment equations say that `(lambda, -1)` is in the kernel of
//! the 6 x 6 matrix whose columns are `(d_i + r_i ; r_i x d_i)` for the five cables and
//! `(g ; 0)`, so that matrix is singular. With every cable column multiplied by `e . e` (which
//! clears the denominator of `r_i = Rhat(e) b_i / (e . e)`) its determinant `p(t)` is a
//! polynomial of degree at most 10. At the two isotropic points of the line (`e . e = 0`)
//! `Rhat(e)` has rank one, the five cable columns span at most three dimensions and `p` has a
//! double root: 4 of the 10 roots are spurious, 6 remain, as many as the homotopy finds.
//!
//! The coefficients of `p` are obtained by evaluating it at 16 points of the unit circle and a
//! discrete Fourier transform (the coefficients of degree 11 to 15 vanish up to rounding, which
//! [`PencilRoots::tail`] measures); its roots by Aberth's simultaneous iteration.

use nalgebra::{DMatrix, Matrix6, Vector4};

use super::system::IgpParams;
use crate::linalg::{CVector3, C64};
use crate::systems::mm::rotate_unnormalized;

/// Number of sample points of the determinant on the unit circle.
const SAMPLES: usize = 16;
/// Degree bound of the determinant.
pub const PENCIL_DEGREE: usize = 10;

/// The roots of the determinant of a 5-cable inverse problem.
#[derive(Debug, Clone, PartialEq)]
pub struct PencilRoots {
    /// Quaternions of the non-spurious roots, scaled to the system's chart `c . e = 1`.
    pub solutions: Vec<Vector4<C64>>,
    /// Roots at (or next to) the isotropic points `e . e = 0`.
    pub spurious: usize,
    /// Largest modulus of the coefficients of degree 11 to 15, relative to the largest one
    /// (rounding level when the degree bound holds).
    pub tail: f64,
}

/// A basis `(u, v)` of the vectors `e` with `f_1 . e = f_2 . e = 0` (bilinear products).
fn line_basis(f1: &Vector4<C64>, f2: &Vector4<C64>) -> (Vector4<C64>, Vector4<C64>) {
    // Two zero rows make the decomposition square, so that all four right singular vectors come
    // out.
    let zero = C64::new(0.0, 0.0);
    let f = DMatrix::from_fn(4, 4, |r, c| match r {
        0 => f1[c],
        1 => f2[c],
        _ => zero,
    });
    let svd = f.svd(false, true);
    let vt = svd.v_t.expect("asked for V^H");
    // Singular values are sorted decreasingly; the last two right singular vectors span the
    // kernel of e -> F e.
    let col = |k: usize| Vector4::from_fn(|i, _| vt[(k, i)].conj());
    (col(2), col(3))
}

/// `p(t)` at `e = u + t v`.
fn determinant(p: &IgpParams, e: &Vector4<C64>) -> C64 {
    let ee = e.dot(e);
    let mut m = Matrix6::<C64>::zeros();
    for i in 0..5 {
        let rb: CVector3 = rotate_unnormalized(e, &p.attach[i]);
        let d = p.offsets[i];
        let force = d * ee + rb;
        let moment = rb.cross(&d);
        for k in 0..3 {
            m[(k, i)] = force[k];
            m[(3 + k, i)] = moment[k];
        }
    }
    for k in 0..3 {
        m[(k, 5)] = p.load[k];
    }
    m.determinant()
}

/// Roots of `sum_j c_j t^j` (`c` has its last entry nonzero) by Aberth's iteration.
fn aberth(c: &[C64]) -> Vec<C64> {
    let n = c.len() - 1;
    let eval = |t: C64| {
        let mut p = C64::new(0.0, 0.0);
        let mut dp = C64::new(0.0, 0.0);
        for &a in c.iter().rev() {
            dp = dp * t + p;
            p = p * t + a;
        }
        (p, dp)
    };
    // Start on a circle of the Cauchy-type radius, off any symmetry of the roots.
    let lead = c[n].norm();
    let radius = (0..n)
        .map(|j| (c[j].norm() / lead).powf(1.0 / (n - j) as f64))
        .fold(0.0, f64::max)
        .max(1e-3);
    let mut z: Vec<C64> = (0..n)
        .map(|k| C64::from_polar(radius, 0.4 + std::f64::consts::TAU * k as f64 / n as f64))
        .collect();
    for _ in 0..500 {
        let mut moved = 0.0f64;
        for k in 0..n {
            let (p, dp) = eval(z[k]);
            if p.norm() == 0.0 {
                continue;
            }
            let ratio = p / dp;
            let repulsion: C64 = (0..n)
                .filter(|&j| j != k)
                .map(|j| C64::new(1.0, 0.0) / (z[k] - z[j]))
                .sum();
            let step = ratio / (C64::new(1.0, 0.0) - ratio * repulsion);
            z[k] -= step;
            moved = moved.max(step.norm() / z[k].norm().max(1.0));
        }
        if moved < 1e-15 {
            break;
        }
    }
    z
}

/// The determinant method for a 5-cable parameter point `p`.
///
/// # Panics
/// If `p` is not a 5-cable point.
pub fn pencil_roots(p: &IgpParams) -> PencilRoots {
    assert_eq!(p.m(), 5, "the determinant method is for 5 taut cables");
    let (u, v) = line_basis(&p.conditions[0], &p.conditions[1]);
    let values: Vec<C64> = (0..SAMPLES)
        .map(|k| {
            let t = C64::from_polar(1.0, std::f64::consts::TAU * k as f64 / SAMPLES as f64);
            determinant(p, &(u + v * t))
        })
        .collect();
    let coef: Vec<C64> = (0..SAMPLES)
        .map(|j| {
            values
                .iter()
                .enumerate()
                .map(|(k, y)| {
                    let angle = -std::f64::consts::TAU * (j * k) as f64 / SAMPLES as f64;
                    y * C64::from_polar(1.0, angle)
                })
                .sum::<C64>()
                / SAMPLES as f64
        })
        .collect();
    let largest = coef.iter().map(|c| c.norm()).fold(0.0, f64::max);
    let tail = coef[PENCIL_DEGREE + 1..]
        .iter()
        .map(|c| c.norm())
        .fold(0.0, f64::max)
        / largest;
    let roots = aberth(&coef[..=PENCIL_DEGREE]);
    let mut solutions = Vec::new();
    let mut spurious = 0;
    for t in roots {
        let e = u + v * t;
        let iso = e.dot(&e).norm() / e.iter().map(|x| x.norm_sqr()).sum::<f64>();
        if iso < 1e-5 {
            spurious += 1;
        } else {
            solutions.push(e / p.chart.dot(&e));
        }
    }
    PencilRoots {
        solutions,
        spurious,
        tail,
    }
}
