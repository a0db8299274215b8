//! One physical pose, one entry: merging the same pose found by several taut subsets, and the
//! members of families.
//!
//! A solution of `S` whose cable `j` carries no tension is also a solution of `S \ {j}` with
//! cable `j` exactly at its length, and a statically indeterminate pose (dependent wrenches, e.g.
//! a square platform hanging level under a square base from four equal cables, where two
//! opposite cables could carry it alone) solves several subsets at once. Such a pose is listed
//! once, with **every cable at its length taut**, and checked again with them
//! ([`crate::check()`]: a cable with no tension is no constraint of the stability test, whatever
//! subset found the pose, and dependent wrenches give the polytope of tension distributions).
//!
//! Families are merged by membership ([`member_angle`]):
//!
//! - a family with a **true feasible arc** (some member has every slack cable shorter than its
//!   length by more than the length tolerance, see [`arc_core`]), with no feasible member, or
//!   with a free orientation, is listed; an isolated configuration that is one of its members
//!   (a solution of a larger subset where the arc ends, its extra cables at their length with
//!   no tension) is merged into it;
//! - a family with only a **point arc** (feasible only at one angle, up to the tolerance) is that
//!   one configuration: it is merged into the isolated solution of the larger subset that is its
//!   member there, if one was found, and listed otherwise.

use nalgebra::Vector3;

use super::family::{arc_core, member, member_angle};
use super::{DgpSolution, AT_LENGTH_TOL, MERGE_TOL};
use crate::check::check;
use crate::error::Error;
use crate::pose::Pose;
use crate::robot::Robot;
use crate::statics::{configuration_points, same_configuration};
use crate::tolerance::Tolerances;

/// How a candidate takes part in the merge.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Role {
    /// An isolated configuration.
    Isolated,
    /// A family with only a point arc: its one feasible configuration.
    PointArc,
    /// A family listed as such (a true arc, no feasible member, or a free orientation).
    Family,
}

/// Merge the candidates of every subset into one entry per physical pose.
pub(crate) fn merge(
    robot: &Robot,
    candidates: Vec<DgpSolution>,
    tol: &Tolerances,
) -> Result<Vec<DgpSolution>, Error> {
    let eps = MERGE_TOL * robot.size();
    let (mut families, mut points, mut isolated) = (Vec::new(), Vec::new(), Vec::new());
    for c in candidates {
        match role(robot, &c, tol) {
            Role::Family => families.push(c),
            Role::PointArc => points.push(c),
            Role::Isolated => isolated.push(c),
        }
    }
    // Isolated configurations: members of a listed family go into it, the others are grouped by
    // configuration.
    let mut groups: Vec<(Vec<Vector3<f64>>, Vec<DgpSolution>)> = Vec::new();
    for c in isolated {
        if families.iter().any(|f| is_member(robot, f, &c, eps)) {
            continue;
        }
        let pts = configuration_points(robot, &c.pose);
        match groups
            .iter_mut()
            .find(|(q, _)| same_configuration(q, &pts, eps))
        {
            Some((_, g)) => g.push(c),
            None => groups.push((pts, vec![c])),
        }
    }
    // A point-arc family joins the group of an isolated configuration that is one of its
    // members, or the group of another point-arc family with the same feasible configuration.
    for f in points {
        let core = point_arc_pose(robot, &f, tol);
        let pts = configuration_points(robot, &core);
        let slot = groups.iter_mut().find(|(q, g)| {
            if g[0].family.is_none() {
                is_member(robot, &f, &g[0], eps)
            } else {
                same_configuration(q, &pts, eps)
            }
        });
        match slot {
            Some((_, g)) => g.push(f),
            None => groups.push((pts, vec![f])),
        }
    }
    let mut out = families;
    for (_, group) in groups {
        let best = group.into_iter().max_by(|a, b| {
            let key = |c: &DgpSolution| {
                (
                    c.report.pushing.is_empty(),
                    c.family.is_none(),
                    c.taut.len(),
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

/// The role of `c` in the merge.
fn role(robot: &Robot, c: &DgpSolution, tol: &Tolerances) -> Role {
    let Some(f) = &c.family else {
        return Role::Isolated;
    };
    let Some(axis) = &f.axis else {
        return Role::Family;
    };
    if f.feasible_arcs.is_empty() {
        return Role::Family;
    }
    let true_arc = f.feasible_arcs.iter().any(|&arc| {
        match arc_core(robot, &c.pose, axis, &f.point, &c.taut, arc) {
            Some((_, stretch)) => stretch < -tol.length,
            None => true,
        }
    });
    if true_arc {
        Role::Family
    } else {
        Role::PointArc
    }
}

/// The one feasible configuration of a point-arc family `f`: the member of least stretch.
fn point_arc_pose(robot: &Robot, f: &DgpSolution, tol: &Tolerances) -> Pose {
    let fam = f.family.as_ref().expect("a family");
    let axis = fam.axis.expect("a family with an axis");
    fam.feasible_arcs
        .iter()
        .filter_map(|&arc| arc_core(robot, &f.pose, &axis, &fam.point, &f.taut, arc))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .filter(|&(_, stretch)| stretch >= -tol.length)
        .map_or(f.pose, |(phi, _)| member(&f.pose, &axis, &fam.point, phi))
}

/// Whether the configuration of `c` is a member of the family of `f`: at some angle of its
/// rotation (the same `G` and attach points to `eps`), or with the same `G` when the whole
/// orientation is free.
fn is_member(robot: &Robot, f: &DgpSolution, c: &DgpSolution, eps: f64) -> bool {
    let Some(fam) = &f.family else {
        return false;
    };
    match &fam.axis {
        Some(axis) => member_angle(robot, &f.pose, axis, &fam.point, &c.pose, eps).is_some(),
        None => (f.pose.position - c.pose.position).norm() <= eps,
    }
}

/// `cand` with every cable at its length taut, checked again with them.
fn all_taut(robot: &Robot, mut cand: DgpSolution, tol: &Tolerances) -> Result<DgpSolution, Error> {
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::dgp::family::{feasible_arcs, Family};
    use crate::robot::Cable;
    use std::f64::consts::FRAC_PI_2;

    /// A platform hanging from cable 0, whose attach point is 0.5 above `G`; cable 1 attaches
    /// 0.5 off the vertical through `B_0` and, with its length, reaches its anchor exactly when
    /// the platform has turned a quarter turn either way from pointing at it.
    fn swing() -> Robot {
        let reach = (4.0f64 + 0.25 + 1.0).sqrt();
        let c = Cable::at;
        Robot::new(
            "swing",
            vec![
                c([0.0, 0.0, 0.0], [0.0, 0.0, 0.5], 1.0),
                c([2.0, 0.0, 0.0], [0.5, 0.0, 0.5], reach),
            ],
            10.0,
            -Vector3::z(),
            Vector3::zeros(),
        )
        .unwrap()
    }

    fn candidate(robot: &Robot, pose: Pose, taut: &[usize], family: Option<Family>) -> DgpSolution {
        let report = check(robot, &pose, Some(taut), &Tolerances::default()).unwrap();
        DgpSolution::new(taut, pose, report, 0.0, family)
    }

    fn turned(phi: f64) -> Pose {
        member(
            &Pose::new(Vector3::new(0.0, 0.0, -1.5), [1.0, 0.0, 0.0, 0.0]).unwrap(),
            &Vector3::z(),
            &Vector3::new(0.0, 0.0, -1.0),
            phi,
        )
    }

    fn family(robot: &Robot) -> DgpSolution {
        let (axis, point) = (Vector3::z(), Vector3::new(0.0, 0.0, -1.0));
        let arcs = feasible_arcs(robot, &turned(0.0), &axis, &point, &[0], 1e-4);
        let fam = Family {
            description: "rotation about the vertical through B0".into(),
            axis: Some(axis),
            point,
            feasible_arcs: arcs,
        };
        candidate(robot, turned(0.0), &[0], Some(fam))
    }

    /// The ends of the family's feasible arc are solutions of both cables, cable 1 at its length
    /// with no tension: members of the family, merged into it.
    #[test]
    fn a_member_of_a_family_is_merged_into_it() {
        let robot = swing();
        let tol = Tolerances::default();
        let f = family(&robot);
        let [[lo, hi]] = f.family.as_ref().unwrap().feasible_arcs[..] else {
            panic!("one feasible arc");
        };
        // Wider by the length tolerance: cable 1 may be stretched by 1e-4 of its length.
        assert!((lo + FRAC_PI_2).abs() < 1e-3 && (hi - FRAC_PI_2).abs() < 1e-3);
        let ends: Vec<DgpSolution> = [FRAC_PI_2, -FRAC_PI_2]
            .iter()
            .map(|&phi| candidate(&robot, turned(phi), &[0, 1], None))
            .collect();
        for e in &ends {
            assert!(e.report.equilibrium);
            assert!(e.report.statics.tensions[1].abs() < 1e-9);
        }
        let mut all = ends.clone();
        all.push(f);
        let merged = merge(&robot, all, &tol).unwrap();
        assert_eq!(merged.len(), 1);
        assert!(merged[0].family.is_some());
        // A pose tilted off the family is no member: nothing merges.
        let tilted = member(
            &turned(0.0),
            &Vector3::x(),
            &Vector3::new(0.0, 0.0, -1.0),
            0.1,
        );
        let other = candidate(&robot, tilted, &[0], None);
        assert_eq!(
            merge(&robot, vec![family(&robot), other], &tol)
                .unwrap()
                .len(),
            2
        );
    }

    /// The same pose found with cable 1 taut at no tension and with it slack is one entry, with
    /// cable 1 taut, and its class is that without cable 1 as a constraint.
    #[test]
    fn a_cable_at_its_length_with_no_tension_is_one_entry_taut() {
        let robot = swing();
        let tol = Tolerances::default();
        let pose = turned(FRAC_PI_2);
        let slack = candidate(&robot, pose, &[0], None);
        let taut = candidate(&robot, pose, &[0, 1], None);
        assert_eq!(taut.report.unloaded, vec![1]);
        assert_eq!(taut.report.spatial.class, slack.report.spatial.class);
        for cands in [vec![slack.clone(), taut.clone()], vec![taut, slack]] {
            let merged = merge(&robot, cands, &tol).unwrap();
            assert_eq!(merged.len(), 1);
            assert_eq!(merged[0].taut, vec![0, 1]);
        }
    }
}
