//! A parameter homotopy along a complex arc between two parameter points, for tracking the
//! solutions of one real point to a nearby real point.
//!
//! Between two real parameter points the straight segment can meet the discriminant: where two
//! real solutions meet and turn into a complex pair, the segment passes through a singular
//! system, whatever its length. The arc
//! `p(s) = p0 + s (p1 - p0) + s (1 - s) w`, with `w` the chord `p1 - p0` turned in each
//! coordinate by a fixed phase, leaves the real parameters at once and meets the discriminant
//! (complex codimension one) with probability zero, at the cost of a path a little longer than
//! the chord.

use nalgebra::DMatrix;

use super::parameter::ParameterPoint;
use super::Homotopy;
use crate::double_double::DdComplex;
use crate::linalg::C64;

/// `H(z, s) = F(z; p0 + s (p1 - p0) + s (1 - s) w)`: a system along a complex arc from `start`
/// (`s = 0`) to `target` (`s = 1`).
#[derive(Debug, Clone, PartialEq)]
pub struct ArcHomotopy<P> {
    start: P,
    target: P,
    chord: P,
    bow: P,
}

impl<P: ParameterPoint> ArcHomotopy<P> {
    /// The arc from `start` to `target` bowed by the chord turned in coordinate `j` by the phase
    /// `1 + 2.399963 j` (so that the bow points out of every real subspace); at `s = 1/2` it is a
    /// quarter of the chord's length off the chord.
    pub fn new(start: P, target: P) -> ArcHomotopy<P> {
        let chord = target.minus(&start);
        let bow: Vec<C64> = chord
            .to_flat()
            .iter()
            .enumerate()
            .map(|(j, c)| c * C64::from_polar(1.0, 1.0 + 2.399963 * j as f64))
            .collect();
        let bow = start.with_flat(&bow);
        ArcHomotopy {
            start,
            target,
            chord,
            bow,
        }
    }

    /// Parameters at `s` (exactly `target` at `s = 1`).
    pub fn params_at(&self, s: f64) -> P {
        if s == 1.0 {
            return self.target.clone();
        }
        self.start
            .axpy(C64::new(s, 0.0), &self.chord)
            .axpy(C64::new(s * (1.0 - s), 0.0), &self.bow)
    }
}

impl<P: ParameterPoint> Homotopy for ArcHomotopy<P> {
    fn dim(&self) -> usize {
        self.start.dim()
    }

    fn value(&self, z: &[C64], s: f64, out: &mut [C64]) {
        self.params_at(s).residual(z, out);
    }

    fn value_and_jacobian(&self, z: &[C64], s: f64, out: &mut [C64], jac: &mut DMatrix<C64>) {
        self.params_at(s).residual_and_jacobian(z, out, jac);
    }

    fn derivative_s(&self, z: &[C64], s: f64, out: &mut [C64]) {
        let direction = self.chord.axpy(C64::new(1.0 - 2.0 * s, 0.0), &self.bow);
        self.params_at(s).parameter_derivative(z, &direction, out);
    }

    fn target_value_extended(&self, z: &[DdComplex], out: &mut [C64]) -> bool {
        self.target.residual_extended(z, out)
    }

    fn pole_distance(&self, z: &[C64]) -> f64 {
        self.start.pole_distance(z)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::homotopy::{track_paths, PathStatus, TrackerOptions};
    use crate::run::RunContext;

    /// `z^2 = p`: the parameter point is `p` itself.
    #[derive(Debug, Clone, PartialEq)]
    struct Square(C64);

    impl ParameterPoint for Square {
        fn dim(&self) -> usize {
            1
        }
        fn to_flat(&self) -> Vec<C64> {
            vec![self.0]
        }
        fn with_flat(&self, flat: &[C64]) -> Self {
            Square(flat[0])
        }
        fn axpy(&self, t: C64, dir: &Self) -> Self {
            Square(self.0 + t * dir.0)
        }
        fn residual(&self, z: &[C64], out: &mut [C64]) {
            out[0] = z[0] * z[0] - self.0;
        }
        fn residual_and_jacobian(&self, z: &[C64], out: &mut [C64], jac: &mut DMatrix<C64>) {
            self.residual(z, out);
            jac[(0, 0)] = z[0] * 2.0;
        }
        fn parameter_derivative(&self, _z: &[C64], dir: &Self, out: &mut [C64]) {
            out[0] = -dir.0;
        }
    }

    #[test]
    fn the_arc_ends_at_both_points_and_leaves_the_real_line() {
        let h = ArcHomotopy::new(Square(C64::new(1.0, 0.0)), Square(C64::new(4.0, 0.0)));
        assert_eq!(h.params_at(0.0), Square(C64::new(1.0, 0.0)));
        assert_eq!(h.params_at(1.0), Square(C64::new(4.0, 0.0)));
        assert!(h.params_at(0.5).0.im.abs() > 0.5);
        // dH/ds against a central difference.
        let (z, s, d) = ([C64::new(1.3, 0.2)], 0.3, 1e-6);
        let (mut hi, mut lo, mut ds) = ([C64::default()], [C64::default()], [C64::default()]);
        h.value(&z, s + d, &mut hi);
        h.value(&z, s - d, &mut lo);
        h.derivative_s(&z, s, &mut ds);
        assert!(((hi[0] - lo[0]) / (2.0 * d) - ds[0]).norm() < 1e-8);
    }

    #[test]
    fn real_roots_that_meet_on_the_segment_pass_around_on_the_arc() {
        // z^2 = p from p = 1 to p = -1: on the segment the roots +-1 meet at p = 0 (a singular
        // point); on the arc each goes on to its own root, +-i.
        let h = ArcHomotopy::new(Square(C64::new(1.0, 0.0)), Square(C64::new(-1.0, 0.0)));
        let starts = vec![vec![C64::new(1.0, 0.0)], vec![C64::new(-1.0, 0.0)]];
        let r = track_paths(
            &h,
            &starts,
            &TrackerOptions::default(),
            &RunContext::unbounded(),
        );
        assert!(r.iter().all(|p| p.status == PathStatus::Success), "{r:?}");
        let ends: Vec<C64> = r.iter().map(|p| p.endpoint[0]).collect();
        assert!((ends[0] - ends[1]).norm() > 1.0, "{ends:?}");
        assert!(ends
            .iter()
            .all(|e| (e.norm() - 1.0).abs() < 1e-10 && e.re.abs() < 1e-10));
    }
}
