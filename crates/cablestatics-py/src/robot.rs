//! The native robot model.

use cablestatics_core as core;
use numpy::{IntoPyArray, PyArray1, PyArray2, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::prelude::*;

use crate::convert::{rows3, vec3};
use crate::errors::{robot_err, RobotError};

#[pyclass(module = "cablestatics._core", frozen)]
pub(crate) struct NativeRobot {
    pub(crate) inner: core::Robot,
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

    /// Sixteen hexadecimal digits identifying the geometry (anchors, attach points relative to
    /// the centre of mass, gravity): the key of the robot's start system.
    #[getter]
    fn geometry_key(&self) -> String {
        core::dgp::GeometryKey::of(&self.inner).hex()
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
