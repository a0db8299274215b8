//! A damped rigid-body fall with unilateral stiff cables, used by [`super::fall`] until the
//! crate's `dynamics` module provides the simulation.

use nalgebra::{UnitQuaternion, Vector3};

use crate::pose::Pose;
use crate::robot::Robot;

/// Where a simulated fall came to rest.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Settled {
    pub(crate) pose: Pose,
    pub(crate) taut: Vec<usize>,
    pub(crate) time: f64,
    pub(crate) at_rest: bool,
}

const G: f64 = 9.81;

/// Simulate from rest at `start` with the cables at `lengths` until the platform is at rest.
pub(crate) fn settle(robot: &Robot, lengths: &[f64], start: &Pose) -> Settled {
    let n = robot.n_cables();
    let q = robot.weight();
    let mass = q / G;
    let l = robot.length_scale();
    let inertia = mass * l * l;
    let lc = lengths.iter().sum::<f64>() / n as f64;
    let k = 1e3 * q / lc;
    let omega0 = (G / lc).sqrt();
    let c_v = 2.0 * mass * omega0;
    let c_w = 2.0 * inertia * omega0;
    let c_cable = (k * mass).sqrt();
    let dt = 0.2 * (mass / (n as f64 * k)).sqrt();
    let t_max = 400.0 * std::f64::consts::TAU / omega0;
    let v_tol = 1e-7 * (G * lc).sqrt();
    let (mut x, mut rot) = (start.position, start.orientation);
    let (mut v, mut w) = (Vector3::zeros(), Vector3::zeros());
    let mut t = 0.0;
    let mut step = 0usize;
    loop {
        let mut f = q * robot.gravity() - c_v * v;
        let mut m = -c_w * w;
        for (i, &length) in lengths.iter().enumerate() {
            let r = rot * robot.attach_from_g(i);
            let s = x + r - robot.anchor(i);
            let d = s.norm();
            if d > length && d > 0.0 {
                let u = s / d;
                let rate = u.dot(&(v + w.cross(&r)));
                let tension = (k * (d - length) + c_cable * rate).max(0.0);
                f -= tension * u;
                m -= tension * r.cross(&u);
            }
        }
        v += dt * f / mass;
        w += dt * m / inertia;
        x += dt * v;
        rot = UnitQuaternion::from_scaled_axis(dt * w) * rot;
        t += dt;
        step += 1;
        if step % 64 == 0 {
            let quiet = v.norm() < v_tol && w.norm() * l < v_tol && f.norm() < 1e-6 * q;
            if quiet || t > t_max {
                let pose = Pose {
                    position: x,
                    orientation: rot,
                };
                let taut = (0..n)
                    .filter(|&i| {
                        let s = x + rot * robot.attach_from_g(i) - robot.anchor(i);
                        s.norm() > lengths[i]
                    })
                    .collect();
                return Settled {
                    pose,
                    taut,
                    time: t,
                    at_rest: quiet,
                };
            }
        }
    }
}
