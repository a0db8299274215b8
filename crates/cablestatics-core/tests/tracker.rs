//! The tracker on univariate homotopies with known paths: roots of a cubic, a path that
//! diverges, and paths that pass near a pole (the predictors and the progress rule).

use cablestatics_core::homotopy::{
    FailReason, Homotopy, PathStatus, Predictor, Tracker, TrackerOptions,
};
use cablestatics_core::linalg::C64;
use nalgebra::DMatrix;

/// `H(z, s) = (s - s*) z - 1`: the path `z(s) = 1 / (s - s*)` from `z(0) = -1 / s*` to
/// `1 / (1 - s*)` passes at distance `|Im s*|` from its pole, where `|z|` peaks at
/// `1 / |Im s*|`: a path that nearly goes to infinity, as on the m-m systems.
struct NearPole {
    pole: C64,
}

impl NearPole {
    fn start(&self) -> Vec<C64> {
        vec![-1.0 / self.pole]
    }

    fn end(&self) -> C64 {
        1.0 / (1.0 - self.pole)
    }
}

impl Homotopy for NearPole {
    fn dim(&self) -> usize {
        1
    }
    fn value(&self, z: &[C64], s: f64, out: &mut [C64]) {
        out[0] = (s - self.pole) * z[0] - 1.0;
    }
    fn value_and_jacobian(&self, z: &[C64], s: f64, out: &mut [C64], jac: &mut DMatrix<C64>) {
        self.value(z, s, out);
        jac[(0, 0)] = s - self.pole;
    }
    fn derivative_s(&self, z: &[C64], _s: f64, out: &mut [C64]) {
        out[0] = z[0];
    }
}

fn options(predictor: Predictor) -> TrackerOptions {
    TrackerOptions {
        predictor,
        ..TrackerOptions::default()
    }
}

#[test]
fn the_rational_predictor_passes_a_near_pole_in_a_fraction_of_the_steps() {
    for im in [1e-2, 1e-3, 1e-4] {
        let h = NearPole {
            pole: C64::new(0.5, im),
        };
        let mut attempts = Vec::new();
        for predictor in [Predictor::Rational, Predictor::Polynomial] {
            let mut o = options(predictor);
            o.progress_window = 0;
            let r = Tracker::new(&h, o).track(&h.start());
            assert!(r.is_success(), "{predictor:?}, Im s* = {im}: {r:?}");
            assert!((r.endpoint[0] - h.end()).norm() < 1e-12, "{r:?}");
            attempts.push(r.steps + r.rejected);
        }
        // The rational interpolant is exact on this path: its steps are bounded by the step
        // size limits alone, while the polynomial's shrink with the distance to the pole.
        assert!(
            3 * attempts[0] < attempts[1],
            "Im s* = {im}: rational {} against polynomial {} steps",
            attempts[0],
            attempts[1]
        );
    }
}

#[test]
fn a_crawling_path_fails_for_lack_of_progress_where_it_crawls() {
    let h = NearPole {
        pole: C64::new(0.5, 1e-6),
    };
    let mut o = options(Predictor::Polynomial);
    o.progress_window = 0;
    let patient = Tracker::new(&h, o.clone()).track(&h.start());
    o.progress_window = 20;
    let r = Tracker::new(&h, o).track(&h.start());
    let PathStatus::Failed(FailReason::NoProgress { s }) = r.status else {
        panic!("not failed for lack of progress: {r:?}");
    };
    assert!((s - 0.5).abs() < 1e-3, "stopped at s = {s}");
    assert_eq!((r.steps + r.rejected) % 20, 0);
    // Without the rule the same path takes many more steps there.
    assert!(
        patient.steps + patient.rejected > 2 * (r.steps + r.rejected),
        "{patient:?} {r:?}"
    );
}

/// `H(z, s) = gamma (1 - s) (z^3 - 1) + s (z^3 - 8 z)`, with the "gamma trick" so that no
/// singular point lies on the path; its endpoints are `0` and `+-sqrt(8)`.
struct Cubic;

const GAMMA: C64 = C64::new(0.6, 0.8);

impl Homotopy for Cubic {
    fn dim(&self) -> usize {
        1
    }
    fn value(&self, z: &[C64], s: f64, out: &mut [C64]) {
        let z = z[0];
        out[0] = (z * z * z - 1.0) * GAMMA * (1.0 - s) + (z * z * z - z * 8.0) * s;
    }
    fn value_and_jacobian(&self, z: &[C64], s: f64, out: &mut [C64], jac: &mut DMatrix<C64>) {
        self.value(z, s, out);
        let z = z[0];
        jac[(0, 0)] = z * z * 3.0 * (GAMMA * (1.0 - s) + s) - 8.0 * s;
    }
    fn derivative_s(&self, z: &[C64], _s: f64, out: &mut [C64]) {
        let z = z[0];
        out[0] = z * z * z * (C64::new(1.0, 0.0) - GAMMA) - z * 8.0 + GAMMA;
    }
}

#[test]
fn tracks_a_univariate_homotopy() {
    let mut t = Tracker::new(&Cubic, TrackerOptions::default());
    let mut ends = Vec::new();
    for k in 0..3 {
        let a = std::f64::consts::TAU * k as f64 / 3.0;
        let r = t.track(&[C64::from_polar(1.0, a)]);
        assert!(r.is_success(), "{r:?}");
        ends.push(r.endpoint[0]);
    }
    let s8 = 8f64.sqrt();
    for root in [0.0, s8, -s8] {
        assert!(ends.iter().any(|z| (z - root).norm() < 1e-12), "{ends:?}");
    }
}

/// `H(z, s) = (1 - s) (z^2 - 1) + gamma s (z - 2)`: at `s = 1` the quadratic drops to a linear
/// equation, so one path ends at `z = 2` and the other diverges like `1 / (1 - s)`.
struct Degree;

impl Homotopy for Degree {
    fn dim(&self) -> usize {
        1
    }
    fn value(&self, z: &[C64], s: f64, out: &mut [C64]) {
        let z = z[0];
        out[0] = (z * z - 1.0) * (1.0 - s) + (z - 2.0) * GAMMA * s;
    }
    fn value_and_jacobian(&self, z: &[C64], s: f64, out: &mut [C64], jac: &mut DMatrix<C64>) {
        self.value(z, s, out);
        jac[(0, 0)] = z[0] * 2.0 * (1.0 - s) + GAMMA * s;
    }
    fn derivative_s(&self, z: &[C64], _s: f64, out: &mut [C64]) {
        let z = z[0];
        out[0] = -(z * z - 1.0) + (z - 2.0) * GAMMA;
    }
}

#[test]
fn a_diverging_path_is_at_infinity() {
    let mut t = Tracker::new(&Degree, TrackerOptions::default());
    let a = t.track(&[C64::new(1.0, 0.0)]);
    let b = t.track(&[C64::new(-1.0, 0.0)]);
    let (fin, inf) = if a.is_success() { (a, b) } else { (b, a) };
    assert!(fin.is_success(), "{fin:?}");
    assert!((fin.endpoint[0] - 2.0).norm() < 1e-12);
    assert_eq!(inf.status, PathStatus::AtInfinity, "{inf:?}");
}
