//! Closed real intervals `[lo, hi]` with outward rounding, for the Krawczyk certification of
//! equilibria ([`mod@crate::certify`]).
//!
//! Every operation computes its bounds in ordinary round-to-nearest floating point and then moves
//! the lower bound one unit in the last place down and the upper bound one up ([`next_down`],
//! [`next_up`]). A round-to-nearest result is within half a unit of the exact value, so the
//! widened interval contains every exact result of the operation applied to members of the
//! operands: the **enclosure property**
//!
//! ```text
//! x in X, y in Y   =>   x op y in X op Y        (op: +, -, *, /)
//! ```
//!
//! holds for real (not just floating-point) `x` and `y`. Results are at most two units wider per
//! bound than the tightest floating-point enclosure, which is immaterial for the tiny boxes of the
//! certification.
//!
//! Conventions: bounds are finite or infinite, never NaN for a valid interval; an operation whose
//! floating-point evaluation produces NaN (an operand with a NaN bound) returns an interval with
//! NaN bounds, which [`Interval::is_nan`] detects and which contains nothing. `0 * inf` is taken
//! as 0 (the limit value that keeps enclosures valid). Division by an interval containing zero
//! returns [`Interval::ENTIRE`]; use [`Interval::checked_div`] to be told instead.
//!
//! ```
//! use cablestatics_core::interval::Interval;
//! let x = Interval::new(1.0, 2.0);
//! let y = Interval::point(0.1);
//! let z = x * y - Interval::point(0.3);
//! // Whatever the rounding, a value computed from members of the operands is inside.
//! assert!(z.contains(1.5 * 0.1 - 0.3));
//! assert!(z.lo <= -0.2 && z.hi >= -0.1);
//! assert!(Interval::new(0.5, 0.6).is_subset_interior_of(&Interval::new(0.0, 1.0)));
//! ```

use std::fmt;
use std::ops::{Add, AddAssign, Div, Mul, MulAssign, Neg, Sub, SubAssign};

/// The least floating-point number greater than `x` (`x` itself for `+inf` and NaN; the least
/// positive subnormal for `0` and `-0`).
///
/// Written with bit operations (a floating-point number's bits, read as a signed integer, step by
/// one to its neighbour away from or towards zero), so that it does not need a recent standard
/// library, and without a branch on the sign.
#[inline]
pub fn next_up(x: f64) -> f64 {
    if x.is_nan() || x == f64::INFINITY {
        return x;
    }
    // -0 becomes +0, whose successor is the least subnormal.
    let bits = (x + 0.0).to_bits() as i64;
    // +1 for positive numbers (away from zero), -1 for negative ones (towards zero).
    let step = (bits >> 63) | 1;
    f64::from_bits(bits.wrapping_add(step) as u64)
}

/// The greatest floating-point number less than `x` (`x` itself for `-inf` and NaN).
#[inline]
pub fn next_down(x: f64) -> f64 {
    -next_up(-x)
}

/// A closed interval `[lo, hi]` of real numbers with outward-rounded arithmetic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Interval {
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
}

/// `a * b` with `0 * inf = 0`.
fn product(a: f64, b: f64) -> f64 {
    if a == 0.0 || b == 0.0 {
        0.0
    } else {
        a * b
    }
}

/// Minimum and maximum of four numbers, NaN if any is NaN.
fn min_max4(v: [f64; 4]) -> (f64, f64) {
    if v.iter().any(|x| x.is_nan()) {
        return (f64::NAN, f64::NAN);
    }
    let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo, hi)
}

impl Interval {
    /// `[0, 0]`.
    pub const ZERO: Interval = Interval { lo: 0.0, hi: 0.0 };
    /// `[1, 1]`.
    pub const ONE: Interval = Interval { lo: 1.0, hi: 1.0 };
    /// The whole real line `[-inf, inf]`.
    pub const ENTIRE: Interval = Interval {
        lo: f64::NEG_INFINITY,
        hi: f64::INFINITY,
    };
    /// The interval with NaN bounds that invalid operations return.
    pub const NAN: Interval = Interval {
        lo: f64::NAN,
        hi: f64::NAN,
    };

    /// `[lo, hi]`.
    ///
    /// # Panics
    /// If `lo > hi` or either bound is NaN.
    pub fn new(lo: f64, hi: f64) -> Interval {
        assert!(
            lo <= hi,
            "interval bounds out of order or NaN: [{lo}, {hi}]"
        );
        Interval { lo, hi }
    }

    /// The degenerate interval `[x, x]` (exact: `x` is a floating-point number).
    pub fn point(x: f64) -> Interval {
        Interval { lo: x, hi: x }
    }

    /// An interval containing `[center - radius, center + radius]` (`radius >= 0`).
    pub fn around(center: f64, radius: f64) -> Interval {
        Interval::point(center) + Interval::new(-radius, radius)
    }

    /// Lower bound rounded down, upper bound rounded up (NaN stays NaN).
    #[inline]
    fn outward(lo: f64, hi: f64) -> Interval {
        Interval {
            lo: next_down(lo),
            hi: next_up(hi),
        }
    }

    /// `X * Y` when a bound product is NaN: `0 * inf` is taken as 0, NaN operands give NaN.
    fn mul_special(self, o: Interval) -> Interval {
        if self.is_nan() || o.is_nan() {
            return Interval::NAN;
        }
        let (lo, hi) = min_max4([
            product(self.lo, o.lo),
            product(self.lo, o.hi),
            product(self.hi, o.lo),
            product(self.hi, o.hi),
        ]);
        Interval::outward(lo, hi)
    }

    /// `k X` for a floating-point `k`: two products instead of four.
    #[inline]
    fn scale(self, k: f64) -> Interval {
        let (a, b) = (k * self.lo, k * self.hi);
        if a.is_nan() || b.is_nan() {
            return Interval::point(k).mul_special(self);
        }
        Interval::outward(a.min(b), a.max(b))
    }

    /// Whether a bound is NaN (the result of an invalid operation).
    pub fn is_nan(&self) -> bool {
        self.lo.is_nan() || self.hi.is_nan()
    }

    /// Whether both bounds are finite.
    pub fn is_finite(&self) -> bool {
        self.lo.is_finite() && self.hi.is_finite()
    }

    /// A floating-point number in the interval, halfway up to rounding (the bound of a degenerate
    /// interval, 0 for [`Interval::ENTIRE`], NaN for an interval with a NaN bound).
    pub fn mid(&self) -> f64 {
        if self.is_nan() {
            return f64::NAN;
        }
        if self.lo == self.hi {
            return self.lo;
        }
        if self.lo == f64::NEG_INFINITY && self.hi == f64::INFINITY {
            return 0.0;
        }
        // Halving first avoids overflow; the result is clamped into the interval.
        (0.5 * self.lo + 0.5 * self.hi).max(self.lo).min(self.hi)
    }

    /// An upper bound of `hi - lo`.
    pub fn width(&self) -> f64 {
        if self.lo == self.hi {
            0.0
        } else {
            next_up(self.hi - self.lo)
        }
    }

    /// An upper bound of the radius: `[mid - rad, mid + rad]` contains the interval.
    pub fn rad(&self) -> f64 {
        let m = self.mid();
        next_up((m - self.lo).max(self.hi - m))
    }

    /// Magnitude `max |x|` over the interval.
    pub fn mag(&self) -> f64 {
        self.lo.abs().max(self.hi.abs())
    }

    /// Mignitude `min |x|` over the interval (0 if it contains 0).
    pub fn mig(&self) -> f64 {
        if self.contains(0.0) {
            0.0
        } else {
            self.lo.abs().min(self.hi.abs())
        }
    }

    /// Whether `x` is in the interval.
    pub fn contains(&self, x: f64) -> bool {
        self.lo <= x && x <= self.hi
    }

    /// Whether `other` is a subset of this interval.
    pub fn contains_interval(&self, other: &Interval) -> bool {
        self.lo <= other.lo && other.hi <= self.hi
    }

    /// Whether this interval lies in the interior of `other`: `other.lo < lo` and `hi < other.hi`.
    pub fn is_subset_interior_of(&self, other: &Interval) -> bool {
        other.lo < self.lo && self.hi < other.hi
    }

    /// The smallest interval containing both.
    pub fn hull(&self, other: &Interval) -> Interval {
        if self.is_nan() || other.is_nan() {
            return Interval::NAN;
        }
        Interval {
            lo: self.lo.min(other.lo),
            hi: self.hi.max(other.hi),
        }
    }

    /// The intersection, `None` if empty.
    pub fn intersection(&self, other: &Interval) -> Option<Interval> {
        let lo = self.lo.max(other.lo);
        let hi = self.hi.min(other.hi);
        (lo <= hi).then_some(Interval { lo, hi })
    }

    /// `{x^2 : x in X}` (tighter than `X * X` when `X` contains 0).
    #[inline]
    pub fn sqr(&self) -> Interval {
        if self.is_nan() {
            return Interval::NAN;
        }
        let (a, b) = (self.lo.abs(), self.hi.abs());
        if self.contains(0.0) {
            let m = a.max(b);
            Interval {
                lo: 0.0,
                hi: next_up(m * m),
            }
        } else {
            let (s, l) = if a < b { (a, b) } else { (b, a) };
            Interval {
                lo: next_down(s * s).max(0.0),
                hi: next_up(l * l),
            }
        }
    }

    /// `{1 / x : x in X}`, `None` if `X` contains 0.
    pub fn recip(&self) -> Option<Interval> {
        Interval::ONE.checked_div(self)
    }

    /// `{x / y : x in X, y in Y}`, `None` if `Y` contains 0.
    pub fn checked_div(&self, other: &Interval) -> Option<Interval> {
        if other.contains(0.0) || other.is_nan() {
            return None;
        }
        let (lo, hi) = min_max4([
            self.lo / other.lo,
            self.lo / other.hi,
            self.hi / other.lo,
            self.hi / other.hi,
        ]);
        Some(Interval::outward(lo, hi))
    }
}

impl fmt::Display for Interval {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "[{:e}, {:e}]", self.lo, self.hi)
    }
}

impl From<f64> for Interval {
    fn from(x: f64) -> Interval {
        Interval::point(x)
    }
}

impl Neg for Interval {
    type Output = Interval;
    #[inline]
    fn neg(self) -> Interval {
        Interval {
            lo: -self.hi,
            hi: -self.lo,
        }
    }
}

impl Add for Interval {
    type Output = Interval;
    #[inline]
    fn add(self, o: Interval) -> Interval {
        Interval::outward(self.lo + o.lo, self.hi + o.hi)
    }
}

impl Sub for Interval {
    type Output = Interval;
    #[inline]
    fn sub(self, o: Interval) -> Interval {
        Interval::outward(self.lo - o.hi, self.hi - o.lo)
    }
}

impl Mul for Interval {
    type Output = Interval;
    #[inline]
    fn mul(self, o: Interval) -> Interval {
        let (a, b) = (self.lo * o.lo, self.lo * o.hi);
        let (c, d) = (self.hi * o.lo, self.hi * o.hi);
        if (a.is_nan() || b.is_nan()) || (c.is_nan() || d.is_nan()) {
            return self.mul_special(o);
        }
        Interval::outward(a.min(b).min(c.min(d)), a.max(b).max(c.max(d)))
    }
}

impl Div for Interval {
    type Output = Interval;
    /// [`Interval::ENTIRE`] if the divisor contains 0.
    fn div(self, o: Interval) -> Interval {
        if self.is_nan() || o.is_nan() {
            return Interval::NAN;
        }
        self.checked_div(&o).unwrap_or(Interval::ENTIRE)
    }
}

macro_rules! scalar_ops {
    ($($tr:ident $f:ident),*) => {$(
        impl $tr<f64> for Interval {
            type Output = Interval;
            fn $f(self, o: f64) -> Interval {
                $tr::$f(self, Interval::point(o))
            }
        }
        impl $tr<Interval> for f64 {
            type Output = Interval;
            fn $f(self, o: Interval) -> Interval {
                $tr::$f(Interval::point(self), o)
            }
        }
    )*};
}
scalar_ops!(Add add, Sub sub, Div div);

impl Mul<f64> for Interval {
    type Output = Interval;
    #[inline]
    fn mul(self, k: f64) -> Interval {
        self.scale(k)
    }
}

impl Mul<Interval> for f64 {
    type Output = Interval;
    #[inline]
    fn mul(self, x: Interval) -> Interval {
        x.scale(self)
    }
}

impl AddAssign for Interval {
    fn add_assign(&mut self, o: Interval) {
        *self = *self + o;
    }
}

impl SubAssign for Interval {
    fn sub_assign(&mut self, o: Interval) {
        *self = *self - o;
    }
}

impl MulAssign for Interval {
    fn mul_assign(&mut self, o: Interval) {
        *self = *self * o;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn next_up_and_down_step_one_ulp() {
        assert_eq!(next_up(1.0), 1.0 + f64::EPSILON);
        assert_eq!(next_down(1.0), 1.0 - f64::EPSILON / 2.0);
        assert_eq!(next_up(-1.0), -1.0 + f64::EPSILON / 2.0);
        assert_eq!(next_up(0.0), f64::from_bits(1));
        assert_eq!(next_up(-0.0), f64::from_bits(1));
        assert_eq!(next_down(0.0), -f64::from_bits(1));
        assert_eq!(next_up(f64::MAX), f64::INFINITY);
        assert_eq!(next_up(f64::INFINITY), f64::INFINITY);
        assert_eq!(next_up(f64::NEG_INFINITY), -f64::MAX);
        assert_eq!(next_down(f64::NEG_INFINITY), f64::NEG_INFINITY);
        assert!(next_up(f64::NAN).is_nan());
        assert_eq!(next_up(-f64::from_bits(1)), -0.0);
    }

    #[test]
    fn division_by_zero_containing_interval() {
        let x = Interval::new(1.0, 2.0);
        assert_eq!(x.checked_div(&Interval::new(-1.0, 1.0)), None);
        assert_eq!(x / Interval::new(0.0, 1.0), Interval::ENTIRE);
        assert!((Interval::NAN + x).is_nan());
        assert_eq!(
            Interval::ZERO * Interval::ENTIRE,
            Interval::outward(0.0, 0.0)
        );
    }
}
