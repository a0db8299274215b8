//! The homotopy direct problem for any number of cables.

use cablestatics_core::{dgp, RunContext};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::check::{add_solution_fields, report_dict};
use crate::convert::tolerances;
use crate::errors::core_err;
use crate::robot::NativeRobot;
use crate::run::watched;
use crate::start_system::NativeStartSystem;

/// Every real equilibrium of a robot with cable lengths, for every taut subset of 1 to
/// `min(n, 6)` cables, by parameter homotopy from stored start systems.
#[pyfunction]
///
/// `progress`, if given, is called from the calling thread about ten times a second with
/// `(paths_done, paths_total)` while the solve runs on `threads` worker threads (0: every core),
/// and once more at the end. Ctrl-C (checked at the same rate) stops the solve as `timeout`
/// does: no new path starts, and what was found is returned as soon as the paths being tracked
/// have ended, with `complete` false and `stopped` `"interrupted"` in the report (so does a
/// `KeyboardInterrupt` the callback raises). Any other exception the callback raises stops the
/// solve the same way and is raised.
///
/// `timeout` (seconds, finite and > 0), if given, bounds the wall time of the paths: once it
/// has passed no new path starts and what was found is returned, with `complete` false and
/// `stopped` `"timeout"` in the report, and `done` false for every subset not solved to its end
/// (its paths never tracked counted as `untracked`).
///
/// With `paths`, each subset also lists `path_status`: the status name of every path, in the
/// order of the start solutions.
///
/// `start_system`, if given, is the robot's own start system (from `prepare`, for this robot's
/// geometry): the subsets it holds are tracked from it, in the lengths only (`start` is
/// `"robot"` in their report), the others from the stored generic start solutions
/// (`"generic"`).
///
/// `warm`, if given, is the `"warm"` entry of a solve of the same robot at nearby lengths from
/// the same `start_system`: the subsets it holds are tracked from their complete solution set
/// there first (`start` is `"warm"`), and from `start_system` where its checks fail. With
/// `keep_warm`, the result's `"warm"` entry holds this solve's complete solution sets (None
/// without a start system).
#[pyo3(signature = (robot, *, seed=0, length_tol=1e-4, residual_tol=1e-4, tension_tol=1e-4,
                    eig_tol=1e-8, threads=0, progress=None, paths=false, timeout=None,
                    start_system=None, warm=None, keep_warm=false))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn solve_homotopy<'py>(
    py: Python<'py>,
    robot: &NativeRobot,
    seed: u64,
    length_tol: f64,
    residual_tol: f64,
    tension_tol: f64,
    eig_tol: f64,
    threads: usize,
    progress: Option<Bound<'py, PyAny>>,
    paths: bool,
    timeout: Option<f64>,
    start_system: Option<&NativeStartSystem>,
    warm: Option<&NativeWarmStart>,
    keep_warm: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let tol = tolerances(length_tol, residual_tol, tension_tol, eig_tol)?;
    let timeout = timeout.map(time_limit).transpose()?;
    let r = &robot.inner;
    let start = std::time::Instant::now();
    let options = dgp::DgpOptions {
        seed,
        threads,
        tolerances: tol,
        start_system: start_system.map(|s| &s.inner),
        warm: warm.map(|w| &w.inner),
        keep_warm,
        ..Default::default()
    };
    let run = RunContext::with_timeout(timeout);
    let outcome = watched(py, progress.as_ref(), &run, || {
        dgp::solve(r, &options, &run)
    })?
    .value_unless_failed(py)?;
    let outcome = outcome.map_err(core_err)?;
    let complete = outcome.complete();
    let stopped = outcome.stopped.map(|s| s.name());
    let (sols, subsets, kept) = (outcome.solutions, outcome.subsets, outcome.warm);
    let seconds = start.elapsed().as_secs_f64();
    let eqs = PyList::empty(py);
    for s in &sols {
        let d = report_dict(py, r, &s.report)?;
        add_solution_fields(&d, s.multiplicity, s.family.as_ref(), s.residual)?;
        d.set_item("certified", s.certified)?;
        d.set_item(
            "tension_range",
            s.tension_range().map(|t| {
                t.low
                    .iter()
                    .zip(&t.high)
                    .map(|(lo, hi)| [*lo, *hi])
                    .collect::<Vec<_>>()
            }),
        )?;
        let range = s.tension_range();
        d.set_item(
            "tension_vertices",
            range.map(|t| t.vertices.iter().map(|v| v.to_vec()).collect::<Vec<_>>()),
        )?;
        d.set_item(
            "vertex_stability",
            range.map(|t| {
                t.vertex_classes
                    .iter()
                    .map(|c| c.symbol())
                    .collect::<Vec<_>>()
            }),
        )?;
        d.set_item("stable_distributions", range.map(|t| t.stable.name()))?;
        eqs.append(d)?;
    }
    let list = PyList::empty(py);
    for s in &subsets {
        let d = PyDict::new(py);
        d.set_item("taut", s.taut.clone())?;
        let c = &s.counts;
        d.set_item("paths", c.paths)?;
        d.set_item("finite", c.success)?;
        d.set_item("real", s.real)?;
        d.set_item("singular", c.singular)?;
        d.set_item("at_infinity", c.at_infinity)?;
        d.set_item("failed", c.failed)?;
        d.set_item("untracked", c.untracked)?;
        d.set_item("done", s.done)?;
        d.set_item("analytic", s.analytic)?;
        d.set_item("start", s.start.map(|k| k.name()))?;
        if paths {
            let names: Vec<&str> = s.statuses.iter().map(|p| p.name()).collect();
            d.set_item("path_status", names)?;
        }
        d.set_item("seconds", s.seconds)?;
        list.append(d)?;
    }
    let rep = PyDict::new(py);
    rep.set_item("method", "homotopy")?;
    rep.set_item("seed", seed)?;
    rep.set_item("threads", threads)?;
    rep.set_item("seconds", seconds)?;
    rep.set_item("complete", complete)?;
    rep.set_item("stopped", stopped)?;
    rep.set_item("start_system", outcome.start_system.map(|k| k.hex()))?;
    rep.set_item("subsets", list)?;
    let out = PyDict::new(py);
    out.set_item("equilibria", eqs)?;
    out.set_item("report", rep)?;
    out.set_item("warm", kept.map(|inner| NativeWarmStart { inner }))?;
    Ok(out)
}

/// The complete solution sets of a solve, per taut subset, to start a solve at nearby lengths
/// from (the `"warm"` entry of `solve_homotopy` with `keep_warm`).
#[pyclass(module = "cablestatics._core", frozen)]
pub(crate) struct NativeWarmStart {
    pub(crate) inner: dgp::WarmStart,
}

#[pymethods]
impl NativeWarmStart {
    /// The taut sets (0-based) whose paths ended at a complete solution set.
    fn subsets(&self) -> Vec<Vec<usize>> {
        self.inner.subsets.iter().map(|s| s.taut.clone()).collect()
    }

    fn __repr__(&self) -> String {
        format!("WarmStart({} subsets)", self.inner.len())
    }
}

/// A timeout in seconds as a duration: finite and > 0.
pub(crate) fn time_limit(seconds: f64) -> PyResult<std::time::Duration> {
    if !(seconds.is_finite() && seconds > 0.0) {
        return Err(PyValueError::new_err(format!(
            "timeout must be a finite number of seconds > 0, got {seconds}"
        )));
    }
    // Longer than the clock can represent: no limit in practice.
    Ok(std::time::Duration::try_from_secs_f64(seconds).unwrap_or(std::time::Duration::MAX))
}
