//! The general inverse problem: 3 to 5 taut cables, the position of `G` assigned.

use cablestatics_core::homotopy::warm::WarmSet;
use cablestatics_core::igp::system::IgpParams;
use cablestatics_core::igp::{self, Condition, IgpOptions};
use cablestatics_core::RunContext;
use nalgebra::Vector3;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::check::{add_solution_fields, report_dict};
use crate::convert::tolerances;
use crate::errors::{core_err, robot_err};
use crate::robot::NativeRobot;

/// Every real solution of the inverse problem of `robot` with the cables `taut` taut (3 to 5),
/// `G` at `position` and the quaternion conditions `(numerator, denominator, ratio)`, meaning
/// `e[numerator] / e[denominator] = ratio` (`m - 3` of them), by parameter homotopy from the
/// stored start systems. Each solution is the check dict of its pose on the robot with the
/// computed lengths, with `certified` and `multiplicity`; the report has the path counts.
///
/// `warm`, if given, is the `"warm"` entry of a solve with the same taut set and conditions at
/// a nearby position: the paths start from its complete solution set there (`start` is
/// `"warm"` in the report), and from the stored start solutions where its checks fail. With
/// `keep_warm`, the result's `"warm"` entry holds this solve's complete solution set, or None.
#[pyfunction]
#[pyo3(signature = (robot, position, *, taut, conditions, seed=0, length_tol=1e-4,
                    residual_tol=1e-4, tension_tol=1e-4, eig_tol=1e-8, warm=None,
                    keep_warm=false))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn inverse_general<'py>(
    py: Python<'py>,
    robot: &NativeRobot,
    position: (f64, f64, f64),
    taut: Vec<usize>,
    conditions: Vec<(usize, usize, f64)>,
    seed: u64,
    length_tol: f64,
    residual_tol: f64,
    tension_tol: f64,
    eig_tol: f64,
    warm: Option<&NativeInverseWarmStart>,
    keep_warm: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let tol = tolerances(length_tol, residual_tol, tension_tol, eig_tol)?;
    let conditions = conditions
        .iter()
        .map(|&(n, d, ratio)| Condition::new(n, d, ratio))
        .collect::<Result<Vec<_>, _>>()
        .map_err(core_err)?;
    let x = Vector3::new(position.0, position.1, position.2);
    let options = IgpOptions {
        seed,
        tolerances: tol,
        warm: warm.map(|w| w.inner.clone()),
        keep_warm,
    };
    let r = &robot.inner;
    let outcome = py
        .detach(|| {
            igp::solve(
                r,
                &taut,
                &x,
                &conditions,
                &options,
                &RunContext::unbounded(),
            )
        })
        .map_err(core_err)?;
    let sols = PyList::empty(py);
    for s in &outcome.solutions {
        let with = r.with_lengths(&s.lengths).map_err(robot_err)?;
        let d = report_dict(py, &with, &s.report)?;
        add_solution_fields(&d, s.multiplicity, None, s.residual)?;
        d.set_item("certified", s.certified)?;
        sols.append(d)?;
    }
    let rep = &outcome.report;
    let report = PyDict::new(py);
    report.set_item("method", "homotopy")?;
    report.set_item("taut", rep.taut.clone())?;
    let c = &rep.counts;
    report.set_item("paths", c.paths)?;
    report.set_item("finite", c.success)?;
    report.set_item("real", rep.real)?;
    report.set_item("singular", c.singular)?;
    report.set_item("at_infinity", c.at_infinity)?;
    // A path left untracked (never, without a deadline) is one the solve gave up.
    report.set_item("failed", c.failed + c.untracked)?;
    report.set_item("start", if rep.warm { "warm" } else { "generic" })?;
    report.set_item("seed", rep.seed)?;
    report.set_item("seconds", rep.seconds)?;
    let out = PyDict::new(py);
    out.set_item("solutions", sols)?;
    out.set_item("report", report)?;
    out.set_item(
        "warm",
        outcome.warm.map(|inner| NativeInverseWarmStart { inner }),
    )?;
    Ok(out)
}

/// The complete solution set of an inverse solve, to start a solve at a nearby position from
/// (the `"warm"` entry of `inverse_general` with `keep_warm`).
#[pyclass(module = "cablestatics._core", frozen)]
pub(crate) struct NativeInverseWarmStart {
    pub(crate) inner: WarmSet<IgpParams>,
}

#[pymethods]
impl NativeInverseWarmStart {
    fn __repr__(&self) -> String {
        format!("InverseWarmStart({} solutions)", self.inner.solutions.len())
    }
}
