//! Conversions between numpy arrays and the core's types.

use cablestatics_core as core;
use nalgebra::Vector3;
use numpy::{IntoPyArray, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::errors::{pose_err, InputError, PoseError};

pub(crate) fn vec3(a: &PyReadonlyArray1<'_, f64>, what: &str) -> PyResult<Vector3<f64>> {
    let s = a
        .as_slice()
        .map_err(|_| InputError::new_err(format!("{what}: not contiguous")))?;
    if s.len() != 3 {
        return Err(InputError::new_err(format!(
            "{what} must have 3 components (got {})",
            s.len()
        )));
    }
    Ok(Vector3::new(s[0], s[1], s[2]))
}

pub(crate) fn rows3(a: &PyReadonlyArray2<'_, f64>, what: &str) -> PyResult<Vec<Vector3<f64>>> {
    let v = a.as_array();
    if v.ncols() != 3 {
        return Err(InputError::new_err(format!(
            "{what} must have shape (n, 3) (got ({}, {}))",
            v.nrows(),
            v.ncols()
        )));
    }
    Ok(v.rows()
        .into_iter()
        .map(|r| Vector3::new(r[0], r[1], r[2]))
        .collect())
}

pub(crate) fn quat(a: &PyReadonlyArray1<'_, f64>) -> PyResult<[f64; 4]> {
    let s = a
        .as_slice()
        .map_err(|_| InputError::new_err("quaternion: not contiguous"))?;
    if s.len() != 4 {
        return Err(PoseError::new_err(format!(
            "quaternion must have 4 components (w, x, y, z) (got {})",
            s.len()
        )));
    }
    Ok([s[0], s[1], s[2], s[3]])
}

pub(crate) fn matrix_to_py<'py>(
    py: Python<'py>,
    m: &nalgebra::DMatrix<f64>,
) -> Bound<'py, PyArray2<f64>> {
    let rows: Vec<Vec<f64>> = (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect();
    if rows.is_empty() || m.ncols() == 0 {
        return numpy::ndarray::Array2::<f64>::zeros((m.nrows(), m.ncols())).into_pyarray(py);
    }
    PyArray2::from_vec2(py, &rows).expect("rectangular")
}

/// A validated robot model (the Python `cablestatics.Robot` wraps it).
pub(crate) fn tolerances(
    length_tol: f64,
    residual_tol: f64,
    tension_tol: f64,
    eig_tol: f64,
) -> PyResult<core::Tolerances> {
    for (name, v) in [
        ("length_tol", length_tol),
        ("residual_tol", residual_tol),
        ("tension_tol", tension_tol),
        ("eig_tol", eig_tol),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(InputError::new_err(format!(
                "{name} must be finite and >= 0 (got {v})"
            )));
        }
    }
    Ok(core::Tolerances {
        length: length_tol,
        residual: residual_tol,
        tension: tension_tol,
        eigenvalue: eig_tol,
        ..core::Tolerances::default()
    })
}

pub(crate) fn pose_of(
    position: &PyReadonlyArray1<'_, f64>,
    quaternion: &PyReadonlyArray1<'_, f64>,
) -> PyResult<core::Pose> {
    let x = vec3(position, "position")?;
    core::Pose::new(x, quat(quaternion)?).map_err(pose_err)
}
