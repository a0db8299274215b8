//! Python bindings of `cablestatics-core`: one-line wrappers and the exception types.
//!
//! The Python package (`python/cablestatics`) converts user input to float64 numpy arrays and
//! checks shapes before calling in here; values are validated by the core crate.

mod check;
mod convert;
mod dgp;
mod dynamics;
mod errors;
mod inverse;
mod pose;
mod robot;
mod run;
mod start_system;
mod track;
mod twocable;

use cablestatics_core as core;
use pyo3::prelude::*;

use errors::{CablestaticsError, InputError, MethodError, PoseError, RobotError};

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    // The exceptions are public as `cablestatics.<Name>`; say so in their repr and tracebacks.
    for (name, ty) in [
        ("CablestaticsError", py.get_type::<CablestaticsError>()),
        ("InputError", py.get_type::<InputError>()),
        ("RobotError", py.get_type::<RobotError>()),
        ("PoseError", py.get_type::<PoseError>()),
        ("MethodError", py.get_type::<MethodError>()),
    ] {
        ty.setattr("__module__", "cablestatics")?;
        m.add(name, ty)?;
    }
    m.add_class::<robot::NativeRobot>()?;
    m.add_function(wrap_pyfunction!(pose::normalize_quaternion, m)?)?;
    m.add_function(wrap_pyfunction!(pose::quaternion_to_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(pose::matrix_to_quaternion, m)?)?;
    m.add_function(wrap_pyfunction!(check::check, m)?)?;
    m.add_function(wrap_pyfunction!(check::classify_batch, m)?)?;
    m.add_function(wrap_pyfunction!(twocable::two_cable_frame, m)?)?;
    m.add_function(wrap_pyfunction!(twocable::solve_two_cable, m)?)?;
    m.add_function(wrap_pyfunction!(twocable::inverse_two_cable, m)?)?;
    m.add_function(wrap_pyfunction!(dgp::solve_homotopy, m)?)?;
    m.add_function(wrap_pyfunction!(start_system::prepare, m)?)?;
    m.add_function(wrap_pyfunction!(start_system::homotopy_subsets, m)?)?;
    m.add_class::<start_system::NativeStartSystem>()?;
    m.add_class::<dgp::NativeWarmStart>()?;
    m.add_class::<inverse::NativeInverseWarmStart>()?;
    m.add("START_SYSTEM_VERSION", start_system::VERSION)?;
    m.add_function(wrap_pyfunction!(track::track_equilibrium, m)?)?;
    m.add_function(wrap_pyfunction!(dynamics::settle, m)?)?;
    m.add_function(wrap_pyfunction!(inverse::inverse_general, m)?)?;
    let classes: Vec<&str> = core::StabilityClass::ALL
        .iter()
        .map(|c| c.symbol())
        .collect();
    m.add("STABILITY_CLASSES", classes)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
