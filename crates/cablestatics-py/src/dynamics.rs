//! The fall simulation; see the Python `cablestatics.settle`.

use cablestatics_core as core;
use core::dynamics::{CableStiffness, SettleOptions, Stop};
use nalgebra::Vector3;
use numpy::{IntoPyArray, PyReadonlyArray1};
use pyo3::prelude::*;
use pyo3::types::PyDict;

use crate::convert::{pose_of, vec3};
use crate::errors::{core_err, InputError, RobotError};
use crate::robot::NativeRobot;

fn optional_vec3(a: Option<PyReadonlyArray1<'_, f64>>, what: &str) -> PyResult<Vector3<f64>> {
    a.map_or(Ok(Vector3::zeros()), |a| vec3(&a, what))
}

fn stop_name(stop: Stop) -> &'static str {
    match stop {
        Stop::AtRest => "at_rest",
        Stop::MaxTime => "max_time",
        Stop::Diverged => "diverged",
    }
}

fn pose_items(d: &Bound<'_, PyDict>, prefix: &str, pose: &core::Pose) -> PyResult<()> {
    let x = pose.position;
    d.set_item(format!("{prefix}position"), [x[0], x[1], x[2]])?;
    d.set_item(format!("{prefix}quaternion"), pose.quaternion())
}

/// Let the platform settle from a pose; see the Python `cablestatics.settle`.
#[pyfunction]
#[pyo3(signature = (robot, position, quaternion, lengths=None, *, velocity=None,
                    angular_velocity=None, damping=None, strain=None, axial_stiffness=None,
                    inertia=None, gravity_acceleration=core::dynamics::STANDARD_GRAVITY,
                    timestep=None, max_time=None, rest_tol=1e-9, rest_window=None,
                    taut_tol=1e-6, unstretch_start=true, record_every=None, polish=true))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn settle<'py>(
    py: Python<'py>,
    robot: &NativeRobot,
    position: PyReadonlyArray1<'_, f64>,
    quaternion: PyReadonlyArray1<'_, f64>,
    lengths: Option<Vec<f64>>,
    velocity: Option<PyReadonlyArray1<'_, f64>>,
    angular_velocity: Option<PyReadonlyArray1<'_, f64>>,
    damping: Option<(f64, f64)>,
    strain: Option<f64>,
    axial_stiffness: Option<f64>,
    inertia: Option<PyReadonlyArray1<'_, f64>>,
    gravity_acceleration: f64,
    timestep: Option<f64>,
    max_time: Option<f64>,
    rest_tol: f64,
    rest_window: Option<f64>,
    taut_tol: f64,
    unstretch_start: bool,
    record_every: Option<usize>,
    polish: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let r = &robot.inner;
    let start = pose_of(&position, &quaternion)?;
    let lengths = match lengths.or_else(|| r.lengths()) {
        Some(l) => l,
        None => {
            return Err(RobotError::new_err(
                "robot has no cable lengths: give lengths",
            ))
        }
    };
    let stiffness = match (strain, axial_stiffness) {
        (Some(_), Some(_)) => {
            return Err(InputError::new_err(
                "give strain or axial_stiffness, not both",
            ))
        }
        (Some(s), None) => CableStiffness::Strain(s),
        (None, Some(ea)) => CableStiffness::Axial(ea),
        (None, None) => CableStiffness::default(),
    };
    let options = SettleOptions {
        velocity: optional_vec3(velocity, "velocity")?,
        angular_velocity: optional_vec3(angular_velocity, "angular_velocity")?,
        damping,
        stiffness,
        inertia: inertia.map(|i| vec3(&i, "inertia")).transpose()?,
        gravity_acceleration,
        timestep,
        max_time,
        rest_tol,
        rest_window,
        taut_tol,
        unstretch_start,
        record_every,
    };
    let result = py.detach(|| {
        let out = core::settle(r, &lengths, &start, &options)?;
        let polished = if polish {
            let model = r.with_lengths(&lengths)?;
            Some(core::polish(&model, &out.pose, &out.taut, 1e-12, 30))
        } else {
            None
        };
        Ok::<_, core::Error>((out, polished))
    });
    let (out, polished) = result.map_err(core_err)?;
    let d = PyDict::new(py);
    pose_items(&d, "", &out.pose)?;
    pose_items(&d, "start_", &out.start)?;
    d.set_item("taut", out.taut.clone())?;
    d.set_item("tensions", out.tensions.clone().into_pyarray(py))?;
    d.set_item("stop", stop_name(out.stop))?;
    d.set_item("time", out.time)?;
    d.set_item("steps", out.steps)?;
    d.set_item("timestep", out.timestep)?;
    d.set_item("max_stretch", out.max_stretch)?;
    d.set_item("max_relative_stretch", out.max_relative_stretch)?;
    d.set_item("final_relative_stretch", out.final_relative_stretch)?;
    let (v, w) = (out.velocity, out.angular_velocity);
    d.set_item("velocity", [v[0], v[1], v[2]])?;
    d.set_item("angular_velocity", [w[0], w[1], w[2]])?;
    match polished {
        Some(p) => {
            pose_items(&d, "polished_", &p.pose)?;
            d.set_item("polish_residual", p.residual)?;
            d.set_item("polish_converged", p.converged)?;
        }
        None => d.set_item("polish_converged", py.None())?,
    }
    let samples = &out.trajectory;
    let k = samples.len();
    let rows = |f: &dyn Fn(&core::dynamics::Sample) -> Vec<f64>, width: usize| {
        let flat: Vec<f64> = samples.iter().flat_map(f).collect();
        numpy::ndarray::Array2::from_shape_vec((k, width), flat)
            .expect("rectangular")
            .into_pyarray(py)
    };
    let t = PyDict::new(py);
    let times: Vec<f64> = samples.iter().map(|s| s.time).collect();
    t.set_item("time", times.into_pyarray(py))?;
    t.set_item(
        "position",
        rows(&|s| s.state.pose.position.as_slice().to_vec(), 3),
    )?;
    t.set_item(
        "quaternion",
        rows(&|s| s.state.pose.quaternion().to_vec(), 4),
    )?;
    t.set_item(
        "velocity",
        rows(&|s| s.state.velocity.as_slice().to_vec(), 3),
    )?;
    t.set_item(
        "angular_velocity",
        rows(&|s| s.state.angular_velocity.as_slice().to_vec(), 3),
    )?;
    d.set_item("trajectory", t)?;
    Ok(d)
}
