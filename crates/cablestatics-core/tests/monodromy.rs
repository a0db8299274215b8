//! Completeness of the stored start systems by independent evidence. A monodromy run from another
//! seed (another generic parameter point, another first solution, other loops) finds a set of
//! solutions at its own point; the parameter homotopy from the stored point maps the stored
//! solutions to distinct solutions at that point which include every one the independent run
//! found. (A monodromy run can stop one short: seed 777 for m = 3 stalls at 155 of 156 for ten
//! loops, because a small loop fixes most solutions. The stored data came from longer runs; the
//! inclusion below is what makes the comparison a check rather than a count.)

use cablestatics_core::homotopy::monodromy::{
    generic_count, monodromy, stored_start, MonodromyOptions,
};
use cablestatics_core::homotopy::{same_point, PathStatus, TrackerOptions};
use cablestatics_core::systems::solve_mm;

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
    assert!(
        found <= n && found >= n * 9 / 10,
        "m = {m}: history {:?}",
        run.history
    );
    // The stored solutions tracked to the new point: n distinct solutions...
    let results = solve_mm(
        &stored.params,
        &stored.solutions,
        &run.data.params,
        &TrackerOptions::default(),
    );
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
