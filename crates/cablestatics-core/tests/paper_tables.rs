//! The paper's Tables I-IV from their published poses: tensions to 0.01 and the classes of the
//! reduced Hessian (and the planar variant for the 2-2 robots).

mod common;

use cablestatics_core::{check, check_with_multipliers, Pose, Tolerances};
use common::*;
use nalgebra::Vector3;

fn assert_close(got: f64, want: f64, tol: f64, what: &str) {
    assert!(
        (got - want).abs() <= tol,
        "{what}: got {got}, paper prints {want}"
    );
}

#[test]
fn table_one_fig4_robot() {
    let t = tables();
    let robot = robot(&t, "fig4_robot");
    for (k, row) in t["table1"]["rows"].as_array().unwrap().iter().enumerate() {
        let (gx, gz, theta) = (row_f64(row, 1), row_f64(row, 2), row_f64(row, 3));
        let single = k == 12;
        // Row 13 prints mode "-": it is mode II with theta = pi/2, cable 2 alone taut.
        let mode = if single {
            "II".to_string()
        } else {
            row_str(row, 0)
        };
        let pose = planar_pose(&mode, gx, gz, theta);
        let taut: &[usize] = if single { &[1] } else { &[0, 1] };
        let rep = check(&robot, &pose, Some(taut), &Tolerances::default()).unwrap();
        let id = format!("Table I row {}", k + 1);
        assert_close(rep.statics.tensions[0], row_f64(row, 4), 0.01, &id);
        assert_close(rep.statics.tensions[1], row_f64(row, 5), 0.01, &id);
        assert!(
            rep.equilibrium,
            "{id}: residual {}",
            rep.statics.relative_residual
        );
        assert_eq!(rep.spatial.class.symbol(), row_str(row, 7), "{id} spatial");
        let planar = rep.planar.expect("2-2 configurations are planar").class;
        let expect_planar = if single {
            "<>".to_string()
        } else {
            row_str(row, 6)
        };
        assert_eq!(planar.symbol(), expect_planar, "{id} planar");
        assert_eq!(rep.stable, k == 0, "{id}: only row 1 is stable");
    }
}

/// Row 13 of Table I prints planar `<`. That class appears only if the slack cable 1 is kept as
/// a constraint; with cable 2 alone the planar reduced Hessian is indefinite. Given as taut,
/// cable 1 carries no tension there, but it is not at its length (0.48 short of it): `check`
/// keeps it as a constraint, as the paper did, since the zero-tension rule is for cables at
/// their length.
#[test]
fn table_one_row_13_planar_class_needs_the_slack_cable_as_a_constraint() {
    let t = tables();
    let robot = robot(&t, "fig4_robot");
    let pose = planar_pose("II", 5.0, 5.0, std::f64::consts::FRAC_PI_2);
    let tol = Tolerances::default();
    let auto = check(&robot, &pose, None, &tol).unwrap();
    assert_eq!(auto.statics.taut, vec![1]);
    assert!((auto.distances[0] - 6.02).abs() < 0.005, "cable 1 is slack");
    assert_eq!(auto.planar.unwrap().class.symbol(), "<>");
    let both = check(&robot, &pose, Some(&[0, 1]), &tol).unwrap();
    assert!(both.unloaded.is_empty());
    assert_eq!(both.planar.unwrap().class.symbol(), "<");
    let constrained =
        check_with_multipliers(&robot, &pose, &[0, 1], &both.statics.lambda, &tol).unwrap();
    assert_eq!(constrained.planar.unwrap().class.symbol(), "<");
}

#[test]
fn table_two_fig5_robot() {
    let t = tables();
    let robot = robot(&t, "fig5_robot");
    for (k, row) in t["table2"]["rows"].as_array().unwrap().iter().enumerate() {
        let pose = planar_pose("I", row_f64(row, 0), row_f64(row, 1), row_f64(row, 2));
        let rep = check(&robot, &pose, Some(&[0, 1]), &Tolerances::default()).unwrap();
        let id = format!("Table II row {}", k + 1);
        assert_close(rep.statics.tensions[0], row_f64(row, 3), 0.01, &id);
        assert_close(rep.statics.tensions[1], row_f64(row, 4), 0.01, &id);
        assert_eq!(
            rep.planar.unwrap().class.symbol(),
            row_str(row, 5),
            "{id} planar"
        );
        assert_eq!(rep.spatial.class.symbol(), row_str(row, 6), "{id} spatial");
        // B1, B2 and G are collinear: the rotation about that line is free, so one eigenvalue
        // of the spatial reduced Hessian vanishes at every row.
        let zero = rep
            .spatial
            .eigenvalues()
            .iter()
            .map(|e| e.abs())
            .fold(f64::MAX, f64::min);
        assert!(zero < 1e-9, "{id}: smallest |eigenvalue| {zero}");
    }
}

fn quaternion_rows(table: &str, robot_key: &str, n: usize) {
    let t = tables();
    let robot = robot(&t, robot_key);
    for (k, row) in t[table]["rows"].as_array().unwrap().iter().enumerate() {
        let e = [0, 1, 2, 3].map(|i| row_f64(row, i));
        let x = Vector3::new(row_f64(row, 4), row_f64(row, 5), row_f64(row, 6));
        let pose = Pose::new(x, e).unwrap();
        // Taut cables are found from the lengths (Table IV row 3: cables 2 and 4 are slack).
        let rep = check(&robot, &pose, None, &Tolerances::default()).unwrap();
        let id = format!("{table} row {}", k + 1);
        for i in 0..n {
            assert_close(rep.statics.tensions[i], row_f64(row, 7 + i), 0.01, &id);
        }
        assert_eq!(rep.spatial.class.symbol(), row_str(row, 7 + n), "{id}");
        assert!(rep.equilibrium && rep.feasible, "{id}");
        let expect_taut: Vec<usize> = (0..n).filter(|&i| row_f64(row, 7 + i) > 0.0).collect();
        assert_eq!(rep.statics.taut, expect_taut, "{id} taut set");
    }
}

#[test]
fn table_three_3_3_robot() {
    quaternion_rows("table3", "table3_robot", 3);
}

#[test]
fn table_four_4_4_robot() {
    quaternion_rows("table4", "table4_robot", 4);
}
