//! # cablestatics-core
//!
//! Statics and stability of crane-type (suspended) cable-driven parallel robots: a rigid platform
//! hangs under gravity from `n` cables of set lengths. This crate implements the model and the
//! stability test of Carricato and Merlet, "Stability Analysis of Underconstrained Cable-Driven
//! Parallel Robots", IEEE Trans. Robotics 29(1), 2013, sections II and III.
//!
//! - [`Robot`], [`Cable`]: the validated model;
//! - [`Pose`]: position of the centre of mass and unit quaternion;
//! - [`statics()`]: cable vectors, least-squares tensions, force and moment residual;
//! - [`check()`]: statics, the spatial and planar reduced Hessians and their classes, feasibility;
//! - [`BatchClassifier`]: the same classification for many configurations, allocation-free;
//! - [`twocable`]: the paper's closed-form direct and inverse problems of the 2-2 robot;
//! - [`polish()`]: Newton refinement of an equilibrium on the full spatial equations, and
//!   [`polish_at_lengths`] for a statically indeterminate one;
//! - [`systems`], [`homotopy`]: the m-m equilibrium systems and the generic path tracker;
//! - [`start`]: the stored start solutions of every system (direct and inverse problems);
//! - [`dgp`]: every equilibrium of any robot, over all taut subsets, by parameter homotopy;
//! - [`track`]: one equilibrium followed along a cable-length trajectory, with its events;
//! - [`dynamics`]: the damped fall of a released platform and where it comes to rest;
//! - [`igp`]: the inverse problem of 3 to 5 taut cables with the position of `G` assigned;
//! - [`distribution`]: the tension distributions of statically indeterminate poses: the
//!   vertices of their polytope, the range of each tension, the stability at each vertex;
//! - [`certify()`]: interval Krawczyk proof that a real equilibrium is isolated and unique in a
//!   small box ([`interval`]: outward-rounded interval arithmetic).
//!
//! Conventions are those of the project's design notes: `gravity` is the unit direction of the
//! weight, quaternions are `(w, x, y, z)`, cables are indexed from 0.

pub mod batch;
pub mod certify;
pub mod check;
pub mod dgp;
pub mod distribution;
pub mod double_double;
pub mod dynamics;
pub mod error;
pub mod homotopy;
pub mod igp;
pub mod interval;
pub mod linalg;
pub mod polish;
pub mod poly;
pub mod pose;
pub mod robot;
pub mod run;
pub mod stability;
pub mod start;
pub mod statics;
pub mod systems;
pub mod tolerance;
pub mod track;
pub mod twocable;

pub use batch::{BatchClassifier, BatchEntry};
pub use certify::{certify, Certificate};
pub use check::{check, check_with_multipliers, taut_from_lengths, validate_taut, CheckReport};
pub use dgp::{DgpOptions, DgpSolution, Family, SubsetReport};
pub use distribution::{tension_range, StableDistributions, TensionRange};
pub use dynamics::{settle, SettleOptions, Settled};
pub use error::{Error, MethodError, ModelError, PoseError};
pub use polish::{independent_cables, polish, polish_at_lengths, Polished};
pub use pose::{
    matrix_to_quaternion, normalize_quaternion, quaternion_to_matrix, Pose, MAX_POSITION,
};
pub use robot::{Cable, Robot, MAX_MAGNITUDE, MIN_MAGNITUDE, POINT_MASS_TOL};
pub use run::{RunContext, Stopped};
pub use stability::{Definiteness, StabilityClass};
pub use statics::{
    cable_states, configuration_points, same_configuration, statics, CableState, Statics, Workspace,
};
pub use tolerance::Tolerances;
