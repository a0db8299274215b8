//! Equilibrium tracking along a cable-length trajectory.

use cablestatics_core as core;
use core::track::{Fall, TrackOptions, TrackState, Trajectory};
use core::twocable::frame::PlanarFrame;
use core::RunContext;
use numpy::{PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::check::{add_solution_fields, report_dict};
use crate::convert::{pose_of, tolerances};
use crate::errors::{core_err, InputError};
use crate::robot::NativeRobot;
use crate::run::Watch;

/// Operation mode (`"I"`, `"II"`) of a planar pose of a 2-cable robot, else None.
fn mode_of(frame: Option<&PlanarFrame>, pose: &core::Pose) -> Option<&'static str> {
    let f = frame?;
    if f.collinear {
        return None;
    }
    match f.planar_coordinates(pose, 1e-6) {
        Ok(Some((mode, ..))) => Some(mode.name()),
        _ => None,
    }
}

fn states_dict<'py>(
    py: Python<'py>,
    states: &[TrackState],
    frame: Option<&PlanarFrame>,
) -> PyResult<Bound<'py, PyDict>> {
    let n = states.first().map_or(0, |s| s.lengths.len());
    let d = PyDict::new(py);
    d.set_item("time", states.iter().map(|s| s.time).collect::<Vec<_>>())?;
    d.set_item(
        "lengths",
        states.iter().map(|s| s.lengths.clone()).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "position",
        states
            .iter()
            .map(|s| s.pose.position.as_slice().to_vec())
            .collect::<Vec<_>>(),
    )?;
    d.set_item(
        "quaternion",
        states
            .iter()
            .map(|s| s.pose.quaternion().to_vec())
            .collect::<Vec<_>>(),
    )?;
    d.set_item(
        "tensions",
        states
            .iter()
            .map(|s| s.tensions.clone())
            .collect::<Vec<_>>(),
    )?;
    d.set_item(
        "distances",
        states
            .iter()
            .map(|s| s.distances.clone())
            .collect::<Vec<_>>(),
    )?;
    d.set_item(
        "taut",
        states
            .iter()
            .map(|s| (0..n).map(|i| s.taut.contains(&i)).collect::<Vec<_>>())
            .collect::<Vec<_>>(),
    )?;
    d.set_item(
        "stability",
        states.iter().map(|s| s.class.symbol()).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "margin",
        states.iter().map(|s| s.margin).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "residual",
        states.iter().map(|s| s.residual).collect::<Vec<_>>(),
    )?;
    d.set_item(
        "mode",
        states
            .iter()
            .map(|s| mode_of(frame, &s.pose))
            .collect::<Vec<_>>(),
    )?;
    Ok(d)
}

fn fall_dict<'py>(
    py: Python<'py>,
    robot: &core::Robot,
    f: &Fall,
    frame: Option<&PlanarFrame>,
) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("time", f.time)?;
    d.set_item("lengths", f.lengths.clone())?;
    d.set_item("start_position", f.start.position.as_slice().to_vec())?;
    d.set_item("start_quaternion", f.start.quaternion().to_vec())?;
    let robot_l = robot
        .with_lengths(&f.lengths)
        .map_err(|e| core_err(e.into()))?;
    let cands = PyList::empty(py);
    for s in &f.candidates {
        let c = report_dict(py, &robot_l, &s.report)?;
        add_solution_fields(&c, s.multiplicity, s.family.as_ref(), s.residual)?;
        c.set_item("certified", s.certified)?;
        c.set_item("mode", mode_of(frame, &s.pose))?;
        cands.append(c)?;
    }
    d.set_item("candidates", cands)?;
    match &f.settled {
        Some(s) => {
            let sd = PyDict::new(py);
            sd.set_item("position", s.pose.position.as_slice().to_vec())?;
            sd.set_item("quaternion", s.pose.quaternion().to_vec())?;
            sd.set_item("taut", s.taut.clone())?;
            sd.set_item("time", s.time)?;
            sd.set_item("at_rest", s.at_rest)?;
            d.set_item("settled", sd)?;
        }
        None => d.set_item("settled", py.None())?,
    }
    d.set_item("landed", f.landed)?;
    d.set_item("distance", f.distance)?;
    d.set_item("refined_match", f.refined_match)?;
    d.set_item("note", f.note.clone())?;
    Ok(d)
}

/// Follow the equilibrium at `(position, quaternion)` with the cables `taut` taut along the
/// lengths `lengths[k]` at `times[k]` (linear in between), with its events.
///
/// `progress(done, total)` is called after each sample; an exception it raises (such as
/// `KeyboardInterrupt`, checked at the same rate) stops tracking and is raised.
#[pyfunction]
#[pyo3(signature = (robot, times, lengths, position, quaternion, taut, *, time_tol=0.0,
                    max_step=0.0, fall_delay=0.0, substeps=false, seed=0, threads=0, length_tol=1e-4,
                    residual_tol=1e-4, tension_tol=1e-4, eig_tol=1e-8, progress=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn track_equilibrium<'py>(
    py: Python<'py>,
    robot: &NativeRobot,
    times: PyReadonlyArray1<'_, f64>,
    lengths: PyReadonlyArray2<'_, f64>,
    position: PyReadonlyArray1<'_, f64>,
    quaternion: PyReadonlyArray1<'_, f64>,
    taut: Vec<usize>,
    time_tol: f64,
    max_step: f64,
    fall_delay: f64,
    substeps: bool,
    seed: u64,
    threads: usize,
    length_tol: f64,
    residual_tol: f64,
    tension_tol: f64,
    eig_tol: f64,
    progress: Option<Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyDict>> {
    let r = &robot.inner;
    let tol = tolerances(length_tol, residual_tol, tension_tol, eig_tol)?;
    for (name, v) in [
        ("time_tol", time_tol),
        ("max_step", max_step),
        ("fall_delay", fall_delay),
    ] {
        if !v.is_finite() || v < 0.0 {
            return Err(InputError::new_err(format!(
                "{name} must be finite and >= 0 (got {v})"
            )));
        }
    }
    let times = times.as_array().to_vec();
    let rows: Vec<Vec<f64>> = lengths
        .as_array()
        .rows()
        .into_iter()
        .map(|row| row.to_vec())
        .collect();
    let traj = Trajectory::new(r.n_cables(), times, rows).map_err(core_err)?;
    let start = pose_of(&position, &quaternion)?;
    let options = TrackOptions {
        time_tol,
        max_step,
        fall_delay,
        seed,
        threads,
        tolerances: tol,
        record_substeps: substeps,
        ..TrackOptions::default()
    };
    // Tracking runs on this thread: Python is told of each sample as it is done.
    let watch = Watch::new(progress.as_ref());
    let listen = |done: usize, total: usize| watch.listen(done, total);
    let run = RunContext::unbounded().with_listener(&listen);
    let out = core::track::track(r, &traj, &start, &taut, &options, &run);
    if let Some(e) = watch.take_raised() {
        return Err(e);
    }
    let out = out.map_err(core_err)?;
    let frame = if r.n_cables() == 2 {
        PlanarFrame::new(r).ok()
    } else {
        None
    };
    let events = PyList::empty(py);
    for (e, &row) in out.events.iter().zip(&out.event_rows) {
        let d = PyDict::new(py);
        d.set_item("kind", e.kind.name())?;
        d.set_item("time", e.time)?;
        d.set_item("cables", e.cables.clone())?;
        d.set_item("row", row)?;
        match &e.fall {
            Some(f) => d.set_item("fall", fall_dict(py, r, f, frame.as_ref())?)?,
            None => d.set_item("fall", py.None())?,
        }
        events.append(d)?;
    }
    let d = PyDict::new(py);
    d.set_item("states", states_dict(py, &out.states, frame.as_ref())?)?;
    d.set_item("events", events)?;
    d.set_item("completed", out.completed)?;
    d.set_item("stopped", out.stopped)?;
    d.set_item("steps", out.steps)?;
    d.set_item("seconds", out.seconds)?;
    Ok(d)
}
