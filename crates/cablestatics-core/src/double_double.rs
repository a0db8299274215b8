//! Double-double arithmetic: a number as the unevaluated sum `hi + lo` of two doubles with
//! `|lo| <= ulp(hi) / 2`, about 106 bits of significand.
//!
//! It is used for one thing: evaluating a residual accurately enough that Newton's method can
//! refine an ill-conditioned solution beyond what double precision allows (mixed-precision
//! iterative refinement, [`crate::homotopy`]'s endpoint). In double precision the correction of
//! a solution whose Jacobian has condition number `k` stalls at about `k eps` relative; with the
//! residual in double-double and everything else in double, each Newton step contracts the error
//! by about `k eps`, so a regular solution converges to full double accuracy as long as
//! `k eps` is well below one, while Newton's method still converges only linearly to a multiple
//! root. That difference is what the endpoint classification reads.
//!
//! The error-free transformations are the classical ones: Knuth's two-sum and the product with
//! a fused multiply-add, `a b = p + fma(a, b, -p)`. Only `+`, `-`, `*` and the reciprocal are
//! provided, on reals ([`Dd`]) and complex numbers ([`DdComplex`]).
//!
//! ```
//! use cablestatics_core::double_double::Dd;
//! // 1 + 2^-60 is not a double, but it is a double-double.
//! let x = Dd::from(1.0) + Dd::from(2f64.powi(-60));
//! assert_eq!((x - Dd::from(1.0)).hi, 2f64.powi(-60));
//! ```

use std::ops::{Add, Mul, Neg, Sub};

use crate::linalg::C64;

/// A double-double real number `hi + lo`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Dd {
    /// The leading double (the value rounded to double precision).
    pub hi: f64,
    /// The trailing double.
    pub lo: f64,
}

/// `a + b = s + e` exactly (Knuth).
fn two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `a + b = s + e` exactly, for `|a| >= |b|` (Dekker).
fn quick_two_sum(a: f64, b: f64) -> (f64, f64) {
    let s = a + b;
    (s, b - (s - a))
}

impl Dd {
    /// The double-double of a double (exact).
    pub fn new(hi: f64) -> Dd {
        Dd { hi, lo: 0.0 }
    }

    /// `1 / self`, by one Newton correction of the double quotient.
    pub fn recip(self) -> Dd {
        let q = 1.0 / self.hi;
        // r = 1 - q self, exactly enough: q is within half an ulp of 1 / hi.
        let r = Dd::new(1.0) - self * Dd::new(q);
        let (s, e) = quick_two_sum(q, q * r.hi);
        Dd { hi: s, lo: e }
    }
}

impl From<f64> for Dd {
    fn from(x: f64) -> Dd {
        Dd::new(x)
    }
}

impl Add for Dd {
    type Output = Dd;
    fn add(self, o: Dd) -> Dd {
        let (s, e) = two_sum(self.hi, o.hi);
        let (t, f) = two_sum(self.lo, o.lo);
        let (s, e) = quick_two_sum(s, e + t);
        let (hi, lo) = quick_two_sum(s, e + f);
        Dd { hi, lo }
    }
}

impl Neg for Dd {
    type Output = Dd;
    fn neg(self) -> Dd {
        Dd {
            hi: -self.hi,
            lo: -self.lo,
        }
    }
}

impl Sub for Dd {
    type Output = Dd;
    fn sub(self, o: Dd) -> Dd {
        self + (-o)
    }
}

impl Mul for Dd {
    type Output = Dd;
    fn mul(self, o: Dd) -> Dd {
        let p = self.hi * o.hi;
        let e = self.hi.mul_add(o.hi, -p);
        let e = e + (self.hi * o.lo + self.lo * o.hi);
        let (hi, lo) = quick_two_sum(p, e);
        Dd { hi, lo }
    }
}

/// A complex number with double-double parts.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DdComplex {
    /// Real part.
    pub re: Dd,
    /// Imaginary part.
    pub im: Dd,
}

impl DdComplex {
    /// The complex number rounded to double precision.
    pub fn to_c64(self) -> C64 {
        C64::new(self.re.hi + self.re.lo, self.im.hi + self.im.lo)
    }

    /// `1 / self`.
    pub fn recip(self) -> DdComplex {
        let d = (self.re * self.re + self.im * self.im).recip();
        DdComplex {
            re: self.re * d,
            im: -(self.im * d),
        }
    }
}

impl From<C64> for DdComplex {
    fn from(c: C64) -> DdComplex {
        DdComplex {
            re: Dd::new(c.re),
            im: Dd::new(c.im),
        }
    }
}

impl Add for DdComplex {
    type Output = DdComplex;
    fn add(self, o: DdComplex) -> DdComplex {
        DdComplex {
            re: self.re + o.re,
            im: self.im + o.im,
        }
    }
}

impl Sub for DdComplex {
    type Output = DdComplex;
    fn sub(self, o: DdComplex) -> DdComplex {
        DdComplex {
            re: self.re - o.re,
            im: self.im - o.im,
        }
    }
}

impl Mul for DdComplex {
    type Output = DdComplex;
    fn mul(self, o: DdComplex) -> DdComplex {
        DdComplex {
            re: self.re * o.re - self.im * o.im,
            im: self.re * o.im + self.im * o.re,
        }
    }
}

impl Mul<f64> for DdComplex {
    type Output = DdComplex;
    fn mul(self, k: f64) -> DdComplex {
        DdComplex {
            re: self.re * Dd::new(k),
            im: self.im * Dd::new(k),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whether `a` and `b` agree to `tol` relative to `a`.
    fn close(a: Dd, b: Dd, tol: f64) -> bool {
        ((a - b).hi).abs() <= tol * a.hi.abs().max(1e-300)
    }

    #[test]
    fn products_and_sums_keep_what_double_precision_loses() {
        // (1 + u)(1 - u) = 1 - u^2 with u = 2^-30: u^2 = 2^-60 is lost in double precision.
        let u = 2f64.powi(-30);
        let p = (Dd::new(1.0) + Dd::new(u)) * (Dd::new(1.0) - Dd::new(u));
        assert_eq!((1.0 + u) * (1.0 - u), 1.0);
        assert_eq!((Dd::new(1.0) - p).hi, 2f64.powi(-60));
    }

    #[test]
    fn the_reciprocal_is_accurate_to_double_double_precision() {
        for &x in &[3.0, -7.25, 1e-5, 123456.789, 0.1] {
            let y = Dd::new(x) + Dd::new(x * 1e-17);
            let one = y * y.recip();
            assert!(close(one, Dd::new(1.0), 1e-30), "{x}: {one:?}");
        }
    }

    #[test]
    fn complex_arithmetic_matches_double_precision_and_goes_beyond_it() {
        let a = C64::new(0.3, -1.7);
        let b = C64::new(-2.1, 0.4);
        let p = (DdComplex::from(a) * DdComplex::from(b)).to_c64();
        assert!((p - a * b).norm() <= 1e-15 * (a * b).norm());
        let q = (DdComplex::from(a) * DdComplex::from(b).recip()).to_c64();
        assert!((q - a / b).norm() <= 1e-15 * (a / b).norm());
        // b * (1 / b) is one to double-double precision.
        let one =
            DdComplex::from(b) * DdComplex::from(b).recip() - DdComplex::from(C64::new(1.0, 0.0));
        assert!(
            one.re.hi.abs() < 1e-30 && one.im.hi.abs() < 1e-30,
            "{one:?}"
        );
    }
}
