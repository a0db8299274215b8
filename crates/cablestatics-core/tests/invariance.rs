//! Properties of the direct problem on random robots that hold whatever the solver does inside:
//!
//! - every reported equilibrium satisfies the equations (taut cables at their lengths, force
//!   and moment balance) to a tolerance relative to the robot's size and weight, and a feasible
//!   one has no pushing cable and no stretched slack cable;
//! - the equilibria are equivariant: translating the anchors, rotating them about the gravity
//!   axis, or listing the cables in another order gives the same configurations, transformed;
//! - scale invariance: the robot in millimetres, metres and kilometres has the same equilibria,
//!   scaled, with the same classes and the same per-subset path counts; scaling the weight scales
//!   the tensions and leaves the poses;
//! - determinism: one seed gives bitwise identical solutions on 1 and 2 threads and on a repeat;
//! - the edges of the supported range (`MAX_MAGNITUDE`, `MIN_MAGNITUDE`, `MAX_POSITION`): the same
//!   equilibria, scaled, and finite numbers in every result, even at poses far from the robot.
//!
//! Full solves are costly (about 0.1 s for three cables, 1 s for five), so those properties run
//! few cases; the same equivariances of the pose check alone run many.

use cablestatics_core::dgp::{self, DgpOptions, DgpSolution, SubsetReport};
use cablestatics_core::RunContext;
use cablestatics_core::{
    check, configuration_points, Cable, Pose, Robot, Tolerances, MAX_MAGNITUDE, MAX_POSITION,
    MIN_MAGNITUDE,
};
use nalgebra::{Rotation3, Unit, UnitQuaternion, Vector3};
use proptest::prelude::*;
use rand_chacha::rand_core::{Rng, SeedableRng};
use rand_chacha::ChaCha20Rng;

/// Relative tolerance of the equations at a reported equilibrium (its polish reaches ~1e-12).
const EQUATION_TOL: f64 = 1e-8;
/// Relative distance under which two configurations of transformed robots are the same.
const MATCH_TOL: f64 = 1e-6;
/// Relative tolerance on tensions of matched configurations (units of the load plus the largest
/// tension, which ill-conditioned wrench matrices make large).
const TENSION_TOL: f64 = 1e-6;

/// Uniform numbers in [-1, 1] from a seed.
struct Uniform(ChaCha20Rng);

impl Uniform {
    fn new(seed: u64) -> Uniform {
        Uniform(ChaCha20Rng::seed_from_u64(seed))
    }
    fn next(&mut self) -> f64 {
        (self.0.next_u64() >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    fn vector(&mut self) -> Vector3<f64> {
        Vector3::new(self.next(), self.next(), self.next())
    }
}

/// A random suspended robot of `n` cables: anchors over a 10 x 10 ceiling, attach points in a
/// unit box around `G`, a gravity direction within ~17 degrees of `-z`, weight 10, and lengths
/// from a random pose 4 to 8 below the ceiling, each changed by up to 5 %.
fn random_robot(n: usize, seed: u64) -> Robot {
    let mut u = Uniform::new(seed);
    let gravity = (Vector3::new(0.0, 0.0, -1.0) + 0.3 * u.vector()).normalize();
    let anchors: Vec<Vector3<f64>> = (0..n)
        .map(|_| Vector3::new(5.0 * u.next(), 5.0 * u.next(), 0.5 * u.next()))
        .collect();
    let attach: Vec<Vector3<f64>> = (0..n).map(|_| u.vector()).collect();
    let pose = Pose::new(
        Vector3::new(u.next(), u.next(), -6.0 + 2.0 * u.next()),
        [1.0, 0.3 * u.next(), 0.3 * u.next(), 0.3 * u.next()],
    )
    .unwrap();
    let r = pose.rotation_matrix();
    let cables = (0..n)
        .map(|i| {
            let l = (pose.position + r * attach[i] - anchors[i]).norm() * (1.0 + 0.05 * u.next());
            Cable::new((i + 1).to_string(), anchors[i], attach[i], Some(l))
        })
        .collect();
    Robot::new("random", cables, 10.0, gravity, Vector3::zeros()).unwrap()
}

/// The robot with every cable's anchor and attach point mapped, lengths and weight scaled, and
/// cable `j` of the result being cable `perm[j]` of `robot` (name included).
fn transformed(
    robot: &Robot,
    anchor: impl Fn(Vector3<f64>) -> Vector3<f64>,
    length_scale: f64,
    weight_scale: f64,
    gravity: Vector3<f64>,
    perm: &[usize],
) -> Robot {
    let cables = perm
        .iter()
        .map(|&i| {
            let c = &robot.cables()[i];
            Cable::new(
                c.name.clone(),
                anchor(c.anchor),
                c.attach * length_scale,
                c.length.map(|l| l * length_scale),
            )
        })
        .collect();
    Robot::new(
        robot.name(),
        cables,
        robot.weight() * weight_scale,
        gravity,
        robot.center_of_mass() * length_scale,
    )
    .unwrap()
}

fn identity(n: usize) -> Vec<usize> {
    (0..n).collect()
}

fn solve(robot: &Robot, seed: u64, threads: usize) -> (Vec<DgpSolution>, Vec<SubsetReport>) {
    let options = DgpOptions {
        seed,
        threads,
        ..DgpOptions::default()
    };
    let out = dgp::solve(robot, &options, &RunContext::unbounded()).unwrap();
    (out.solutions, out.subsets)
}

/// Every solution satisfies the equations with its reported tensions; feasible ones have no
/// pushing cable and no stretched slack cable.
fn assert_equations(robot: &Robot, sols: &[DgpSolution], what: &str) {
    let size = robot.size();
    let q = robot.weight();
    let lengths = robot.lengths().unwrap();
    let tol = Tolerances::default();
    for s in sols {
        let pts = configuration_points(robot, &s.pose);
        let tensions = &s.report.statics.tensions;
        let scale = q + tensions.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
        let mut force = robot.load();
        let mut moment = Vector3::zeros();
        for i in 0..robot.n_cables() {
            let cable = robot.anchor(i) - pts[i + 1];
            let d = cable.norm();
            let taut = s.taut.contains(&i);
            if taut {
                assert!(
                    (d - lengths[i]).abs() <= EQUATION_TOL * size,
                    "{what}: taut cable {i} at {d}, length {}: {s:?}",
                    lengths[i]
                );
            } else {
                assert_eq!(tensions[i], 0.0, "{what}: slack cable {i} pulls: {s:?}");
            }
            let f = cable / d * tensions[i];
            force += f;
            moment += (pts[i + 1] - pts[0]).cross(&f);
        }
        assert!(
            force.norm() <= EQUATION_TOL * scale,
            "{what}: force residual {force:?}: {s:?}"
        );
        assert!(
            moment.norm() <= EQUATION_TOL * scale * size,
            "{what}: moment residual {moment:?}: {s:?}"
        );
        assert!(s.report.equilibrium, "{what}: {s:?}");
        if s.feasible() {
            for &i in &s.taut {
                assert!(
                    tensions[i] >= -tol.tension * q,
                    "{what}: feasible, cable {i} pushes: {s:?}"
                );
            }
            for i in (0..robot.n_cables()).filter(|i| !s.taut.contains(i)) {
                let d = (robot.anchor(i) - pts[i + 1]).norm();
                assert!(
                    d <= lengths[i] * (1.0 + tol.length),
                    "{what}: feasible, slack cable {i} stretched to {d} > {}: {s:?}",
                    lengths[i]
                );
            }
        }
    }
}

/// The points of a configuration that do not move along its family: `G` and, for a family of
/// rotations, the taut cables' attach points (on the axis); for an isolated one every attach
/// point. As `(cable index or None for G, point)`.
fn fixed_points(robot: &Robot, s: &DgpSolution) -> Vec<(Option<usize>, Vector3<f64>)> {
    let pts = configuration_points(robot, &s.pose);
    std::iter::once((None, pts[0]))
        .chain(
            (0..robot.n_cables())
                .filter(|i| s.family.is_none() || s.taut.contains(i))
                .map(|i| (Some(i), pts[i + 1])),
        )
        .collect()
}

/// Whether the configuration `t` of `robot` has the points `want` (from [`fixed_points`]) within
/// `eps`.
fn at_points(
    robot: &Robot,
    t: &DgpSolution,
    want: &[(Option<usize>, Vector3<f64>)],
    eps: f64,
) -> bool {
    let pts = configuration_points(robot, &t.pose);
    want.iter().all(|(i, p)| {
        let q = match i {
            None => pts[0],
            Some(j) => pts[j + 1],
        };
        (p - q).norm() <= eps
    })
}

/// The solutions `b` of robot `rb` are those of `a` (robot `ra`) with every point mapped by
/// `map`, cable `j` of `rb` being cable `perm[j]` of `ra`, and tensions times `tension_scale`:
/// one to one, with the same taut sets, classes, feasibility, multiplicity and families.
#[allow(clippy::too_many_arguments)]
fn assert_same_equilibria(
    ra: &Robot,
    a: &[DgpSolution],
    rb: &Robot,
    b: &[DgpSolution],
    map: impl Fn(Vector3<f64>) -> Vector3<f64>,
    perm: &[usize],
    tension_scale: f64,
    what: &str,
) {
    // Not vacuous: the homotopy found isolated equilibria (random robots have some).
    assert!(
        a.iter().any(|s| s.taut.len() >= 2 && s.family.is_none()),
        "{what}: no isolated equilibrium to compare"
    );
    let eps = MATCH_TOL * rb.size();
    let inverse: Vec<usize> = (0..perm.len())
        .map(|i| perm.iter().position(|&p| p == i).unwrap())
        .collect();
    let mut used = vec![false; b.len()];
    for s in a {
        let mut taut: Vec<usize> = s.taut.iter().map(|&i| inverse[i]).collect();
        taut.sort_unstable();
        let want: Vec<(Option<usize>, Vector3<f64>)> = fixed_points(ra, s)
            .into_iter()
            .map(|(i, p)| (i.map(|i| inverse[i]), map(p)))
            .collect();
        let found = b.iter().enumerate().position(|(k, t)| {
            !used[k]
                && t.taut == taut
                && t.family.is_some() == s.family.is_some()
                && at_points(rb, t, &want, eps)
        });
        let Some(k) = found else {
            panic!(
                "{what}: no match for taut {:?} at {:?}\n among {:#?}",
                s.taut,
                s.pose,
                b.iter().map(|t| (&t.taut, t.pose)).collect::<Vec<_>>()
            );
        };
        used[k] = true;
        let t = &b[k];
        assert_eq!(t.feasible(), s.feasible(), "{what}: feasibility of {s:?}");
        assert_eq!(t.stable(), s.stable(), "{what}: stability of {s:?}");
        assert_eq!(t.report.class(), s.report.class(), "{what}: class of {s:?}");
        assert_eq!(
            t.multiplicity, s.multiplicity,
            "{what}: multiplicity of {s:?}"
        );
        let ta = &s.report.statics.tensions;
        let tb = &t.report.statics.tensions;
        let scale = tension_scale * (ra.weight() + ta.iter().fold(0.0_f64, |m, x| m.max(x.abs())));
        for (j, &i) in perm.iter().enumerate() {
            assert!(
                (tb[j] - tension_scale * ta[i]).abs() <= TENSION_TOL * scale,
                "{what}: tension of cable {i}: {} vs {} x {}",
                tb[j],
                tension_scale,
                ta[i]
            );
        }
    }
    assert_eq!(
        a.len(),
        b.len(),
        "{what}: {} equilibria, then {}",
        a.len(),
        b.len()
    );
}

/// Per-subset counts, keyed by the taut set in `ra`'s numbering.
fn counts(reports: &[SubsetReport]) -> Vec<(Vec<usize>, [usize; 7])> {
    let mut out: Vec<_> = reports
        .iter()
        .map(|r| {
            (
                r.taut.clone(),
                [
                    r.counts.paths,
                    r.counts.success,
                    r.real,
                    r.counts.singular,
                    r.counts.at_infinity,
                    r.counts.failed,
                    r.analytic,
                ],
            )
        })
        .collect();
    out.sort();
    out
}

/// A random permutation of `0..n` from `u`.
fn permutation(n: usize, u: &mut Uniform) -> Vec<usize> {
    let mut p: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        let j = (((u.next() + 1.0) / 2.0 * (i + 1) as f64) as usize).min(i);
        p.swap(i, j);
    }
    p
}

fn sizes() -> impl Strategy<Value = usize> {
    prop_oneof![3 => Just(3usize), 1 => Just(4usize)]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, failure_persistence: None, ..ProptestConfig::default() })]

    /// The equations hold, and translating the whole robot translates the equilibria.
    #[test]
    fn translation(n in sizes(), seed in any::<u64>(), solve_seed in 0u64..1000) {
        let robot = random_robot(n, seed);
        let mut u = Uniform::new(seed ^ 0x5eed);
        let shift = 50.0 * u.vector();
        let moved = transformed(&robot, |a| a + shift, 1.0, 1.0, robot.gravity(), &identity(n));
        let (a, _) = solve(&robot, solve_seed, 0);
        let (b, _) = solve(&moved, solve_seed, 0);
        assert_equations(&robot, &a, "base");
        assert_equations(&moved, &b, "translated");
        assert_same_equilibria(&robot, &a, &moved, &b, |p| p + shift, &identity(n), 1.0,
            &format!("translation {shift:?}, n = {n}, seed {seed}"));
    }

    /// Rotating the anchors about the gravity axis rotates the equilibria.
    #[test]
    fn rotation_about_gravity(n in sizes(), seed in any::<u64>(), angle in -3.1f64..3.1) {
        let robot = random_robot(n, seed);
        let axis = Unit::new_normalize(robot.gravity());
        let rot = Rotation3::from_axis_angle(&axis, angle);
        let turned = transformed(&robot, |a| rot * a, 1.0, 1.0, robot.gravity(), &identity(n));
        let (a, _) = solve(&robot, 3, 0);
        let (b, _) = solve(&turned, 3, 0);
        assert_equations(&turned, &b, "rotated");
        assert_same_equilibria(&robot, &a, &turned, &b, |p| rot * p, &identity(n), 1.0,
            &format!("rotation by {angle}, n = {n}, seed {seed}"));
    }

    /// Listing the cables in another order permutes the taut sets and tensions, nothing else.
    #[test]
    fn cable_order(n in sizes(), seed in any::<u64>()) {
        let robot = random_robot(n, seed);
        let mut u = Uniform::new(seed ^ 0xcab1e);
        let perm = permutation(n, &mut u);
        let shuffled = transformed(&robot, |a| a, 1.0, 1.0, robot.gravity(), &perm);
        let (a, _) = solve(&robot, 5, 0);
        let (b, _) = solve(&shuffled, 5, 0);
        assert_equations(&shuffled, &b, "permuted");
        assert_same_equilibria(&robot, &a, &shuffled, &b, |p| p, &perm, 1.0,
            &format!("order {perm:?}, seed {seed}"));
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 4, failure_persistence: None, ..ProptestConfig::default() })]

    /// The robot in millimetres, metres and kilometres: the same equilibria, scaled, the same
    /// classes, and the same counts for every taut subset.
    #[test]
    fn units(n in sizes(), seed in any::<u64>()) {
        let robot = random_robot(n, seed);
        let (a, ra) = solve(&robot, 11, 0);
        assert_equations(&robot, &a, "metres");
        for unit in [1e3, 1e-3] {
            let scaled = transformed(&robot, |p| p * unit, unit, 1.0, robot.gravity(), &identity(n));
            let (b, rb) = solve(&scaled, 11, 0);
            let what = format!("unit {unit}, n = {n}, seed {seed}");
            assert_equations(&scaled, &b, &what);
            assert_same_equilibria(&robot, &a, &scaled, &b, |p| p * unit, &identity(n), 1.0, &what);
            prop_assert_eq!(counts(&ra), counts(&rb), "{}", what);
        }
    }

    /// Scaling the weight leaves the poses and scales the tensions.
    #[test]
    fn weight(n in sizes(), seed in any::<u64>()) {
        let robot = random_robot(n, seed);
        let (a, ra) = solve(&robot, 13, 0);
        for factor in [1e-3, 1e6] {
            let heavier = transformed(&robot, |p| p, 1.0, factor, robot.gravity(), &identity(n));
            let (b, rb) = solve(&heavier, 13, 0);
            let what = format!("weight x {factor}, n = {n}, seed {seed}");
            assert_equations(&heavier, &b, &what);
            assert_same_equilibria(&robot, &a, &heavier, &b, |p| p, &identity(n), factor, &what);
            prop_assert_eq!(counts(&ra), counts(&rb), "{}", what);
        }
    }

    /// One seed, the same bits on 1 and 2 threads and on a repeat.
    #[test]
    fn determinism(n in sizes(), seed in any::<u64>(), solve_seed in any::<u64>()) {
        let robot = random_robot(n, seed);
        let (one, r1) = solve(&robot, solve_seed, 1);
        let (two, r2) = solve(&robot, solve_seed, 2);
        let (again, r3) = solve(&robot, solve_seed, 2);
        prop_assert_eq!(fingerprint(&one), fingerprint(&two));
        prop_assert_eq!(fingerprint(&two), fingerprint(&again));
        prop_assert_eq!(&one, &two);
        prop_assert_eq!(&two, &again);
        let statuses = |r: &[SubsetReport]| r.iter().map(|s| s.statuses.clone()).collect::<Vec<_>>();
        prop_assert_eq!(counts(&r1), counts(&r2));
        prop_assert_eq!(statuses(&r1), statuses(&r2));
        prop_assert_eq!(statuses(&r2), statuses(&r3));
    }
}

/// Five cables: the equations and an arbitrary rigid motion about the gravity axis combined with
/// a new cable order (two cases: a five-cable solve tracks about 3000 paths).
#[test]
fn five_cables_moved_and_reordered() {
    for seed in [101u64, 202] {
        let robot = random_robot(5, seed);
        let mut u = Uniform::new(seed);
        let perm = permutation(5, &mut u);
        let shift = 20.0 * u.vector();
        let rot = Rotation3::from_axis_angle(&Unit::new_normalize(robot.gravity()), 2.0 * u.next());
        let map = |p: Vector3<f64>| rot * p + shift;
        let other = transformed(&robot, map, 1.0, 1.0, robot.gravity(), &perm);
        let (a, _) = solve(&robot, 17, 0);
        let (b, _) = solve(&other, 17, 0);
        assert_equations(&robot, &a, "five cables");
        assert_equations(&other, &b, "five cables, moved");
        assert_same_equilibria(&robot, &a, &other, &b, map, &perm, 1.0, "five cables");
    }
}

/// A random robot scaled to the largest accepted lengths and to the smallest, each with the
/// largest and the smallest accepted weight (to within 1e-15 of the edges, which `Robot::new`'s
/// own tests hit exactly): the same equilibria as in metres, scaled, the same path counts, and
/// nothing non-finite in any solution.
#[test]
fn the_edges_of_the_supported_range() {
    let robot = random_robot(3, 5);
    let (a, ra) = solve(&robot, 11, 0);
    let largest = robot
        .cables()
        .iter()
        .flat_map(|c| {
            c.anchor
                .iter()
                .chain(c.attach.iter())
                .map(|v| v.abs())
                .chain(c.length)
        })
        .fold(0.0, f64::max);
    let shortest = robot
        .lengths()
        .unwrap()
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    let up = MAX_MAGNITUDE / largest * (1.0 - 1e-15);
    let down = MIN_MAGNITUDE / shortest * (1.0 + 1e-15);
    let heavy = MAX_MAGNITUDE / robot.weight() * (1.0 - 1e-15);
    let light = MIN_MAGNITUDE / robot.weight() * (1.0 + 1e-15);
    for (unit, factor) in [(up, heavy), (up, light), (down, heavy), (down, light)] {
        let scaled = transformed(
            &robot,
            |p| p * unit,
            unit,
            factor,
            robot.gravity(),
            &identity(3),
        );
        let (b, rb) = solve(&scaled, 11, 0);
        let what = format!("unit {unit:e}, weight {:e}", scaled.weight());
        assert_equations(&scaled, &b, &what);
        assert_same_equilibria(
            &robot,
            &a,
            &scaled,
            &b,
            |p| p * unit,
            &identity(3),
            factor,
            &what,
        );
        assert_eq!(counts(&ra), counts(&rb), "{what}");
        for s in &b {
            let st = &s.report.statics;
            let numbers = s
                .pose
                .position
                .iter()
                .chain(&s.pose.quaternion())
                .chain(&st.tensions)
                .chain(&st.lambda)
                .chain(s.report.spatial.eigenvalues())
                .chain(s.report.distances.iter())
                .chain(s.report.hessian.iter())
                .chain(s.report.jacobian.iter())
                .chain(s.report.reduced_hessian.iter())
                .copied()
                .chain([s.residual, st.relative_residual])
                .collect::<Vec<f64>>();
            assert!(numbers.iter().all(|v| v.is_finite()), "{what}: {s:?}");
        }
    }
}

/// `check` at the edges of the supported range, at the robot's own stable pose and at the
/// farthest accepted pose, with every cable taut: finite numbers in the whole report.
#[test]
fn check_is_finite_across_the_supported_range() {
    let robot = random_robot(3, 5);
    let (a, _) = solve(&robot, 11, 0);
    let stable = a
        .iter()
        .find(|s| s.taut.len() == 3)
        .expect("a 3-3 equilibrium")
        .pose;
    for unit in [MAX_MAGNITUDE / 10.0, MIN_MAGNITUDE] {
        for factor in [MAX_MAGNITUDE / 10.0, MIN_MAGNITUDE / 10.0] {
            let scaled = transformed(
                &robot,
                |p| p * unit,
                unit,
                factor,
                robot.gravity(),
                &identity(3),
            );
            let poses = [
                Pose {
                    position: stable.position * unit,
                    ..stable
                },
                Pose::new(
                    Vector3::new(MAX_POSITION, -MAX_POSITION, MAX_POSITION),
                    [1.0, 2.0, 3.0, 4.0],
                )
                .unwrap(),
            ];
            for pose in poses {
                let rep = check(&scaled, &pose, Some(&[0, 1, 2]), &Tolerances::default()).unwrap();
                let numbers: Vec<f64> = rep
                    .distances
                    .iter()
                    .chain(&rep.statics.tensions)
                    .chain(&rep.statics.lambda)
                    .chain(rep.spatial.eigenvalues())
                    .chain(rep.hessian.iter())
                    .chain(rep.jacobian.iter())
                    .chain(rep.null_space.iter())
                    .chain(rep.reduced_hessian.iter())
                    .chain(rep.statics.force_residual.iter())
                    .chain(rep.statics.moment_residual.iter())
                    .copied()
                    .chain([rep.statics.relative_residual])
                    .collect();
                assert!(
                    numbers.iter().all(|v| v.is_finite()),
                    "unit {unit:e}, weight x {factor:e}: {rep:?}"
                );
            }
        }
    }
}

/// The bits of everything numeric in the solutions, in order.
fn fingerprint(sols: &[DgpSolution]) -> Vec<u64> {
    let mut out = Vec::new();
    for s in sols {
        out.extend(s.taut.iter().map(|&i| i as u64));
        out.extend(s.pose.position.iter().map(|v| v.to_bits()));
        out.extend(s.pose.quaternion().iter().map(|v| v.to_bits()));
        out.extend(s.report.statics.tensions.iter().map(|v| v.to_bits()));
        out.extend(s.report.spatial.eigenvalues().iter().map(|v| v.to_bits()));
        out.push(s.residual.to_bits());
        out.push(s.multiplicity as u64);
    }
    out
}

/// Cheap version of the equivariances, at a random pose with a random taut set: the pose check
/// gives the same class, feasibility, residual and tensions (scaled) after a translation, a
/// rotation about gravity, a change of units, of weight, and of cable order.
mod pose_check {
    use super::*;

    proptest! {
        #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

        #[test]
        fn check_is_equivariant(
            n in 2usize..=6,
            seed in any::<u64>(),
            mask in 1u32..64,
            unit in prop_oneof![Just(1e-3), Just(1.0), Just(1e3)],
            weight in prop_oneof![Just(1e-3), Just(1.0), Just(1e6)],
        ) {
            let robot = random_robot(n, seed);
            let mut u = Uniform::new(seed ^ 0xc4ec);
            let pose = Pose::new(
                Vector3::new(u.next(), u.next(), -6.0 + 2.0 * u.next()),
                [u.next(), u.next(), u.next(), u.next() + 0.01],
            ).unwrap();
            let taut: Vec<usize> = (0..n).filter(|i| mask & (1 << i) != 0).collect();
            prop_assume!(!taut.is_empty());
            let perm = permutation(n, &mut u);
            let inverse: Vec<usize> =
                (0..n).map(|i| perm.iter().position(|&p| p == i).unwrap()).collect();
            let shift = 50.0 * u.vector();
            let rot = Rotation3::from_axis_angle(&Unit::new_normalize(robot.gravity()), 3.0 * u.next());
            let map = |p: Vector3<f64>| (rot * p + shift) * unit;
            let other = transformed(&robot, map, unit, weight, robot.gravity(), &perm);
            let moved = Pose {
                position: map(pose.position),
                orientation: UnitQuaternion::from_rotation_matrix(&rot) * pose.orientation,
            };
            let mut taut_b: Vec<usize> = taut.iter().map(|&i| inverse[i]).collect();
            taut_b.sort_unstable();
            let tol = Tolerances::default();
            let a = check(&robot, &pose, Some(&taut), &tol).unwrap();
            let b = check(&other, &moved, Some(&taut_b), &tol).unwrap();
            let rel = a.statics.relative_residual.max(b.statics.relative_residual);
            prop_assert!(
                (a.statics.relative_residual - b.statics.relative_residual).abs() <= 1e-9 + 1e-6 * rel
            );
            prop_assert_eq!(a.statics.rank, b.statics.rank);
            // With independent wrenches the least-squares tensions are unique, and with them the
            // reduced Hessian; with dependent ones the basic solution depends on the pivoting.
            if a.statics.rank == taut.len() {
                prop_assert_eq!(a.class(), b.class());
                prop_assert_eq!(a.feasible, b.feasible);
                let scale = robot.weight() + a.statics.tensions.iter().fold(0.0_f64, |m, t| m.max(t.abs()));
                for (j, &i) in perm.iter().enumerate() {
                    prop_assert!(
                        (b.statics.tensions[j] - weight * a.statics.tensions[i]).abs()
                            <= 1e-8 * weight * scale
                    );
                }
            }
            for (j, &i) in perm.iter().enumerate() {
                prop_assert!(
                    (b.distances[j] - unit * a.distances[i]).abs() <= 1e-12 * unit * robot.size() * 10.0
                );
            }
        }
    }
}
