//! Generate the stored start system of the m-m parameter homotopy by monodromy.
//!
//! ```text
//! cargo run --release -p cablestatics-core --bin cablestatics-monodromy -- \
//!     --m 3 --seed 1 --out crates/cablestatics-core/data/start_m3.txt
//! ```
//!
//! Options: `--m M` (2..=6, required), `--seed S` (default 1), `--out FILE` (default: print a
//! summary only), `--stable-loops K` (default 10). The summary goes to standard error; the exit
//! code is 1 when the count differs from the generic number of solutions.

use std::process::ExitCode;
use std::time::Instant;

use cablestatics_core::homotopy::monodromy::{generic_count, monodromy, MonodromyOptions};

struct Args {
    m: usize,
    seed: u64,
    out: Option<String>,
    stable_loops: usize,
}

fn parse_args() -> Result<Args, String> {
    let mut args = Args {
        m: 0,
        seed: 1,
        out: None,
        stable_loops: 10,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = || it.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--m" => args.m = value()?.parse().map_err(|_| "--m: not a number")?,
            "--seed" => args.seed = value()?.parse().map_err(|_| "--seed: not a number")?,
            "--out" => args.out = Some(value()?),
            "--stable-loops" => {
                args.stable_loops = value()?
                    .parse()
                    .map_err(|_| "--stable-loops: not a number")?
            }
            other => return Err(format!("unknown option {other}")),
        }
    }
    if !(2..=6).contains(&args.m) {
        return Err("--m must be 2..=6".into());
    }
    Ok(args)
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("cablestatics-monodromy: {e}");
            return ExitCode::from(2);
        }
    };
    let options = MonodromyOptions {
        stable_loops: args.stable_loops,
        ..MonodromyOptions::default()
    };
    let t0 = Instant::now();
    let report = monodromy(args.m, args.seed, &options);
    let seconds = t0.elapsed().as_secs_f64();
    let count = report.data.solutions.len();
    let expected = generic_count(args.m).unwrap_or(0);
    eprintln!(
        "m = {}, seed = {}: {count} solutions (generic {expected}) after {} loops, {} paths \
         ({} unsuccessful), {seconds:.2} s, {:.1} us per path",
        args.m,
        args.seed,
        report.loops,
        report.paths,
        report.unsuccessful_paths,
        1e6 * seconds / report.paths.max(1) as f64
    );
    eprintln!("history: {:?}", report.history);
    if let Some(path) = &args.out {
        let comment = vec![
            format!(
                "Start system of the m-m equilibrium problem, m = {}: a generic complex parameter",
                args.m
            ),
            "point p* and all the solutions of F(z; p*) = 0, computed by monodromy.".to_string(),
            format!(
                "Regenerate: cargo run --release -p cablestatics-core --bin \
                 cablestatics-monodromy -- --m {} --seed {} --out {path}",
                args.m, args.seed
            ),
            format!(
                "Parameters: anchors (3m), attach (3m), rho^2 (m), load (3), chart (4). \
                 Unknowns: x (3), e (4), lambda (m). {} loops, {} stable.",
                report.loops, args.stable_loops
            ),
        ];
        if let Err(e) = std::fs::write(path, report.data.to_text(&comment)) {
            eprintln!("cablestatics-monodromy: cannot write {path}: {e}");
            return ExitCode::from(2);
        }
    }
    if count == expected {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
