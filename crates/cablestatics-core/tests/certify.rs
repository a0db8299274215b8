//! Interval arithmetic and the Krawczyk certification of equilibria: enclosure properties checked
//! against exact floating-point error terms, the paper's tables, poses that must not certify, and
//! an independent re-check on robots built around a known equilibrium and on the direct solver's
//! output, with the equilibrium equations re-implemented here.

mod common;

use cablestatics_core::certify::{certify_point, krawczyk, RealSystem};
use cablestatics_core::dgp::{DgpOptions, DgpOutcome};
use cablestatics_core::interval::{next_down, next_up, Interval};
use cablestatics_core::systems::Scaling;
use cablestatics_core::RunContext;
use cablestatics_core::{certify, polish, Cable, Pose, Robot, Tolerances};
use common::*;
use nalgebra::{DMatrix, DVector, Quaternion, UnitQuaternion, Vector3, Vector4};

/// A deterministic pseudo-random stream (splitmix64).
struct Rng(u64);

impl Rng {
    fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    fn unit(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [a, b).
    fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.unit()
    }
    fn vec3(&mut self, s: f64) -> Vector3<f64> {
        Vector3::new(self.range(-s, s), self.range(-s, s), self.range(-s, s))
    }
    /// A float of random sign, mantissa and exponent in [2^lo, 2^hi).
    fn wide(&mut self, lo: i32, hi: i32) -> f64 {
        let e = self.range(lo as f64, hi as f64).floor() as i32;
        let sign = if self.unit() < 0.5 { -1.0 } else { 1.0 };
        sign * (1.0 + self.unit()) * 2f64.powi(e)
    }
    fn interval(&mut self) -> Interval {
        let a = self.wide(-30, 30);
        let kind = self.unit();
        if kind < 0.1 {
            Interval::point(a)
        } else if kind < 0.2 {
            // Straddles zero.
            Interval::new(-a.abs() * self.unit(), a.abs())
        } else {
            let w = a.abs() * 2f64.powi(-(self.range(0.0, 40.0) as i32));
            Interval::new(a, a + w)
        }
    }
    /// Points of an interval: both bounds, the midpoint and random members.
    fn members(&mut self, x: &Interval) -> Vec<f64> {
        let mut v = vec![x.lo, x.hi, x.mid()];
        for _ in 0..5 {
            v.push((x.lo + self.unit() * (x.hi - x.lo)).clamp(x.lo, x.hi));
        }
        v
    }
}

// ---------------------------------------------------------------------------------------------
// Interval arithmetic

/// An exact real number `approx + err`, with `err` exact (error-free transformations).
#[derive(Clone, Copy)]
struct Exact {
    approx: f64,
    err: f64,
}

fn exact_sum(a: f64, b: f64) -> Exact {
    let s = a + b;
    let bb = s - a;
    let err = (a - (s - bb)) + (b - bb);
    Exact { approx: s, err }
}

fn exact_product(a: f64, b: f64) -> Exact {
    let p = a * b;
    Exact {
        approx: p,
        err: a.mul_add(b, -p),
    }
}

/// `a / b = q + rem / b` with `rem = a - q b` exact; only the sign of the error matters.
fn exact_quotient(a: f64, b: f64) -> Exact {
    let q = a / b;
    let rem = (-q).mul_add(b, a);
    Exact {
        approx: q,
        err: rem * b.signum(),
    }
}

/// Whether the exact value lies in `x` (comparisons are exact: a float below `approx` is below
/// `approx + err` because `|err|` is at most half an ulp of `approx`).
fn encloses(x: &Interval, v: Exact) -> bool {
    let above_lo = x.lo < v.approx || (x.lo == v.approx && v.err >= 0.0);
    let below_hi = x.hi > v.approx || (x.hi == v.approx && v.err <= 0.0);
    above_lo && below_hi
}

#[test]
fn next_up_and_next_down_are_neighbours() {
    let mut rng = Rng(1);
    for _ in 0..10_000 {
        let x = rng.wide(-1070, 1020);
        let (u, d) = (next_up(x), next_down(x));
        assert!(d < x && x < u, "{x}");
        // Nothing lies strictly between: the midpoints round back to x or to the neighbour.
        let mid_up = x + (u - x) / 2.0;
        assert!(mid_up == x || mid_up == u);
        assert_eq!(next_down(u), x);
        assert_eq!(next_up(d), x);
    }
}

#[test]
fn arithmetic_encloses_exact_results() {
    let mut rng = Rng(2);
    for _ in 0..4000 {
        let (x, y) = (rng.interval(), rng.interval());
        let (sum, diff, prod) = (x + y, x - y, x * y);
        let sq = x.sqr();
        let quot = y.checked_div(&x);
        assert_eq!(quot.is_none(), x.contains(0.0));
        for a in rng.members(&x) {
            assert!(encloses(&sq, exact_product(a, a)), "{a}^2 not in {sq}");
            assert!((-x).contains(-a));
            for b in rng.members(&y) {
                assert!(encloses(&sum, exact_sum(a, b)), "{a} + {b} not in {sum}");
                assert!(encloses(&diff, exact_sum(a, -b)), "{a} - {b} not in {diff}");
                assert!(
                    encloses(&prod, exact_product(a, b)),
                    "{a} * {b} not in {prod}"
                );
                if let Some(q) = quot {
                    assert!(encloses(&q, exact_quotient(b, a)), "{b} / {a} not in {q}");
                }
                // Scalar operands, both sides.
                assert!(encloses(&(x + b), exact_sum(a, b)));
                assert!(encloses(&(b - x), exact_sum(b, -a)));
                assert!(encloses(&(b * x), exact_product(a, b)));
                if !x.contains(0.0) {
                    assert!(encloses(&(b / x), exact_quotient(b, a)));
                }
            }
        }
        assert!(sq.lo >= 0.0);
    }
}

#[test]
fn set_operations_and_measures() {
    let mut rng = Rng(3);
    for _ in 0..4000 {
        let (x, y) = (rng.interval(), rng.interval());
        let h = x.hull(&y);
        assert!(h.contains_interval(&x) && h.contains_interval(&y));
        assert!(h.lo == x.lo.min(y.lo) && h.hi == x.hi.max(y.hi));
        match x.intersection(&y) {
            Some(i) => {
                assert!(x.contains_interval(&i) && y.contains_interval(&i));
                assert!(i.lo == x.lo.max(y.lo) && i.hi == x.hi.min(y.hi));
            }
            None => assert!(x.hi < y.lo || y.hi < x.lo),
        }
        let m = x.mid();
        assert!(x.contains(m));
        let r = x.rad();
        // mid - rad <= lo and hi <= mid + rad, checked exactly.
        assert!(encloses(&Interval::new(-r, r), exact_sum(x.lo, -m)));
        assert!(encloses(&Interval::new(-r, r), exact_sum(x.hi, -m)));
        assert!(encloses(
            &Interval::new(0.0, x.width()),
            exact_sum(x.hi, -x.lo)
        ));
        assert_eq!(x.mag(), x.lo.abs().max(x.hi.abs()));
        for a in rng.members(&x) {
            assert!(x.contains(a) && a.abs() <= x.mag() && a.abs() >= x.mig());
        }
        let around = Interval::around(m, r);
        assert!(around.contains_interval(&x));
        let inner = Interval::new(x.lo, x.hi);
        assert!(
            !inner.is_subset_interior_of(&x),
            "an interval touches its own bounds"
        );
        assert!(x.is_subset_interior_of(&Interval::new(next_down(x.lo), next_up(x.hi))));
    }
    assert!(Interval::new(0.2, 0.3).is_subset_interior_of(&Interval::new(0.1, 0.4)));
    assert!(!Interval::new(0.2, 0.4).is_subset_interior_of(&Interval::new(0.1, 0.4)));
    assert!(!Interval::new(0.0, 0.5).is_subset_interior_of(&Interval::new(0.1, 0.4)));
}

// ---------------------------------------------------------------------------------------------
// The equilibrium equations, written again here (rotation matrices from nalgebra's quaternions)

/// Scaled real parameters of a system, as plain floats.
#[derive(Clone)]
struct Params {
    anchors: Vec<Vector3<f64>>,
    attach: Vec<Vector3<f64>>,
    rho2: Vec<f64>,
    load: Vector3<f64>,
    chart: Vector4<f64>,
}

impl Params {
    fn of_robot(robot: &Robot, taut: &[usize], chart: Vector4<f64>) -> Params {
        let sc = Scaling::of_robot(robot);
        Params {
            anchors: taut
                .iter()
                .map(|&i| (robot.anchor(i) - sc.center) / sc.length)
                .collect(),
            attach: taut
                .iter()
                .map(|&i| robot.attach_from_g(i) / sc.length)
                .collect(),
            rho2: taut
                .iter()
                .map(|&i| (robot.length(i).unwrap() / sc.length).powi(2))
                .collect(),
            load: robot.gravity(),
            chart,
        }
    }

    fn system(&self) -> RealSystem {
        let a: Vec<[f64; 3]> = self.anchors.iter().map(|v| [v[0], v[1], v[2]]).collect();
        let b: Vec<[f64; 3]> = self.attach.iter().map(|v| [v[0], v[1], v[2]]).collect();
        let c = self.chart;
        let g = self.load;
        RealSystem::new(
            &a,
            &b,
            &self.rho2,
            [g[0], g[1], g[2]],
            [c[0], c[1], c[2], c[3]],
        )
        .unwrap()
    }

    fn dim(&self) -> usize {
        7 + self.anchors.len()
    }

    /// Chart, cable lengths, force, moment about G.
    fn residual(&self, z: &[f64]) -> Vec<f64> {
        let m = self.anchors.len();
        let x = Vector3::new(z[0], z[1], z[2]);
        let e = Vector4::new(z[3], z[4], z[5], z[6]);
        let rot = UnitQuaternion::from_quaternion(Quaternion::new(e[0], e[1], e[2], e[3]));
        let mut out = vec![self.chart.dot(&e) - 1.0];
        let mut force = -self.load;
        let mut moment = Vector3::zeros();
        for i in 0..m {
            let r = rot * self.attach[i];
            let s = x + r - self.anchors[i];
            out.push(s.norm_squared() - self.rho2[i]);
            force += z[7 + i] * s;
            moment += z[7 + i] * r.cross(&s);
        }
        out.extend(force.iter());
        out.extend(moment.iter());
        out
    }

    /// Central-difference Jacobian.
    fn jacobian(&self, z: &[f64]) -> DMatrix<f64> {
        let n = self.dim();
        let h = 1e-7;
        let mut jac = DMatrix::zeros(n, n);
        for j in 0..n {
            let (mut zp, mut zm) = (z.to_vec(), z.to_vec());
            zp[j] += h;
            zm[j] -= h;
            let (fp, fm) = (self.residual(&zp), self.residual(&zm));
            for i in 0..n {
                jac[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
            }
        }
        jac
    }

    fn newton_step(&self, z: &[f64]) -> Vec<f64> {
        let f = DVector::from_vec(self.residual(z));
        let step = self.jacobian(z).lu().solve(&f).expect("nonsingular");
        z.iter().zip(step.iter()).map(|(a, d)| a - d).collect()
    }

    fn rcond(&self, z: &[f64]) -> f64 {
        let sv = self.jacobian(z).singular_values();
        sv.min() / sv.max()
    }
}

/// The scaled point `(x', e, lambda')` of a pose with the chart through its quaternion.
fn scaled_point(robot: &Robot, pose: &Pose, lambda: &[f64]) -> (Vec<f64>, Vector4<f64>) {
    let sc = Scaling::of_robot(robot);
    let q = pose.quaternion();
    let e = Vector4::new(q[0], q[1], q[2], q[3]);
    let chart = e / e.norm_squared();
    let x = (pose.position - sc.center) / sc.length;
    let mut z = vec![x[0], x[1], x[2], e[0], e[1], e[2], e[3]];
    z.extend(lambda.iter().map(|l| l * sc.length / sc.weight));
    (z, chart)
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |a, b| a.max(b.abs()))
}

fn dist(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).fold(0.0, |m, (x, y)| m.max((x - y).abs()))
}

#[test]
fn enclosures_contain_sampled_values_and_derivatives() {
    let mut rng = Rng(4);
    for m in 2..=6 {
        for _ in 0..3 {
            let p = Params {
                anchors: (0..m).map(|_| rng.vec3(1.0)).collect(),
                attach: (0..m).map(|_| rng.vec3(0.5)).collect(),
                rho2: (0..m).map(|_| rng.range(0.5, 2.0)).collect(),
                load: rng.vec3(1.0),
                chart: Vector4::new(rng.range(-1.0, 1.0), 0.3, -0.2, 0.5),
            };
            let sys = p.system();
            let n = p.dim();
            let center: Vec<f64> = (0..n).map(|_| rng.range(-1.0, 1.0)).collect();
            let r = 1e-3;
            let bx: Vec<Interval> = center.iter().map(|&c| Interval::around(c, r)).collect();
            let mut f_enc = vec![Interval::ZERO; n];
            sys.residual_enclosure(&bx, &mut f_enc);
            let j_enc = sys.jacobian_enclosure(&bx);
            for _ in 0..30 {
                let z: Vec<f64> = bx
                    .iter()
                    .map(|b| rng.range(b.lo + 2e-7, b.hi - 2e-7))
                    .collect();
                let f = p.residual(&z);
                let jac = p.jacobian(&z);
                for i in 0..n {
                    let slack = 1e-12 * (1.0 + f[i].abs());
                    assert!(
                        f_enc[i].lo - slack <= f[i] && f[i] <= f_enc[i].hi + slack,
                        "m {m}: F_{i} = {} not in {}",
                        f[i],
                        f_enc[i]
                    );
                    for j in 0..n {
                        let e = j_enc[i * n + j];
                        let v = jac[(i, j)];
                        let slack = 1e-6 * (1.0 + v.abs());
                        assert!(e.lo - slack <= v && v <= e.hi + slack, "m {m}: J_{i}{j}");
                    }
                }
            }
            // The enclosures are tight for a small box (no blow-up of the dependency effect).
            assert!(f_enc.iter().all(|e| e.width() < 1e-1));
        }
    }
}

// ---------------------------------------------------------------------------------------------
// The paper's tables

fn taut_of_row(row: &serde_json::Value, n: usize) -> Vec<usize> {
    (0..n).filter(|&i| row_f64(row, 7 + i) > 0.0).collect()
}

fn polished(robot: &Robot, pose: &Pose, taut: &[usize], id: &str) -> Pose {
    let p = polish(robot, pose, taut, 1e-13, 40);
    assert!(p.residual < 1e-11, "{id}: polish residual {}", p.residual);
    p.pose
}

fn certify_quaternion_rows(table: &str, robot_key: &str, n: usize) {
    let t = tables();
    let robot = robot(&t, robot_key);
    for (k, row) in t[table]["rows"].as_array().unwrap().iter().enumerate() {
        let id = format!("{table} row {}", k + 1);
        let e = [0, 1, 2, 3].map(|i| row_f64(row, i));
        let x = Vector3::new(row_f64(row, 4), row_f64(row, 5), row_f64(row, 6));
        let taut = taut_of_row(row, n);
        let pose = polished(&robot, &Pose::new(x, e).unwrap(), &taut, &id);
        let cert = certify(&robot, &pose, &taut);
        assert!(cert.certified, "{id}: {:?}", cert.reason);
        assert!(
            cert.reason.is_none() && cert.radius > 0.0 && cert.radius <= 1e-4,
            "{id}"
        );
        assert!(cert.contraction < 1.0, "{id}: {}", cert.contraction);
    }
}

#[test]
fn table_three_equilibria_certify() {
    certify_quaternion_rows("table3", "table3_robot", 3);
}

#[test]
fn table_four_equilibria_certify() {
    certify_quaternion_rows("table4", "table4_robot", 4);
}

#[test]
fn table_one_two_cable_equilibria_certify() {
    let t = tables();
    let robot = robot(&t, "fig4_robot");
    for (k, row) in t["table1"]["rows"].as_array().unwrap().iter().enumerate() {
        let id = format!("Table I row {}", k + 1);
        if k == 12 {
            // One taut cable (a family of rotations about the vertical): out of scope.
            let pose = planar_pose("II", 5.0, 5.0, std::f64::consts::FRAC_PI_2);
            let cert = certify(&robot, &pose, &[1]);
            assert!(!cert.certified && cert.reason.unwrap().contains("2 to 6"));
            continue;
        }
        let mode = row_str(row, 0);
        let printed = planar_pose(&mode, row_f64(row, 1), row_f64(row, 2), row_f64(row, 3));
        let pose = polished(&robot, &printed, &[0, 1], &id);
        let cert = certify(&robot, &pose, &[0, 1]);
        assert!(cert.certified, "{id}: {:?}", cert.reason);
        assert!(cert.contraction < 1.0, "{id}");
    }
}

#[test]
fn fig5_equilibria_are_curves_and_do_not_certify() {
    let t = tables();
    let robot = robot(&t, "fig5_robot");
    for (k, row) in t["table2"]["rows"].as_array().unwrap().iter().enumerate() {
        let id = format!("Table II row {}", k + 1);
        let printed = planar_pose("I", row_f64(row, 0), row_f64(row, 1), row_f64(row, 2));
        let pose = polished(&robot, &printed, &[0, 1], &id);
        let cert = certify(&robot, &pose, &[0, 1]);
        assert!(!cert.certified, "{id}: a curve of equilibria was certified");
        let reason = cert.reason.unwrap();
        assert!(reason.contains("singular"), "{id}: {reason}");
        // The rotation about B1B2 really is free: the rotated pose is an equilibrium too.
        let axis = nalgebra::Unit::new_normalize(pose.rotation_matrix() * Vector3::x());
        let turned = Pose {
            position: pose.position,
            orientation: UnitQuaternion::from_axis_angle(&axis, 0.3) * pose.orientation,
        };
        let rep = cablestatics_core::check(&robot, &turned, Some(&[0, 1]), &Tolerances::default());
        assert!(rep.unwrap().statics.relative_residual < 1e-9, "{id}");
    }
}

#[test]
fn poses_far_from_an_equilibrium_do_not_certify() {
    let t = tables();
    let robot = robot(&t, "table3_robot");
    let row = &t["table3"]["rows"][0];
    let e = [0, 1, 2, 3].map(|i| row_f64(row, i));
    let x = Vector3::new(row_f64(row, 4), row_f64(row, 5), row_f64(row, 6));
    let pose = polished(
        &robot,
        &Pose::new(x, e).unwrap(),
        &[0, 1, 2],
        "Table III row 1",
    );
    assert!(certify(&robot, &pose, &[0, 1, 2]).certified);
    let shifted = |dx: Vector3<f64>, angle: f64| Pose {
        position: pose.position + dx,
        orientation: UnitQuaternion::from_axis_angle(&Vector3::y_axis(), angle) * pose.orientation,
    };
    for (dx, angle) in [
        (Vector3::new(1e-2, 0.0, 0.0), 0.0),
        (Vector3::new(0.0, -3e-2, 1e-2), 0.0),
        (Vector3::zeros(), 1e-2),
        (Vector3::new(0.0, 0.0, 0.5), 0.2),
    ] {
        let cert = certify(&robot, &shifted(dx, angle), &[0, 1, 2]);
        assert!(!cert.certified, "{dx:?} {angle}");
        assert!(!cert.reason.unwrap().is_empty());
    }
    // A pose off by much less than the largest box still certifies, with a box that holds it.
    let near = certify(
        &robot,
        &shifted(Vector3::new(3e-7, 0.0, 0.0), 0.0),
        &[0, 1, 2],
    );
    assert!(
        near.certified && near.radius * robot.size() >= 3e-7,
        "{near:?}"
    );
    // Wrong taut sets and robots.
    let wrong = certify(&robot, &pose, &[0, 1]);
    assert!(
        !wrong.certified,
        "cable 3 carries load: not an equilibrium of cables 1 and 2"
    );
    for taut in [&[][..], &[0], &[0, 0, 1], &[0, 1, 7]] {
        let cert = certify(&robot, &pose, taut);
        assert!(!cert.certified && cert.reason.is_some(), "{taut:?}");
    }
    let cables: Vec<Cable> = robot
        .cables()
        .iter()
        .map(|c| Cable::new(c.name.clone(), c.anchor, c.attach, None))
        .collect();
    let no_lengths = Robot::new("r", cables, 10.0, Vector3::z(), Vector3::zeros()).unwrap();
    let cert = certify(&no_lengths, &pose, &[0, 1, 2]);
    assert!(cert.reason.unwrap().contains("length"));
    let seven: Vec<Cable> = (0..7)
        .map(|i| {
            let a = Vector3::new(i as f64, (i * i) as f64, 0.0);
            Cable::new(i.to_string(), a, Vector3::zeros(), Some(5.0))
        })
        .collect();
    let seven = Robot::new("seven", seven, 1.0, Vector3::z(), Vector3::zeros()).unwrap();
    let all: Vec<usize> = (0..7).collect();
    assert!(certify(&seven, &pose, &all)
        .reason
        .unwrap()
        .contains("2 to 6"));
}

// ---------------------------------------------------------------------------------------------
// Independent re-check

/// A random robot built around a known equilibrium with `m` taut cables: pose, attach points,
/// multipliers (either sign) and cable vectors are drawn, the cable vectors are projected onto the
/// moment equation (linear in them), and the load, anchors and lengths are read off the force and
/// cable equations. Returns the robot, the pose and the multipliers.
fn robot_around_equilibrium(m: usize, rng: &mut Rng) -> (Robot, Pose, Vec<f64>) {
    let x = rng.vec3(2.0);
    let q = UnitQuaternion::from_quaternion(Quaternion::new(
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
        rng.range(-1.0, 1.0),
    ));
    let attach: Vec<Vector3<f64>> = (0..m).map(|_| rng.vec3(1.0)).collect();
    let lambda: Vec<f64> = (0..m)
        .map(|_| rng.range(0.2, 1.5) * if rng.unit() < 0.3 { -1.0 } else { 1.0 })
        .collect();
    let r: Vec<Vector3<f64>> = attach.iter().map(|b| q * b).collect();
    let mut s = DVector::from_fn(3 * m, |k, _| {
        if k % 3 == 2 {
            rng.range(2.0, 4.0)
        } else {
            rng.range(-1.0, 1.0)
        }
    });
    // Moment: sum lambda_i r_i x s_i = A s = 0.
    let mut a = DMatrix::zeros(3, 3 * m);
    for i in 0..m {
        a.view_mut((0, 3 * i), (3, 3))
            .copy_from(&(r[i].cross_matrix() * lambda[i]));
    }
    let aat = &a * a.transpose();
    let correction = a.transpose() * aat.lu().solve(&(&a * &s)).unwrap();
    s -= correction;
    let sv: Vec<Vector3<f64>> = (0..m)
        .map(|i| Vector3::new(s[3 * i], s[3 * i + 1], s[3 * i + 2]))
        .collect();
    let load: Vector3<f64> = (0..m).map(|i| lambda[i] * sv[i]).sum();
    let cables = (0..m)
        .map(|i| {
            let anchor = x + r[i] - sv[i];
            Cable::new((i + 1).to_string(), anchor, attach[i], Some(sv[i].norm()))
        })
        .collect();
    let robot = Robot::new("random", cables, load.norm(), load, Vector3::zeros()).unwrap();
    (
        robot,
        Pose {
            position: x,
            orientation: q,
        },
        lambda,
    )
}

/// Everything the re-check asks of a certified point `y` with box radius `r` of `p`: Newton
/// iterates (of the equations written here) from the centre and from points of the box stay in
/// the box, the residual is small all over it, and boxes shifted off the solution do not certify.
fn recheck_box(p: &Params, sys: &RealSystem, y: &[f64], r: f64, rng: &mut Rng, id: &str) {
    let n = p.dim();
    assert!(
        dist(&p.newton_step(y), y) <= r,
        "{id}: Newton leaves the box"
    );
    let lip = p.jacobian(y).abs().column_sum().max();
    for _ in 0..10 {
        let z: Vec<f64> = y.iter().map(|c| c + rng.range(-r, r)).collect();
        assert!(max_abs(&p.residual(&z)) <= 2.0 * lip * r + 1e-12, "{id}");
        assert!(
            dist(&p.newton_step(&z), y) <= r,
            "{id}: Newton from the box leaves it"
        );
    }
    let test = krawczyk(sys, y, r).unwrap();
    assert!(test.certified, "{id}");
    for k in 0..n {
        assert!(test.image[k].is_subset_interior_of(&test.domain[k]));
    }
    for k in [0, 3, 5, n - 1] {
        for sign in [-2.0, 2.0] {
            let mut c = y.to_vec();
            c[k] += sign * r;
            let shifted = krawczyk(sys, &c, r).unwrap();
            assert!(
                !shifted.certified,
                "{id}: a box without the solution certified"
            );
        }
    }
    let c: Vec<f64> = y.iter().map(|v| v + 3.0 * r).collect();
    assert!(!krawczyk(sys, &c, r).unwrap().certified, "{id}");
}

#[test]
fn equilibria_of_robots_built_around_them_certify_and_recheck() {
    let mut rng = Rng(5);
    for m in 3..=6 {
        let (mut negative, mut ill) = (0, 0);
        for trial in 0..10 {
            let id = format!("m {m} trial {trial}");
            let (robot, exact, lambda) = robot_around_equilibrium(m, &mut rng);
            negative += lambda.iter().filter(|l| **l < 0.0).count();
            let taut: Vec<usize> = (0..m).collect();
            // The given pose is off by 1e-9 of the robot's size.
            let off = Pose {
                position: exact.position + rng.vec3(1e-9 * robot.size()),
                orientation: UnitQuaternion::from_scaled_axis(rng.vec3(1e-9)) * exact.orientation,
            };
            let cert = certify(&robot, &off, &taut);
            let (z_exact, chart_exact) = scaled_point(&robot, &exact, &lambda);
            if Params::of_robot(&robot, &taut, chart_exact).rcond(&z_exact) < 1e-7 {
                // Too close to a singular configuration to ask for a proof in double precision.
                ill += 1;
                continue;
            }
            assert!(cert.certified, "{id}: {:?}", cert.reason);
            // The same with the lower-level function, to see the box.
            let st = cablestatics_core::statics(&robot, &off, &taut);
            let (z, chart) = scaled_point(&robot, &off, &st.lambda);
            let p = Params::of_robot(&robot, &taut, chart);
            let sys = RealSystem::of_robot(&robot, &taut, [chart[0], chart[1], chart[2], chart[3]])
                .unwrap();
            let (cert2, y) = certify_point(&sys, &z);
            let same = (cert2.radius - cert.radius).abs() <= 1e-6 * cert.radius;
            assert!(cert2.certified && same, "{id}: {cert:?} {cert2:?}");
            let r = cert2.radius;
            assert!(
                dist(&y[..7], &z[..7]) <= r,
                "{id}: the box does not hold the given pose"
            );
            // The known equilibrium, on the chart, is in the box.
            let (mut star, _) = scaled_point(&robot, &exact, &lambda);
            let e = Vector4::new(star[3], star[4], star[5], star[6]);
            let t = chart.dot(&e);
            for v in &mut star[3..7] {
                *v /= t;
            }
            assert!(max_abs(&p.residual(&star)) < 1e-12, "{id}");
            assert!(
                dist(&star, &y) < r,
                "{id}: the known equilibrium is outside the box"
            );
            recheck_box(&p, &sys, &y, r, &mut rng, &id);
        }
        assert!(negative > 0, "m {m}: no negative multiplier was drawn");
        assert!(
            ill <= 2,
            "m {m}: {ill} of 10 random equilibria nearly singular"
        );
    }
}

#[test]
fn every_nonsingular_equilibrium_of_the_direct_solver_certifies() {
    let mut rng = Rng(6);
    // A random 3-cable robot: anchors near a triangle, a small platform, gravity along +z.
    let cables = (0..3)
        .map(|i| {
            let angle = 2.0 * std::f64::consts::PI * i as f64 / 3.0;
            let anchor = 4.0 * Vector3::new(angle.cos(), angle.sin(), 0.0) + rng.vec3(0.5);
            Cable::new(
                (i + 1).to_string(),
                anchor,
                rng.vec3(1.0),
                Some(rng.range(4.0, 6.0)),
            )
        })
        .collect();
    let robot = Robot::new("random 3", cables, 10.0, Vector3::z(), Vector3::zeros()).unwrap();
    let DgpOutcome {
        solutions: sols, ..
    } = cablestatics_core::dgp::solve(&robot, &DgpOptions::default(), &RunContext::unbounded())
        .unwrap();
    let (mut certified, mut negative) = (0, 0);
    for (k, s) in sols.iter().enumerate() {
        if s.family.is_some() || s.taut.len() < 2 {
            continue;
        }
        let id = format!("solution {k} taut {:?}", s.taut);
        let st = &s.report.statics;
        let (z, chart) = scaled_point(&robot, &s.pose, &st.lambda);
        let p = Params::of_robot(&robot, &s.taut, chart);
        if p.rcond(&z) < 1e-8 {
            continue;
        }
        let cert = certify(&robot, &s.pose, &s.taut);
        assert!(cert.certified, "{id}: {:?}", cert.reason);
        let sys = RealSystem::of_robot(&robot, &s.taut, [chart[0], chart[1], chart[2], chart[3]])
            .unwrap();
        let (_, y) = certify_point(&sys, &z);
        recheck_box(&p, &sys, &y, cert.radius, &mut rng, &id);
        certified += 1;
        if st.lambda.iter().any(|l| *l < 0.0) {
            negative += 1;
        }
    }
    assert!(certified >= 4, "only {certified} equilibria certified");
    assert!(
        negative >= 1,
        "no equilibrium with a pushing cable was checked"
    );
}
