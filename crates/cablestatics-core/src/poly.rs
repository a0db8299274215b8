//! Univariate polynomials: roots by companion-matrix eigenvalues (with the Aberth-Ehrlich
//! iteration as a fallback), and trigonometric polynomials in an angle rewritten as ordinary
//! polynomials in `t = tan(theta / 2)`.

use nalgebra::{Complex, DMatrix, Schur};

/// Budget of QR sweeps per root for the Schur decomposition of a companion matrix. The shifted
/// QR iteration converges in a few sweeps per eigenvalue; an unbounded loop can cycle forever on
/// rare matrices (a 2-cable robot's degree-12 eliminant did), so the budget is finite and the
/// roots then come from [`aberth_roots`].
const SCHUR_SWEEPS_PER_ROOT: usize = 60;

/// Iteration limit of [`aberth_roots`].
const ABERTH_ITERATIONS: usize = 500;

/// Sweep limit of the balancing iteration (it normally stops after a handful).
const BALANCE_SWEEPS: usize = 200;

/// Coefficients of a polynomial, lowest degree first.
pub type Coefficients = Vec<f64>;

/// Complex roots of `sum_k c[k] t^k` from the eigenvalues of its balanced companion matrix.
///
/// Leading coefficients below `1e-14` of the largest one are dropped first (the corresponding
/// roots are at infinity); the returned vector has one root per remaining degree. If the QR
/// iteration does not converge within its budget, the roots come from [`aberth_roots`] instead,
/// so the call always returns.
///
/// ```
/// use cablestatics_core::poly::roots;
/// let mut r: Vec<f64> = roots(&[-6.0, 11.0, -6.0, 1.0]).iter().map(|z| z.re).collect();
/// r.sort_by(f64::total_cmp);
/// assert!((r[0] - 1.0).abs() < 1e-12 && (r[2] - 3.0).abs() < 1e-12);
/// ```
pub fn roots(c: &[f64]) -> Vec<Complex<f64>> {
    let big = c.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if big == 0.0 {
        return Vec::new();
    }
    let mut deg = c.len() - 1;
    while deg > 0 && c[deg].abs() <= 1e-14 * big {
        deg -= 1;
    }
    if deg == 0 {
        return Vec::new();
    }
    let lead = c[deg];
    let mut m = DMatrix::<f64>::zeros(deg, deg);
    for i in 1..deg {
        m[(i, i - 1)] = 1.0;
    }
    for i in 0..deg {
        m[(i, deg - 1)] = -c[i] / lead;
    }
    balance(&mut m);
    match Schur::try_new(m, f64::EPSILON, SCHUR_SWEEPS_PER_ROOT * deg) {
        Some(schur) => schur.complex_eigenvalues().iter().copied().collect(),
        None => aberth_roots(&c[..=deg]),
    }
}

/// Complex roots of `sum_k c[k] t^k` (`c[deg] != 0`) by the Aberth-Ehrlich simultaneous
/// iteration: every approximation `z_k` moves by the Newton correction `w = p(z_k) / p'(z_k)`
/// deflated by the other approximations, `z_k -= w / (1 - w sum_{j != k} 1 / (z_k - z_j))`.
/// The starting points lie on a circle of the radius of Fujiwara's bound on the roots, at angles
/// offset from the real axis so that no two start conjugate. Used when the companion matrix's QR
/// iteration does not converge; cubically convergent on simple roots.
///
/// ```
/// use cablestatics_core::poly::aberth_roots;
/// let mut r: Vec<f64> = aberth_roots(&[-6.0, 11.0, -6.0, 1.0]).iter().map(|z| z.re).collect();
/// r.sort_by(f64::total_cmp);
/// assert!((r[0] - 1.0).abs() < 1e-12 && (r[1] - 2.0).abs() < 1e-12);
/// ```
pub fn aberth_roots(c: &[f64]) -> Vec<Complex<f64>> {
    let deg = c.len() - 1;
    if deg == 0 {
        return Vec::new();
    }
    let lead = c[deg];
    // Fujiwara: every root has |z| <= 2 max_k |c[deg-k] / lead|^(1/k).
    let radius = (1..=deg)
        .map(|k| (c[deg - k] / lead).abs().powf(1.0 / k as f64))
        .fold(0.0f64, f64::max)
        .max(f64::MIN_POSITIVE)
        * 2.0;
    let derivative: Vec<f64> = (1..=deg).map(|k| k as f64 * c[k]).collect();
    let mut z: Vec<Complex<f64>> = (0..deg)
        .map(|k| {
            let angle = std::f64::consts::TAU * (k as f64 + 0.25) / deg as f64 + 0.4;
            Complex::from_polar(radius, angle)
        })
        .collect();
    for _ in 0..ABERTH_ITERATIONS {
        let mut largest = 0.0f64;
        for k in 0..deg {
            let p = eval_complex(c, z[k]);
            let dp = eval_complex(&derivative, z[k]);
            if p == Complex::new(0.0, 0.0) {
                continue;
            }
            let w = p / dp;
            let repulsion: Complex<f64> = (0..deg)
                .filter(|&j| j != k)
                .map(|j| Complex::new(1.0, 0.0) / (z[k] - z[j]))
                .sum();
            let step = w / (Complex::new(1.0, 0.0) - w * repulsion);
            if step.re.is_finite() && step.im.is_finite() {
                z[k] -= step;
                largest = largest.max(step.norm() / z[k].norm().max(1.0));
            }
        }
        if largest < 4.0 * f64::EPSILON {
            break;
        }
    }
    z
}

/// Balance a square matrix in place by a diagonal similarity with powers of two (the classical
/// Parlett-Reinsch iteration), so that rows and columns have comparable norms. The eigenvalues
/// do not change; their computed accuracy improves greatly for companion matrices, whose entries
/// span many orders of magnitude.
fn balance(m: &mut DMatrix<f64>) {
    let n = m.nrows();
    let radix = 2.0f64;
    for _ in 0..BALANCE_SWEEPS {
        let mut done = true;
        for i in 0..n {
            let mut c = 0.0;
            let mut r = 0.0;
            for j in 0..n {
                if j != i {
                    c += m[(j, i)].abs();
                    r += m[(i, j)].abs();
                }
            }
            if c == 0.0 || r == 0.0 {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let (mut cc, mut rr) = (c, r);
            while cc < rr / radix {
                f *= radix;
                cc *= radix * radix;
            }
            while cc > rr * radix {
                f /= radix;
                rr *= radix * radix;
            }
            if (c * f + r / f) < 0.95 * s {
                done = false;
                for j in 0..n {
                    m[(i, j)] /= f;
                    m[(j, i)] *= f;
                }
            }
        }
        if done {
            break;
        }
    }
}

/// Evaluate `sum_k c[k] t^k` at a complex point.
pub fn eval_complex(c: &[f64], t: Complex<f64>) -> Complex<f64> {
    c.iter()
        .rev()
        .fold(Complex::new(0.0, 0.0), |acc, &ck| acc * t + ck)
}

/// Fourier coefficients `c_j`, `j = -d..=d`, of a real trigonometric polynomial of degree `d`
/// sampled at `n` equispaced angles `2 pi k / n` (`n > 2 d`), and the largest magnitude among the
/// coefficients of degree above `d` relative to the largest one (zero when the degree is right).
pub fn fourier_coefficients(samples: &[f64], d: usize) -> (Vec<Complex<f64>>, f64) {
    let n = samples.len();
    assert!(n > 2 * d);
    let coef = |j: i64| -> Complex<f64> {
        let mut acc = Complex::new(0.0, 0.0);
        for (k, &f) in samples.iter().enumerate() {
            let ang = -std::f64::consts::TAU * (j as f64) * (k as f64) / n as f64;
            acc += Complex::from_polar(f, ang);
        }
        acc / n as f64
    };
    let d = d as i64;
    let main: Vec<Complex<f64>> = (-d..=d).map(coef).collect();
    let big = main.iter().fold(0.0f64, |m, z| m.max(z.norm()));
    let top = (n as i64) / 2;
    let tail = (d + 1..=top).map(|j| coef(j).norm()).fold(0.0f64, f64::max);
    (main, if big > 0.0 { tail / big } else { 0.0 })
}

/// The polynomial `P(t) = (1 + t^2)^d * f(theta)` of degree `2 d` in `t = tan(theta / 2)`, for the
/// trigonometric polynomial `f(theta) = sum_{j=-d}^{d} c_j e^{i j theta}` (real valued).
///
/// With `e^{i theta} = (1 + i t) / (1 - i t)`, each term is `c_j (1 + i t)^{d + j} (1 - i t)^{d - j}`.
pub fn trigonometric_to_tan_half(c: &[Complex<f64>]) -> Coefficients {
    let d = (c.len() - 1) / 2;
    let mut out = vec![Complex::new(0.0, 0.0); 2 * d + 1];
    let i = Complex::new(0.0, 1.0);
    for (idx, &cj) in c.iter().enumerate() {
        let j = idx as i64 - d as i64;
        let mut p = vec![Complex::new(1.0, 0.0)];
        let mul = |p: &mut Vec<Complex<f64>>, a: Complex<f64>| {
            // p *= (1 + a t)
            p.push(Complex::new(0.0, 0.0));
            for k in (1..p.len()).rev() {
                let prev = p[k - 1];
                p[k] += a * prev;
            }
        };
        for _ in 0..(d as i64 + j) {
            mul(&mut p, i);
        }
        for _ in 0..(d as i64 - j) {
            mul(&mut p, -i);
        }
        for (k, v) in p.iter().enumerate() {
            out[k] += cj * v;
        }
    }
    out.iter().map(|z| z.re).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `|p(z)|` relative to `sum |c_k| |z|^k`: near machine precision at a computed root.
    fn relative_residual(c: &[f64], z: Complex<f64>) -> f64 {
        let scale: f64 = c
            .iter()
            .enumerate()
            .map(|(k, v)| v.abs() * z.norm().powi(k as i32))
            .sum();
        eval_complex(c, z).norm() / scale
    }

    /// The eliminant of a 2-cable robot on whose companion matrix the unbounded QR iteration
    /// cycled: every root comes back, accurate.
    #[test]
    fn roots_return_where_the_qr_iteration_cycles() {
        let c = [
            19655563.95803568,
            -1322869.8742446532,
            41012947.06923064,
            -2276625.526684248,
            -7505104.487760485,
            1521686.8486355583,
            -43615610.53634554,
            2417658.8568973057,
            16961118.033180304,
            -4037931.6520321025,
            44752652.28938433,
            -3635629.142681394,
            13432605.970480343,
        ];
        let r = roots(&c);
        assert_eq!(r.len(), 12);
        for z in &r {
            assert!(
                relative_residual(&c, *z) < 1e-12,
                "{z}: {}",
                relative_residual(&c, *z)
            );
        }
        // Twelve distinct roots: the Aberth and the eigenvalue answers are the same set.
        for (i, a) in r.iter().enumerate() {
            assert!(r[..i].iter().all(|b| (a - b).norm() > 1e-8));
        }
    }

    /// The fallback alone agrees with the companion eigenvalues on random polynomials.
    #[test]
    fn aberth_agrees_with_the_companion_matrix() {
        let mut state = 12345u64;
        let mut next = || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for deg in [1usize, 2, 5, 12, 16] {
            let c: Vec<f64> = (0..=deg).map(|_| next()).collect();
            let a = aberth_roots(&c);
            let e = roots(&c);
            assert_eq!(a.len(), deg);
            for z in &a {
                assert!(relative_residual(&c, *z) < 1e-12);
                assert!(e.iter().any(|w| (w - z).norm() < 1e-8 * z.norm().max(1.0)));
            }
        }
    }

    #[test]
    fn trigonometric_rewrite_is_exact() {
        // f(theta) = 1 + 2 cos(theta) - 3 sin(2 theta) + 0.5 cos(3 theta)
        let f = |t: f64| 1.0 + 2.0 * t.cos() - 3.0 * (2.0 * t).sin() + 0.5 * (3.0 * t).cos();
        let n = 16;
        let samples: Vec<f64> = (0..n)
            .map(|k| f(std::f64::consts::TAU * k as f64 / n as f64))
            .collect();
        let (c, tail) = fourier_coefficients(&samples, 3);
        assert!(tail < 1e-14);
        let p = trigonometric_to_tan_half(&c);
        for theta in [0.1f64, 1.0, 2.5, -2.0] {
            let t = (theta / 2.0).tan();
            let lhs = eval_complex(&p, Complex::new(t, 0.0)).re;
            let rhs = (1.0 + t * t).powi(3) * f(theta);
            assert!((lhs - rhs).abs() < 1e-10 * rhs.abs().max(1.0));
        }
    }
}
