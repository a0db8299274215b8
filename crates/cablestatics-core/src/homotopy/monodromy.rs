//! Monodromy: all the solutions of a parameterised system at a generic complex parameter point,
//! from one, for any system ([`ParameterPoint`]), and the text form of the start data it gives.
//!
//! From a parameter point `p*` and one known solution of `F(z; p*) = 0`:
//!
//! 1. **Loops.** Draw two random complex parameter points `p1`, `p2`; track every known solution
//!    along the triangle `p* -> p1 -> p2 -> p*`; keep every endpoint that the system accepts as
//!    a solution (a nonsingular point away from the poles) distinct from the known ones.
//! 2. **Stop** when `stable_loops` consecutive loops find nothing new.
//!
//! The seed solutions and the stored start data of each system are in [`crate::start`].

use rand_chacha::rand_core::Rng;
use rand_chacha::ChaCha20Rng;

use super::{
    same_point, track_paths, ParameterHomotopy, ParameterPoint, PathStatus, TrackerOptions,
};
use crate::linalg::{CVector3, C64};
use crate::run::RunContext;

/// A parameter point `p*` and the solutions of its system: the start data of a parameter
/// homotopy ([`crate::start::StartData`] for the m-m system, [`crate::start::IgpStartData`]
/// for the inverse problem).
#[derive(Debug, Clone, PartialEq)]
pub struct StartPoints<P> {
    /// Seed of the generator that produced the data.
    pub seed: u64,
    /// The parameter point `p*`.
    pub params: P,
    /// The solutions of `F(z; p*) = 0`, each with as many entries as the system has unknowns.
    pub solutions: Vec<Vec<C64>>,
}

/// A parameter point that start data can be stored for in the text form of [`start_text`].
pub trait StoredParams: ParameterPoint {
    /// Number of taut cables `m`.
    fn cables(&self) -> usize;
    /// Number of unknowns of the system of `m` cables.
    fn unknowns(m: usize) -> usize;
    /// Number of parameters (entries of [`ParameterPoint::to_flat`]) of the system of `m` cables.
    fn n_params(m: usize) -> usize;
    /// The point of `m` cables from [`ParameterPoint::to_flat`]'s form; `None` if `flat` has the
    /// wrong length.
    fn from_flat_of(m: usize, flat: &[C64]) -> Option<Self>;
}

/// Tuning of [`monodromy_loops`].
#[derive(Debug, Clone, PartialEq)]
pub struct MonodromyOptions {
    /// Stop after this many consecutive loops without a new solution.
    pub stable_loops: usize,
    /// Hard limit on the number of loops.
    pub max_loops: usize,
    /// Path tracker options.
    pub tracker: TrackerOptions,
}

impl Default for MonodromyOptions {
    fn default() -> Self {
        MonodromyOptions {
            stable_loops: 10,
            max_loops: 1000,
            tracker: TrackerOptions::default(),
        }
    }
}

/// What a monodromy computation did ([`crate::start::MonodromyReport`] for the m-m
/// system, [`crate::start::IgpMonodromyReport`] for the inverse problem).
#[derive(Debug, Clone, PartialEq)]
pub struct Monodromy<P> {
    /// The parameter point and the solutions found.
    pub data: StartPoints<P>,
    /// Loops run.
    pub loops: usize,
    /// Number of known solutions after each loop.
    pub history: Vec<usize>,
    /// Paths tracked (all legs).
    pub paths: usize,
    /// Paths that did not end in [`PathStatus::Success`].
    pub unsuccessful_paths: usize,
}

/// Uniform number in `[0, 1)` from 53 random bits.
fn uniform(rng: &mut ChaCha20Rng) -> f64 {
    (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64
}

/// Standard complex normal number (real and imaginary parts of variance 1/2), by Box-Muller.
pub fn complex_normal(rng: &mut ChaCha20Rng) -> C64 {
    let u = 1.0 - uniform(rng);
    let v = uniform(rng);
    C64::from_polar((-u.ln()).sqrt(), std::f64::consts::TAU * v)
}

/// A random complex 3-vector (every entry standard complex normal).
pub fn random_vector3(rng: &mut ChaCha20Rng) -> CVector3 {
    CVector3::new(
        complex_normal(rng),
        complex_normal(rng),
        complex_normal(rng),
    )
}

/// A random complex parameter point for `m` cables of any stored system (every entry standard
/// complex normal).
pub fn random_point<P: StoredParams>(m: usize, rng: &mut ChaCha20Rng) -> P {
    let flat: Vec<C64> = (0..P::n_params(m)).map(|_| complex_normal(rng)).collect();
    P::from_flat_of(m, &flat).expect("length is right by construction")
}

/// Track `points` along `start -> target`; keep the successful endpoints (and, when `last` is
/// false, the ill-conditioned ones too: a random intermediate point has no singular solutions,
/// only badly conditioned ones). Adds the paths tracked and those dropped to `counts`.
fn leg<P: ParameterPoint>(
    start: &P,
    target: &P,
    points: &[Vec<C64>],
    options: &TrackerOptions,
    last: bool,
    counts: &mut (usize, usize),
) -> Vec<Vec<C64>> {
    let h = ParameterHomotopy::new(start.clone(), target.clone());
    let results = track_paths(&h, points, options, &RunContext::unbounded());
    counts.0 += results.len();
    results
        .into_iter()
        .filter_map(|r| {
            let keep =
                r.status == PathStatus::Success || (!last && r.status == PathStatus::Singular);
            if keep {
                Some(r.endpoint)
            } else {
                counts.1 += 1;
                None
            }
        })
        .collect()
}

/// What [`monodromy_loops`] found.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopOutcome {
    /// The solutions at the base point, the seed solution first.
    pub solutions: Vec<Vec<C64>>,
    /// Loops run.
    pub loops: usize,
    /// Number of known solutions after each loop.
    pub history: Vec<usize>,
    /// Paths tracked (all legs).
    pub paths: usize,
    /// Paths that did not end in [`PathStatus::Success`].
    pub unsuccessful_paths: usize,
}

impl LoopOutcome {
    /// The report of a monodromy computation from `seed` at the base point `params`.
    pub fn report<P>(self, seed: u64, params: P) -> Monodromy<P> {
        Monodromy {
            data: StartPoints {
                seed,
                params,
                solutions: self.solutions,
            },
            loops: self.loops,
            history: self.history,
            paths: self.paths,
            unsuccessful_paths: self.unsuccessful_paths,
        }
    }
}

/// Monodromy loops of any parameterised system from one known solution `z0` of `F(.; base)`
/// (the module documentation): each loop goes `base -> p1 -> p2 -> base`
/// through two points drawn by `random`; an endpoint is added if `acceptable` says it is a
/// solution of `F(.; base)` and it is new.
pub fn monodromy_loops<P: ParameterPoint>(
    base: &P,
    z0: Vec<C64>,
    rng: &mut ChaCha20Rng,
    random: &dyn Fn(&mut ChaCha20Rng) -> P,
    acceptable: &dyn Fn(&P, &[C64]) -> bool,
    options: &MonodromyOptions,
) -> LoopOutcome {
    let mut out = LoopOutcome {
        solutions: vec![z0],
        loops: 0,
        history: Vec::new(),
        paths: 0,
        unsuccessful_paths: 0,
    };
    let mut counts = (0, 0);
    let mut quiet = 0;
    while quiet < options.stable_loops && out.loops < options.max_loops {
        out.loops += 1;
        let p1 = random(rng);
        let p2 = random(rng);
        let at1 = leg(
            base,
            &p1,
            &out.solutions,
            &options.tracker,
            false,
            &mut counts,
        );
        let at2 = leg(&p1, &p2, &at1, &options.tracker, false, &mut counts);
        let back = leg(&p2, base, &at2, &options.tracker, true, &mut counts);
        let mut added = 0;
        for z in back {
            if acceptable(base, &z) && !out.solutions.iter().any(|w| same_point(w, &z, 1e-6)) {
                out.solutions.push(z);
                added += 1;
            }
        }
        out.history.push(out.solutions.len());
        quiet = if added == 0 { quiet + 1 } else { 0 };
    }
    out.paths = counts.0;
    out.unsuccessful_paths = counts.1;
    out
}

/// Plain-text form of start data: `#` comment lines (`comment`, one per line), then `m`, `seed`,
/// `params N` followed by N lines `re im`, and `solutions K` followed by the solutions' entries,
/// one `re im` line each, solution after solution. Numbers are printed in shortest round-trip
/// form.
pub fn start_text(
    comment: &[String],
    m: usize,
    seed: u64,
    flat: &[C64],
    solutions: &[Vec<C64>],
) -> String {
    let mut out = String::new();
    for line in comment {
        out.push_str(&format!("# {line}\n"));
    }
    out.push_str(&format!("m {m}\nseed {seed}\nparams {}\n", flat.len()));
    let push = |out: &mut String, v: &C64| out.push_str(&format!("{:e} {:e}\n", v.re, v.im));
    for v in flat {
        push(&mut out, v);
    }
    out.push_str(&format!("solutions {}\n", solutions.len()));
    for z in solutions {
        for v in z {
            push(&mut out, v);
        }
    }
    out
}

/// Parse the form written by [`start_text`]: `(m, seed, params, solutions)`, each solution of
/// `unknowns(m)` entries.
#[allow(clippy::type_complexity)]
pub fn parse_start_text(
    text: &str,
    unknowns: impl Fn(usize) -> usize,
) -> Result<(usize, u64, Vec<C64>, Vec<Vec<C64>>), String> {
    let mut lines = text
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty() && !l.starts_with('#'));
    let mut header = |key: &str| -> Result<u64, String> {
        let line = lines.next().ok_or(format!("missing `{key}`"))?;
        let (k, v) = line.split_once(' ').ok_or(format!("bad line `{line}`"))?;
        if k != key {
            return Err(format!("expected `{key}`, found `{line}`"));
        }
        v.trim()
            .parse()
            .map_err(|_| format!("bad number in `{line}`"))
    };
    let m = header("m")? as usize;
    let seed = header("seed")?;
    let n_params = header("params")? as usize;
    let complex = |lines: &mut dyn Iterator<Item = &str>| -> Result<C64, String> {
        let line = lines.next().ok_or("unexpected end of data")?;
        let mut it = line.split_whitespace().map(str::parse::<f64>);
        match (it.next(), it.next()) {
            (Some(Ok(re)), Some(Ok(im))) => Ok(C64::new(re, im)),
            _ => Err(format!("bad complex number `{line}`")),
        }
    };
    let flat = (0..n_params)
        .map(|_| complex(&mut lines))
        .collect::<Result<Vec<_>, _>>()?;
    let line = lines.next().ok_or("missing `solutions`")?;
    let k: usize = line
        .strip_prefix("solutions ")
        .and_then(|v| v.trim().parse().ok())
        .ok_or(format!("expected `solutions K`, found `{line}`"))?;
    let n = unknowns(m);
    let solutions = (0..k)
        .map(|_| (0..n).map(|_| complex(&mut lines)).collect())
        .collect::<Result<Vec<Vec<C64>>, _>>()?;
    Ok((m, seed, flat, solutions))
}

impl<P: StoredParams> StartPoints<P> {
    /// Number of taut cables.
    pub fn m(&self) -> usize {
        self.params.cables()
    }

    /// Plain-text form (see [`start_text`]).
    pub fn to_text(&self, comment: &[String]) -> String {
        let flat = self.params.to_flat();
        start_text(comment, self.m(), self.seed, &flat, &self.solutions)
    }

    /// Parse the form written by [`StartPoints::to_text`].
    pub fn parse(text: &str) -> Result<StartPoints<P>, String> {
        let (m, seed, flat, solutions) = parse_start_text(text, P::unknowns)?;
        let params = P::from_flat_of(m, &flat).ok_or("wrong number of parameters")?;
        Ok(StartPoints {
            seed,
            params,
            solutions,
        })
    }
}
