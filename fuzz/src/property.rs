//! What every input must satisfy: the robot constructor, the pose check and the direct problem
//! return a value or a typed error with a one-line message, never panic, and every returned
//! number that describes an equilibrium is finite. Time is bounded: every path has a step
//! budget, and a solve slower than [`SOLVE_BUDGET`] is a finding too.

use cablestatics_core::dgp::{solve, DgpOptions};
use cablestatics_core::RunContext;
use cablestatics_core::{check, Error, Pose, Robot, Tolerances};

use std::time::{Duration, Instant};

use crate::decode::Case;

/// Longest acceptable solve of one input (a generic 4-cable solve takes well under a second; the
/// slowest input found, a 4-cable robot with three attach points collinear with `G`, about 10 s).
pub const SOLVE_BUDGET: Duration = Duration::from_secs(120);

fn assert_one_line(what: &str, message: &str) {
    assert!(
        !message.is_empty() && !message.contains('\n'),
        "{what}: error message {message:?}"
    );
}

fn assert_error(what: &str, e: &Error) {
    // The enum is the typed error; its variants carry the message.
    match e {
        Error::Model(m) => assert_one_line(what, &m.0),
        Error::Pose(m) => assert_one_line(what, &m.0),
        Error::Method(m) => assert_one_line(what, &m.0),
    }
}

fn assert_finite(what: &str, values: &[f64]) {
    assert!(
        values.iter().all(|v| v.is_finite()),
        "{what}: non-finite {values:?}"
    );
}

/// Run the constructor, the check at the decoded pose and the solve (one thread) on `case`.
///
/// # Panics
/// When a property fails: that is the finding.
pub fn exercise(case: &Case) {
    let robot = match Robot::new(
        "fuzz",
        case.cables.clone(),
        case.weight,
        case.gravity,
        case.center_of_mass,
    ) {
        Ok(robot) => robot,
        Err(e) => return assert_one_line("Robot::new", &e.0),
    };
    let tol = Tolerances::default();
    match Pose::new(case.position, case.quaternion) {
        Err(e) => assert_one_line("Pose::new", &e.0),
        Ok(pose) => match check(&robot, &pose, case.taut.as_deref(), &tol) {
            Err(e) => assert_error("check", &e),
            Ok(report) => {
                assert_finite("check: quaternion", &report.pose.quaternion());
            }
        },
    }
    let options = DgpOptions {
        seed: case.seed,
        threads: 1,
        ..DgpOptions::default()
    };
    let start = Instant::now();
    let result = solve(&robot, &options, &RunContext::unbounded());
    assert!(
        start.elapsed() <= SOLVE_BUDGET,
        "solve took {:?}",
        start.elapsed()
    );
    match result {
        Err(e) => assert_error("solve", &e),
        Ok(outcome) => {
            for s in &outcome.solutions {
                let what = format!("solve: taut {:?}", s.taut);
                assert_finite(&what, s.pose.position.as_slice());
                assert_finite(&what, &s.pose.quaternion());
                assert_finite(&what, &s.report.statics.tensions);
                assert_finite(&what, s.report.spatial.eigenvalues());
                assert_finite(&what, &[s.residual]);
                assert!(s.taut.iter().all(|&i| i < robot.n_cables()), "{what}");
                assert!(s.multiplicity >= 1, "{what}");
            }
            for r in &outcome.subsets {
                assert!(r.is_complete(), "solve: counts do not add up: {r:?}");
            }
        }
    }
}
