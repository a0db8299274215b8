//! The predictor of the [`super::Tracker`]: a Hermite interpolant (polynomial or rational with
//! one pole per coordinate, see [`super::Predictor`]) through the last accepted points and their
//! tangents.

use super::tracker::{Node, HISTORY};
use super::Predictor;
use crate::linalg::C64;

/// Predict the path at `t` into `out` with the interpolant `predictor` through the `nodes`
/// (oldest first) with their values and tangents (see [`Predictor`]); one node gives an
/// Euler step.
pub(super) fn predict(nodes: &[Node], predictor: Predictor, t: f64, out: &mut [C64]) {
    let m = 2 * nodes.len();
    let newest = nodes[nodes.len() - 1].s;
    // The doubled nodes: x_j = s of node j / 2.
    let x = |j: usize| nodes[j / 2].s;
    // The reciprocals of the node spacings of every pass, shared by all coordinates
    // (`recip[order * m + j] = 1 / (x_j - x_(j - order))`, 0 for two copies of one node).
    let mut recip = [0.0; (2 * HISTORY) * (2 * HISTORY)];
    for order in 1..m {
        for j in order..m {
            let dx = x(j) - x(j - order);
            recip[order * m + j] = if dx == 0.0 { 0.0 } else { 1.0 / dx };
        }
    }
    // Horner on Newton's form: p(t) = c0 + (t - x0) (c1 + (t - x1) (c2 + ...)).
    let evaluate = |table: &[C64]| {
        let mut acc = table[m - 1];
        for j in (0..m - 1).rev() {
            acc = table[j] + acc * (t - x(j));
        }
        acc
    };
    let rational = predictor == Predictor::Rational && m >= 4;
    let zero = C64::new(0.0, 0.0);
    let (mut table, mut shifted) = ([zero; 2 * HISTORY], [zero; 2 * HISTORY]);
    let (table, shifted) = (&mut table[..m], &mut shifted[..m]);
    for (i, o) in out.iter_mut().enumerate() {
        for (k, n) in nodes.iter().enumerate() {
            table[2 * k] = n.z[i];
            table[2 * k + 1] = n.z[i];
        }
        divided_differences(table, &recip, |k| nodes[k].dz[i]);
        let polynomial = evaluate(table);
        *o = polynomial;
        if !rational {
            continue;
        }
        // The interpolant of g = (s - s_k) f, with g' = f + (s - s_k) f'.
        for (k, n) in nodes.iter().enumerate() {
            shifted[2 * k] = n.z[i] * (n.s - newest);
            shifted[2 * k + 1] = shifted[2 * k];
        }
        divided_differences(shifted, &recip, |k| {
            let n = &nodes[k];
            n.z[i] + n.dz[i] * (n.s - newest)
        });
        let (lead_f, lead_g) = (table[m - 1], shifted[m - 1]);
        if lead_g == zero {
            continue;
        }
        let q = -lead_f / lead_g;
        let denominator = C64::new(1.0, 0.0) + q * (t - newest);
        let value = (polynomial + q * evaluate(shifted)) / denominator;
        if value.re.is_finite() && value.im.is_finite() {
            *o = value;
        }
    }
}

/// Newton's form of a Hermite interpolant, in place: `table` holds the values at the doubled
/// nodes `x_j` (each node twice, oldest first) and `slope(k)` gives the derivative at node `k`;
/// `recip[order * m + j] = 1 / (x_j - x_(j - order))` (0 for two copies of one node). Column
/// by column: after pass `order`, `table[j]` holds `f[x_(j - order) .. x_j]` for `j >= order`.
fn divided_differences(table: &mut [C64], recip: &[f64], slope: impl Fn(usize) -> C64) {
    let m = table.len();
    for order in 1..m {
        for j in (order..m).rev() {
            let r = recip[order * m + j];
            table[j] = if r == 0.0 {
                // Two copies of one node: the derivative (only for order 1).
                slope(j / 2)
            } else {
                (table[j] - table[j - 1]) * r
            };
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(re: f64, im: f64) -> C64 {
        C64::new(re, im)
    }

    /// Nodes at `s` of the one-coordinate path `f` with derivative `df`.
    fn nodes(s: &[f64], f: impl Fn(f64) -> C64, df: impl Fn(f64) -> C64) -> Vec<Node> {
        s.iter()
            .map(|&s| Node {
                s,
                z: vec![f(s)],
                dz: vec![df(s)],
            })
            .collect()
    }

    #[test]
    fn the_rational_predictor_is_exact_on_a_function_with_one_pole() {
        // f(t) = alpha / (t - pole) + linear part: P / Q with deg P = 4 represents it exactly,
        // a polynomial does not.
        let (alpha, pole) = (c(0.3, -0.2), c(0.62, 0.004));
        let f = |t: f64| alpha / (c(t, 0.0) - pole) + c(1.0 + 2.0 * t, -t);
        let df = |t: f64| -alpha / ((c(t, 0.0) - pole) * (c(t, 0.0) - pole)) + c(2.0, -1.0);
        let hist = nodes(&[0.5, 0.53, 0.55], f, df);
        let t = 0.6;
        let (mut rational, mut polynomial) = ([c(0.0, 0.0)], [c(0.0, 0.0)]);
        predict(&hist, Predictor::Rational, t, &mut rational);
        predict(&hist, Predictor::Polynomial, t, &mut polynomial);
        let exact = f(t);
        assert!(
            (rational[0] - exact).norm() < 1e-9 * exact.norm(),
            "rational {} exact {exact}",
            rational[0]
        );
        assert!((polynomial[0] - exact).norm() > 1e-3 * exact.norm());
    }

    #[test]
    fn both_predictors_are_exact_on_a_quintic() {
        // Three nodes with tangents determine a polynomial of degree 5; the rational form's
        // correction then vanishes with the top coefficient (here, up to rounding).
        let f = |t: f64| c(1.0, 0.5) + c(0.0, 2.0) * t - c(3.0, 0.0) * t.powi(3);
        let df = |t: f64| c(0.0, 2.0) - c(9.0, 0.0) * t * t;
        let hist = nodes(&[0.1, 0.15, 0.18], f, df);
        for predictor in [Predictor::Polynomial, Predictor::Rational] {
            let mut out = [c(0.0, 0.0)];
            predict(&hist, predictor, 0.25, &mut out);
            assert!(
                (out[0] - f(0.25)).norm() < 1e-12,
                "{predictor:?}: {}",
                out[0]
            );
        }
    }
}
