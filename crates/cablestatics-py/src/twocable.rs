//! The closed-form 2-2 method: the paper's frames, the direct and the inverse problem.

use cablestatics_core as core;
use cablestatics_core::twocable::{self, IgpFamily, IgpInput, Mode, PlanarFrame, PlanarSolution};
use nalgebra::Matrix3;
use numpy::{IntoPyArray, PyArray2};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::check::{add_solution_fields, report_dict};
use crate::convert::tolerances;
use crate::errors::{core_err, robot_err, InputError, MethodError};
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

/// What the dict of a closed-form solution needs besides the check at its pose.
struct Planar<'a> {
    mode: Mode,
    theta: f64,
    x: f64,
    z: f64,
    taut: &'a [usize],
    pose: &'a core::Pose,
    multiplicity: usize,
    family: Option<&'a core::Family>,
    residual: f64,
}

impl<'a> From<&'a PlanarSolution> for Planar<'a> {
    fn from(s: &'a PlanarSolution) -> Self {
        Planar {
            mode: s.mode,
            theta: s.theta,
            x: s.x,
            z: s.z,
            taut: &s.taut,
            pose: &s.pose,
            multiplicity: s.multiplicity,
            family: s.family.as_ref(),
            residual: s.residual,
        }
    }
}

/// The check dict of a closed-form solution, with its mode, angle, plane position, multiplicity
/// and family.
fn solution_dict<'py>(
    py: Python<'py>,
    r: &core::Robot,
    s: &Planar<'_>,
    tol: &core::Tolerances,
) -> PyResult<Bound<'py, PyDict>> {
    let rep = core::check(r, s.pose, Some(s.taut), tol).map_err(core_err)?;
    let d = report_dict(py, r, &rep)?;
    d.set_item("mode", s.mode.name())?;
    d.set_item("theta", s.theta)?;
    d.set_item("plane_position", vec![s.x, s.z].into_pyarray(py))?;
    add_solution_fields(&d, s.multiplicity, s.family, s.residual)?;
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
        eqs.append(solution_dict(py, r, &Planar::from(s), &tol)?)?;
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

fn parse_mode(mode: Option<&str>) -> PyResult<Option<Mode>> {
    mode.map(|m| {
        Mode::parse(m)
            .ok_or_else(|| InputError::new_err(format!("mode must be I or II (got {m:?})")))
    })
    .transpose()
}

/// The inverse problem of a 2-cable robot (section IV-B), in the paper's frame: orientation
/// (`mode`, `theta`) with `x`, `z` or an approximate position `target = (xd, zd)`; or the
/// position `(x, z)` alone (both modes unless `mode` is given).
#[pyfunction]
#[pyo3(signature = (robot, *, mode=None, theta=None, x=None, z=None, target=None,
                    length_tol=1e-4, residual_tol=1e-4, tension_tol=1e-4, eig_tol=1e-8))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn inverse_two_cable<'py>(
    py: Python<'py>,
    robot: &NativeRobot,
    mode: Option<&str>,
    theta: Option<f64>,
    x: Option<f64>,
    z: Option<f64>,
    target: Option<(f64, f64)>,
    length_tol: f64,
    residual_tol: f64,
    tension_tol: f64,
    eig_tol: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let tol = tolerances(length_tol, residual_tol, tension_tol, eig_tol)?;
    let mode = parse_mode(mode)?;
    let input = match (theta, x, z, target) {
        (Some(theta), x, z, target) => {
            let mode = mode.ok_or_else(|| {
                InputError::new_err("an orientation needs both mode (I or II) and theta")
            })?;
            match (x, z, target) {
                (Some(x), None, None) => IgpInput::OrientationX { mode, theta, x },
                (None, Some(z), None) => IgpInput::OrientationZ { mode, theta, z },
                (None, None, Some((xd, zd))) => IgpInput::OrientationTarget {
                    mode,
                    theta,
                    xd,
                    zd,
                },
                _ => {
                    return Err(InputError::new_err(
                        "with an orientation give exactly one of x, z or target=(xd, zd)",
                    ))
                }
            }
        }
        (None, Some(x), Some(z), None) => IgpInput::Position { x, z, mode },
        _ => {
            return Err(InputError::new_err(
                "give mode and theta with one of x, z or target, or the position x and z",
            ))
        }
    };
    let r = &robot.inner;
    let (sols, families) = twocable::inverse(r, &input).map_err(core_err)?;
    let out_sols = PyList::empty(py);
    for s in &sols {
        let with = r.with_lengths(&s.lengths).map_err(robot_err)?;
        let sol = Planar {
            mode: s.mode,
            theta: s.theta,
            x: s.x,
            z: s.z,
            taut: &[0, 1],
            pose: &s.pose,
            multiplicity: 1,
            family: None,
            residual: s.residual,
        };
        out_sols.append(solution_dict(py, &with, &sol, &tol)?)?;
    }
    let out_fams = PyList::empty(py);
    for f in &families {
        let d = PyDict::new(py);
        match f {
            IgpFamily::VerticalLine {
                mode,
                theta,
                x,
                description,
            } => {
                d.set_item("kind", "vertical line")?;
                d.set_item("mode", mode.name())?;
                d.set_item("theta", *theta)?;
                d.set_item("x", *x)?;
                d.set_item("z", py.None())?;
                d.set_item("description", description)?;
            }
            IgpFamily::HorizontalLine {
                mode,
                theta,
                z,
                description,
            } => {
                d.set_item("kind", "horizontal line")?;
                d.set_item("mode", mode.name())?;
                d.set_item("theta", *theta)?;
                d.set_item("x", py.None())?;
                d.set_item("z", *z)?;
                d.set_item("description", description)?;
            }
        }
        out_fams.append(d)?;
    }
    let out = PyDict::new(py);
    out.set_item("solutions", out_sols)?;
    out.set_item("families", out_fams)?;
    Ok(out)
}
