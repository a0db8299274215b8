//! Warm starts (`dgp::warm`): a solve tracked from the complete solution set of a solve at
//! nearby lengths finds the same equilibria as a solve from the robot's start system, and falls
//! back to that start where the warm set is not complete.

mod common;

use cablestatics_core::dgp::prepare::{prepare, PrepareOptions};
use cablestatics_core::dgp::{solve, DgpOptions, DgpOutcome, StartKind, StartSystem, WarmStart};
use cablestatics_core::{Cable, Robot, RunContext};
use common::*;
use nalgebra::Vector3;

fn prepared(robot: &Robot) -> StartSystem {
    prepare(robot, &PrepareOptions::default(), &RunContext::unbounded()).unwrap()
}

fn solve_at(
    robot: &Robot,
    lengths: &[f64],
    start: &StartSystem,
    warm: Option<&WarmStart>,
) -> DgpOutcome {
    let options = DgpOptions {
        threads: 1,
        start_system: Some(start),
        warm,
        keep_warm: true,
        ..DgpOptions::default()
    };
    let robot = robot.with_lengths(lengths).unwrap();
    solve(&robot, &options, &RunContext::unbounded()).unwrap()
}

fn starts(out: &DgpOutcome) -> Vec<Option<StartKind>> {
    out.subsets
        .iter()
        .filter(|s| s.counts.paths > 0)
        .map(|s| s.start)
        .collect()
}

/// Along a walk of the lengths, each solve warm-started from the one before agrees with a cold
/// solve, and its homotopy subsets all start warm.
fn walk_agrees_with_cold_solves(robot: &Robot, step: &[f64], points: usize) {
    let start = prepared(robot);
    let home = robot.lengths().unwrap();
    let mut warm: Option<WarmStart> = None;
    for k in 0..points {
        let lengths: Vec<f64> = home
            .iter()
            .zip(step)
            .map(|(l, d)| l + d * k as f64)
            .collect();
        let cold = solve_at(robot, &lengths, &start, None);
        let out = solve_at(robot, &lengths, &start, warm.as_ref());
        assert_same_equilibria(&out, &cold);
        assert_eq!(
            out.solutions.iter().filter(|s| s.stable()).count(),
            cold.solutions.iter().filter(|s| s.stable()).count()
        );
        if k > 0 {
            assert!(
                starts(&out).iter().all(|s| *s == Some(StartKind::Warm)),
                "point {k}: {:?}",
                starts(&out)
            );
        }
        warm = out.warm;
        assert_eq!(warm.as_ref().unwrap().len(), start.subsets.len());
    }
}

#[test]
fn a_walk_of_table3_warm_agrees_with_cold_solves() {
    let robot = robot(&tables(), "table3_robot");
    walk_agrees_with_cold_solves(&robot, &[0.05, -0.04, 0.03], 6);
}

#[test]
fn a_walk_of_a_robot_with_shared_attach_points_warm_agrees_with_cold_solves() {
    let (p, q) = ([0.5, 0.0, 0.3], [-0.5, 0.0, 0.3]);
    let cable = |i: usize, a: [f64; 3], b: [f64; 3], l: f64| {
        Cable::new(
            (i + 1).to_string(),
            Vector3::from(a),
            Vector3::from(b),
            Some(l),
        )
    };
    let robot = Robot::new(
        "eyelet4",
        vec![
            cable(0, [4.0, 4.0, 6.0], p, 6.0),
            cable(1, [4.0, -4.0, 6.0], p, 6.3),
            cable(2, [-4.0, -4.0, 6.0], q, 6.1),
            cable(3, [-4.0, 4.0, 6.0], q, 6.2),
        ],
        100.0,
        -Vector3::z(),
        Vector3::zeros(),
    )
    .unwrap();
    walk_agrees_with_cold_solves(&robot, &[0.04, 0.02, -0.03, 0.05], 4);
}

#[test]
fn a_warm_set_that_is_not_complete_falls_back_to_the_robots_start() {
    let robot = robot(&tables(), "table3_robot");
    let start = prepared(&robot);
    let home = robot.lengths().unwrap();
    let first = solve_at(&robot, &home, &start, None);
    let mut warm = first.warm.unwrap();
    // Two start points at one solution: the set no longer holds every solution.
    let big = warm.subsets.iter_mut().find(|s| s.taut.len() == 3).unwrap();
    big.set.solutions[1] = big.set.solutions[0].clone();
    let next: Vec<f64> = home.iter().map(|l| l + 0.05).collect();
    let out = solve_at(&robot, &next, &start, Some(&warm));
    let cold = solve_at(&robot, &next, &start, None);
    assert_same_equilibria(&out, &cold);
    let big = out.subsets.iter().find(|s| s.taut.len() == 3).unwrap();
    assert_eq!(big.start, Some(StartKind::Robot));
    let pairs = out.subsets.iter().filter(|s| s.taut.len() == 2);
    assert!(pairs.into_iter().all(|s| s.start == Some(StartKind::Warm)));
}

#[test]
fn a_warm_start_goes_with_its_own_start_system() {
    let robot = robot(&tables(), "table3_robot");
    let start = prepared(&robot);
    let first = solve_at(&robot, &robot.lengths().unwrap(), &start, None);
    let options = DgpOptions {
        warm: first.warm.as_ref(),
        ..DgpOptions::default()
    };
    let err = solve(&robot, &options, &RunContext::unbounded()).unwrap_err();
    assert!(err.to_string().contains("warm start"), "{err}");
}

#[test]
fn an_inverse_walk_warm_agrees_with_cold_solves_and_starts_warm() {
    use cablestatics_core::igp::{solve as inverse, IgpOptions};
    let robot = robot(&tables(), "table3_robot");
    let mut warm = None;
    for k in 0..8 {
        let x = Vector3::new(1.0 + 0.25 * k as f64, 3.0 + 0.2 * k as f64, 5.5);
        let run = RunContext::unbounded();
        let cold = inverse(&robot, &[0, 1, 2], &x, &[], &IgpOptions::default(), &run).unwrap();
        let options = IgpOptions {
            warm: warm.take(),
            keep_warm: true,
            ..IgpOptions::default()
        };
        let out = inverse(&robot, &[0, 1, 2], &x, &[], &options, &run).unwrap();
        assert_eq!(out.report.warm, k > 0, "point {k}");
        assert_eq!(out.solutions.len(), cold.solutions.len(), "point {k}");
        for (a, b) in out.solutions.iter().zip(&cold.solutions) {
            let (p, q) = (a.pose.quaternion(), b.pose.quaternion());
            assert!((0..4).all(|i| (p[i] - q[i]).abs() < 1e-9), "{p:?} {q:?}");
            assert_eq!(a.report.stable, b.report.stable);
        }
        warm = out.warm;
        assert!(warm.is_some(), "point {k}: no complete set");
    }
}
