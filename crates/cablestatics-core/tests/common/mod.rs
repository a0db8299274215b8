//! Shared helpers of the integration tests: the paper's robots and rows, read from the
//! transcription of its tables that the Python package ships,
//! `python/cablestatics/data/paper_tables.json` at the repository root.

#![allow(dead_code)]

use cablestatics_core::dgp::DgpOutcome;
use cablestatics_core::{Cable, Pose, Robot};
use nalgebra::{Matrix3, Vector3};
use serde_json::Value;

pub fn tables() -> Value {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../python/cablestatics/data/paper_tables.json"
    );
    serde_json::from_str(&std::fs::read_to_string(path).expect("paper tables")).unwrap()
}

fn v3(v: &Value) -> Vector3<f64> {
    Vector3::new(
        v[0].as_f64().unwrap(),
        v[1].as_f64().unwrap(),
        v[2].as_f64().unwrap(),
    )
}

/// One of the paper's robots (`fig4_robot`, `fig5_robot`, `table3_robot`, `table4_robot`):
/// gravity along +z and Q = 10, as in the paper.
pub fn robot(t: &Value, key: &str) -> Robot {
    robot_from_value(&t[key], key)
}

/// A robot from JSON with `anchors`, `attach`, `lengths`, `weight` and, optionally, `gravity`
/// (default +z, as in the paper).
pub fn robot_from_value(r: &Value, name: &str) -> Robot {
    let n = r["anchors"].as_array().unwrap().len();
    let cables = (0..n)
        .map(|i| {
            Cable::new(
                (i + 1).to_string(),
                v3(&r["anchors"][i]),
                v3(&r["attach"][i]),
                Some(r["lengths"][i].as_f64().unwrap()),
            )
        })
        .collect();
    let gravity = if r["gravity"].is_array() {
        v3(&r["gravity"])
    } else {
        Vector3::z()
    };
    Robot::new(
        name,
        cables,
        r["weight"].as_f64().unwrap(),
        gravity,
        Vector3::zeros(),
    )
    .unwrap()
}

pub fn mode_matrix(mode: &str, theta: f64) -> Matrix3<f64> {
    let (s, c) = theta.sin_cos();
    match mode {
        "I" => Matrix3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c),
        _ => Matrix3::new(c, 0.0, s, 0.0, -1.0, 0.0, s, 0.0, -c),
    }
}

/// Pose of a Table I/II row: G = (x, 0, z) and the mode's rotation.
pub fn planar_pose(mode: &str, gx: f64, gz: f64, theta: f64) -> Pose {
    Pose::from_matrix(Vector3::new(gx, 0.0, gz), &mode_matrix(mode, theta)).unwrap()
}

pub fn row_f64(row: &Value, i: usize) -> f64 {
    row[i].as_f64().unwrap()
}

pub fn row_str(row: &Value, i: usize) -> String {
    row[i].as_str().unwrap().to_string()
}

/// The real equilibria of an outcome: position, Euler parameters (sign fixed) and taut set.
pub fn poses(out: &DgpOutcome) -> Vec<([f64; 7], Vec<usize>)> {
    out.solutions
        .iter()
        .filter(|s| s.family.is_none())
        .map(|s| {
            // The sign of the first component clear of zero (largest-magnitude ties make the
            // largest one an unstable choice).
            let mut e = s.pose.euler_parameters();
            let size = e.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
            let k = (0..4).find(|&i| e[i].abs() > 1e-6 * size).unwrap_or(0);
            if e[k] < 0.0 {
                e = e.map(|v| -v);
            }
            let x = s.pose.position;
            ([x[0], x[1], x[2], e[0], e[1], e[2], e[3]], s.taut.clone())
        })
        .collect()
}

/// Every real equilibrium of `a` is one of `b`, and the other way round.
pub fn assert_same_equilibria(a: &DgpOutcome, b: &DgpOutcome) {
    let (pa, pb) = (poses(a), poses(b));
    assert_eq!(pa.len(), pb.len(), "{pa:?}\n{pb:?}");
    for (x, taut) in &pa {
        let found = pb.iter().any(|(y, t)| {
            t == taut
                && x.iter()
                    .zip(y)
                    .all(|(u, v)| (u - v).abs() < 1e-6 * (1.0 + u.abs()))
        });
        assert!(found, "{x:?} {taut:?} missing from {pb:?}");
    }
}
