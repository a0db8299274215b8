//! Python bindings of `cablestatics-core`: one-line wrappers and the exception types.
//!
//! The Python package (`python/cablestatics`) converts user input to float64 numpy arrays and
//! checks shapes before calling in here; values are validated by the core crate.

use cablestatics_core as core;
use nalgebra::{Matrix3, Vector3};
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::PyDict;

create_exception!(
    _core,
    CablestaticsError,
    PyValueError,
    "Base of the errors raised on purpose (a ValueError: they all come from bad input)."
);
create_exception!(_core, InputError, CablestaticsError, "Bad input.");
create_exception!(_core, RobotError, InputError, "An invalid robot model.");
create_exception!(
    _core,
    PoseError,
    InputError,
    "An invalid pose or request at a pose."
);

fn robot_err(e: core::ModelError) -> PyErr {
    RobotError::new_err(e.0)
}

fn pose_err(e: core::PoseError) -> PyErr {
    PoseError::new_err(e.0)
}

fn core_err(e: core::Error) -> PyErr {
    match e {
        core::Error::Model(m) => robot_err(m),
        core::Error::Pose(p) => pose_err(p),
    }
}

fn vec3(a: &PyReadonlyArray1<'_, f64>, what: &str) -> PyResult<Vector3<f64>> {
    let s = a
        .as_slice()
        .map_err(|_| InputError::new_err(format!("{what}: not contiguous")))?;
    if s.len() != 3 {
        return Err(InputError::new_err(format!(
            "{what} must have 3 components (got {})",
            s.len()
        )));
    }
    Ok(Vector3::new(s[0], s[1], s[2]))
}

fn rows3(a: &PyReadonlyArray2<'_, f64>, what: &str) -> PyResult<Vec<Vector3<f64>>> {
    let v = a.as_array();
    if v.ncols() != 3 {
        return Err(InputError::new_err(format!(
            "{what} must have shape (n, 3) (got ({}, {}))",
            v.nrows(),
            v.ncols()
        )));
    }
    Ok(v.rows()
        .into_iter()
        .map(|r| Vector3::new(r[0], r[1], r[2]))
        .collect())
}

fn quat(a: &PyReadonlyArray1<'_, f64>) -> PyResult<[f64; 4]> {
    let s = a
        .as_slice()
        .map_err(|_| InputError::new_err("quaternion: not contiguous"))?;
    if s.len() != 4 {
        return Err(PoseError::new_err(format!(
            "quaternion must have 4 components (w, x, y, z) (got {})",
            s.len()
        )));
    }
    Ok([s[0], s[1], s[2], s[3]])
}

fn matrix_to_py<'py>(py: Python<'py>, m: &nalgebra::DMatrix<f64>) -> Bound<'py, PyArray2<f64>> {
    let rows: Vec<Vec<f64>> = (0..m.nrows())
        .map(|i| (0..m.ncols()).map(|j| m[(i, j)]).collect())
        .collect();
    if rows.is_empty() || m.ncols() == 0 {
        return numpy::ndarray::Array2::<f64>::zeros((m.nrows(), m.ncols())).into_pyarray(py);
    }
    PyArray2::from_vec2(py, &rows).expect("rectangular")
}

/// A validated robot model (the Python `cablestatics.Robot` wraps it).
#[pyclass(module = "cablestatics._core", frozen)]
struct NativeRobot {
    inner: core::Robot,
}

#[pymethods]
impl NativeRobot {
    #[new]
    #[pyo3(signature = (anchors, attach, weight, gravity, center_of_mass, lengths, names, name))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        anchors: PyReadonlyArray2<'_, f64>,
        attach: PyReadonlyArray2<'_, f64>,
        weight: f64,
        gravity: PyReadonlyArray1<'_, f64>,
        center_of_mass: PyReadonlyArray1<'_, f64>,
        lengths: Option<PyReadonlyArray1<'_, f64>>,
        names: Vec<String>,
        name: String,
    ) -> PyResult<Self> {
        let a = rows3(&anchors, "anchors")?;
        let b = rows3(&attach, "attach")?;
        let n = a.len();
        if b.len() != n || names.len() != n {
            return Err(RobotError::new_err(format!(
                "anchors, attach and names need one entry per cable (got {}, {}, {})",
                n,
                b.len(),
                names.len()
            )));
        }
        let lengths: Option<Vec<f64>> = lengths.map(|l| l.as_array().to_vec());
        if let Some(l) = &lengths {
            if l.len() != n {
                return Err(RobotError::new_err(format!(
                    "lengths: expected {n} values, one per cable (got {})",
                    l.len()
                )));
            }
        }
        let cables = (0..n)
            .map(|i| core::Cable::new(names[i].clone(), a[i], b[i], lengths.as_ref().map(|l| l[i])))
            .collect();
        let g = vec3(&gravity, "gravity")?;
        let com = vec3(&center_of_mass, "center_of_mass")?;
        let inner = core::Robot::new(name, cables, weight, g, com).map_err(robot_err)?;
        Ok(NativeRobot { inner })
    }

    #[getter]
    fn n_cables(&self) -> usize {
        self.inner.n_cables()
    }
    #[getter]
    fn name(&self) -> String {
        self.inner.name().to_string()
    }
    #[getter]
    fn names(&self) -> Vec<String> {
        self.inner.cables().iter().map(|c| c.name.clone()).collect()
    }
    #[getter]
    fn anchors<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<Vec<f64>> = self
            .inner
            .cables()
            .iter()
            .map(|c| c.anchor.iter().copied().collect())
            .collect();
        PyArray2::from_vec2(py, &rows).expect("n x 3")
    }
    #[getter]
    fn attach<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray2<f64>> {
        let rows: Vec<Vec<f64>> = self
            .inner
            .cables()
            .iter()
            .map(|c| c.attach.iter().copied().collect())
            .collect();
        PyArray2::from_vec2(py, &rows).expect("n x 3")
    }
    #[getter]
    fn center_of_mass<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner
            .center_of_mass()
            .iter()
            .copied()
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }
    #[getter]
    fn lengths<'py>(&self, py: Python<'py>) -> Option<Bound<'py, PyArray1<f64>>> {
        self.inner.lengths().map(|l| l.into_pyarray(py))
    }
    #[getter]
    fn weight(&self) -> f64 {
        self.inner.weight()
    }
    #[getter]
    fn gravity<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner
            .gravity()
            .iter()
            .copied()
            .collect::<Vec<_>>()
            .into_pyarray(py)
    }
    #[getter]
    fn characteristic_length(&self) -> f64 {
        self.inner.length_scale()
    }

    /// A validated copy with other cable lengths.
    fn with_lengths(&self, lengths: PyReadonlyArray1<'_, f64>) -> PyResult<Self> {
        let l = lengths.as_array().to_vec();
        Ok(NativeRobot {
            inner: self.inner.with_lengths(&l).map_err(robot_err)?,
        })
    }

    fn __repr__(&self) -> String {
        format!(
            "NativeRobot(name={:?}, n_cables={})",
            self.inner.name(),
            self.inner.n_cables()
        )
    }
}

/// Normalise a quaternion (w, x, y, z).
#[pyfunction]
fn normalize_quaternion<'py>(
    py: Python<'py>,
    q: PyReadonlyArray1<'_, f64>,
) -> PyResult<Bound<'py, PyArray1<f64>>> {
    let q = core::normalize_quaternion(quat(&q)?).map_err(pose_err)?;
    Ok(q.to_vec().into_pyarray(py))
}

/// Rotation matrix of a quaternion (w, x, y, z), normalised first.
#[pyfunction]
fn quaternion_to_matrix<'py>(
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
fn matrix_to_quaternion<'py>(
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

fn tolerances(
    length_tol: f64,
    residual_tol: f64,
    tension_tol: f64,
    eig_tol: f64,
) -> PyResult<core::Tolerances> {
    for (name, v) in [
        ("length_tol", length_tol),
        ("residual_tol", residual_tol),
        ("tension_tol", tension_tol),
        ("eig_tol", eig_tol),
    ] {
        if !(v.is_finite() && v >= 0.0) {
            return Err(InputError::new_err(format!(
                "{name} must be finite and >= 0 (got {v})"
            )));
        }
    }
    Ok(core::Tolerances {
        length: length_tol,
        residual: residual_tol,
        tension: tension_tol,
        eigenvalue: eig_tol,
        ..core::Tolerances::default()
    })
}

fn pose_of(
    position: &PyReadonlyArray1<'_, f64>,
    quaternion: &PyReadonlyArray1<'_, f64>,
) -> PyResult<core::Pose> {
    let x = vec3(position, "position")?;
    core::Pose::new(x, quat(quaternion)?).map_err(pose_err)
}

/// Statics, stability and feasibility at one pose; see the Python `cablestatics.check`.
#[pyfunction]
#[pyo3(signature = (robot, position, quaternion, taut=None, *, length_tol=1e-4, residual_tol=1e-4,
                    tension_tol=1e-4, eig_tol=1e-8))]
#[allow(clippy::too_many_arguments)]
fn check<'py>(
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

/// Classify many configurations; see the Python `cablestatics.classify_batch`.
#[pyfunction]
#[pyo3(signature = (robot, positions, quaternions, taut, *, length_tol=1e-4, residual_tol=1e-4,
                    tension_tol=1e-4, eig_tol=1e-8))]
#[allow(clippy::too_many_arguments)]
fn classify_batch<'py>(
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
    d.set_item(
        "code",
        entries
            .iter()
            .map(|e| e.class.code())
            .collect::<Vec<u8>>()
            .into_pyarray(py),
    )?;
    d.set_item(
        "min_eigenvalue",
        entries
            .iter()
            .map(|e| e.min_eigenvalue)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item(
        "feasible",
        entries
            .iter()
            .map(|e| e.feasible)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item(
        "stable",
        entries
            .iter()
            .map(|e| e.stable)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    d.set_item(
        "residual",
        entries
            .iter()
            .map(|e| e.residual)
            .collect::<Vec<_>>()
            .into_pyarray(py),
    )?;
    Ok(d)
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    // The exceptions are public as `cablestatics.<Name>`; say so in their repr and tracebacks.
    for (name, ty) in [
        ("CablestaticsError", py.get_type::<CablestaticsError>()),
        ("InputError", py.get_type::<InputError>()),
        ("RobotError", py.get_type::<RobotError>()),
        ("PoseError", py.get_type::<PoseError>()),
    ] {
        ty.setattr("__module__", "cablestatics")?;
        m.add(name, ty)?;
    }
    m.add_class::<NativeRobot>()?;
    m.add_function(wrap_pyfunction!(normalize_quaternion, m)?)?;
    m.add_function(wrap_pyfunction!(quaternion_to_matrix, m)?)?;
    m.add_function(wrap_pyfunction!(matrix_to_quaternion, m)?)?;
    m.add_function(wrap_pyfunction!(check, m)?)?;
    m.add_function(wrap_pyfunction!(classify_batch, m)?)?;
    let classes: Vec<&str> = core::StabilityClass::ALL
        .iter()
        .map(|c| c.symbol())
        .collect();
    m.add("STABILITY_CLASSES", classes)?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
