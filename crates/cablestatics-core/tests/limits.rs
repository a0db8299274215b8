//! Resource bounds of the direct problem: a wall-clock timeout and a cancel flag stop the solve
//! early, and what it returns says so. A partial result never looks complete: every path of
//! every subset is counted once (untracked paths as such), and a subset solved to its end in a
//! partial solve is exactly that subset of the full solve.

mod common;

use std::time::{Duration, Instant};

use cablestatics_core::dgp::{solve, DgpOptions, DgpOutcome, SubsetReport};
use cablestatics_core::homotopy::PathStatus;
use cablestatics_core::{Cable, Pose, Robot};
use cablestatics_core::{RunContext, Stopped};
use nalgebra::Vector3;
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;

/// A random suspended robot of `n` cables, with lengths from a random pose below the anchors.
fn random_robot(n: usize, seed: u64) -> Robot {
    let mut rng = ChaCha20Rng::seed_from_u64(seed);
    let mut u = || (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0;
    let anchors: Vec<Vector3<f64>> = (0..n)
        .map(|_| Vector3::new(5.0 * u(), 5.0 * u(), 0.5 * u()))
        .collect();
    let attach: Vec<Vector3<f64>> = (0..n).map(|_| Vector3::new(u(), u(), u())).collect();
    let pose = Pose::new(
        Vector3::new(u(), u(), -6.0 + 2.0 * u()),
        [1.0, 0.2, -0.1, 0.3],
    )
    .unwrap();
    let r = pose.rotation_matrix();
    let cables = (0..n)
        .map(|i| {
            let l = (pose.position + r * attach[i] - anchors[i]).norm();
            Cable::new((i + 1).to_string(), anchors[i], attach[i], Some(l))
        })
        .collect();
    Robot::new("random", cables, 10.0, -Vector3::z(), Vector3::zeros()).unwrap()
}

fn table3() -> Robot {
    common::robot(&common::tables(), "table3_robot")
}

/// Every path counted exactly once, statuses agreeing with the counts, and a subset with an
/// untracked path never marked done.
fn check_consistent(out: &DgpOutcome) {
    for r in &out.subsets {
        assert!(r.is_complete(), "{r:?}");
        if r.counts.paths > 0 {
            assert_eq!(r.statuses.len(), r.counts.paths, "{r:?}");
            let untracked = r
                .statuses
                .iter()
                .filter(|s| **s == PathStatus::Untracked)
                .count();
            assert_eq!(untracked, r.counts.untracked, "{r:?}");
        }
        if r.counts.untracked > 0 {
            assert!(!r.done, "{r:?}");
        }
    }
    assert_eq!(out.complete(), out.subsets.iter().all(|r| r.done));
    assert_eq!(out.complete(), out.stopped.is_none());
}

fn without_times(reports: &[SubsetReport]) -> Vec<SubsetReport> {
    reports
        .iter()
        .cloned()
        .map(|mut r| {
            r.seconds = 0.0;
            r
        })
        .collect()
}

#[test]
fn a_zero_timeout_tracks_no_path_and_says_so() {
    let run = RunContext::with_timeout(Some(Duration::ZERO));
    let out = solve(&table3(), &DgpOptions::default(), &run).unwrap();
    check_consistent(&out);
    assert_eq!(out.stopped, Some(Stopped::Timeout));
    assert!(!out.complete());
    for r in &out.subsets {
        if r.taut.len() >= 2 {
            // Generic subsets of the Table III robot: every path is left untracked.
            assert!(
                r.counts.paths > 0 && r.counts.untracked == r.counts.paths && !r.done,
                "{r:?}"
            );
            assert_eq!(
                r.counts.success + r.counts.singular + r.counts.at_infinity + r.counts.failed,
                0,
                "{r:?}"
            );
        } else {
            // One taut cable is solved in closed form, whatever the deadline.
            assert!(r.done, "{r:?}");
        }
    }
    // Only configurations with one taut cable can have been found.
    assert!(out.solutions.iter().all(|s| s.taut.len() == 1));
}

#[test]
fn a_raised_cancel_flag_stops_with_interrupted() {
    let run = RunContext::unbounded();
    run.cancel();
    let out = solve(&table3(), &DgpOptions::default(), &run).unwrap();
    check_consistent(&out);
    assert_eq!(out.stopped, Some(Stopped::Interrupted));
    assert_eq!(out.stopped.map(|s| s.name()), Some("interrupted"));
    assert_eq!(run.progress().0, 0);
}

#[test]
fn a_timeout_that_does_not_fire_changes_nothing() {
    let robot = table3();
    let full = solve(&robot, &DgpOptions::default(), &RunContext::unbounded()).unwrap();
    check_consistent(&full);
    assert!(full.complete() && full.stopped.is_none());
    assert!(full
        .subsets
        .iter()
        .all(|r| r.done && r.counts.untracked == 0));
    let bounded = solve(
        &robot,
        &DgpOptions {
            threads: 1,
            ..DgpOptions::default()
        },
        &RunContext::with_timeout(Some(Duration::from_secs(3600))),
    )
    .unwrap();
    assert!(bounded.complete());
    assert_eq!(bounded.solutions, full.solutions);
    assert_eq!(
        without_times(&bounded.subsets),
        without_times(&full.subsets)
    );
}

/// Cancelled by another thread after a few hundred of its 984 paths: the partial result is
/// consistent, the subsets it finished are those of the full solve, path for path, and every
/// equilibrium it lists is one of the full solve's.
#[test]
fn a_partial_solve_is_a_consistent_part_of_the_full_one() {
    let robot = random_robot(4, 11);
    let full = solve(
        &robot,
        &DgpOptions {
            threads: 2,
            ..DgpOptions::default()
        },
        &RunContext::unbounded(),
    )
    .unwrap();
    assert!(full.complete());
    let total: usize = full.subsets.iter().map(|r| r.counts.paths).sum();
    assert_eq!(total, 216 + 4 * 156 + 6 * 24);
    let run = RunContext::unbounded();
    let options = DgpOptions {
        threads: 2,
        ..DgpOptions::default()
    };
    let partial = std::thread::scope(|scope| {
        scope.spawn(|| {
            while run.progress().0 < 300 {
                std::thread::sleep(Duration::from_micros(200));
            }
            run.cancel();
        });
        solve(&robot, &options, &run).unwrap()
    });
    check_consistent(&partial);
    assert_eq!(partial.stopped, Some(Stopped::Interrupted));
    let untracked: usize = partial.subsets.iter().map(|r| r.counts.untracked).sum();
    assert!(untracked > 0 && untracked < total, "{untracked} of {total}");
    assert_eq!(partial.subsets.len(), full.subsets.len());
    for (p, f) in partial.subsets.iter().zip(&full.subsets) {
        assert_eq!(p.taut, f.taut);
        assert_eq!(p.counts.paths, f.counts.paths);
        if p.done {
            assert_eq!(
                (&p.statuses, p.counts.success, p.real, p.counts.failed),
                (&f.statuses, f.counts.success, f.real, f.counts.failed)
            );
        }
    }
    assert!(partial.subsets.iter().any(|r| r.counts.paths > 0 && r.done));
    assert!(partial
        .subsets
        .iter()
        .any(|r| r.counts.paths > 0 && !r.done));
    for s in &partial.solutions {
        let twin = full
            .solutions
            .iter()
            .find(|f| (f.pose.position - s.pose.position).norm() < 1e-7);
        assert!(twin.is_some(), "{:?} is not in the full solve", s.pose);
    }
}

/// A 50 ms budget on a 6-cable robot (7600 paths, seconds of work) returns promptly.
#[test]
fn a_short_timeout_returns_promptly() {
    let robot = random_robot(6, 3);
    let start = Instant::now();
    let out = solve(
        &robot,
        &DgpOptions {
            threads: 2,
            ..DgpOptions::default()
        },
        &RunContext::with_timeout(Some(Duration::from_millis(50))),
    )
    .unwrap();
    let seconds = start.elapsed().as_secs_f64();
    check_consistent(&out);
    assert_eq!(out.stopped, Some(Stopped::Timeout));
    let untracked: usize = out.subsets.iter().map(|r| r.counts.untracked).sum();
    let total: usize = out.subsets.iter().map(|r| r.counts.paths).sum();
    assert_eq!(total, 40 + 6 * 140 + 15 * 216 + 20 * 156 + 15 * 24);
    assert!(untracked > total / 2, "{untracked} of {total}");
    assert!(seconds < 1.0, "took {seconds} s");
}
