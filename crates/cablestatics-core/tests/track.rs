//! Equilibrium tracking: samples are DGP equilibria, a slack event's time agrees with the
//! independent two-cable equilibrium, a fold is followed by a fall, a cable tightening against
//! a free rotation turns a 2-cable platform into the other operation mode, every tracked state
//! is feasible, bad input is refused.

use cablestatics_core::dgp::family::member;
use cablestatics_core::dgp::solve;
use cablestatics_core::dgp::{DgpOptions, DgpOutcome};
use cablestatics_core::stability::StabilityClass;
use cablestatics_core::track::TrackOutcome;
use cablestatics_core::track::{track, EventKind, TrackOptions, Trajectory};
use cablestatics_core::RunContext;
use cablestatics_core::{check, Cable, Pose, Robot, Tolerances};
use nalgebra::Vector3;

mod common;

/// The Table III robot of the paper (z along the weight).
fn table3() -> Robot {
    let c = |a: [f64; 3], b: [f64; 3], l: f64, n: &str| {
        Cable::new(n, Vector3::from(a), Vector3::from(b), Some(l))
    };
    Robot::new(
        "t3",
        vec![
            c([0.0, 0.0, 0.0], [1.0, 0.0, 0.0], 7.5, "1"),
            c([10.0, 0.0, 0.0], [0.0, 1.0, 0.0], 10.0, "2"),
            c([0.0, 12.0, 0.0], [0.0, 0.0, 1.0], 9.5, "3"),
        ],
        10.0,
        Vector3::z(),
        Vector3::zeros(),
    )
    .unwrap()
}

fn stable_start(robot: &Robot) -> (cablestatics_core::Pose, Vec<usize>) {
    let DgpOutcome {
        solutions: sols, ..
    } = solve(robot, &DgpOptions::default(), &RunContext::unbounded()).unwrap();
    let s = sols.iter().find(|s| s.stable()).unwrap();
    (s.pose, s.taut.clone())
}

#[test]
fn samples_without_events_are_equilibria_of_the_dgp() {
    let robot = table3();
    let (pose, taut) = stable_start(&robot);
    let traj = Trajectory::new(
        3,
        vec![0.0, 1.0],
        vec![vec![7.5, 10.0, 9.5], vec![7.8, 9.7, 9.6]],
    )
    .unwrap();
    let out = track(
        &robot,
        &traj,
        &pose,
        &taut,
        &TrackOptions::default(),
        &RunContext::unbounded(),
    )
    .unwrap();
    assert!(out.completed && out.events.is_empty());
    let last = out.states.last().unwrap();
    assert_eq!(last.time, 1.0);
    let at = robot.with_lengths(&last.lengths).unwrap();
    let rep = check(&at, &last.pose, Some(&last.taut), &Tolerances::default()).unwrap();
    assert!(rep.equilibrium && rep.stable);
    let DgpOutcome {
        solutions: sols, ..
    } = solve(&at, &DgpOptions::default(), &RunContext::unbounded()).unwrap();
    let near = sols
        .iter()
        .map(|s| (s.pose.position - last.pose.position).norm())
        .fold(f64::INFINITY, f64::min);
    assert!(near < 1e-7, "nearest DGP equilibrium {near} away");
}

#[test]
fn slack_time_matches_the_two_cable_equilibrium() {
    // Cable 1 let out by 6 per unit time: once slack, the platform hangs from cables 2 and 3,
    // whose equilibrium does not depend on rho_1.
    let robot = table3();
    let (pose, taut) = stable_start(&robot);
    let traj = Trajectory::new(
        3,
        vec![0.0, 1.0],
        vec![vec![7.5, 10.0, 9.5], vec![13.5, 10.0, 9.5]],
    )
    .unwrap();
    let opts = TrackOptions {
        time_tol: 1e-9,
        ..TrackOptions::default()
    };
    let out = track(&robot, &traj, &pose, &taut, &opts, &RunContext::unbounded()).unwrap();
    assert_eq!(out.events.len(), 1);
    let e = &out.events[0];
    assert_eq!((e.kind, e.cables.clone()), (EventKind::Slack, vec![0]));
    let hanging = robot.with_lengths(&[100.0, 10.0, 9.5]).unwrap();
    let DgpOutcome {
        solutions: sols, ..
    } = solve(&hanging, &DgpOptions::default(), &RunContext::unbounded()).unwrap();
    let two = sols
        .iter()
        .find(|s| s.stable() && s.taut == vec![1, 2])
        .expect("a stable equilibrium on cables 2 and 3");
    let b1 = two.pose.position + two.pose.rotation_matrix() * robot.attach_from_g(0);
    let t_star = ((b1 - robot.anchor(0)).norm() - 7.5) / 6.0;
    assert!((e.time - t_star).abs() <= 2e-9, "{} vs {t_star}", e.time);
}

#[test]
fn fold_is_followed_by_a_fall_into_the_other_stable_equilibrium() {
    let robot = table3();
    let (pose, taut) = stable_start(&robot);
    let traj = Trajectory::new(
        3,
        vec![0.0, 1.0, 2.0],
        vec![
            vec![7.5, 10.0, 9.5],
            vec![5.21, 9.16, 7.06],
            vec![8.1, 8.56, 8.09],
        ],
    )
    .unwrap();
    let out = track(
        &robot,
        &traj,
        &pose,
        &taut,
        &TrackOptions::default(),
        &RunContext::unbounded(),
    )
    .unwrap();
    assert!(out.completed);
    let e = out
        .events
        .iter()
        .find(|e| e.kind == EventKind::Fold)
        .unwrap();
    let fall = e.fall.as_ref().unwrap();
    let k = fall.landed.expect("decided");
    assert_eq!(fall.candidates.len(), 2);
    assert!(fall.candidates[k].stable());
    // The equilibrium it lands in is not the one it left.
    assert!((fall.candidates[k].pose.position - e.state.pose.position).norm() > 0.1);
    assert!(e.state.margin.abs() < 1e-2 * out.states[0].margin);
}

/// The Fig. 4 robot of the paper (anchors and attach points in the plane y = 0).
fn fig4() -> Robot {
    common::robot(&common::tables(), "fig4_robot")
}

/// Operation mode of a planar pose of the Fig. 4 robot: I when the platform's y axis points
/// along the base's, II when against it.
fn mode_one(pose: &Pose) -> bool {
    pose.rotation_matrix()[(1, 1)] > 0.0
}

/// Cable 2 taken in from 14 to 6.5 in 10 s while the platform hangs from cable 1 alone, turned
/// so that its y axis points against the base's (the mode II member of the family of rotations
/// about cable 1).
fn take_cable_two_in(fall_delay: f64) -> (Robot, TrackOutcome) {
    let robot = fig4();
    let start = robot.with_lengths(&[6.5, 14.0]).unwrap();
    let DgpOutcome {
        solutions: sols, ..
    } = solve(&start, &DgpOptions::default(), &RunContext::unbounded()).unwrap();
    let family = sols
        .iter()
        .find(|s| {
            s.taut == vec![0]
                && s.report.spatial.class == StabilityClass::PositiveSemidefinite
                && s.family.is_some()
        })
        .expect("the platform hanging from cable 1, free to turn about it");
    let f = family.family.as_ref().unwrap();
    // The member turned by a half turn about the vertical through cable 1 from the listed one.
    let mut hanging = member(
        &family.pose,
        &f.axis.unwrap(),
        &f.point,
        std::f64::consts::PI,
    );
    if mode_one(&hanging) {
        hanging = family.pose;
    }
    assert!(!mode_one(&hanging));
    let traj = Trajectory::new(2, vec![0.0, 10.0], vec![vec![6.5, 14.0], vec![6.5, 6.5]]).unwrap();
    let opts = TrackOptions {
        fall_delay,
        ..TrackOptions::default()
    };
    let out = track(
        &robot,
        &traj,
        &hanging,
        &[0],
        &opts,
        &RunContext::unbounded(),
    )
    .unwrap();
    (robot, out)
}

fn assert_feasible(robot: &Robot, out: &TrackOutcome) {
    let tol = Tolerances::default();
    for s in &out.states {
        assert!(
            s.feasible(robot, &tol),
            "t = {}: taut {:?}, tensions {:?}, distances {:?}, lengths {:?}",
            s.time,
            s.taut,
            s.tensions,
            s.distances,
            s.lengths
        );
    }
}

/// Where the track ends: the stable mode I equilibrium of Table I, row 1 (G1).
fn assert_ends_at_g1(out: &TrackOutcome) {
    assert!(out.completed, "{:?}", out.stopped);
    let last = out.states.last().unwrap();
    assert_eq!(last.taut, vec![0, 1]);
    assert!(last.stable() && mode_one(&last.pose));
    let g1 = Vector3::new(2.8195, 0.0, 6.2996);
    assert!(
        (last.pose.position - g1).norm() < 1e-4,
        "{}",
        last.pose.position
    );
}

#[test]
fn a_cable_tightening_against_the_free_rotation_turns_the_platform_into_mode_one() {
    let (robot, out) = take_cable_two_in(1.0);
    let kinds: Vec<_> = out.events.iter().map(|e| e.kind).collect();
    assert_eq!(kinds, vec![EventKind::Taut, EventKind::StabilityLost]);
    let (taut, lost) = (&out.events[0], &out.events[1]);
    // Cable 2 tightens with the platform in mode II: that equilibrium of both cables is
    // unstable at once, so the platform leaves it at the same instant.
    assert_eq!(
        (taut.cables.clone(), taut.state.taut.clone()),
        (vec![1], vec![0, 1])
    );
    assert!(!mode_one(&taut.state.pose) && !taut.state.stable());
    assert_eq!(lost.time, taut.time);
    let fall = lost.fall.as_ref().unwrap();
    let k = fall.landed.expect("decided");
    let landed = &fall.candidates[k];
    assert!(landed.stable() && landed.taut == vec![0, 1] && mode_one(&landed.pose));
    assert_feasible(&robot, &out);
    assert_ends_at_g1(&out);
}

#[test]
fn however_long_the_platform_lingers_it_ends_in_mode_one_and_never_infeasible() {
    // A short lingering lets the platform turn a little on cable 1 alone; cable 2 then drags it
    // round with zero tension until it reaches mode I. Before the zero band of the events, a
    // cable that went slack a hair past zero was never seen to tighten again, and the track
    // ended with cable 2 stretched by 3.6.
    for delay in [0.2, 0.5, 2.0] {
        let (robot, out) = take_cable_two_in(delay);
        assert!(!mode_one(&out.states[0].pose));
        assert_feasible(&robot, &out);
        assert_ends_at_g1(&out);
    }
}

#[test]
fn bad_input_is_refused() {
    assert!(Trajectory::new(2, vec![0.0], vec![vec![1.0, 1.0]]).is_err());
    assert!(Trajectory::new(2, vec![0.0, 1.0], vec![vec![1.0, 1.0], vec![1.0, -1.0]]).is_err());
    assert!(Trajectory::new(2, vec![0.0, f64::NAN], vec![vec![1.0, 1.0]; 2]).is_err());
    assert!(Trajectory::new(2, vec![1.0, 0.0], vec![vec![1.0, 1.0]; 2]).is_err());
    let robot = table3();
    let (pose, taut) = stable_start(&robot);
    let two = Trajectory::new(2, vec![0.0, 1.0], vec![vec![1.0, 1.0]; 2]).unwrap();
    let opts = TrackOptions::default();
    assert!(track(&robot, &two, &pose, &taut, &opts, &RunContext::unbounded()).is_err());
    let off = Trajectory::new(3, vec![0.0, 1.0], vec![vec![8.5, 11.0, 10.5]; 2]).unwrap();
    let err = track(&robot, &off, &pose, &taut, &opts, &RunContext::unbounded()).unwrap_err();
    assert!(err.to_string().contains("not an equilibrium"));
}
