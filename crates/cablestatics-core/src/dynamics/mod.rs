//! Fall simulation: where a released platform comes to rest.
//!
//! When an equilibrium loses stability the platform falls, and the question is which stable
//! equilibrium it lands in. [`settle`] integrates the damped motion of the platform as a rigid
//! body ([`body`]) hanging from massless unilateral cables ([`cables`]) with a linearly implicit
//! integrator ([`integrator`]), until it comes to rest.
//!
//! The model, and why:
//!
//! - the platform has the mass `weight / g` and the inertia of a box spanning its attach
//!   points, exactly as the MuJoCo export, so that the two simulations can be compared; the
//!   statics do not depend on the inertia, but the landing equilibrium can;
//! - each cable is a very stiff spring that only pulls (by default a cable holding the whole
//!   weight stretches by `1e-7` of its length): a penalty formulation of the inextensible
//!   unilateral cable. Its force is treated implicitly and the set of pulling cables is solved
//!   within each step, so the step is stable whatever the stiffness and a cable never pushes;
//!   the rest pose is an equilibrium of the statics up to the cables' static stretch, which
//!   [`Settled::max_stretch`] reports and a Newton polish ([`crate::polish()`]) with
//!   [`Settled::taut`] removes;
//! - linear and angular viscous damping (by default critical damping of a pendulum of the mean
//!   cable length, as the MuJoCo export) make the platform come to rest;
//! - the orientation is a unit quaternion advanced by the exponential map.
//!
//! The simulation is deterministic: the same input gives the same output, bit for bit.
//!
//! A start at an exact equilibrium stays there, stable or not (up to the static stretch of the
//! springs): to see an unstable equilibrium fall, perturb the start.
//!
//! ```
//! use cablestatics_core::dynamics::{settle, SettleOptions};
//! use cablestatics_core::{Cable, Pose, Robot};
//! use nalgebra::Vector3;
//! // A point-mass platform on one cable of length 2 anchored at the origin, z along gravity,
//! // released 0.3 to the side of the anchor with the cable slack: it falls, swings and hangs.
//! let cables = vec![Cable::new("1", Vector3::zeros(), Vector3::zeros(), Some(2.0))];
//! let robot = Robot::new("pendulum", cables, 10.0, Vector3::z(), Vector3::zeros()).unwrap();
//! let start = Pose::new(Vector3::new(0.3, 0.0, 1.0), [1.0, 0.0, 0.0, 0.0]).unwrap();
//! let out = settle(&robot, &[2.0], &start, &SettleOptions::default()).unwrap();
//! assert!(out.at_rest());
//! assert_eq!(out.taut, vec![0]);
//! assert!((out.pose.position - Vector3::new(0.0, 0.0, 2.0)).norm() < 1e-5);
//! ```

pub mod body;
pub mod cables;
pub mod integrator;

use nalgebra::Vector3;

pub use body::{default_damping, platform_box, RigidBody, STANDARD_GRAVITY};
pub use cables::{CableStiffness, Cables};
pub use integrator::{Model, State, StepInfo, Stepper};

use crate::error::{method_err, pose_err, Error};
use crate::pose::Pose;
use crate::robot::Robot;

/// Settings of [`settle`]. Durations are in seconds; `None` picks a default scaled to the robot
/// from the pendulum time `t0 = sqrt(l / g)`, `l` the mean cable length.
#[derive(Debug, Clone, PartialEq)]
pub struct SettleOptions {
    /// Initial velocity of `G` (base frame, m/s).
    pub velocity: Vector3<f64>,
    /// Initial angular velocity (base frame, rad/s).
    pub angular_velocity: Vector3<f64>,
    /// Linear (N s/m) and angular (N m s/rad) viscous damping, >= 0; by default
    /// [`default_damping`].
    pub damping: Option<(f64, f64)>,
    /// Stiffness of the cables.
    pub stiffness: CableStiffness,
    /// Principal moments of inertia (platform frame, about `G`, kg m^2); by default those of
    /// [`RigidBody::of_robot`].
    pub inertia: Option<Vector3<f64>>,
    /// Acceleration of gravity (m/s^2); the mass is `weight / gravity_acceleration`.
    pub gravity_acceleration: f64,
    /// Time step; by default `t0 / 500`.
    pub timestep: Option<f64>,
    /// Longest simulated time; by default `1000 t0`.
    pub max_time: Option<f64>,
    /// The platform is at rest when, over `rest_window`, every step has `|v|` and `L |omega|`
    /// below `rest_tol * sqrt(g l)` and the accelerations `|a|` and `L |alpha|` below
    /// `rest_tol * g` (`L` the robot's length scale).
    pub rest_tol: f64,
    /// Duration over which the rest criterion must hold; by default `t0`.
    pub rest_window: Option<f64>,
    /// A cable is taut at the end if its distance is at least `(1 - taut_tol)` times its length.
    pub taut_tol: f64,
    /// Move the start inside the cable lengths first (least-norm steps), so that a start with a
    /// stretched cable is not thrown back by the stiff spring.
    pub unstretch_start: bool,
    /// Record the state every this many steps (and the first and last states).
    pub record_every: Option<usize>,
}

impl Default for SettleOptions {
    fn default() -> Self {
        SettleOptions {
            velocity: Vector3::zeros(),
            angular_velocity: Vector3::zeros(),
            damping: None,
            stiffness: CableStiffness::default(),
            inertia: None,
            gravity_acceleration: STANDARD_GRAVITY,
            timestep: None,
            max_time: None,
            rest_tol: 1e-9,
            rest_window: None,
            taut_tol: 1e-6,
            unstretch_start: true,
            record_every: None,
        }
    }
}

/// Why [`settle`] stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stop {
    /// The rest criterion held.
    AtRest,
    /// The platform was still moving at the maximum time.
    MaxTime,
    /// The state stopped being finite (a time step far too large).
    Diverged,
}

/// One recorded state of the trajectory.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Simulated time (s).
    pub time: f64,
    /// The state at that time.
    pub state: State,
}

/// Where and how the platform came to rest, as [`settle`] returns it.
#[derive(Debug, Clone, PartialEq)]
pub struct Settled {
    /// The pose at the end.
    pub pose: Pose,
    /// The pose the motion started from (the given one, moved inside the cable lengths if
    /// [`SettleOptions::unstretch_start`]).
    pub start: Pose,
    /// Cables at their length at the end, within [`SettleOptions::taut_tol`] (ascending).
    pub taut: Vec<usize>,
    /// Spring tensions at the end (newtons), zero for slack cables.
    pub tensions: Vec<f64>,
    /// Why the simulation stopped.
    pub stop: Stop,
    /// Simulated time (s).
    pub time: f64,
    /// Number of steps.
    pub steps: usize,
    /// Time step used (s).
    pub timestep: f64,
    /// Largest stretch `|s_i| - rho_i` seen over the motion (m; negative if no cable was ever
    /// taut).
    pub max_stretch: f64,
    /// Largest stretch relative to the cable's length seen over the motion.
    pub max_relative_stretch: f64,
    /// Largest relative stretch at the end (the static stretch of the taut cables).
    pub final_relative_stretch: f64,
    /// Velocity of `G` at the end (base frame).
    pub velocity: Vector3<f64>,
    /// Angular velocity at the end (base frame).
    pub angular_velocity: Vector3<f64>,
    /// Recorded states, if [`SettleOptions::record_every`] was set.
    pub trajectory: Vec<Sample>,
}

impl Settled {
    /// Whether the platform came to rest.
    pub fn at_rest(&self) -> bool {
        self.stop == Stop::AtRest
    }
}

fn positive(value: f64, what: &str) -> Result<f64, Error> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(method_err(format!(
            "settle: {what} must be finite and > 0 (got {value})"
        ))
        .into())
    }
}

fn finite3(v: &Vector3<f64>, what: &str) -> Result<(), Error> {
    if v.iter().all(|c| c.is_finite()) {
        Ok(())
    } else {
        Err(pose_err(format!(
            "settle: {what} must be finite (got [{}, {}, {}])",
            v[0], v[1], v[2]
        ))
        .into())
    }
}

/// Validated settings with the defaults filled in.
struct Plan {
    model: Model,
    h: f64,
    max_time: f64,
    window: f64,
    velocity_tol: f64,
    acceleration_tol: f64,
    length_scale: f64,
}

fn plan(robot: &Robot, lengths: &[f64], options: &SettleOptions) -> Result<Plan, Error> {
    let robot = robot.with_lengths(lengths)?;
    let lengths = robot.lengths().expect("validated lengths");
    let g = positive(options.gravity_acceleration, "gravity_acceleration")?;
    let mut body = RigidBody::of_robot(&robot, g);
    if let Some(inertia) = options.inertia {
        if !inertia.iter().all(|c| c.is_finite() && *c > 0.0) {
            return Err(method_err(format!(
                "settle: inertia must be three finite moments > 0 (got [{}, {}, {}])",
                inertia[0], inertia[1], inertia[2]
            ))
            .into());
        }
        body.inertia = inertia;
    }
    let damping = match options.damping {
        None => default_damping(&body, &lengths, g),
        Some((lin, ang)) => {
            if !(lin.is_finite() && lin >= 0.0 && ang.is_finite() && ang >= 0.0) {
                return Err(method_err(format!(
                    "settle: damping must be finite and >= 0 (got ({lin}, {ang}))"
                ))
                .into());
            }
            (lin, ang)
        }
    };
    let axial = match options.stiffness {
        CableStiffness::Strain(s) => robot.weight() / positive(s, "stiffness strain")?,
        CableStiffness::Axial(ea) => positive(ea, "axial stiffness")?,
    };
    let mean_length = lengths.iter().sum::<f64>() / lengths.len() as f64;
    let t0 = (mean_length / g).sqrt();
    let h = positive(options.timestep.unwrap_or(t0 / 500.0), "timestep")?;
    let max_time = positive(options.max_time.unwrap_or(1000.0 * t0), "max_time")?;
    let window = positive(options.rest_window.unwrap_or(t0), "rest_window")?;
    let rest_tol = positive(options.rest_tol, "rest_tol")?;
    if !(options.taut_tol.is_finite() && options.taut_tol >= 0.0) {
        return Err(method_err(format!(
            "settle: taut_tol must be finite and >= 0 (got {})",
            options.taut_tol
        ))
        .into());
    }
    if options.record_every == Some(0) {
        return Err(method_err("settle: record_every must be >= 1").into());
    }
    Ok(Plan {
        model: Model {
            body,
            cables: Cables::new(&robot, &lengths, axial),
            load: robot.load(),
            damping,
        },
        h,
        max_time,
        window,
        velocity_tol: rest_tol * (g * mean_length).sqrt(),
        acceleration_tol: rest_tol * g,
        length_scale: robot.length_scale(),
    })
}

/// Release the platform of `robot` with cable lengths `lengths` from `start` and integrate its
/// damped motion until it comes to rest (see the module documentation for the model).
///
/// Errors: `lengths` not one finite positive value per cable ([`crate::ModelError`]); a start
/// pose or velocity that is not finite ([`crate::PoseError`]); an invalid setting
/// ([`crate::MethodError`]). A platform that does not come to rest is not an error: see
/// [`Settled::stop`].
pub fn settle(
    robot: &Robot,
    lengths: &[f64],
    start: &Pose,
    options: &SettleOptions,
) -> Result<Settled, Error> {
    finite3(&start.position, "start position")?;
    if !start.orientation.coords.iter().all(|c| c.is_finite()) {
        return Err(pose_err("settle: start orientation must be finite").into());
    }
    finite3(&options.velocity, "velocity")?;
    finite3(&options.angular_velocity, "angular velocity")?;
    let plan = plan(robot, lengths, options)?;
    let model = &plan.model;
    let start = if options.unstretch_start {
        model
            .cables
            .unstretch(start, 50)
            .ok_or_else(|| pose_err("settle: could not move the start inside the cable lengths"))?
    } else {
        *start
    };
    let mut state = State {
        pose: start,
        velocity: options.velocity,
        angular_velocity: options.angular_velocity,
    };
    let mut stepper = Stepper::new(model.cables.len());
    let mut trajectory = Vec::new();
    let h = plan.h;
    let l = plan.length_scale;
    let max_steps = (plan.max_time / h).ceil() as usize;
    let window_steps = ((plan.window / h).ceil() as usize).max(1);
    let mut quiet = 0usize;
    let mut steps = 0usize;
    let mut max_stretch = f64::NEG_INFINITY;
    let mut max_relative = f64::NEG_INFINITY;
    let mut stop = Stop::MaxTime;
    if options.record_every.is_some() {
        trajectory.push(Sample { time: 0.0, state });
    }
    while steps < max_steps {
        let info = stepper.step(model, &mut state, h);
        steps += 1;
        max_stretch = max_stretch.max(info.max_stretch);
        max_relative = max_relative.max(info.max_relative_stretch);
        let finite = state.pose.position.iter().all(|c| c.is_finite())
            && state.pose.orientation.coords.iter().all(|c| c.is_finite())
            && info.acceleration.iter().all(|c| c.is_finite());
        if !finite {
            stop = Stop::Diverged;
            break;
        }
        if let Some(k) = options.record_every {
            if steps % k == 0 {
                trajectory.push(Sample {
                    time: steps as f64 * h,
                    state,
                });
            }
        }
        let a = &info.acceleration;
        let still = state.velocity.norm() <= plan.velocity_tol
            && l * state.angular_velocity.norm() <= plan.velocity_tol
            && a.fixed_rows::<3>(0).norm() <= plan.acceleration_tol
            && l * a.fixed_rows::<3>(3).norm() <= plan.acceleration_tol;
        quiet = if still { quiet + 1 } else { 0 };
        if quiet >= window_steps {
            stop = Stop::AtRest;
            break;
        }
    }
    let time = steps as f64 * h;
    if let Some(k) = options.record_every {
        if steps % k != 0 || steps == 0 {
            trajectory.push(Sample { time, state });
        }
    }
    let mut rows = Vec::new();
    model.cables.rows(&state.pose, &mut rows);
    let lengths = model.cables.lengths();
    let taut = (0..rows.len())
        .filter(|&i| rows[i].stretch >= -options.taut_tol * lengths[i])
        .collect();
    let final_relative_stretch = rows
        .iter()
        .zip(lengths)
        .map(|(r, rho)| r.stretch / rho)
        .fold(f64::NEG_INFINITY, f64::max);
    Ok(Settled {
        pose: state.pose,
        start,
        taut,
        tensions: stepper.tensions.clone(),
        stop,
        time,
        steps,
        timestep: h,
        max_stretch,
        max_relative_stretch: max_relative,
        final_relative_stretch,
        velocity: state.velocity,
        angular_velocity: state.angular_velocity,
        trajectory,
    })
}
