//! The robot's own start system: for every taut subset solved by homotopy, the isolated
//! solutions of its m-m system at one random complex point of **that robot's** parameter space.
//!
//! A robot keeps its geometry (anchors, attach points, centre of mass, gravity) while its winches
//! change the cable lengths, so the parameter space that matters is the robot's own: the squared
//! lengths `rho_i^2` vary, everything else is fixed. Special designs (shared pulleys and eyelets,
//! octahedral layouts, symmetric platforms) are special points of the generic parameter space, and
//! from the generic start solutions most of their paths end at infinity or on degenerate sets. In
//! the robot's own family they do not: its start system holds exactly the isolated solutions of
//! each subset at a generic length vector ([`super::prepare`] computes them), and every later solve
//! tracks only those, from `p_R` to the robot's lengths, changing only the lengths.
//!
//! A start system is tied to a geometry by [`GeometryKey`] and checked against it exactly before
//! use ([`StartSystem::matches`]). Its text form ([`StartSystem::to_text`]) is what the cache
//! and `cablestatics prepare -o FILE` store.

use nalgebra::Vector3;

use crate::homotopy::PathCounts;
use crate::linalg::C64;
use crate::robot::Robot;
use crate::start::StartData;
use crate::systems::mm::MmParams;
use crate::systems::Scaling;

/// Version of the method and of the text form. A start system of another version is not used
/// (a cache recomputes it).
pub const START_SYSTEM_VERSION: u32 = 1;

/// First line of the text form.
const MAGIC: &str = "cablestatics start system";

/// A 64-bit fingerprint of a robot's geometry: the anchors, the attach points relative to `G` and
/// the direction of gravity, in cable order (FNV-1a over the bits of the numbers). Lengths, names
/// and weight do not enter it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct GeometryKey(pub u64);

impl GeometryKey {
    /// The key of `robot`'s geometry.
    pub fn of(robot: &Robot) -> GeometryKey {
        fingerprint(&geometry(robot))
    }

    /// Sixteen lowercase hexadecimal digits.
    pub fn hex(&self) -> String {
        format!("{:016x}", self.0)
    }
}

/// The geometry of `robot` as a flat list of vectors: gravity, then per cable its anchor and its
/// attach point relative to `G`.
fn geometry(robot: &Robot) -> Vec<Vector3<f64>> {
    let mut out = vec![robot.gravity()];
    for i in 0..robot.n_cables() {
        out.push(robot.anchor(i));
        out.push(robot.attach_from_g(i));
    }
    out
}

/// The translation and length unit of a start system: the centroid of the anchors and the
/// larger of the base radius and the platform radius. Unlike [`Scaling::of_robot`] it does not
/// depend on the cable lengths, so one start system serves every length vector.
pub fn geometry_scaling(robot: &Robot) -> Scaling {
    let n = robot.n_cables();
    let center = (0..n).map(|i| robot.anchor(i)).sum::<Vector3<f64>>() / n as f64;
    let base = (0..n)
        .map(|i| (robot.anchor(i) - center).norm())
        .fold(0.0, f64::max);
    let platform = (0..n)
        .map(|i| robot.attach_from_g(i).norm())
        .fold(0.0, f64::max);
    let length = base.max(platform);
    Scaling {
        center,
        length: if length > 0.0 && length.is_finite() {
            length
        } else {
            robot.size()
        },
        weight: robot.weight(),
    }
}

/// Which start solutions a subset's paths start from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum StartKind {
    /// The stored generic start solutions (24, 156, 216, 140 or 40), tracked from a generic
    /// complex parameter point.
    Generic,
    /// The robot's own start system ([`SubsetStart`]), tracked in the lengths only.
    Robot,
    /// The complete solution set of a solve at nearby lengths ([`super::warm`]).
    Warm,
}

impl StartKind {
    /// Short lowercase name: `generic`, `robot` or `warm`.
    pub fn name(&self) -> &'static str {
        match self {
            StartKind::Generic => "generic",
            StartKind::Robot => "robot",
            StartKind::Warm => "warm",
        }
    }
}

/// What preparing one subset's start system did.
#[derive(Debug, Clone, PartialEq)]
pub struct Preparation {
    /// The generic start solutions tracked to `p_R`, by status.
    pub generic: PathCounts,
    /// Distinct regular endpoints of those paths (the seeds of the loops).
    pub seeds: usize,
    /// Monodromy loops run in the lengths.
    pub loops: usize,
    /// Known solutions after each loop.
    pub history: Vec<usize>,
    /// Seeds that no loop reached again (singular or spurious endpoints), left out.
    pub dropped: usize,
    /// Loop paths that did not end at a regular solution.
    pub loop_failures: usize,
    /// Wall time, seconds.
    pub seconds: f64,
}

impl Preparation {
    /// Whether the last loops found nothing new: the count is stable.
    pub fn stable(&self, quiet: usize) -> bool {
        let h = &self.history;
        h.len() >= quiet && h[h.len() - quiet..].iter().all(|&c| c == h[h.len() - 1])
    }
}

/// The start system of one taut subset: the base point `p_R` (the robot's scaled geometry, a
/// random complex chart and random complex squared lengths) and every isolated solution there.
#[derive(Debug, Clone, PartialEq)]
pub struct SubsetStart {
    /// The taut cables (ascending).
    pub taut: Vec<usize>,
    /// `p_R` and its solutions.
    pub start: StartData,
    /// How they were found.
    pub preparation: Preparation,
}

impl SubsetStart {
    /// The target of a solve at the robot's lengths: `p_R` with its squared lengths replaced by
    /// `(rho_i / L)^2`, so that the path moves in the lengths only.
    pub fn target(&self, lengths: &[f64], scale: f64) -> MmParams {
        let mut p = self.start.params;
        for (k, &i) in self.taut.iter().enumerate() {
            p.rho2[k] = C64::new((lengths[i] / scale).powi(2), 0.0);
        }
        p
    }
}

/// A robot's own start system: one [`SubsetStart`] per taut subset solved by homotopy.
#[derive(Debug, Clone, PartialEq)]
pub struct StartSystem {
    /// The key of the geometry it was prepared for.
    pub key: GeometryKey,
    /// Seed of the random choices of the preparation.
    pub seed: u64,
    /// Gravity, then per cable the anchor and the attach point relative to `G`: checked exactly
    /// against a robot before use.
    geometry: Vec<Vector3<f64>>,
    /// Centroid of the anchors and length unit of the scaled systems ([`geometry_scaling`]).
    pub center: Vector3<f64>,
    /// See `center`.
    pub length: f64,
    /// The subsets, in the order of the solve (largest first, then lexicographic).
    pub subsets: Vec<SubsetStart>,
}

impl StartSystem {
    /// A start system for `robot` from its subsets.
    pub fn new(robot: &Robot, seed: u64, subsets: Vec<SubsetStart>) -> StartSystem {
        let scaling = geometry_scaling(robot);
        StartSystem {
            key: GeometryKey::of(robot),
            seed,
            geometry: geometry(robot),
            center: scaling.center,
            length: scaling.length,
            subsets,
        }
    }

    /// Whether it was prepared for exactly `robot`'s geometry (every coordinate equal).
    pub fn matches(&self, robot: &Robot) -> bool {
        let g = geometry(robot);
        g.len() == self.geometry.len()
            && g.iter()
                .zip(&self.geometry)
                .all(|(a, b)| a.iter().zip(b.iter()).all(|(x, y)| x == y))
    }

    /// The scaling of the robot's systems with this start system (the robot's weight).
    pub fn scaling(&self, robot: &Robot) -> Scaling {
        Scaling {
            center: self.center,
            length: self.length,
            weight: robot.weight(),
        }
    }

    /// The start of the subset `taut`, if it has one.
    pub fn subset(&self, taut: &[usize]) -> Option<&SubsetStart> {
        self.subsets.iter().find(|s| s.taut == taut)
    }

    /// Number of cables of the robot.
    pub fn n_cables(&self) -> usize {
        (self.geometry.len() - 1) / 2
    }

    /// Paths a solve tracks: the solutions of every subset.
    pub fn paths(&self) -> usize {
        self.subsets.iter().map(|s| s.start.solutions.len()).sum()
    }

    /// The text form: a header with the version, the key, the seed, the geometry and the
    /// scaling, then per subset its cables, what the preparation did, `p_R` and the solutions.
    /// Numbers are printed in shortest round-trip form, so [`StartSystem::parse`] gives back the
    /// same start system.
    pub fn to_text(&self) -> String {
        let mut out = String::new();
        let line = |out: &mut String, s: String| {
            out.push_str(&s);
            out.push('\n');
        };
        let v3 = |v: &Vector3<f64>| format!("{:e} {:e} {:e}", v[0], v[1], v[2]);
        line(&mut out, format!("{MAGIC} {START_SYSTEM_VERSION}"));
        line(&mut out, format!("key {}", self.key.hex()));
        line(&mut out, format!("seed {}", self.seed));
        line(&mut out, format!("cables {}", self.n_cables()));
        line(&mut out, format!("gravity {}", v3(&self.geometry[0])));
        for i in 0..self.n_cables() {
            line(
                &mut out,
                format!(
                    "cable {} {}",
                    v3(&self.geometry[1 + 2 * i]),
                    v3(&self.geometry[2 + 2 * i])
                ),
            );
        }
        line(
            &mut out,
            format!("scaling {} {:e}", v3(&self.center), self.length),
        );
        line(&mut out, format!("subsets {}", self.subsets.len()));
        for s in &self.subsets {
            let taut: Vec<String> = s.taut.iter().map(|i| i.to_string()).collect();
            line(&mut out, format!("subset {}", taut.join(" ")));
            let p = &s.preparation;
            let g = &p.generic;
            line(
                &mut out,
                format!(
                    "generic {} {} {} {} {} {}",
                    g.paths, g.success, g.singular, g.at_infinity, g.failed, g.untracked
                ),
            );
            let history: Vec<String> = p.history.iter().map(|c| c.to_string()).collect();
            line(
                &mut out,
                format!(
                    "loops {} {} {} {} {:e} history {}",
                    p.seeds,
                    p.loops,
                    p.dropped,
                    p.loop_failures,
                    p.seconds,
                    history.join(" ")
                ),
            );
            let flat = s.start.params.to_flat();
            line(&mut out, format!("params {}", flat.len()));
            let push =
                |out: &mut String, v: &C64| out.push_str(&format!("{:e} {:e}\n", v.re, v.im));
            for v in &flat {
                push(&mut out, v);
            }
            line(&mut out, format!("solutions {}", s.start.solutions.len()));
            for z in &s.start.solutions {
                for v in z {
                    push(&mut out, v);
                }
            }
        }
        line(&mut out, "end".to_string());
        out
    }

    /// Parse the text form of [`StartSystem::to_text`].
    ///
    /// # Errors
    /// A one-line message naming what is wrong: another format or version, a malformed or
    /// truncated line, a key that does not match the stored geometry.
    pub fn parse(text: &str) -> Result<StartSystem, String> {
        let mut lines = Reader {
            lines: text.lines().enumerate(),
        };
        let (n, first) = lines.next()?;
        let version = first
            .strip_prefix(MAGIC)
            .map(str::trim)
            .ok_or(format!("line {n}: not a cablestatics start system"))?;
        if version != START_SYSTEM_VERSION.to_string() {
            return Err(format!(
                "line {n}: start system version {version}, this version of cablestatics reads \
                 version {START_SYSTEM_VERSION}"
            ));
        }
        let num = |n: usize, w: &str| -> Result<f64, String> {
            w.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or(format!("line {n}: bad number `{w}`"))
        };
        let int = |n: usize, w: &str| -> Result<usize, String> {
            w.parse::<usize>()
                .map_err(|_| format!("line {n}: bad count `{w}`"))
        };
        let vecs = |n: usize, w: &[String], k: usize| -> Result<Vec<Vector3<f64>>, String> {
            if w.len() != 3 * k {
                return Err(format!("line {n}: expected {} numbers", 3 * k));
            }
            (0..k)
                .map(|j| {
                    Ok(Vector3::new(
                        num(n, &w[3 * j])?,
                        num(n, &w[3 * j + 1])?,
                        num(n, &w[3 * j + 2])?,
                    ))
                })
                .collect()
        };
        let (n, w) = lines.field("key")?;
        let key = w
            .first()
            .and_then(|h| u64::from_str_radix(h, 16).ok())
            .ok_or(format!("line {n}: bad key"))?;
        let (n, w) = lines.field("seed")?;
        let seed = w
            .first()
            .and_then(|s| s.parse::<u64>().ok())
            .ok_or(format!("line {n}: bad seed"))?;
        let (n, w) = lines.field("cables")?;
        let cables = int(n, w.first().map_or("", String::as_str))?;
        let (n, w) = lines.field("gravity")?;
        let mut geometry = vecs(n, &w, 1)?;
        for _ in 0..cables {
            let (n, w) = lines.field("cable")?;
            geometry.extend(vecs(n, &w, 2)?);
        }
        let (n, w) = lines.field("scaling")?;
        if w.len() != 4 {
            return Err(format!("line {n}: expected 4 numbers"));
        }
        let center = vecs(n, &w[..3], 1)?[0];
        let length = num(n, &w[3])?;
        let (n, w) = lines.field("subsets")?;
        let count = int(n, w.first().map_or("", String::as_str))?;
        let mut subsets = Vec::with_capacity(count);
        for _ in 0..count {
            let (n, w) = lines.field("subset")?;
            let taut = w
                .iter()
                .map(|x| int(n, x))
                .collect::<Result<Vec<usize>, _>>()?;
            let m = taut.len();
            if !(2..=6).contains(&m) || taut.iter().any(|&i| i >= cables) {
                return Err(format!("line {n}: bad subset"));
            }
            let (n, w) = lines.field("generic")?;
            let c = w
                .iter()
                .map(|x| int(n, x))
                .collect::<Result<Vec<usize>, _>>()?;
            if c.len() != 6 {
                return Err(format!("line {n}: expected 6 counts"));
            }
            let generic = PathCounts {
                paths: c[0],
                success: c[1],
                singular: c[2],
                at_infinity: c[3],
                failed: c[4],
                untracked: c[5],
            };
            let (n, w) = lines.field("loops")?;
            if w.len() < 6 || w[5] != "history" {
                return Err(format!("line {n}: malformed loop record"));
            }
            let preparation = Preparation {
                generic,
                seeds: int(n, &w[0])?,
                loops: int(n, &w[1])?,
                dropped: int(n, &w[2])?,
                loop_failures: int(n, &w[3])?,
                seconds: num(n, &w[4])?,
                history: w[6..].iter().map(|x| int(n, x)).collect::<Result<_, _>>()?,
            };
            let (n, w) = lines.field("params")?;
            let k = int(n, w.first().map_or("", String::as_str))?;
            if k != MmParams::n_params(m) {
                return Err(format!("line {n}: wrong number of parameters"));
            }
            let flat = lines.complex(k)?;
            let params = MmParams::from_flat(m, &flat).ok_or("wrong number of parameters")?;
            let (n, w) = lines.field("solutions")?;
            let k = int(n, w.first().map_or("", String::as_str))?;
            let solutions = (0..k)
                .map(|_| lines.complex(7 + m))
                .collect::<Result<Vec<_>, _>>()?;
            subsets.push(SubsetStart {
                taut,
                start: StartData {
                    seed,
                    params,
                    solutions,
                },
                preparation,
            });
        }
        let (n, l) = lines.next()?;
        if l != "end" {
            return Err(format!("line {n}: expected `end`"));
        }
        let out = StartSystem {
            key: GeometryKey(key),
            seed,
            geometry,
            center,
            length,
            subsets,
        };
        if fingerprint(&out.geometry) != out.key {
            return Err("the key does not match the stored geometry".to_string());
        }
        Ok(out)
    }
}

/// The lines of a text form, numbered from 1, trimmed.
struct Reader<'t> {
    lines: std::iter::Enumerate<std::str::Lines<'t>>,
}

impl<'t> Reader<'t> {
    fn next(&mut self) -> Result<(usize, &'t str), String> {
        self.lines
            .next()
            .map(|(n, l)| (n + 1, l.trim()))
            .ok_or("unexpected end of the file".to_string())
    }

    /// The next line, which must start with the word `key`: its number and its other words.
    fn field(&mut self, key: &str) -> Result<(usize, Vec<String>), String> {
        let (n, l) = self.next()?;
        let mut words = l.split_whitespace();
        if words.next() != Some(key) {
            return Err(format!("line {n}: expected `{key}`"));
        }
        Ok((n, words.map(str::to_string).collect()))
    }

    /// The next `count` lines, each a complex number `re im` (finite).
    fn complex(&mut self, count: usize) -> Result<Vec<C64>, String> {
        (0..count)
            .map(|_| {
                let (n, l) = self.next()?;
                let mut it = l.split_whitespace().map(|w| w.parse::<f64>());
                match (it.next(), it.next(), it.next()) {
                    (Some(Ok(a)), Some(Ok(b)), None) if a.is_finite() && b.is_finite() => {
                        Ok(C64::new(a, b))
                    }
                    _ => Err(format!("line {n}: expected a complex number `re im`")),
                }
            })
            .collect()
    }
}

/// FNV-1a over the bits of the number of cables and of every coordinate of `geometry` (as
/// [`geometry`] lists it); `-0.0` counts as `0.0`.
fn fingerprint(geometry: &[Vector3<f64>]) -> GeometryKey {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let mut eat = |x: f64| {
        let bits = if x == 0.0 { 0u64 } else { x.to_bits() };
        for byte in bits.to_le_bytes() {
            h ^= u64::from(byte);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
    };
    eat(((geometry.len() - 1) / 2) as f64);
    for v in geometry {
        v.iter().for_each(|&x| eat(x));
    }
    GeometryKey(h)
}
