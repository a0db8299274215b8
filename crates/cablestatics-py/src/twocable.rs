//! The closed-form 2-2 method: the paper's frames and the direct problem.

use cablestatics_core as core;
use cablestatics_core::twocable::{self, PlanarFrame, PlanarSolution};
use nalgebra::Matrix3;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::check::report_dict;
use crate::convert::tolerances;
use crate::errors::{core_err, MethodError};
use crate::robot::NativeRobot;

fn matrix3<'py>(py: Python<'py>, m: &Matrix3<f64>) -> Bound<'py, PyArray2<f64>> {
    let rows: Vec<Vec<f64>> = (0..3)
        .map(|i| (0..3).map(|j| m[(i, j)]).collect())
        .collect();
    PyArray2::from_vec2(py, &rows).expect("3 x 3")
}

/// The paper's frames of a 2-cable robot (section IV-A).
#[pyfunction]
pub(crate) fn two_cable_frame<'py>(
    py: Python<'py>,
    robot: &NativeRobot,
) -> PyResult<Bound<'py, PyDict>> {
    let r = &robot.inner;
    let f = PlanarFrame::new(r).map_err(|e| MethodError::new_err(e.0))?;
    let d = PyDict::new(py);
    d.set_item(
        "origin",
        f.origin
            .iter()
            .copied()
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item("base_rotation", matrix3(py, &f.base_rotation))?;
    d.set_item("platform_rotation", matrix3(py, &f.platform_rotation))?;
    d.set_item("a2", f.a2.to_vec().into_pyarray(py))?;
    let b: Vec<Vec<f64>> = f.b.iter().map(|v| v.to_vec()).collect();
    d.set_item("b", PyArray2::from_vec2(py, &b).expect("2 x 2"))?;
    d.set_item("collinear", f.collinear)?;
    d.set_item("rho", r.lengths().map(|l| l.into_pyarray(py)))?;
    Ok(d)
}

/// The check dict of a closed-form solution, with its mode, angle, plane position, multiplicity
/// and family.
pub(crate) fn solution_dict<'py>(
    py: Python<'py>,
    r: &core::Robot,
    s: &PlanarSolution,
    tol: &core::Tolerances,
) -> PyResult<Bound<'py, PyDict>> {
    let rep = core::check(r, &s.pose, Some(&s.taut), tol).map_err(core_err)?;
    let d = report_dict(py, r, &rep)?;
    d.set_item("mode", s.mode.name())?;
    d.set_item("theta", s.theta)?;
    d.set_item("plane_position", vec![s.x, s.z].into_pyarray(py))?;
    d.set_item("multiplicity", s.multiplicity)?;
    d.set_item("family", s.family.clone())?;
    d.set_item("certified", py.None())?;
    d.set_item("polish_residual", s.residual)?;
    Ok(d)
}

/// Every real equilibrium of a 2-cable robot by the paper's closed-form method (section IV-C).
#[pyfunction]
#[pyo3(signature = (robot, *, seed=0, length_tol=1e-4, residual_tol=1e-4, tension_tol=1e-4,
                    eig_tol=1e-8))]
pub(crate) fn solve_two_cable<'py>(
    py: Python<'py>,
    robot: &NativeRobot,
    seed: u64,
    length_tol: f64,
    residual_tol: f64,
    tension_tol: f64,
    eig_tol: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let tol = tolerances(length_tol, residual_tol, tension_tol, eig_tol)?;
    let r = &robot.inner;
    let (sols, report) = py.detach(|| twocable::solve(r, seed)).map_err(core_err)?;
    let eqs = PyList::empty(py);
    for s in &sols {
        eqs.append(solution_dict(py, r, s, &tol)?)?;
    }
    let rep = PyDict::new(py);
    rep.set_item("method", "closed-form")?;
    rep.set_item("seed", report.seed)?;
    rep.set_item("theta0", report.theta0)?;
    rep.set_item("seconds", report.seconds)?;
    rep.set_item("collinear", report.collinear)?;
    let modes = PyList::empty(py);
    for m in &report.modes {
        let md = PyDict::new(py);
        md.set_item("mode", m.mode.name())?;
        md.set_item("degree", m.degree)?;
        md.set_item("real_roots", m.real_roots)?;
        md.set_item("solutions", m.solutions)?;
        md.set_item("failed", m.failed)?;
        md.set_item("degree_check", m.degree_check)?;
        modes.append(md)?;
    }
    rep.set_item("modes", modes)?;
    let single = PyDict::new(py);
    single.set_item("candidates", report.single_candidates)?;
    single.set_item("kept", report.single_kept)?;
    rep.set_item("single_cable", single)?;
    let out = PyDict::new(py);
    out.set_item("equilibria", eqs)?;
    out.set_item("report", rep)?;
    Ok(out)
}
