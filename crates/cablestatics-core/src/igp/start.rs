//! Start systems of the inverse-problem homotopies, computed by monodromy.
//!
//! As for the direct problem ([`crate::homotopy::monodromy`]), a generic complex parameter point
//! `p*` and all the solutions of the inverse-problem system at `p*` are computed once, offline,
//! by the seeded tool `cablestatics-monodromy --igp`, and stored in the crate's `data/`
//! directory ([`stored_igp_start`]). The seed solution:
//!
//! 1. draw `e`, `lambda`, the attach points `b_i` and a chart `c` at random (complex, `c`
//!    scaled so that `c . e = 1`), and conditions `f_j` random, made to vanish at `e` by
//!    `f_j <- f_j - (f_j . e) c`;
//! 2. the moment equations `sum_i lambda_i r_i x d_i = 0` are linear in the offsets `d_i`: draw
//!    them at random and correct them by the minimum-norm (bilinear) solution of the 3 x 3m
//!    linear system;
//! 3. the force equation gives `g = sum_i lambda_i (d_i + r_i)`.
//!
//! Monodromy loops ([`monodromy_loops`]) then find the other solutions; independent seeds that
//! agree on the count, and a count that stops growing, are the completeness check. The generic
//! numbers are [`igp_generic_count`].

use nalgebra::{DMatrix, Vector4};
use rand_chacha::rand_core::SeedableRng;
use rand_chacha::ChaCha20Rng;

use super::system::{isotropy, IgpParams, MAX_IGP_TAUT, MIN_IGP_TAUT};
use crate::homotopy::monodromy::{
    complex_normal, monodromy_loops, random_point, random_vector3, Monodromy, MonodromyOptions,
    StartPoints, StoredParams,
};
use crate::homotopy::solve_in_place;
use crate::linalg::{CVector3, C64};
use crate::systems::mm::rotate_unnormalized;

/// Generic number of solutions of the inverse-problem system, `m = 3..=5` (`None` otherwise).
pub fn igp_generic_count(m: usize) -> Option<usize> {
    match m {
        3 => Some(IGP_COUNTS[0]),
        4 => Some(IGP_COUNTS[1]),
        5 => Some(IGP_COUNTS[2]),
        _ => None,
    }
}

/// The generic counts for `m = 3, 4, 5`, established by monodromy (see the data files).
const IGP_COUNTS: [usize; 3] = [24, 16, 6];

/// Start data of the inverse problem (solutions of `4 + m` entries).
pub type IgpStartData = StartPoints<IgpParams>;

/// What [`igp_monodromy`] did.
pub type IgpMonodromyReport = Monodromy<IgpParams>;

impl StoredParams for IgpParams {
    fn cables(&self) -> usize {
        self.m()
    }

    fn unknowns(m: usize) -> usize {
        4 + m
    }

    fn n_params(m: usize) -> usize {
        IgpParams::n_params(m)
    }

    fn from_flat_of(m: usize, flat: &[C64]) -> Option<Self> {
        IgpParams::from_flat(m, flat)
    }
}

/// A random parameter point with one solution known by construction (module documentation).
///
/// # Panics
/// If `m` is not in `3..=5`.
pub fn igp_seed_solution(m: usize, rng: &mut ChaCha20Rng) -> (IgpParams, Vec<C64>) {
    assert!(
        (MIN_IGP_TAUT..=MAX_IGP_TAUT).contains(&m),
        "m must be 3..=5"
    );
    let e = Vector4::from_fn(|_, _| complex_normal(rng));
    let lambda: Vec<C64> = (0..m).map(|_| complex_normal(rng)).collect();
    let attach: Vec<CVector3> = (0..m).map(|_| random_vector3(rng)).collect();
    let raw_chart = Vector4::from_fn(|_, _| complex_normal(rng));
    let chart = raw_chart / raw_chart.dot(&e);
    let conditions: Vec<Vector4<C64>> = (0..m - 3)
        .map(|_| {
            let f = Vector4::from_fn(|_, _| complex_normal(rng));
            f - chart * f.dot(&e)
        })
        .collect();
    let inv = C64::new(1.0, 0.0) / e.dot(&e);
    let r: Vec<CVector3> = attach
        .iter()
        .map(|b| rotate_unnormalized(&e, b) * inv)
        .collect();
    // Moment: sum K_i d_i = 0 with K_i = lambda_i [r_i]_x; correct d_i -= K_i^T y where
    // (sum K_i K_i^T) y = sum K_i d_i.
    let mut offsets: Vec<CVector3> = (0..m).map(|_| random_vector3(rng)).collect();
    let mut residual = CVector3::zeros();
    let mut gram3 = nalgebra::Matrix3::<C64>::zeros();
    for i in 0..m {
        let k = r[i].cross_matrix() * lambda[i];
        residual += k * offsets[i];
        gram3 += k * k.transpose();
    }
    let mut gram = DMatrix::from_fn(3, 3, |a, b| gram3[(a, b)]);
    let mut y = [residual[0], residual[1], residual[2]];
    assert!(solve_in_place(&mut gram, &mut y), "degenerate seed");
    let y = CVector3::new(y[0], y[1], y[2]);
    for i in 0..m {
        offsets[i] -= (r[i].cross_matrix() * lambda[i]).transpose() * y;
    }
    let load: CVector3 = (0..m).map(|i| (offsets[i] + r[i]) * lambda[i]).sum();
    let params = IgpParams::new(&offsets, &attach, load, chart, &conditions);
    let mut z: Vec<C64> = e.iter().copied().collect();
    z.extend(&lambda);
    (params, z)
}

/// Whether `z` is an acceptable solution at `p`: small residual, away from `e . e = 0`.
fn acceptable(p: &IgpParams, z: &[C64]) -> bool {
    let scale = z.iter().map(|v| v.norm()).fold(1.0f64, f64::max);
    p.residual_norm(z) <= 1e-9 * scale * scale && isotropy(z) > 1e-8
}

/// Compute a generic parameter point of the inverse problem for `m` cables and all its
/// solutions, from `seed`.
pub fn igp_monodromy(m: usize, seed: u64, options: &MonodromyOptions) -> IgpMonodromyReport {
    let mut rng = ChaCha20Rng::seed_from_u64(seed);
    let (params, z0) = igp_seed_solution(m, &mut rng);
    let random = |rng: &mut ChaCha20Rng| random_point::<IgpParams>(m, rng);
    monodromy_loops(&params, z0, &mut rng, &random, &acceptable, options).report(seed, params)
}

/// The stored start data of the inverse problem (`3 <= m <= 5`), carried by the crate
/// (generated by `cablestatics-monodromy --igp`, see the header of each file in `data/`).
pub fn stored_igp_start(m: usize) -> Option<IgpStartData> {
    let text = match m {
        3 => include_str!("../../data/igp_start_m3.txt"),
        4 => include_str!("../../data/igp_start_m4.txt"),
        5 => include_str!("../../data/igp_start_m5.txt"),
        _ => return None,
    };
    Some(IgpStartData::parse(text).expect("stored start data are well formed"))
}
