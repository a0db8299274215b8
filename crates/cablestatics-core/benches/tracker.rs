//! Path-tracking benchmark: the parameter homotopy from the stored start system to the 3-3 system
//! of the paper's Table III robot (all three cables taut), and to the m-m systems of a Table IV
//! subset. Prints the cost of one evaluation of the 3-3 system and its Jacobian and of one LU
//! factorisation, then, per system, the median time per path over several runs, the accepted and
//! rejected steps per path (mean, median and 90th percentile) and the path statuses.
//!
//! Run with `cargo bench -p cablestatics-core --bench tracker`.
//!
//! `CABLESTATICS_BENCH_AB="spec;spec;..."` compares tracker options instead, in alternating
//! rounds on the same four systems: each spec is `default`, `loose` (the looser step control
//! tried on 2026-12-22: predictor error `1e-2`, at most `0.2`, six corrector iterations) or a list
//! of changes to the default, such as `predictor_error=3e-2,max_contraction=0.5`. Each row gives the
//! median time per path, its ratio to the first spec's, the steps per path and how many paths
//! of a single pass without retries ended at the same point as another (a sign of path jumping).

use std::time::Instant;

use cablestatics_core::homotopy::{PathResult, PathStatus, TrackerOptions};
use cablestatics_core::linalg::C64;
use cablestatics_core::start::stored_start;
use cablestatics_core::systems::{solve_mm, Scaling};
use cablestatics_core::Robot;
use cablestatics_core::RunContext;
use nalgebra::Vector4;
use serde_json::Value;

#[path = "../tests/common/mod.rs"]
mod common;

fn paper_robot(key: &str) -> Robot {
    common::robot(&common::tables(), key)
}

fn chart() -> Vector4<C64> {
    Vector4::new(
        C64::new(0.83, 0.31),
        C64::new(-0.27, 0.52),
        C64::new(0.44, -0.61),
        C64::new(0.12, 0.77),
    )
}

fn run(name: &str, robot: &Robot, taut: &[usize], repeats: usize) {
    let scaling = Scaling::of_robot(robot);
    let target = scaling.params(robot, taut, chart()).unwrap();
    let data = stored_start(taut.len()).unwrap();
    let options = TrackerOptions::default();
    let mut times = Vec::new();
    let mut last = Vec::new();
    for _ in 0..repeats {
        let t0 = Instant::now();
        last = solve_mm(
            &data.params,
            &data.solutions,
            &target,
            &options,
            &RunContext::unbounded(),
        )
        .0;
        times.push(t0.elapsed().as_secs_f64() / last.len() as f64 * 1e6);
    }
    times.sort_by(f64::total_cmp);
    for r in last.iter().filter(|r| !r.is_success()) {
        let size = r.endpoint.iter().map(|v| v.norm()).fold(0.0, f64::max);
        println!(
            "  path not successful: {:?} at 1 - s = {:.3e}, |z| = {size:.3e} {:?}",
            r.status,
            1.0 - r.s,
            r.endpoint
                .iter()
                .map(|v| v.norm() as f32)
                .collect::<Vec<_>>()
        );
    }
    let count = |f: &dyn Fn(&PathStatus) -> bool| last.iter().filter(|r| f(&r.status)).count();
    println!(
        "{name:<22} paths {:>4}  median {:>9.1} us/path (min {:>9.1})  {}  \
         success {} singular {} infinity {} failed {}",
        last.len(),
        times[times.len() / 2],
        times[0],
        step_counts(&last),
        count(&|s| *s == PathStatus::Success),
        count(&|s| *s == PathStatus::Singular),
        count(&|s| *s == PathStatus::AtInfinity),
        count(&|s| matches!(s, PathStatus::Failed(_))),
    );
}

/// The accepted and rejected steps per path of `results`: mean, median and 90th percentile.
fn step_counts(results: &[PathResult]) -> String {
    let summary = |steps: Vec<usize>| {
        let mean = steps.iter().sum::<usize>() as f64 / steps.len().max(1) as f64;
        format!(
            "{mean:>6.1} (median {} p90 {})",
            percentile(&steps, 0.5),
            percentile(&steps, 0.9)
        )
    };
    format!(
        "steps {}  rejected {}",
        summary(results.iter().map(|r| r.steps).collect()),
        summary(results.iter().map(|r| r.rejected).collect())
    )
}

/// The `q`-quantile of `values` (nearest rank: the smallest value with at least a fraction `q`
/// of the values at or below it).
fn percentile(values: &[usize], q: f64) -> usize {
    let mut sorted = values.to_vec();
    sorted.sort_unstable();
    let rank = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len().max(1));
    sorted.get(rank - 1).copied().unwrap_or(0)
}

/// The fastest of 30 timings of 5,000 calls of `f`, in us per call: on a shared machine the
/// minimum is the figure least disturbed by other work.
fn fastest(mut f: impl FnMut()) -> f64 {
    let mut best = f64::INFINITY;
    for _ in 0..30 {
        let t0 = Instant::now();
        for _ in 0..5_000 {
            f();
        }
        best = best.min(t0.elapsed().as_secs_f64() / 5_000.0 * 1e6);
    }
    best
}

/// The cost of one residual, one residual and Jacobian, one LU factorisation and one solve with
/// its factors, for the 2-2 and 3-3 systems of the Table III robot.
fn micro() {
    let t3 = paper_robot("table3_robot");
    let sc = Scaling::of_robot(&t3);
    for taut in [&[0usize, 1][..], &[0, 1, 2]] {
        let tg = sc.params(&t3, taut, chart()).unwrap();
        let d = stored_start(taut.len()).unwrap();
        let z = d.solutions[0].clone();
        let n = z.len();
        let mut out = vec![C64::new(0.0, 0.0); n];
        let mut lu = cablestatics_core::homotopy::Lu::new(n);
        let res = fastest(|| tg.residual(std::hint::black_box(&z), &mut out));
        let jac = fastest(|| {
            tg.residual_and_jacobian(std::hint::black_box(&z), &mut out, lu.matrix_mut())
        });
        let both = fastest(|| {
            tg.residual_and_jacobian(std::hint::black_box(&z), &mut out, lu.matrix_mut());
            std::hint::black_box(lu.factor());
        });
        let mut b = z.clone();
        let solve = fastest(|| lu.solve(std::hint::black_box(&mut b)));
        println!(
            "m={} (n = {n}), fastest of 30 batches: residual {res:.3} us, residual+jacobian \
             {jac:.3} us, LU {:.3} us, solve {solve:.3} us",
            taut.len(),
            both - jac
        );
    }
}

/// Tracker options from a spec of [`ab`].
fn ab_options(spec: &str) -> TrackerOptions {
    let mut o = TrackerOptions::default();
    match spec {
        "default" => return o,
        "loose" => {
            o.predictor_error = 1e-2;
            o.max_predictor_error = 0.2;
            o.max_corrector_iterations = 6;
            return o;
        }
        _ => {}
    }
    for change in spec.split(',') {
        let (key, value) = change
            .split_once('=')
            .unwrap_or_else(|| panic!("{change}: expected key=value"));
        let x: f64 = value
            .parse()
            .unwrap_or_else(|_| panic!("{change}: not a number"));
        match key {
            "predictor_error" => o.predictor_error = x,
            "max_predictor_error" => o.max_predictor_error = x,
            "max_corrector_iterations" => o.max_corrector_iterations = x as usize,
            "max_contraction" => o.max_contraction = x,
            "max_step" => o.max_step = x,
            _ => panic!("{key}: not an option this bench changes"),
        }
    }
    o
}

/// Alternating rounds of every spec on the four systems (see the module documentation).
fn ab(specs: &[&str]) {
    let options: Vec<TrackerOptions> = specs.iter().map(|s| ab_options(s)).collect();
    for (name, key, taut, _) in SYSTEMS {
        let robot = &paper_robot(key);
        let target = Scaling::of_robot(robot)
            .params(robot, taut, chart())
            .unwrap();
        let data = stored_start(taut.len()).unwrap();
        let mut times = vec![Vec::new(); specs.len()];
        let mut last = vec![Vec::new(); specs.len()];
        for _round in 0..7 {
            for (k, o) in options.iter().enumerate() {
                let t0 = Instant::now();
                last[k] = solve_mm(
                    &data.params,
                    &data.solutions,
                    &target,
                    o,
                    &RunContext::unbounded(),
                )
                .0;
                times[k].push(t0.elapsed().as_secs_f64() / last[k].len() as f64 * 1e6);
            }
        }
        let h = cablestatics_core::systems::MmHomotopy::new(data.params, target);
        let mut first = 0.0;
        for (k, spec) in specs.iter().enumerate() {
            times[k].sort_by(f64::total_cmp);
            let median = times[k][times[k].len() / 2];
            if k == 0 {
                first = median;
            }
            let success = last[k].iter().filter(|r| r.is_success()).count();
            let mut tracker = cablestatics_core::homotopy::Tracker::new(&h, options[k].clone());
            let single: Vec<_> = data.solutions.iter().map(|z| tracker.track(z)).collect();
            let clash = cablestatics_core::homotopy::colliding_paths(&single).len();
            println!(
                "{name:<17} {spec:<40} {median:>7.1} us/path  ratio {:.2}  {}  \
                 success {success}/{}  colliding in one pass {clash}",
                median / first,
                step_counts(&last[k]),
                last[k].len(),
            );
        }
    }
}

/// A robot from a JSON file with `anchors`, `attach`, `weight`, `gravity` and `lengths`.
fn json_robot(path: &str) -> Robot {
    let r: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    common::robot_from_value(&r, "json")
}

/// Every taut subset of 2 to `min(n, 6)` cables of `robot`, one run each.
fn all_subsets(robot: &Robot) {
    let n = robot.n_cables();
    for mask in 1u32..(1 << n) {
        let taut: Vec<usize> = (0..n).filter(|&i| mask & (1 << i) != 0).collect();
        if taut.len() < 2 || taut.len() > 6 {
            continue;
        }
        run(&format!("{taut:?}"), robot, &taut, 1);
    }
}

/// Track every path of one subset with the default options; track each failed path again with
/// very careful options and print both outcomes.
fn probe(robot: &Robot, taut: &[usize]) {
    use cablestatics_core::homotopy::Tracker;
    let scaling = Scaling::of_robot(robot);
    let target = scaling.params(robot, taut, chart()).unwrap();
    let data = stored_start(taut.len()).unwrap();
    let h = cablestatics_core::systems::MmHomotopy::new(data.params, target);
    let mut tr = Tracker::new(&h, TrackerOptions::default());
    let mut careful = TrackerOptions::default().careful().careful();
    careful.max_steps = 200_000;
    let mut tc = Tracker::new(&h, careful);
    let only: Option<usize> = std::env::var("CS_PATH").ok().map(|v| v.parse().unwrap());
    for (i, z) in data.solutions.iter().enumerate() {
        if only.is_some_and(|k| k != i) {
            continue;
        }
        let r = tr.track(z);
        if r.is_success() {
            continue;
        }
        if only.is_some() {
            println!("{:?} cond {:e}", r.status, r.condition);
            for v in &r.endpoint {
                println!("  {v}");
            }
            return;
        }
        let c = tc.track(z);
        let size = |z: &[C64]| z.iter().map(|v| v.norm()).fold(0.0, f64::max);
        println!(
            "path {i}: {:?} at 1-s {:.2e} |z| {:.2e} steps {}; careful: {:?} at 1-s {:.2e} |z| {:.2e} steps {} rejected {}",
            r.status, 1.0 - r.s, size(&r.endpoint), r.steps, c.status, 1.0 - c.s, size(&c.endpoint), c.steps, c.rejected
        );
    }
}

/// The benchmark's systems: name, robot of `tables.json`, taut cables and timed runs.
const SYSTEMS: [(&str, &str, &[usize], usize); 4] = [
    ("table3 {1,2,3}", "table3_robot", &[0, 1, 2], 5),
    ("table4 {1,2}", "table4_robot", &[0, 1], 5),
    ("table4 {1,2,3}", "table4_robot", &[0, 1, 2], 3),
    ("table4 {1,2,3,4}", "table4_robot", &[0, 1, 2, 3], 3),
];

fn main() {
    if let (Ok(path), Ok(subset)) = (
        std::env::var("CABLESTATICS_BENCH_ROBOT"),
        std::env::var("CABLESTATICS_BENCH_SUBSET"),
    ) {
        let taut: Vec<usize> = subset.split(',').map(|v| v.parse().unwrap()).collect();
        probe(&json_robot(&path), &taut);
        return;
    }
    // `CABLESTATICS_BENCH_ROBOT=robot.json` tracks every taut subset of that robot instead.
    if let Ok(path) = std::env::var("CABLESTATICS_BENCH_ROBOT") {
        all_subsets(&json_robot(&path));
        return;
    }
    // `cargo bench` passes `--bench`; any other argument is ignored.
    rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build_global()
        .ok();
    if let Ok(specs) = std::env::var("CABLESTATICS_BENCH_AB") {
        ab(&specs.split(';').collect::<Vec<_>>());
        return;
    }
    micro();
    for (name, key, taut, repeats) in SYSTEMS {
        run(name, &paper_robot(key), taut, repeats);
    }
}
