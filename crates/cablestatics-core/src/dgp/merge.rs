//! One entry per configuration: merging the same pose found by several taut subsets, and the
//! statically indeterminate poses.
//!
//! A solution of `S` whose cable `j` carries no tension is also a solution of `S \ {j}` with
//! cable `j` exactly at its length, and a statically indeterminate pose (dependent wrenches, e.g.
//! a square platform hanging level under a square base from four equal cables, where two
//! opposite cables could carry it alone) solves several subsets at once. Such a pose is listed
//! once, with **every cable at its length taut**, and checked again with them
//! ([`crate::check()`]: a cable with no tension is no constraint of the stability test, and
//! dependent wrenches give the polytope of tension distributions).

use nalgebra::Vector3;

use super::{Candidate, AT_LENGTH_TOL, MERGE_TOL};
use crate::check::check;
use crate::error::Error;
use crate::robot::Robot;
use crate::statics::{configuration_points, same_configuration};
use crate::tolerance::Tolerances;

/// Merge the candidates of every subset into one entry per configuration.
pub(crate) fn merge(
    robot: &Robot,
    candidates: Vec<Candidate>,
    tol: &Tolerances,
) -> Result<Vec<Candidate>, Error> {
    let eps = MERGE_TOL * robot.size();
    let mut groups: Vec<(Vec<Vector3<f64>>, Vec<Candidate>)> = Vec::new();
    for c in candidates {
        let pts = configuration_points(robot, &c.pose);
        // A family with a feasible arc of positive width is represented by a chosen member and
        // never merged. One without (its members stretch a slack cable except perhaps at one
        // angle, up to the length tolerance) is merged like an isolated configuration: at that angle it is the same pose as
        // a solution of a larger taut subset, e.g. a square platform's diagonal pair of cables.
        let slot = if spans_an_arc(&c) {
            None
        } else {
            groups
                .iter_mut()
                .find(|(q, g)| !spans_an_arc(&g[0]) && same_configuration(q, &pts, eps))
        };
        match slot {
            Some((_, g)) => g.push(c),
            None => groups.push((pts, vec![c])),
        }
    }
    let mut out = Vec::with_capacity(groups.len());
    for (_, group) in groups {
        let best = group.into_iter().max_by(|a, b| {
            let key = |c: &Candidate| {
                (
                    c.report.pushing.is_empty(),
                    c.taut.len(),
                    c.family.is_none(),
                )
            };
            key(a).cmp(&key(b))
        });
        if let Some(best) = best {
            out.push(if best.family.is_some() {
                best
            } else {
                all_taut(robot, best, tol)?
            });
        }
    }
    Ok(out)
}

/// Feasible arcs narrower than this (radians) are a point: the width that the length tolerance
/// alone gives a family whose members all stretch a slack cable except at one angle.
const POINT_ARC: f64 = 1e-3;

/// Whether `c` is a family with a feasible arc wider than [`POINT_ARC`] (or a free orientation).
fn spans_an_arc(c: &Candidate) -> bool {
    c.family.as_ref().is_some_and(|f| {
        f.axis.is_none() || f.feasible_arcs.iter().any(|a| a[1] - a[0] > POINT_ARC)
    })
}

/// `cand` with every cable at its length taut, checked again with them.
fn all_taut(robot: &Robot, mut cand: Candidate, tol: &Tolerances) -> Result<Candidate, Error> {
    let Some(lengths) = robot.lengths() else {
        return Ok(cand);
    };
    let distances = &cand.report.distances;
    let taut: Vec<usize> = (0..robot.n_cables())
        .filter(|&j| {
            cand.taut.contains(&j)
                || (distances[j] - lengths[j]).abs() <= AT_LENGTH_TOL * lengths[j]
        })
        .collect();
    if taut.len() == cand.taut.len() {
        return Ok(cand);
    }
    let report = check(robot, &cand.pose, Some(&taut), tol)?;
    if report.equilibrium {
        cand.taut = taut;
        cand.report = report;
    }
    Ok(cand)
}
