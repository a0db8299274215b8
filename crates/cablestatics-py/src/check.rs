//! Statics and stability at one pose, and of many configurations at once.

use cablestatics_core as core;
use nalgebra::Vector3;
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{matrix_to_py, pose_of, tolerances};
use crate::errors::{core_err, InputError, PoseError};
use crate::robot::NativeRobot;

/// Statics, stability and feasibility at one pose; see the Python `cablestatics.check`.
#[pyfunction]
#[pyo3(signature = (robot, position, quaternion, taut=None, *, length_tol=1e-4, residual_tol=1e-4,
                    tension_tol=1e-4, eig_tol=1e-8))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn check<'py>(
    py: Python<'py>,
    robot: &NativeRobot,
    position: PyReadonlyArray1<'_, f64>,
    quaternion: PyReadonlyArray1<'_, f64>,
    taut: Option<Vec<usize>>,
    length_tol: f64,
    residual_tol: f64,
    tension_tol: f64,
    eig_tol: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let tol = tolerances(length_tol, residual_tol, tension_tol, eig_tol)?;
    let pose = pose_of(&position, &quaternion)?;
    let r = &robot.inner;
    let rep = core::check(r, &pose, taut.as_deref(), &tol).map_err(core_err)?;
    report_dict(py, r, &rep)
}

/// Classify many configurations; see the Python `cablestatics.classify_batch`.
#[pyfunction]
#[pyo3(signature = (robot, positions, quaternions, taut, *, length_tol=1e-4, residual_tol=1e-4,
                    tension_tol=1e-4, eig_tol=1e-8))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn classify_batch<'py>(
    py: Python<'py>,
    robot: &NativeRobot,
    positions: PyReadonlyArray2<'_, f64>,
    quaternions: PyReadonlyArray2<'_, f64>,
    taut: PyReadonlyArray2<'_, bool>,
    length_tol: f64,
    residual_tol: f64,
    tension_tol: f64,
    eig_tol: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let tol = tolerances(length_tol, residual_tol, tension_tol, eig_tol)?;
    let r = &robot.inner;
    let x = positions.as_array();
    let q = quaternions.as_array();
    let t = taut.as_array();
    let n = x.nrows();
    if x.ncols() != 3 || q.ncols() != 4 || q.nrows() != n {
        return Err(InputError::new_err(format!(
            "positions must be (N, 3) and quaternions (N, 4) (got {:?} and {:?})",
            x.shape(),
            q.shape()
        )));
    }
    if t.ncols() != r.n_cables() || (t.nrows() != n && t.nrows() != 1) {
        return Err(InputError::new_err(format!(
            "taut must be (N, {0}) or (1, {0}) booleans (got {1:?})",
            r.n_cables(),
            t.shape()
        )));
    }
    let n_cables = r.n_cables();
    let entries = py.detach(|| {
        let mut clf = core::BatchClassifier::new(tol);
        let mut taut_set = Vec::with_capacity(n_cables);
        let mut out = Vec::with_capacity(n);
        for k in 0..n {
            let pose = core::Pose::new(
                Vector3::new(x[[k, 0]], x[[k, 1]], x[[k, 2]]),
                [q[[k, 0]], q[[k, 1]], q[[k, 2]], q[[k, 3]]],
            )
            .map_err(|e| (k, e))?;
            let row = if t.nrows() == 1 { 0 } else { k };
            taut_set.clear();
            taut_set.extend((0..n_cables).filter(|&i| t[[row, i]]));
            out.push(clf.classify(r, &pose, &taut_set));
        }
        Ok(out)
    });
    let entries = entries.map_err(|(k, e): (usize, core::PoseError)| {
        PoseError::new_err(format!("configuration {k}: {}", e.0))
    })?;
    let d = PyDict::new(py);
    d.set_item("code", column(py, &entries, |e| e.class.code()))?;
    d.set_item("min_eigenvalue", column(py, &entries, |e| e.min_eigenvalue))?;
    d.set_item("feasible", column(py, &entries, |e| e.feasible))?;
    d.set_item("stable", column(py, &entries, |e| e.stable))?;
    d.set_item("residual", column(py, &entries, |e| e.residual))?;
    Ok(d)
}

/// Add the fields a solver's equilibrium has beyond the check at its pose (docs/design.md,
/// "Results"): its multiplicity, its family (description, axis and feasible arcs; `None` for an
/// isolated equilibrium) and the residual of its polish.
pub(crate) fn add_solution_fields(
    d: &Bound<'_, PyDict>,
    multiplicity: usize,
    family: Option<&core::Family>,
    polish_residual: f64,
) -> PyResult<()> {
    d.set_item("multiplicity", multiplicity)?;
    d.set_item("family", family.map(|f| f.description.as_str()))?;
    d.set_item(
        "family_axis",
        family.and_then(|f| f.axis).map(|a| [a[0], a[1], a[2]]),
    )?;
    d.set_item(
        "family_arcs",
        family
            .filter(|f| f.axis.is_some())
            .map(|f| f.feasible_arcs.clone()),
    )?;
    d.set_item("certified", d.py().None())?;
    d.set_item("polish_residual", polish_residual)
}

/// One field of every batch entry as a numpy array.
fn column<'py, T: numpy::Element>(
    py: Python<'py>,
    entries: &[core::BatchEntry],
    field: impl Fn(&core::BatchEntry) -> T,
) -> Bound<'py, numpy::PyArray1<T>> {
    entries
        .iter()
        .map(field)
        .collect::<Vec<T>>()
        .into_pyarray(py)
}

/// The dict of a [`core::CheckReport`]: the fields of `cablestatics.CheckResult`.
pub(crate) fn report_dict<'py>(
    py: Python<'py>,
    r: &core::Robot,
    rep: &core::CheckReport,
) -> PyResult<Bound<'py, PyDict>> {
    let pose = rep.pose;
    let d = PyDict::new(py);
    let st = &rep.statics;
    d.set_item("taut", st.taut.clone())?;
    d.set_item(
        "position",
        pose.position
            .iter()
            .copied()
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item("quaternion", pose.quaternion().to_vec().into_pyarray(py))?;
    d.set_item("distances", rep.distances.clone().into_pyarray(py))?;
    let lengths: Vec<f64> = (0..r.n_cables())
        .map(|i| r.length(i).unwrap_or(rep.distances[i]))
        .collect();
    d.set_item("cable_lengths", lengths.into_pyarray(py))?;
    d.set_item("tensions", st.tensions.clone().into_pyarray(py))?;
    d.set_item(
        "force_residual",
        st.force_residual
            .iter()
            .copied()
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item(
        "moment_residual",
        st.moment_residual
            .iter()
            .copied()
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item("residual", st.relative_residual)?;
    d.set_item("rank", st.rank)?;
    d.set_item("equilibrium", rep.equilibrium)?;
    d.set_item("stability", rep.spatial.class.symbol())?;
    d.set_item(
        "eigenvalues",
        rep.spatial.eigenvalues().to_vec().into_pyarray(py),
    )?;
    match &rep.planar {
        Some(p) => {
            d.set_item("planar_stability", p.class.symbol())?;
            d.set_item(
                "planar_eigenvalues",
                p.eigenvalues().to_vec().into_pyarray(py),
            )?;
        }
        None => {
            d.set_item("planar_stability", py.None())?;
            d.set_item("planar_eigenvalues", py.None())?;
        }
    }
    d.set_item(
        "plane_normal",
        rep.plane_normal
            .map(|n| n.iter().copied().collect::<Vec<_>>().into_pyarray(py)),
    )?;
    d.set_item("feasible", rep.feasible)?;
    d.set_item("stable", rep.stable)?;
    d.set_item("stretched", rep.stretched.clone())?;
    d.set_item("short", rep.short.clone())?;
    d.set_item("pushing", rep.pushing.clone())?;
    let h = nalgebra::DMatrix::from_fn(6, 6, |i, j| rep.hessian[(i, j)]);
    d.set_item("hessian", matrix_to_py(py, &h))?;
    d.set_item("jacobian", matrix_to_py(py, &rep.jacobian))?;
    d.set_item("null_space", matrix_to_py(py, &rep.null_space))?;
    d.set_item("reduced_hessian", matrix_to_py(py, &rep.reduced_hessian))?;
    d.set_item("length_scale", rep.length_scale)?;
    Ok(d)
}
