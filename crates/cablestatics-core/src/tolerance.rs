//! The tolerances that decide "taut", "equilibrium", "feasible" and "zero eigenvalue".
//!
//! All are relative, so that a robot in millimetres and the same robot in metres get the same
//! answers:
//!
//! | field        | meaning                                                                    |
//! |--------------|----------------------------------------------------------------------------|
//! | `length`     | a cable is at its length if `| |s_i| - rho_i | <= length * rho_i`           |
//! | `residual`   | equilibrium if `max(|f| / Q, |m| / (Q L)) <= residual` (`L`: length scale)  |
//! | `tension`    | a taut cable pushes if `tau_i < -tension * Q`                               |
//! | `eigenvalue` | an eigenvalue `mu` of `H_r` is zero if `|mu| <= eigenvalue * ||H||_F`       |
//! | `planar`     | points lie in one vertical plane if within `planar * size` of it            |
//!
//! The defaults suit poses printed with 4 to 6 significant digits, as in the paper's tables:
//! a pose known to 1e-4 cannot resolve tensions or residuals better than about 1e-4 of the load.

/// Relative tolerances; see the module documentation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerances {
    /// Relative tolerance on cable lengths.
    pub length: f64,
    /// Relative tolerance on the force and moment residual.
    pub residual: f64,
    /// Relative tolerance on negative tensions.
    pub tension: f64,
    /// Relative threshold below which an eigenvalue of the reduced Hessian counts as zero.
    pub eigenvalue: f64,
    /// Relative tolerance of the vertical-plane test for the planar stability variant.
    pub planar: f64,
}

impl Default for Tolerances {
    fn default() -> Self {
        Tolerances {
            length: 1e-4,
            residual: 1e-4,
            tension: 1e-4,
            eigenvalue: 1e-8,
            planar: 1e-6,
        }
    }
}
