//! The fall simulation: stable equilibria attract, unstable ones repel, the rest poses satisfy
//! the statics, free fall is a parabola, a pendulum swings with the right period, bad input is
//! refused, and the same input gives the same output.

mod common;

use std::time::Instant;

use cablestatics_core::dgp::{solve, DgpSolution};
use cablestatics_core::dgp::{DgpOptions, DgpOutcome};
use cablestatics_core::dynamics::{
    settle, CableStiffness, RigidBody, SettleOptions, Settled, Stop,
};
use cablestatics_core::RunContext;
use cablestatics_core::{check, polish, Cable, Error, Pose, Robot, Tolerances};
use common::*;
use nalgebra::{UnitQuaternion, Vector3};

const G: f64 = 9.81;

fn paper_robot(key: &str) -> Robot {
    robot(&tables(), key)
}

fn lengths(robot: &Robot) -> Vec<f64> {
    robot.lengths().unwrap()
}

/// `pose` moved by `d` along `dir` and turned by `angle` about `axis` (base frame, through G).
fn perturbed(pose: &Pose, dir: Vector3<f64>, d: f64, axis: Vector3<f64>, angle: f64) -> Pose {
    Pose {
        position: pose.position + d * dir.normalize(),
        orientation: UnitQuaternion::from_scaled_axis(angle * axis.normalize()) * pose.orientation,
    }
}

/// Three fixed (displacement, rotation axis) pairs.
fn directions() -> Vec<(Vector3<f64>, Vector3<f64>)> {
    vec![
        (Vector3::new(1.0, 0.3, -0.2), Vector3::new(0.2, 1.0, 0.5)),
        (Vector3::new(-0.4, 1.0, 0.6), Vector3::new(-1.0, 0.1, 0.7)),
        (Vector3::new(0.1, -0.8, -1.0), Vector3::new(0.3, -0.6, 1.0)),
    ]
}

/// Distance of G plus the length scale times the rotation angle.
fn distance(robot: &Robot, a: &Pose, b: &Pose) -> f64 {
    (a.position - b.position).norm() + robot.length_scale() * a.orientation.angle_to(&b.orientation)
}

/// The settled pose polished as an equilibrium with its taut set.
fn polished(robot: &Robot, s: &Settled) -> Pose {
    let p = polish(robot, &s.pose, &s.taut, 1e-13, 20);
    assert!(p.converged, "polish failed: {p:?}");
    p.pose
}

fn feasible_equilibria(robot: &Robot) -> Vec<DgpSolution> {
    let DgpOutcome {
        solutions: sols, ..
    } = solve(robot, &DgpOptions::default(), &RunContext::unbounded()).unwrap();
    sols.into_iter().filter(|s| s.feasible()).collect()
}

/// Perturb every feasible equilibrium, let it settle: stable ones come back, unstable ones
/// leave and land on a stable one. Returns the number of falls checked.
fn attract_and_repel(key: &str) -> usize {
    let robot = paper_robot(key);
    let rho = lengths(&robot);
    let eqs = feasible_equilibria(&robot);
    let stable: Vec<&DgpSolution> = eqs.iter().filter(|e| e.stable()).collect();
    assert!(
        !stable.is_empty() && stable.len() < eqs.len(),
        "{key}: need both kinds"
    );
    let mut falls = 0;
    for e in &eqs {
        for (dir, axis) in directions() {
            let start = perturbed(&e.pose, dir, 1e-3, axis, 1e-3);
            let s = settle(&robot, &rho, &start, &SettleOptions::default()).unwrap();
            assert_eq!(s.stop, Stop::AtRest, "{key} from {:?}", e.taut);
            // A cable's stretch stays a small fraction of its length, even at impacts.
            assert!(s.max_relative_stretch < 1e-4, "{}", s.max_relative_stretch);
            let rest = polished(&robot, &s);
            // Before the polish the pose is within the cables' static stretch of it.
            assert!(distance(&robot, &rest, &s.pose) < 1e-5);
            let back = distance(&robot, &rest, &e.pose);
            if e.stable() {
                assert!(
                    back < 1e-9,
                    "{key}: stable {:?} not recovered ({back})",
                    e.taut
                );
                assert_eq!(s.taut, e.taut);
            } else {
                assert!(back > 0.1, "{key}: unstable {:?} stayed ({back})", e.taut);
                let landed = stable
                    .iter()
                    .find(|t| distance(&robot, &rest, &t.pose) < 1e-9)
                    .unwrap_or_else(|| panic!("{key}: rest pose is no stable equilibrium"));
                assert_eq!(s.taut, landed.taut);
            }
            falls += 1;
        }
    }
    falls
}

#[test]
fn table3_stable_equilibrium_attracts_and_unstable_ones_repel() {
    // Table III: six equilibria with the three cables taut, only the first stable.
    assert_eq!(attract_and_repel("table3_robot"), 18);
}

#[test]
fn table4_stable_equilibrium_attracts_and_unstable_ones_repel() {
    // Table IV: two feasible unstable equilibria with all cables taut; the stable one has
    // cables 2 and 4 slack.
    assert!(attract_and_repel("table4_robot") >= 9);
}

#[test]
fn released_platform_rests_where_the_statics_hold() {
    let robot = paper_robot("table4_robot");
    let rho = lengths(&robot);
    // Released from a level pose above the base's middle, cables slack.
    let start = Pose::new(Vector3::new(4.5, 3.7, 3.0), [1.0, 0.0, 0.0, 0.0]).unwrap();
    let t = Instant::now();
    let s = settle(&robot, &rho, &start, &SettleOptions::default()).unwrap();
    let cpu = t.elapsed().as_secs_f64();
    eprintln!(
        "table4 release: {:?} after {:.2} s simulated, {} steps, {:.4} s cpu, max stretch {:.2e}",
        s.stop, s.time, s.steps, cpu, s.max_relative_stretch
    );
    assert!(s.at_rest());
    assert!(cpu < 1.0, "{cpu} s");
    // The statics at the unpolished rest pose, with its taut set.
    let rep = check(&robot, &s.pose, Some(&s.taut), &Tolerances::default()).unwrap();
    assert!(
        rep.statics.relative_residual < 1e-5,
        "{}",
        rep.statics.relative_residual
    );
    assert!(rep.statics.tensions.iter().all(|&t| t >= 0.0));
    assert!(rep.stable, "{rep:?}");
    // The spring tensions are the statics' tensions, and each taut cable is stretched by the
    // model's static stretch, strain * tension / weight of its length.
    for &i in &s.taut {
        let tau = rep.statics.tensions[i];
        assert!((s.tensions[i] - tau).abs() < 1e-4 * robot.weight());
        let stretch = (s.pose.position + s.pose.rotation_matrix() * robot.attach_from_g(i)
            - robot.anchor(i))
        .norm()
            - rho[i];
        let expect = 1e-7 * tau / robot.weight() * rho[i];
        assert!(
            (stretch - expect).abs() < 0.01 * expect,
            "{stretch} vs {expect}"
        );
    }
    // And it is one of the DGP's stable equilibria.
    let rest = polished(&robot, &s);
    let eqs = feasible_equilibria(&robot);
    assert!(eqs
        .iter()
        .any(|e| e.stable() && distance(&robot, &rest, &e.pose) < 1e-9));
}

/// A point-mass platform (attach point at G) on one cable of length `l` from the origin,
/// gravity along +z.
fn pendulum(l: f64) -> Robot {
    let cables = vec![Cable::new("1", Vector3::zeros(), Vector3::zeros(), Some(l))];
    Robot::new("pendulum", cables, 10.0, Vector3::z(), Vector3::zeros()).unwrap()
}

#[test]
fn free_fall_is_a_parabola() {
    let robot = pendulum(100.0);
    let v0 = Vector3::new(0.5, -0.2, -1.0);
    let start = Pose::new(Vector3::new(0.0, 0.0, 1.0), [1.0, 0.0, 0.0, 0.0]).unwrap();
    let mut errors = Vec::new();
    for h in [2e-3, 1e-3] {
        let options = SettleOptions {
            velocity: v0,
            damping: Some((0.0, 0.0)),
            timestep: Some(h),
            max_time: Some(2.0),
            record_every: Some(1),
            ..SettleOptions::default()
        };
        let s = settle(&robot, &[100.0], &start, &options).unwrap();
        assert_eq!(s.stop, Stop::MaxTime);
        assert!(s.max_stretch < 0.0, "the cable must stay slack");
        let mut worst: f64 = 0.0;
        for sample in &s.trajectory {
            let t = sample.time;
            let exact = start.position + v0 * t + 0.5 * G * t * t * Vector3::z();
            worst = worst.max((sample.state.pose.position - exact).norm());
            let v = sample.state.velocity - (v0 + G * t * Vector3::z());
            assert!(v.norm() < 1e-10, "velocity off at t = {t}: {v}");
        }
        // First-order position update: the error is g h t / 2 at most.
        assert!(worst <= 0.5 * G * h * 2.0 * (1.0 + 1e-9), "{worst}");
        // Second differences of the positions are exactly g h^2: the points lie on a parabola.
        for w in s.trajectory.windows(3) {
            let dd = w[2].state.pose.position - 2.0 * w[1].state.pose.position
                + w[0].state.pose.position;
            assert!((dd - G * h * h * Vector3::z()).norm() < 1e-11, "{dd}");
        }
        errors.push(worst);
    }
    // Halving the step halves the error: first order, as documented.
    assert!((errors[0] / errors[1] - 2.0).abs() < 0.05, "{errors:?}");
}

/// Swing a pendulum of length `l` from `theta0` without damping; returns the recorded
/// horizontal coordinate of G and the time step.
fn swing(l: f64, theta0: f64, periods: f64) -> (Vec<(f64, f64)>, f64) {
    let robot = pendulum(l);
    let start = Pose::new(
        Vector3::new(l * theta0.sin(), 0.0, l * theta0.cos()),
        [1.0, 0.0, 0.0, 0.0],
    )
    .unwrap();
    let period = 2.0 * std::f64::consts::PI * (l / G).sqrt();
    let options = SettleOptions {
        damping: Some((0.0, 0.0)),
        max_time: Some(periods * period),
        record_every: Some(1),
        ..SettleOptions::default()
    };
    let s = settle(&robot, &[l], &start, &options).unwrap();
    assert_eq!(s.stop, Stop::MaxTime);
    let xs = s
        .trajectory
        .iter()
        .map(|p| (p.time, p.state.pose.position[0]))
        .collect();
    (xs, s.timestep)
}

/// Times at which x crosses zero downwards, by linear interpolation.
fn downward_crossings(xs: &[(f64, f64)]) -> Vec<f64> {
    xs.windows(2)
        .filter(|w| w[0].1 > 0.0 && w[1].1 <= 0.0)
        .map(|w| w[0].0 + (w[1].0 - w[0].0) * w[0].1 / (w[0].1 - w[1].1))
        .collect()
}

#[test]
fn pendulum_has_the_small_oscillation_period_and_keeps_its_energy() {
    let l = 3.0;
    let theta0 = 0.02;
    let (xs, _) = swing(l, theta0, 10.5);
    let crossings = downward_crossings(&xs);
    assert!(crossings.len() >= 10);
    let measured = (crossings[crossings.len() - 1] - crossings[0]) / (crossings.len() - 1) as f64;
    // The model's effective length: the cable stretched by its static strain (1e-7 under the
    // weight); the finite amplitude lengthens the period by theta0^2 / 16.
    let l_eff = l * (1.0 + 1e-7);
    let expect = 2.0 * std::f64::consts::PI * (l_eff / G).sqrt() * (1.0 + theta0 * theta0 / 16.0);
    let rel = (measured - expect).abs() / expect;
    eprintln!("pendulum period {measured:.6} s, expected {expect:.6} s, relative error {rel:.2e}");
    assert!(rel < 1e-3, "period {measured} vs {expect}");
    // Without damping the swing keeps its amplitude (the stiff cable's implicit treatment
    // does not dissipate the slow motion).
    let amplitude = |from: f64, to: f64| {
        xs.iter()
            .filter(|p| p.0 >= from && p.0 < to)
            .map(|p| p.1.abs())
            .fold(0.0, f64::max)
    };
    let first = amplitude(0.0, expect);
    let last = amplitude(9.0 * expect, 10.0 * expect);
    assert!((last / first - 1.0).abs() < 0.01, "{first} -> {last}");
}

#[test]
fn stiffer_cables_stretch_less() {
    let robot = paper_robot("table3_robot");
    let rho = lengths(&robot);
    let start = Pose::new(Vector3::new(3.0, 4.0, 5.5), [1.0, 0.0, 0.0, 0.0]).unwrap();
    let stretch = |strain: f64| {
        let options = SettleOptions {
            stiffness: CableStiffness::Strain(strain),
            ..SettleOptions::default()
        };
        let s = settle(&robot, &rho, &start, &options).unwrap();
        assert!(s.at_rest());
        s.final_relative_stretch
    };
    let (soft, stiff) = (stretch(1e-6), stretch(1e-8));
    assert!(soft > 0.0 && stiff > 0.0);
    assert!((soft / stiff - 100.0).abs() < 1.0, "{soft} {stiff}");
}

#[test]
fn settle_is_deterministic() {
    let robot = paper_robot("table3_robot");
    let rho = lengths(&robot);
    let start = Pose::new(Vector3::new(3.0, 4.0, 5.5), [1.0, 0.2, 0.1, 0.0]).unwrap();
    let options = SettleOptions {
        record_every: Some(100),
        ..SettleOptions::default()
    };
    let a = settle(&robot, &rho, &start, &options).unwrap();
    let b = settle(&robot, &rho, &start, &options).unwrap();
    assert_eq!(a, b);
    assert!(a.trajectory.len() > 10);
    assert_eq!(a.trajectory.last().unwrap().state.pose, a.pose);
}

#[test]
fn bad_input_is_refused() {
    let robot = paper_robot("table3_robot");
    let rho = lengths(&robot);
    let pose = Pose::new(Vector3::new(3.0, 4.0, 5.5), [1.0, 0.0, 0.0, 0.0]).unwrap();
    let ok = SettleOptions::default();
    let err = |r: Result<Settled, Error>| r.expect_err("should fail");
    assert!(matches!(
        err(settle(&robot, &rho[..2], &pose, &ok)),
        Error::Model(_)
    ));
    assert!(matches!(
        err(settle(&robot, &[7.5, -1.0, 9.5], &pose, &ok)),
        Error::Model(_)
    ));
    let mut nan = pose;
    nan.position[1] = f64::NAN;
    assert!(matches!(
        err(settle(&robot, &rho, &nan, &ok)),
        Error::Pose(_)
    ));
    let fast = SettleOptions {
        velocity: Vector3::new(f64::INFINITY, 0.0, 0.0),
        ..SettleOptions::default()
    };
    assert!(matches!(
        err(settle(&robot, &rho, &pose, &fast)),
        Error::Pose(_)
    ));
    for bad in [
        SettleOptions {
            timestep: Some(0.0),
            ..SettleOptions::default()
        },
        SettleOptions {
            damping: Some((-1.0, 0.0)),
            ..SettleOptions::default()
        },
        SettleOptions {
            stiffness: CableStiffness::Strain(f64::NAN),
            ..SettleOptions::default()
        },
        SettleOptions {
            record_every: Some(0),
            ..SettleOptions::default()
        },
        SettleOptions {
            timestep: Some(1e-12),
            ..SettleOptions::default()
        },
    ] {
        let e = err(settle(&robot, &rho, &pose, &bad));
        assert!(matches!(e, Error::Method(_)), "{e:?}");
        assert!(!e.to_string().contains('\n'));
    }
}

#[test]
fn timing_of_table_falls() {
    for key in ["table3_robot", "table4_robot"] {
        let robot = paper_robot(key);
        let rho = lengths(&robot);
        let eqs = feasible_equilibria(&robot);
        let unstable: Vec<_> = eqs.iter().filter(|e| !e.stable()).collect();
        let t = Instant::now();
        let mut simulated = 0.0;
        for e in &unstable {
            let (dir, axis) = directions()[0];
            let start = perturbed(&e.pose, dir, 1e-3, axis, 1e-3);
            let s = settle(&robot, &rho, &start, &SettleOptions::default()).unwrap();
            assert!(s.at_rest());
            simulated += s.time;
        }
        let cpu = t.elapsed().as_secs_f64() / unstable.len() as f64;
        eprintln!(
            "{key}: {} falls, {:.1} s simulated and {:.4} s cpu per fall",
            unstable.len(),
            simulated / unstable.len() as f64,
            cpu
        );
        assert!(cpu < 1.0, "{key}: {cpu} s per fall");
    }
}

#[test]
fn torque_free_rotation_keeps_its_angular_momentum_and_energy() {
    // A flat platform (box half extents 2, 1, 0.2) on one long slack cable, spinning near its
    // intermediate axis while it falls freely: a demanding test of the gyroscopic term.
    let cables = vec![Cable::new(
        "1",
        Vector3::zeros(),
        Vector3::new(2.0, 1.0, 0.0),
        Some(1000.0),
    )];
    let robot = Robot::new("flat", cables, 10.0, Vector3::z(), Vector3::zeros()).unwrap();
    let body = RigidBody::of_robot(&robot, G);
    let start = Pose::new(Vector3::new(0.0, 0.0, 1.0), [1.0, 0.0, 0.0, 0.0]).unwrap();
    let w0 = Vector3::new(0.05, 2.0, 0.1);
    let options = SettleOptions {
        angular_velocity: w0,
        damping: Some((0.0, 0.0)),
        timestep: Some(1e-3),
        max_time: Some(3.0),
        record_every: Some(10),
        ..SettleOptions::default()
    };
    let s = settle(&robot, &[1000.0], &start, &options).unwrap();
    assert!(s.max_stretch < 0.0);
    let momentum = |pose: &Pose, w: &Vector3<f64>| {
        let r = pose.rotation_matrix();
        let inertia = r * nalgebra::Matrix3::from_diagonal(&body.inertia) * r.transpose();
        (inertia * w, 0.5 * w.dot(&(inertia * w)))
    };
    let (l0, e0) = momentum(&start, &w0);
    let mut worst = (0.0f64, 0.0f64);
    for sample in &s.trajectory {
        let (l, e) = momentum(&sample.state.pose, &sample.state.angular_velocity);
        worst.0 = worst.0.max((l - l0).norm() / l0.norm());
        worst.1 = worst.1.max((e - e0).abs() / e0);
    }
    eprintln!(
        "torque-free: angular momentum drift {:.2e}, energy drift {:.2e}",
        worst.0, worst.1
    );
    // The intermediate axis is unstable: the body must have tumbled, not just spun.
    let last = s.trajectory.last().unwrap().state;
    let axis = last.pose.rotation_matrix().transpose() * last.angular_velocity;
    assert!(axis[1].abs() < 0.99 * w0.norm(), "no tumbling: {axis}");
    assert!(worst.0 < 1e-2 && worst.1 < 1e-2, "{worst:?}");
}
