//! Stability classification of many configurations at once, without allocation per pose.

use crate::pose::Pose;
use crate::robot::Robot;
use crate::stability::StabilityClass;
use crate::statics::Workspace;
use crate::tolerance::Tolerances;

/// The summary of one configuration in a batch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BatchEntry {
    /// Spatial class of `H_r`.
    pub class: StabilityClass,
    /// Smallest eigenvalue of `H_r` (NaN when rigid).
    pub min_eigenvalue: f64,
    /// No taut cable pushes and no cable is stretched or (when taut) too short.
    pub feasible: bool,
    /// Equilibrium, feasible and `H_r` positive definite (or rigid).
    pub stable: bool,
    /// Relative force and moment residual.
    pub residual: f64,
}

/// Reusable classifier: statics and spatial stability of one configuration after another.
///
/// ```
/// use cablestatics_core::{BatchClassifier, Cable, Pose, Robot, Tolerances};
/// use nalgebra::Vector3;
/// let robot = Robot::new("one", vec![Cable::new("1", Vector3::zeros(),
///     Vector3::new(0.0, 0.0, -1.0), Some(3.0))], 10.0, Vector3::z(), Vector3::zeros()).unwrap();
/// let mut clf = BatchClassifier::new(Tolerances::default());
/// let hanging = Pose::new(Vector3::new(0.0, 0.0, 4.0), [1.0, 0.0, 0.0, 0.0]).unwrap();
/// assert_eq!(clf.classify(&robot, &hanging, &[0]).class.symbol(), ">=");
/// ```
#[derive(Debug, Clone)]
pub struct BatchClassifier {
    ws: Workspace,
    tol: Tolerances,
}

impl BatchClassifier {
    /// A classifier with these tolerances.
    pub fn new(tol: Tolerances) -> Self {
        BatchClassifier {
            ws: Workspace::new(),
            tol,
        }
    }

    /// Classify `pose` with the cables `taut` (valid, distinct, ascending indices) taut.
    ///
    /// The result is that of [`crate::check()`]. A taut set that [`crate::check()`] treats by
    /// its own rules (a taut cable with no tension, or dependent wrenches, rare at the
    /// configurations of a batch) is handed to it, which allocates.
    pub fn classify(&mut self, robot: &Robot, pose: &Pose, taut: &[usize]) -> BatchEntry {
        let ws = &mut self.ws;
        ws.set_pose(robot, pose);
        ws.solve_tensions(robot, taut);
        let q = robot.weight();
        let zero = self.tol.tension * q;
        let special =
            ws.qr.rank() < taut.len() || (0..taut.len()).any(|k| ws.tension_of(k).abs() <= zero);
        if special {
            if let Ok(rep) = crate::check::check(robot, pose, Some(taut), &self.tol) {
                return BatchEntry {
                    class: rep.spatial.class,
                    min_eigenvalue: rep
                        .spatial
                        .eigenvalues()
                        .first()
                        .copied()
                        .unwrap_or(f64::NAN),
                    feasible: rep.feasible,
                    stable: rep.stable,
                    residual: rep.statics.relative_residual,
                };
            }
        }
        let def = ws.spatial_definiteness(self.tol.eigenvalue);
        let mut feasible = (0..taut.len()).all(|k| ws.tension_of(k) >= -self.tol.tension * q);
        if feasible {
            let lt = self.tol.length;
            let mut next_taut = taut.iter().peekable();
            for (i, c) in ws.cables().iter().enumerate() {
                let is_taut = next_taut.next_if_eq(&&i).is_some();
                if let Some(l) = robot.length(i) {
                    if c.distance > l * (1.0 + lt) || (is_taut && c.distance < l * (1.0 - lt)) {
                        feasible = false;
                        break;
                    }
                }
            }
        }
        let residual = ws.relative_residual;
        let stable = feasible && residual <= self.tol.residual && def.class.is_stable();
        BatchEntry {
            class: def.class,
            min_eigenvalue: if def.dim == 0 {
                f64::NAN
            } else {
                def.eigenvalues[0]
            },
            feasible,
            stable,
            residual,
        }
    }
}
