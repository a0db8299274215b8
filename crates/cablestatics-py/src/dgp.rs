//! The homotopy direct problem for any number of cables.

use cablestatics_core::dgp;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::check::{add_solution_fields, report_dict};
use crate::convert::tolerances;
use crate::errors::core_err;
use crate::robot::NativeRobot;

/// Every real equilibrium of a robot with cable lengths, for every taut subset of 1 to
/// `min(n, 6)` cables, by parameter homotopy from stored start systems.
#[pyfunction]
#[pyo3(signature = (robot, *, seed=0, length_tol=1e-4, residual_tol=1e-4, tension_tol=1e-4,
                    eig_tol=1e-8))]
pub(crate) fn solve_homotopy<'py>(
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
    let start = std::time::Instant::now();
    let (sols, subsets) = py.detach(|| dgp::solve(r, seed, &tol)).map_err(core_err)?;
    let seconds = start.elapsed().as_secs_f64();
    let eqs = PyList::empty(py);
    for s in &sols {
        let d = report_dict(py, r, &s.report)?;
        add_solution_fields(&d, s.multiplicity, s.family.as_deref(), s.residual)?;
        eqs.append(d)?;
    }
    let list = PyList::empty(py);
    for s in &subsets {
        let d = PyDict::new(py);
        d.set_item("taut", s.taut.clone())?;
        d.set_item("paths", s.paths)?;
        d.set_item("finite", s.finite)?;
        d.set_item("real", s.real)?;
        d.set_item("singular", s.singular)?;
        d.set_item("at_infinity", s.at_infinity)?;
        d.set_item("failed", s.failed)?;
        d.set_item("seconds", s.seconds)?;
        list.append(d)?;
    }
    let rep = PyDict::new(py);
    rep.set_item("method", "homotopy")?;
    rep.set_item("seed", seed)?;
    rep.set_item("seconds", seconds)?;
    rep.set_item("subsets", list)?;
    let out = PyDict::new(py);
    out.set_item("equilibria", eqs)?;
    out.set_item("report", rep)?;
    Ok(out)
}
