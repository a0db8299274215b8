//! The robot's own start system (`dgp::prepare`, `dgp::start_system`): its root counts, its
//! text form and key, and solves from it that agree with solves from the generic start.

mod common;

use cablestatics_core::dgp::prepare::{homotopy_subsets, prepare, PrepareOptions};
use cablestatics_core::dgp::{solve, DgpOptions, DgpOutcome, GeometryKey, StartKind, StartSystem};
use cablestatics_core::{Cable, Robot, RunContext};
use common::*;
use nalgebra::Vector3;

/// The number of isolated solutions of a generic m-m system (paper, Table II).
fn generic_count(m: usize) -> usize {
    [0, 0, 24, 156, 216, 140, 40][m]
}

fn robot_of(name: &str, cables: &[([f64; 3], [f64; 3], f64)]) -> Robot {
    let cables = cables
        .iter()
        .enumerate()
        .map(|(i, &(a, b, l))| {
            Cable::new(
                (i + 1).to_string(),
                Vector3::from(a),
                Vector3::from(b),
                Some(l),
            )
        })
        .collect();
    Robot::new(name, cables, 100.0, -Vector3::z(), Vector3::zeros()).unwrap()
}

/// Three cables, the first two from one pulley.
fn pulley3() -> Robot {
    robot_of(
        "pulley3",
        &[
            ([0.0, 0.0, 5.0], [-0.4, 0.2, 0.1], 4.2),
            ([0.0, 0.0, 5.0], [0.4, 0.25, 0.0], 4.4),
            ([4.0, 3.0, 5.0], [0.05, -0.4, 0.05], 4.0),
        ],
    )
}

/// Four cables on a square base; the platform has two points, each taking two cables.
fn eyelet4() -> Robot {
    let (p, q) = ([0.5, 0.0, 0.3], [-0.5, 0.0, 0.3]);
    robot_of(
        "eyelet4",
        &[
            ([4.0, 4.0, 6.0], p, 6.0),
            ([4.0, -4.0, 6.0], p, 6.3),
            ([-4.0, -4.0, 6.0], q, 6.1),
            ([-4.0, 4.0, 6.0], q, 6.2),
        ],
    )
}

fn prepared(robot: &Robot, seed: u64) -> StartSystem {
    let options = PrepareOptions {
        seed,
        ..PrepareOptions::default()
    };
    prepare(robot, &options, &RunContext::unbounded()).unwrap()
}

fn counts(start: &StartSystem) -> Vec<(Vec<usize>, usize)> {
    start
        .subsets
        .iter()
        .map(|s| (s.taut.clone(), s.start.solutions.len()))
        .collect()
}

fn solve_from(robot: &Robot, start: Option<&StartSystem>) -> DgpOutcome {
    let options = DgpOptions {
        start_system: start,
        ..DgpOptions::default()
    };
    solve(robot, &options, &RunContext::unbounded()).unwrap()
}

fn failed(out: &DgpOutcome) -> usize {
    out.subsets.iter().map(|r| r.counts.failed).sum()
}

#[test]
fn a_generic_robot_has_the_generic_root_count_in_every_subset() {
    let robot = robot(&tables(), "table3_robot");
    let start = prepared(&robot, 7);
    assert_eq!(start.subsets.len(), 4);
    for s in &start.subsets {
        assert_eq!(
            s.start.solutions.len(),
            generic_count(s.taut.len()),
            "{:?}",
            s.preparation
        );
        // Complete by the count, so the loops only had to reach every seed again.
        let p = &s.preparation;
        assert_eq!(
            (p.seeds, p.dropped),
            (generic_count(s.taut.len()), 0),
            "{p:?}"
        );
        assert!(p.loops >= 1 && p.stable(1), "{p:?}");
    }
}

#[test]
fn special_designs_have_fewer_roots_and_two_seeds_agree_on_them() {
    for robot in [pulley3(), eyelet4()] {
        let (a, b) = (prepared(&robot, 1), prepared(&robot, 2));
        assert_ne!(a.subsets[0].start.params, b.subsets[0].start.params);
        assert_eq!(counts(&a), counts(&b), "{}", robot.name());
        let generic: usize = a.subsets.iter().map(|s| generic_count(s.taut.len())).sum();
        assert!(a.paths() < generic, "{}: {} paths", robot.name(), a.paths());
    }
}

#[test]
fn the_pendulum_pair_is_left_to_the_closed_form() {
    let robot = pulley3();
    let subsets = homotopy_subsets(&robot);
    assert_eq!(subsets, vec![vec![0, 1, 2], vec![0, 2], vec![1, 2]]);
}

#[test]
fn a_solve_from_the_robots_start_tracks_its_roots_and_finds_every_real_equilibrium() {
    for robot in [pulley3(), eyelet4()] {
        let start = prepared(&robot, 3);
        let own = solve_from(&robot, Some(&start));
        let generic = solve_from(&robot, None);
        assert_eq!(own.start_system, Some(start.key));
        assert_eq!(failed(&own), 0, "{}", robot.name());
        for s in &start.subsets {
            let r = own.subsets.iter().find(|r| r.taut == s.taut).unwrap();
            assert_eq!(r.start, Some(StartKind::Robot));
            assert_eq!(r.counts.paths, s.start.solutions.len());
            assert!(r.is_complete());
        }
        assert_same_equilibria(&own, &generic);
        // At other lengths too: the start system does not depend on them.
        let lengths: Vec<f64> = robot.lengths().unwrap().iter().map(|l| l * 1.03).collect();
        let other = robot.with_lengths(&lengths).unwrap();
        assert!(start.matches(&other));
        let own = solve_from(&other, Some(&start));
        assert_eq!(failed(&own), 0);
        assert_same_equilibria(&own, &solve_from(&other, None));
    }
}

#[test]
fn the_text_form_round_trips_exactly() {
    let start = prepared(&pulley3(), 5);
    let text = start.to_text();
    let back = StartSystem::parse(&text).unwrap();
    assert_eq!(back, start);
    assert_eq!(back.to_text(), text);
}

#[test]
fn the_key_follows_the_geometry_and_not_the_lengths() {
    let robot = pulley3();
    let key = GeometryKey::of(&robot);
    let longer = robot.with_lengths(&[5.0, 5.0, 5.0]).unwrap();
    assert_eq!(GeometryKey::of(&longer), key);
    let start = prepared(&robot, 0);
    assert!(start.matches(&longer));
    let mut cables = robot.cables().to_vec();
    cables[2].anchor.x = f64::from_bits(cables[2].anchor.x.to_bits() + 1);
    let moved = Robot::new("moved", cables, 100.0, -Vector3::z(), Vector3::zeros()).unwrap();
    assert_ne!(GeometryKey::of(&moved), key);
    assert!(!start.matches(&moved));
    let options = DgpOptions {
        start_system: Some(&start),
        ..DgpOptions::default()
    };
    assert!(solve(&moved, &options, &RunContext::unbounded()).is_err());
}

#[test]
fn another_version_or_a_damaged_file_is_refused_with_one_line() {
    let text = prepared(&pulley3(), 0).to_text();
    let other = text.replacen(
        "cablestatics start system 1",
        "cablestatics start system 99",
        1,
    );
    let err = StartSystem::parse(&other).unwrap_err();
    assert!(err.contains("version 99"), "{err}");
    let cut = &text[..text.len() / 2];
    let err = StartSystem::parse(cut).unwrap_err();
    assert!(!err.contains('\n'), "{err}");
    let garbled = text.replacen("params", "parms", 1);
    assert!(StartSystem::parse(&garbled).is_err());
    assert!(StartSystem::parse("").is_err());
}
