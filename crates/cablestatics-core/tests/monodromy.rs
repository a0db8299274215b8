//! Completeness of the stored start systems by independent evidence, for m = 2 to 6. A monodromy
//! run from another seed (another generic parameter point, another first solution, other loops)
//! finds, from scratch, the generic count of solutions at its own point (24, 156, 216, 140, 40);
//! the parameter homotopy from the stored point maps the stored solutions to as many distinct
//! solutions at that point, which include every one the independent run found. (A monodromy run
//! can stop one short: seed 777 for m = 3 stalls at 155 of 156 for ten loops, because a small loop
//! fixes most solutions. The seeds here do not; the inclusion is what makes the comparison a check
//! rather than a count.)

use cablestatics_core::homotopy::monodromy::MonodromyOptions;
use cablestatics_core::homotopy::{same_point, PathStatus, TrackerOptions};
use cablestatics_core::start::{generic_count, monodromy, stored_start};
use cablestatics_core::systems::solve_mm;
use cablestatics_core::RunContext;

fn independent_run_agrees(m: usize, seed: u64) {
    let stored = stored_start(m).unwrap();
    assert_ne!(stored.seed, seed, "use another seed than the stored data");
    let options = MonodromyOptions {
        stable_loops: 5,
        ..MonodromyOptions::default()
    };
    let run = monodromy(m, seed, &options);
    let n = generic_count(m).unwrap();
    let found = run.data.solutions.len();
    assert_eq!(found, n, "m = {m}: history {:?}", run.history);
    // The stored solutions tracked to the new point: n distinct solutions...
    let results = solve_mm(
        &stored.params,
        &stored.solutions,
        &run.data.params,
        &TrackerOptions::default(),
        &RunContext::unbounded(),
    )
    .0;
    let bad: Vec<_> = results
        .iter()
        .filter(|r| r.status != PathStatus::Success)
        .map(|r| (r.status, r.s, r.steps, r.rejected))
        .collect();
    assert!(bad.is_empty(), "m = {m}: {bad:?}");
    for (i, a) in results.iter().enumerate() {
        for b in &results[i + 1..] {
            assert!(
                !same_point(&a.endpoint, &b.endpoint, 1e-6),
                "m = {m}: repeated"
            );
        }
    }
    // ...among which every solution of the independent run.
    for w in &run.data.solutions {
        assert!(
            results.iter().any(|r| same_point(w, &r.endpoint, 1e-6)),
            "m = {m}: the independent run found a solution the stored data misses"
        );
    }
}

#[test]
fn two_cables_independent_seed() {
    independent_run_agrees(2, 12345);
}

#[test]
fn three_cables_independent_seed() {
    independent_run_agrees(3, 4242);
}

#[test]
fn four_cables_independent_seed() {
    independent_run_agrees(4, 4243);
}

#[test]
fn five_cables_independent_seed() {
    independent_run_agrees(5, 4244);
}

#[test]
fn six_cables_independent_seed() {
    independent_run_agrees(6, 4245);
}
