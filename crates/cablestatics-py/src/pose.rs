//! Quaternion and rotation-matrix conversions.

use cablestatics_core as core;
use nalgebra::Matrix3;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::convert::quat;
use crate::errors::{pose_err, PoseError};

/// Normalise a quaternion (w, x, y, z).
#[pyfunction]
pub(crate) fn normalize_quaternion<'py>(
    py: Python<'py>,
    q: PyReadonlyArray1<'_, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let q = core::normalize_quaternion(quat(&q)?).map_err(pose_err)?;
    Ok(q.to_vec().into_pyarray(py))
}

/// Rotation matrix of a quaternion (w, x, y, z), normalised first.
#[pyfunction]
pub(crate) fn quaternion_to_matrix<'py>(
    py: Python<'py>,
    q: PyReadonlyArray1<'_, f64>,
) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let m = core::quaternion_to_matrix(quat(&q)?).map_err(pose_err)?;
    let rows: Vec<Vec<f64>> = (0..3)
        .map(|i| (0..3).map(|j| m[(i, j)]).collect())
        .collect();
    Ok(PyArray2::from_vec2(py, &rows).expect("3 x 3"))
}

/// Unit quaternion (w >= 0) of a rotation matrix.
#[pyfunction]
pub(crate) fn matrix_to_quaternion<'py>(
    py: Python<'py>,
    m: PyReadonlyArray2<'_, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let v = m.as_array();
    if v.shape() != [3, 3] {
        return Err(PoseError::new_err(format!(
            "rotation matrix must have shape (3, 3) (got {:?})",
            v.shape()
        )));
    }
    let mat = Matrix3::from_fn(|i, j| v[[i, j]]);
    let q = core::matrix_to_quaternion(&mat).map_err(pose_err)?;
    Ok(q.to_vec().into_pyarray(py))
}
