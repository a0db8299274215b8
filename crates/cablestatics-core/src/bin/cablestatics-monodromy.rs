//! Generate the stored start system of the m-m parameter homotopy (or, with `--igp`, of the
//! inverse problem) by monodromy.
//!
//! ```text
//! cargo run --release -p cablestatics-core --bin cablestatics-monodromy -- \
//!     --m 3 --seed 1 --out crates/cablestatics-core/data/start_m3.txt
//! cargo run --release -p cablestatics-core --bin cablestatics-monodromy -- \
//!     --igp --m 4 --seed 1 --out crates/cablestatics-core/data/igp_start_m4.txt
//! ```
//!
//! Options: `--m M` (2..=6, or 3..=5 with `--igp`; required), `--seed S` (default 1), `--out
//! FILE` (default: print a summary only), `--stable-loops K` (default 10), `--igp` (the inverse
//! problem with the position of `G` assigned, see `cablestatics_core::igp`). The summary goes to
//! standard error; the exit code is 1 when the count differs from the generic number of
//! solutions (not checked with `--igp --discover`, which only reports the count).

use std::process::ExitCode;
use std::time::Instant;

use cablestatics_core::homotopy::monodromy::{Monodromy, MonodromyOptions, StoredParams};
use cablestatics_core::start::{generic_count, igp_generic_count, igp_monodromy, monodromy};

struct Args {
    m: usize,
    seed: u64,
    out: Option<String>,
    stable_loops: usize,
    igp: bool,
    discover: bool,
}

/// The text form of start data, given its comment lines.
type ToText = dyn Fn(&[String]) -> String;

/// What one run found, whichever system it was.
struct Found {
    count: usize,
    loops: usize,
    paths: usize,
    unsuccessful: usize,
    history: Vec<usize>,
    /// The start data in their text form, given the comment lines.
    text: Box<ToText>,
}

impl Found {
    fn of<P: StoredParams + 'static>(report: Monodromy<P>) -> Found {
        let data = report.data;
        Found {
            count: data.solutions.len(),
            loops: report.loops,
            paths: report.paths,
            unsuccessful: report.unsuccessful_paths,
            history: report.history,
            text: Box::new(move |comment| data.to_text(comment)),
        }
    }
}

fn parse_args() -> Result<Args, String> {
    let mut args = Args {
        m: 0,
        seed: 1,
        out: None,
        stable_loops: 10,
        igp: false,
        discover: false,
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
            "--igp" => args.igp = true,
            "--discover" => args.discover = true,
            other => return Err(format!("unknown option {other}")),
        }
    }
    if args.igp && !(3..=5).contains(&args.m) {
        return Err("--m must be 3..=5 with --igp".into());
    }
    if !args.igp && !(2..=6).contains(&args.m) {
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
    let found = if args.igp {
        Found::of(igp_monodromy(args.m, args.seed, &options))
    } else {
        Found::of(monodromy(args.m, args.seed, &options))
    };
    let seconds = t0.elapsed().as_secs_f64();
    let count = found.count;
    let expected = if args.igp {
        igp_generic_count(args.m).unwrap_or(0)
    } else {
        generic_count(args.m).unwrap_or(0)
    };
    eprintln!(
        "{} m = {}, seed = {}: {count} solutions (generic {expected}) after {} loops, {} paths \
         ({} unsuccessful), {seconds:.2} s, {:.1} us per path",
        if args.igp { "IGP" } else { "m-m" },
        args.m,
        args.seed,
        found.loops,
        found.paths,
        found.unsuccessful,
        1e6 * seconds / found.paths.max(1) as f64
    );
    eprintln!("history: {:?}", found.history);
    if let Some(path) = &args.out {
        let comment = if args.igp {
            vec![
                format!(
                    "Start system of the inverse problem (position of G assigned), m = {}: a \
                     generic complex",
                    args.m
                ),
                "parameter point p* and all the solutions at p*, computed by monodromy."
                    .to_string(),
                format!(
                    "Regenerate: cargo run --release -p cablestatics-core --bin \
                     cablestatics-monodromy -- --igp --m {} --seed {} --out {path}",
                    args.m, args.seed
                ),
                format!(
                    "Parameters: offsets d_i = x - a_i (3m), attach (3m), load (3), chart (4), \
                     conditions (4(m-3)). Unknowns: e (4), lambda (m). {} loops, {} stable.",
                    found.loops, args.stable_loops
                ),
            ]
        } else {
            vec![
                format!(
                    "Start system of the m-m equilibrium problem, m = {}: a generic complex \
                     parameter",
                    args.m
                ),
                "point p* and all the solutions of F(z; p*) = 0, computed by monodromy."
                    .to_string(),
                format!(
                    "Regenerate: cargo run --release -p cablestatics-core --bin \
                     cablestatics-monodromy -- --m {} --seed {} --out {path}",
                    args.m, args.seed
                ),
                format!(
                    "Parameters: anchors (3m), attach (3m), rho^2 (m), load (3), chart (4). \
                     Unknowns: x (3), e (4), lambda (m). {} loops, {} stable.",
                    found.loops, args.stable_loops
                ),
            ]
        };
        if let Err(e) = std::fs::write(path, (found.text)(&comment)) {
            eprintln!("cablestatics-monodromy: cannot write {path}: {e}");
            return ExitCode::from(2);
        }
    }
    if args.discover {
        return ExitCode::SUCCESS;
    }
    if count == expected {
        ExitCode::SUCCESS
    } else {
        ExitCode::FAILURE
    }
}
