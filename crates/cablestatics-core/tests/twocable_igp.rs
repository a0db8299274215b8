//! The inverse geometrico-static problem of the 2-2 robot (section IV-B): the four cases at the
//! poses of Table I, the one-dimensional families of Fig. 3, random robots, and the round trip
//! through the closed-form direct problem.

mod common;

use std::f64::consts::{PI, TAU};

use cablestatics_core::twocable::{
    inverse, solve, IgpFamily, IgpInput, IgpSolution, Mode, PlanarFrame, PlanarSolution,
};
use cablestatics_core::{check, Cable, Error, Robot, Tolerances};
use common::*;
use nalgebra::{Rotation3, Vector3};

/// The IGP solution is an equilibrium of the spatial equations for its own lengths: checked
/// with `check`, both cables taut, on the robot with those lengths.
fn assert_equilibrium(robot: &Robot, s: &IgpSolution, id: &str) {
    let r = robot.with_lengths(&s.lengths).unwrap();
    let rep = check(&r, &s.pose, Some(&[0, 1]), &Tolerances::default()).unwrap();
    assert!(
        rep.statics.relative_residual < 1e-9,
        "{id}: residual {} at {s:?}",
        rep.statics.relative_residual
    );
    for i in 0..2 {
        assert!((rep.distances[i] - s.lengths[i]).abs() < 1e-12, "{id}");
        assert!(
            (rep.statics.tensions[i] - s.tensions[i]).abs() < 1e-9,
            "{id}"
        );
    }
}

/// The closed-form DGP's solution at a Table I row: the published pose to full precision.
fn exact_row(sols: &[PlanarSolution], row: &serde_json::Value) -> PlanarSolution {
    let (gx, gz) = (row_f64(row, 1), row_f64(row, 2));
    let s = sols
        .iter()
        .min_by(|a, b| {
            let da = (a.x - gx).hypot(a.z - gz);
            let db = (b.x - gx).hypot(b.z - gz);
            da.total_cmp(&db)
        })
        .unwrap()
        .clone();
    assert!((s.x - gx).abs() < 1e-4 && (s.z - gz).abs() < 1e-4);
    assert!((s.theta - row_f64(row, 3)).abs() < 1e-4);
    s
}

fn angle_gap(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

/// The lengths of Tables I and II, 6.5 and 6.5, to `tol`.
fn assert_row_lengths(s: &IgpSolution, tol: f64, id: &str) {
    assert!(
        (s.lengths[0] - 6.5).abs() < tol && (s.lengths[1] - 6.5).abs() < tol,
        "{id}: lengths {:?}",
        s.lengths
    );
}

/// Cases 1-4 at every row of Table I with both cables taut (rows 1-12), from the published
/// poses to full precision (the DGP's): the lengths come back as 6.5 to 1e-8.
#[test]
fn table_one_poses_in_all_four_cases() {
    let t = tables();
    let robot = robot(&t, "fig4_robot");
    let (dgp, _) = solve(&robot, 0).unwrap();
    let rows = t["table1"]["rows"].as_array().unwrap();
    for (k, row) in rows.iter().enumerate().take(12) {
        let e = exact_row(&dgp, row);
        let mode = Mode::parse(&row_str(row, 0)).unwrap();
        assert_eq!(e.mode, mode);
        let (theta, x, z) = (e.theta, e.x, e.z);
        let id = format!("Table I row {}", k + 1);

        // Case 1: orientation and x give the row's z.
        let (sols, fam) = inverse(&robot, &IgpInput::OrientationX { mode, theta, x }).unwrap();
        assert!(fam.is_empty() && sols.len() == 1, "{id}: {sols:?}");
        assert!((sols[0].z - z).abs() < 1e-9, "{id}: z {}", sols[0].z);
        assert!((sols[0].z - row_f64(row, 2)).abs() < 1e-4, "{id}");
        assert_row_lengths(&sols[0], 1e-8, &id);
        assert_equilibrium(&robot, &sols[0], &id);
        // The tensions are those of the table.
        assert!((sols[0].tensions[0] - row_f64(row, 4)).abs() < 0.01, "{id}");
        assert!((sols[0].tensions[1] - row_f64(row, 5)).abs() < 0.01, "{id}");

        // Case 2: orientation and z give two x, the row's among them.
        let (sols, fam) = inverse(&robot, &IgpInput::OrientationZ { mode, theta, z }).unwrap();
        assert!(fam.is_empty() && sols.len() == 2, "{id}: {sols:?}");
        assert!(sols[0].x < sols[1].x);
        let hit = sols.iter().find(|s| (s.x - x).abs() < 1e-9).expect(&id);
        assert_row_lengths(hit, 1e-8, &id);
        for s in &sols {
            assert_equilibrium(&robot, s, &id);
        }

        // Case 3: the row's G as the target is its own nearest equilibrium.
        let input = IgpInput::OrientationTarget {
            mode,
            theta,
            xd: x,
            zd: z,
        };
        let (sols, _) = inverse(&robot, &input).unwrap();
        let eps = |s: &IgpSolution| (s.x - x).powi(2) + (s.z - z).powi(2);
        assert!(eps(&sols[0]) < 1e-16, "{id}: epsilon {}", eps(&sols[0]));
        assert!(sols.windows(2).all(|w| eps(&w[0]) <= eps(&w[1])));
        assert!(sols.len() >= 2 && sols.len() <= 5, "{id}: {}", sols.len());
        assert_row_lengths(&sols[0], 1e-8, &id);
        for s in &sols {
            assert_equilibrium(&robot, s, &id);
        }

        // Case 4: the position gives the row's angle in the row's mode.
        let (sols, _) = inverse(&robot, &IgpInput::Position { x, z, mode: None }).unwrap();
        assert!(sols.len() <= 8);
        let hit = sols
            .iter()
            .find(|s| s.mode == mode && angle_gap(s.theta, theta) < 1e-9)
            .unwrap_or_else(|| panic!("{id}: theta {theta} not in {sols:?}"));
        assert!((hit.theta - row_f64(row, 3)).abs() < 1e-4, "{id}");
        assert_row_lengths(hit, 1e-8, &id);
        for s in &sols {
            assert_equilibrium(&robot, s, &id);
        }
        let (one_mode, _) = inverse(
            &robot,
            &IgpInput::Position {
                x,
                z,
                mode: Some(mode),
            },
        )
        .unwrap();
        assert!(one_mode.iter().all(|s| s.mode == mode));
        assert_eq!(
            one_mode.len(),
            sols.iter().filter(|s| s.mode == mode).count()
        );
    }
}

/// With the printed (4-digit) values of row 1 instead, the IGP still lands on the row: the
/// printed pose lies on `p1 = 0` to the precision of the print.
#[test]
fn table_one_row_one_from_printed_values() {
    let t = tables();
    let robot = robot(&t, "fig4_robot");
    let (gx, gz, theta) = (2.8195, 6.2996, 0.4401);
    let (sols, _) = inverse(
        &robot,
        &IgpInput::Position {
            x: gx,
            z: gz,
            mode: None,
        },
    )
    .unwrap();
    let hit = sols
        .iter()
        .find(|s| s.mode == Mode::I && (s.theta - theta).abs() < 1e-4)
        .unwrap();
    assert!((hit.lengths[0] - 6.5).abs() < 1e-4 && (hit.lengths[1] - 6.5).abs() < 1e-4);
    let input = IgpInput::OrientationTarget {
        mode: Mode::I,
        theta,
        xd: gx,
        zd: gz,
    };
    let (sols, _) = inverse(&robot, &input).unwrap();
    let eps = (sols[0].x - gx).powi(2) + (sols[0].z - gz).powi(2);
    assert!(eps < 1e-8, "epsilon {eps}");
    let far = (sols[1].x - gx).powi(2) + (sols[1].z - gz).powi(2);
    assert!(far > 1.0, "the other stationary point is far: {far}");
}

/// Case 1 when the coefficient of z vanishes but p1 does not: no solution.
#[test]
fn orientation_and_x_without_solution() {
    let t = tables();
    let robot = robot(&t, "fig4_robot");
    // theta = 0, mode I: p1 = (2 x - 5) z - 0.5 x^2 + 2.5 x - 0.5, which is 2.625 at x = 2.5.
    let input = IgpInput::OrientationX {
        mode: Mode::I,
        theta: 0.0,
        x: 2.5,
    };
    let (sols, fam) = inverse(&robot, &input).unwrap();
    assert!(sols.is_empty() && fam.is_empty());
    let near = IgpInput::OrientationX {
        mode: Mode::I,
        theta: 0.0,
        x: 2.6,
    };
    let (sols, _) = inverse(&robot, &near).unwrap();
    // z = (0.5 x^2 - 2.5 x + 0.5) / (2 x - 5) = -2.62 / 0.2.
    assert_eq!(sols.len(), 1);
    assert!((sols[0].z + 13.1).abs() < 1e-9, "{}", sols[0].z);
}

fn fig3_robot(b1: [f64; 3], b2: [f64; 3]) -> Robot {
    Robot::new(
        "fig3",
        vec![
            Cable::new("1", Vector3::zeros(), Vector3::from(b1), None),
            Cable::new("2", Vector3::new(4.0, 0.0, 1.0), Vector3::from(b2), None),
        ],
        10.0,
        Vector3::z(),
        Vector3::zeros(),
    )
    .unwrap()
}

/// Fig. 3(a): a2 = (4, 1), r1 = (-1, -0.5), r2 = (1, 0) (theta = 0, mode I), x = 2. A1A2 and
/// B1B2 are parallel: G slides along the vertical x = 2, both cables pulling, for z > 0.75.
#[test]
fn fig3a_vertical_line_with_parallel_segments() {
    let robot = fig3_robot([-1.0, 0.0, -0.5], [1.0, 0.0, 0.0]);
    let input = IgpInput::OrientationX {
        mode: Mode::I,
        theta: 0.0,
        x: 2.0,
    };
    let (sols, fam) = inverse(&robot, &input).unwrap();
    assert!(sols.is_empty());
    assert_eq!(fam.len(), 1);
    let IgpFamily::VerticalLine {
        mode,
        theta,
        x,
        description,
    } = &fam[0]
    else {
        panic!("{fam:?}")
    };
    assert_eq!((*mode, *theta, *x), (Mode::I, 0.0, 2.0));
    assert!(description.contains("parallel"), "{description}");
    let mut last = [0.0, 0.0];
    for z in [1.0, 2.0, 4.0, 7.0] {
        let s = fam[0].at(&robot, z).unwrap();
        assert_eq!((s.x, s.z), (2.0, z));
        assert_equilibrium(&robot, &s, "Fig. 3(a)");
        // lambda_1 = lambda_2 = Q / (2 z - 1.5): both cables pull.
        let lambda = 10.0 / (2.0 * z - 1.5);
        assert!((s.tensions[0] - lambda * s.lengths[0]).abs() < 1e-9);
        assert!((s.tensions[1] - lambda * s.lengths[1]).abs() < 1e-9);
        assert!(
            s.lengths[0] > last[0] && s.lengths[1] > last[1],
            "lengths vary"
        );
        last = s.lengths;
    }
    // At another angle the problem has one solution again.
    let tilted = IgpInput::OrientationX {
        mode: Mode::I,
        theta: 0.01,
        x: 2.0,
    };
    let (sols, fam) = inverse(&robot, &tilted).unwrap();
    assert!(fam.is_empty() && sols.len() == 1);
    assert_equilibrium(&robot, &sols[0], "near Fig. 3(a)");
    // At theta = 0, p1 = (x - 2) (2 z - (x + 1) / 2): off the line x = 2 its root puts B1 and B2
    // on the line A1A2, both cables on one line, which cannot balance the weight. Not an
    // equilibrium, so not a solution.
    let off = IgpInput::OrientationX {
        mode: Mode::I,
        theta: 0.0,
        x: 2.1,
    };
    let (sols, fam) = inverse(&robot, &off).unwrap();
    assert!(sols.is_empty() && fam.is_empty(), "{sols:?}");
}

/// Fig. 3(b): a2 = (4, 1), r1 = (0, -0.5), r2 = (1.5, -0.5), z = 1.5. B1, B2 and A2 lie on the
/// horizontal z = 1 and B1G is vertical: G slides along z = 1.5, cable 2 horizontal.
#[test]
fn fig3b_horizontal_line() {
    let robot = fig3_robot([0.0, 0.0, -0.5], [1.5, 0.0, -0.5]);
    let input = IgpInput::OrientationZ {
        mode: Mode::I,
        theta: 0.0,
        z: 1.5,
    };
    let (sols, fam) = inverse(&robot, &input).unwrap();
    assert!(sols.is_empty());
    let [IgpFamily::HorizontalLine { z, description, .. }] = &fam[..] else {
        panic!("{fam:?}")
    };
    assert_eq!(*z, 1.5);
    assert!(
        description.contains("A2") && description.contains("meet in B1"),
        "{description}"
    );
    let mut last = [0.0, 0.0];
    for x in [0.5, 1.25, 2.0] {
        let s = fam[0].at(&robot, x).unwrap();
        assert_equilibrium(&robot, &s, "Fig. 3(b)");
        // lambda_1 = Q, lambda_2 = Q x / (2.5 - x): feasible for 0 < x < 2.5.
        assert!((s.tensions[0] - 10.0 * s.lengths[0]).abs() < 1e-9);
        assert!((s.tensions[1] - 10.0 * x / (2.5 - x) * s.lengths[1]).abs() < 1e-9);
        assert!(s.lengths[0] > last[0] && s.lengths[1] != last[1]);
        last = s.lengths;
    }
    // The crane sub-case of case 1 on the same robot: r1x = 0 and x = a1x = 0.
    let crane = IgpInput::OrientationX {
        mode: Mode::I,
        theta: 0.0,
        x: 0.0,
    };
    let (sols, fam) = inverse(&robot, &crane).unwrap();
    assert!(sols.is_empty());
    let [IgpFamily::VerticalLine { description, .. }] = &fam[..] else {
        panic!("{fam:?}")
    };
    assert!(description.contains("crane"), "{description}");
    let s = fam[0].at(&robot, 5.0).unwrap();
    assert_equilibrium(&robot, &s, "crane");
    assert!((s.tensions[0] - 10.0).abs() < 1e-12 && s.tensions[1].abs() < 1e-12);
}

/// Case 4 finds theta = pi, where tan(theta / 2) is infinite, and the single-cable
/// configurations when x = a_ix.
#[test]
fn position_at_half_turn_and_below_an_anchor() {
    let t = tables();
    let robot = robot(&t, "fig4_robot");
    for mode in Mode::BOTH {
        let x = 1.5;
        let (s, _) = inverse(&robot, &IgpInput::OrientationX { mode, theta: PI, x }).unwrap();
        let z = s[0].z;
        let (sols, _) = inverse(
            &robot,
            &IgpInput::Position {
                x,
                z,
                mode: Some(mode),
            },
        )
        .unwrap();
        assert!(
            sols.iter().any(|s| angle_gap(s.theta, PI) < 1e-12),
            "{mode:?}: {sols:?}"
        );
    }
    // G right below A1: among the solutions, B1 hangs on the vertical through A1 and G, and
    // cable 2 carries nothing (the configurations with cable 1 alone taut).
    let (sols, _) = inverse(
        &robot,
        &IgpInput::Position {
            x: 0.0,
            z: 7.0,
            mode: None,
        },
    )
    .unwrap();
    let frame = PlanarFrame::new(&robot).unwrap();
    let crane: Vec<_> = sols.iter().filter(|s| s.tensions[1].abs() < 1e-9).collect();
    assert_eq!(crane.len(), 4, "{sols:?}");
    for s in crane {
        assert!(s.mode.rotate(s.theta, frame.b[0])[0].abs() < 1e-9);
        assert!((s.tensions[0].abs() - 10.0).abs() < 1e-9);
        assert_equilibrium(&robot, s, "crane");
    }
}

/// Eight real solutions, as the paper says can happen: the Fig. 4 robot with G = (0.2, 0) near
/// anchor A1, four per mode (the most a trigonometric polynomial of degree 2 has).
#[test]
fn position_with_eight_real_solutions() {
    let t = tables();
    let robot = robot(&t, "fig4_robot");
    let frame = PlanarFrame::new(&robot).unwrap();
    let (x, z) = (0.2, 0.0);
    let (sols, _) = inverse(&robot, &IgpInput::Position { x, z, mode: None }).unwrap();
    assert_eq!(sols.len(), 8, "{sols:?}");
    for mode in Mode::BOTH {
        let found: Vec<_> = sols.iter().filter(|s| s.mode == mode).collect();
        assert_eq!(found.len(), 4);
        assert!(found.windows(2).all(|w| w[0].theta < w[1].theta));
        for s in found {
            assert!(
                p1(&frame, mode, s.theta, x, z).abs() < 1e-12,
                "{}",
                p1(&frame, mode, s.theta, x, z)
            );
            assert_equilibrium(&robot, s, "eight");
        }
    }
}

#[test]
fn bad_input_is_an_error() {
    let t = tables();
    let fig4 = robot(&t, "fig4_robot");
    let nan = IgpInput::Position {
        x: f64::NAN,
        z: 1.0,
        mode: None,
    };
    assert!(matches!(inverse(&fig4, &nan), Err(Error::Pose(_))));
    let three = robot(&t, "table3_robot");
    let input = IgpInput::Position {
        x: 1.0,
        z: 1.0,
        mode: None,
    };
    assert!(matches!(inverse(&three, &input), Err(Error::Method(_))));
    // B1 at G and G right below A1: every orientation is an equilibrium (cable 1 vertical
    // through G), so the position does not determine the angle.
    let point = Robot::new(
        "B1 = G",
        vec![
            Cable::new("1", Vector3::zeros(), Vector3::zeros(), None),
            Cable::new("2", Vector3::new(5.0, 0.0, -0.5), Vector3::x(), None),
        ],
        10.0,
        Vector3::z(),
        Vector3::zeros(),
    )
    .unwrap();
    let below = IgpInput::Position {
        x: 0.0,
        z: 3.0,
        mode: None,
    };
    let Err(Error::Method(e)) = inverse(&point, &below) else {
        panic!("expected an error")
    };
    assert!(e.0.contains("every orientation"), "{e}");
    let beside = IgpInput::Position {
        x: 1.0,
        z: 3.0,
        mode: None,
    };
    assert!(!inverse(&point, &beside).unwrap().0.is_empty());
}

/// Deterministic numbers in [0, 1) (xorshift64*).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// A random 2-cable robot satisfying assumption A, given in a frame that is not the paper's:
/// z up (gravity -z), the anchors turned about the vertical and shifted, the attach points off
/// the x'z' plane.
fn random_robot(rng: &mut Rng) -> Robot {
    let turn = Rotation3::from_axis_angle(&Vector3::z_axis(), rng.range(0.0, TAU));
    let shift = Vector3::new(rng.range(-2.0, 2.0), rng.range(-2.0, 2.0), 10.0);
    let a2 = Vector3::new(rng.range(3.0, 6.0), 0.0, rng.range(-1.0, 1.0));
    let b = |rng: &mut Rng| {
        Vector3::new(
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
            rng.range(-1.0, 1.0),
        )
    };
    let (b1, b2) = (b(rng), b(rng));
    Robot::new(
        "random",
        vec![
            Cable::new("1", shift, b1, None),
            Cable::new("2", shift + turn * a2, b2, None),
        ],
        rng.range(1.0, 20.0),
        -Vector3::z(),
        Vector3::zeros(),
    )
    .unwrap()
}

/// `p1` of eq. 26, written out again from the paper for an independent count of its roots.
fn p1(frame: &PlanarFrame, mode: Mode, theta: f64, x: f64, z: f64) -> f64 {
    let [a2x, a2z] = frame.a2;
    let r1 = mode.rotate(theta, frame.b[0]);
    let r2 = mode.rotate(theta, frame.b[1]);
    let (r21x, r21z) = (r2[0] - r1[0], r2[1] - r1[1]);
    (r21x * x + a2x * r1[0]) * z - r21z * x * x
        + (r1[1] * r2[0] - r1[0] * r2[1] + a2x * r21z - a2z * r2[0]) * x
        + r1[0] * (a2x * r2[1] - a2z * r2[0])
}

/// Case 4 on random robots: at most 8 solutions, as many per mode as p1(theta) has sign
/// changes on a fine grid, every one an equilibrium, and the DGP of its lengths finds it.
#[test]
fn position_on_random_robots_is_complete_and_round_trips() {
    let mut rng = Rng(0x5EED_1234_ABCD_0001);
    let mut counts = [0usize; 9];
    for trial in 0..40 {
        let robot = random_robot(&mut rng);
        let frame = PlanarFrame::new(&robot).unwrap();
        // Positions near the anchors too, where most solutions are real.
        let (x, z) = if trial % 2 == 0 {
            (rng.range(-2.0, 8.0), rng.range(1.0, 9.0))
        } else {
            (rng.range(-0.5, 0.5), rng.range(-0.5, 0.5))
        };
        let (sols, fam) = inverse(&robot, &IgpInput::Position { x, z, mode: None }).unwrap();
        assert!(fam.is_empty() && sols.len() <= 8);
        counts[sols.len()] += 1;
        for mode in Mode::BOTH {
            let n = 20_000;
            let f = |k: usize| p1(&frame, mode, TAU * k as f64 / n as f64, x, z);
            let changes = (0..n).filter(|&k| f(k) * f(k + 1) < 0.0).count();
            let found = sols.iter().filter(|s| s.mode == mode).count();
            assert_eq!(found, changes, "trial {trial} mode {mode:?}");
        }
        for (k, s) in sols.iter().enumerate() {
            let id = format!("trial {trial} solution {k}");
            assert!((s.x, s.z) == (x, z));
            assert_equilibrium(&robot, s, &id);
            let with = robot.with_lengths(&s.lengths).unwrap();
            let (dgp, _) = solve(&with, 7).unwrap();
            let back = dgp.iter().any(|d| {
                d.taut == [0, 1]
                    && (d.pose.position - s.pose.position).norm() < 1e-7
                    && d.pose.orientation.angle_to(&s.pose.orientation) < 1e-7
            });
            assert!(back, "{id}: {s:?} not among the DGP's {dgp:#?}");
        }
    }
    println!("solution counts 0..=8: {counts:?}");
    assert!(counts[4] > 0 && counts[8] > 0, "{counts:?}");
}

/// Cases 1-3 on random robots: equilibria everywhere, and the first solution of case 3 is the
/// global minimum of epsilon, against a brute-force scan of the conic p1 = 0 through cases 1
/// and 2.
#[test]
fn orientation_cases_on_random_robots() {
    let mut rng = Rng(0xC0FF_EE00_1357_9BDF);
    for trial in 0..12 {
        let robot = random_robot(&mut rng);
        let mode = if rng.next() < 0.5 { Mode::I } else { Mode::II };
        let theta = rng.range(0.0, TAU);
        let (xd, zd) = (rng.range(-2.0, 8.0), rng.range(1.0, 9.0));
        let input = IgpInput::OrientationTarget {
            mode,
            theta,
            xd,
            zd,
        };
        let (best, _) = inverse(&robot, &input).unwrap();
        assert!(!best.is_empty() && best.len() <= 5, "trial {trial}");
        let eps = |s: &IgpSolution| (s.x - xd).powi(2) + (s.z - zd).powi(2);
        let mut brute = f64::INFINITY;
        for k in 0..=2000 {
            let v = -40.0 + 80.0 * k as f64 / 2000.0;
            let (by_x, _) = inverse(&robot, &IgpInput::OrientationX { mode, theta, x: v }).unwrap();
            let (by_z, _) = inverse(&robot, &IgpInput::OrientationZ { mode, theta, z: v }).unwrap();
            for s in by_x.iter().chain(&by_z) {
                brute = brute.min(eps(s));
            }
            if k % 500 == 0 {
                for s in by_x.iter().chain(&by_z) {
                    assert_equilibrium(&robot, s, &format!("trial {trial} scan"));
                }
            }
        }
        assert!(
            eps(&best[0]) <= brute + 1e-9,
            "trial {trial}: IGP {} > scan {brute}",
            eps(&best[0])
        );
        assert!(brute - eps(&best[0]) < 1e-3, "the scan is fine enough");
        for s in &best {
            assert_equilibrium(&robot, s, &format!("trial {trial} case 3"));
        }
    }
}

/// Round trip at Table I: the lengths of the IGP solution of row 1 (cases 1 and 4) fed to the
/// DGP give back Table I, that pose among the 13 solutions.
#[test]
fn table_one_round_trip_through_the_dgp() {
    let t = tables();
    let robot = robot(&t, "fig4_robot");
    let (dgp, _) = solve(&robot, 0).unwrap();
    for k in [0, 6, 8] {
        let row = &t["table1"]["rows"][k];
        let e = exact_row(&dgp, row);
        let input = IgpInput::Position {
            x: e.x,
            z: e.z,
            mode: Some(e.mode),
        };
        let (sols, _) = inverse(&robot, &input).unwrap();
        let s = sols
            .iter()
            .find(|s| angle_gap(s.theta, e.theta) < 1e-9)
            .unwrap();
        let (back, _) = solve(&robot.with_lengths(&s.lengths).unwrap(), 3).unwrap();
        assert_eq!(back.len(), 13);
        assert!(back.iter().any(|d| d.mode == e.mode
            && (d.x - e.x).hypot(d.z - e.z) < 1e-9
            && angle_gap(d.theta, e.theta) < 1e-9));
    }
}

/// Table II (Fig. 5 robot: B1, B2 and G collinear, a2z = 0): the printed positions give back
/// the printed angles, theta = pi at row 4 included, with lengths 6.5.
#[test]
fn table_two_positions_give_the_angles() {
    let t = tables();
    let robot = robot(&t, "fig5_robot");
    for (k, row) in t["table2"]["rows"].as_array().unwrap().iter().enumerate() {
        let (x, z, theta) = (row_f64(row, 0), row_f64(row, 1), row_f64(row, 2));
        let input = IgpInput::Position {
            x,
            z,
            mode: Some(Mode::I),
        };
        let (sols, _) = inverse(&robot, &input).unwrap();
        let id = format!("Table II row {}", k + 1);
        let hit = sols
            .iter()
            .find(|s| angle_gap(s.theta, theta) < 1e-4)
            .unwrap_or_else(|| panic!("{id}: {sols:?}"));
        assert_row_lengths(hit, 1e-4, &id);
        assert_equilibrium(&robot, hit, &id);
    }
}
