//! The exception types and the mapping of core errors onto them.

use cablestatics_core as core;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    _core,
    CablestaticsError,
    PyValueError,
    "Base of the errors raised on purpose (a ValueError: they all come from bad input)."
);
create_exception!(_core, InputError, CablestaticsError, "Bad input.");
create_exception!(_core, RobotError, InputError, "An invalid robot model.");
create_exception!(
    _core,
    PoseError,
    InputError,
    "An invalid pose or request at a pose."
);
create_exception!(
    _core,
    MethodError,
    InputError,
    "A robot outside the scope of the requested method."
);

pub(crate) fn robot_err(e: core::ModelError) -> PyErr {
    RobotError::new_err(e.0)
}

pub(crate) fn pose_err(e: core::PoseError) -> PyErr {
    PoseError::new_err(e.0)
}

pub(crate) fn core_err(e: core::Error) -> PyErr {
    match e {
        core::Error::Model(m) => robot_err(m),
        core::Error::Pose(p) => pose_err(p),
        core::Error::Method(m) => MethodError::new_err(m.0),
    }
}
