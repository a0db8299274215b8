//! Univariate polynomials: roots by companion-matrix eigenvalues, and trigonometric polynomials
//! in an angle rewritten as ordinary polynomials in `t = tan(theta / 2)`.

use nalgebra::{Complex, DMatrix};

/// Coefficients of a polynomial, lowest degree first.
pub type Coefficients = Vec<f64>;

/// Complex roots of `sum_k c[k] t^k` from the eigenvalues of its companion matrix.
///
/// Leading coefficients below `1e-14` of the largest one are dropped first (the corresponding
/// roots are at infinity); the returned vector has one root per remaining degree.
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
    m.complex_eigenvalues().iter().copied().collect()
}

/// Balance a square matrix in place by a diagonal similarity with powers of two (the classical
/// Parlett-Reinsch iteration), so that rows and columns have comparable norms. The eigenvalues
/// do not change; their computed accuracy improves greatly for companion matrices, whose entries
/// span many orders of magnitude.
fn balance(m: &mut DMatrix<f64>) {
    let n = m.nrows();
    let radix = 2.0f64;
    loop {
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
