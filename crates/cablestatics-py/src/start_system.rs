//! The robot's own start system: preparing it, and its text form.

use cablestatics_core::dgp::prepare::{prepare as prepare_core, PrepareOptions};
use cablestatics_core::dgp::start_system::START_SYSTEM_VERSION;
use cablestatics_core::dgp::StartSystem;
use cablestatics_core::RunContext;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::{core_err, InputError};
use crate::robot::NativeRobot;
use crate::run::watched;

/// A robot's own start system (see `prepare`).
#[pyclass(module = "cablestatics._core", frozen)]
pub(crate) struct NativeStartSystem {
    pub(crate) inner: StartSystem,
}

#[pymethods]
impl NativeStartSystem {
    /// Parse the text form written by `to_text`; an `InputError` names the line and the problem.
    #[staticmethod]
    fn from_text(text: &str) -> PyResult<Self> {
        StartSystem::parse(text)
            .map(|inner| NativeStartSystem { inner })
            .map_err(InputError::new_err)
    }

    /// The text form (versioned, shortest round-trip numbers).
    fn to_text(&self) -> String {
        self.inner.to_text()
    }

    /// Whether it was prepared for exactly this robot's geometry.
    fn matches(&self, robot: &NativeRobot) -> bool {
        self.inner.matches(&robot.inner)
    }

    /// Sixteen hexadecimal digits identifying the geometry.
    #[getter]
    fn key(&self) -> String {
        self.inner.key.hex()
    }

    #[getter]
    fn seed(&self) -> u64 {
        self.inner.seed
    }

    /// Number of cables of the robot.
    #[getter]
    fn n_cables(&self) -> usize {
        self.inner.n_cables()
    }

    /// Paths a solve tracks from it.
    #[getter]
    fn paths(&self) -> usize {
        self.inner.paths()
    }

    /// One dict per subset: `taut`, `solutions` (the root count), and what the preparation did:
    /// `generic` (the generic paths to the base point, by status), `seeds`, `loops`, `history`,
    /// `dropped`, `loop_failures`, `seconds`.
    fn subsets<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyList>> {
        let out = PyList::empty(py);
        for s in &self.inner.subsets {
            let p = &s.preparation;
            let d = PyDict::new(py);
            d.set_item("taut", s.taut.clone())?;
            d.set_item("solutions", s.start.solutions.len())?;
            let g = PyDict::new(py);
            g.set_item("paths", p.generic.paths)?;
            g.set_item("finite", p.generic.success)?;
            g.set_item("singular", p.generic.singular)?;
            g.set_item("at_infinity", p.generic.at_infinity)?;
            g.set_item("failed", p.generic.failed)?;
            d.set_item("generic", g)?;
            d.set_item("seeds", p.seeds)?;
            d.set_item("loops", p.loops)?;
            d.set_item("history", p.history.clone())?;
            d.set_item("dropped", p.dropped)?;
            d.set_item("loop_failures", p.loop_failures)?;
            d.set_item("seconds", p.seconds)?;
            out.append(d)?;
        }
        Ok(out)
    }
}

/// Prepare the start system of `robot`'s geometry: per taut subset solved by homotopy, seeds
/// from the generic start solutions, then monodromy loops in the lengths until `quiet_loops`
/// loops in a row find nothing new (where the seeds number the generic count, until every seed
/// has been reached again). `progress(done, total)` counts subsets; Ctrl-C or an
/// exception from it stops the preparation.
#[pyfunction]
#[pyo3(signature = (robot, *, seed=0, threads=0, quiet_loops=3, progress=None, timeout=None))]
pub(crate) fn prepare(
    py: Python<'_>,
    robot: &NativeRobot,
    seed: u64,
    threads: usize,
    quiet_loops: usize,
    progress: Option<Bound<'_, PyAny>>,
    timeout: Option<f64>,
) -> PyResult<NativeStartSystem> {
    if quiet_loops == 0 {
        return Err(InputError::new_err("quiet_loops must be at least 1"));
    }
    let timeout = timeout.map(crate::dgp::time_limit).transpose()?;
    let options = PrepareOptions {
        seed,
        threads,
        quiet_loops,
        ..PrepareOptions::default()
    };
    let run = RunContext::with_timeout(timeout);
    let r = &robot.inner;
    let out = watched(py, progress.as_ref(), &run, || {
        prepare_core(r, &options, &run)
    })?
    .value()?;
    out.map(|inner| NativeStartSystem { inner })
        .map_err(core_err)
}

/// The taut subsets of `robot` that the direct problem solves by homotopy from a start system
/// (2 to `min(n, 6)` cables, not solved in closed form), largest first.
#[pyfunction]
pub(crate) fn homotopy_subsets(robot: &NativeRobot) -> Vec<Vec<usize>> {
    cablestatics_core::dgp::prepare::homotopy_subsets(&robot.inner)
}

/// The version of the start systems' method and text form.
pub(crate) const VERSION: u32 = START_SYSTEM_VERSION;
