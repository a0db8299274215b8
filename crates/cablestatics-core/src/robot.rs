//! The robot model: cables, weight, gravity direction and centre of mass.
//!
//! Conventions (docs/design.md, "Conventions"): anchors `a_i` are in the base frame, attach
//! points `b_i` in the platform frame. The platform frame may have its origin anywhere;
//! `center_of_mass` gives `G` in that frame and the model stores the attach points relative to
//! `G`, so that internally `G` is the platform origin. `gravity` is the unit direction in which
//! the weight acts.
//!
//! **Supported range.** Statics, stability, certification and the closed-form 2-2 method compute
//! in the robot's own units, with squares and higher powers of lengths (the 2-2 eliminant is of
//! degree 12 in them) and squares of stiffnesses (weight over length). [`Robot::new`] therefore
//! accepts coordinates and cable lengths of magnitude at most [`MAX_MAGNITUDE`], cable lengths and
//! the weight of at least [`MIN_MAGNITUDE`], and a robot whose size is at least `MIN_MAGNITUDE`
//! (or zero: a robot with no extent at all has the unit size). A robot from nanometres to
//! kilometres across, written in any unit from nanometres to kilometres, needs `1e-12..1e12`; the
//! first computation to lose its digits (the 2-2 eliminant) does so past `1e30`. Outside the
//! range a one-line [`ModelError`] asks for another unit. A platform whose radius is at most
//! [`POINT_MASS_TOL`] times the robot's size is a point mass: in double precision its orientation
//! is immaterial.

use nalgebra::Vector3;

use crate::error::{model_err, ModelError};

/// One cable: exit point on the base, attach point on the platform, optional length.
#[derive(Debug, Clone, PartialEq)]
pub struct Cable {
    /// Name shown to people (default "1".."n").
    pub name: String,
    /// Exit point `A_i` in the base frame.
    pub anchor: Vector3<f64>,
    /// Attach point `B_i` in the platform frame, as given (before the centre-of-mass shift).
    pub attach: Vector3<f64>,
    /// Cable length `rho_i > 0`, if set.
    pub length: Option<f64>,
}

impl Cable {
    /// A cable with a default-less name.
    pub fn new(
        name: impl Into<String>,
        anchor: Vector3<f64>,
        attach: Vector3<f64>,
        length: Option<f64>,
    ) -> Self {
        Cable {
            name: name.into(),
            anchor,
            attach,
            length,
        }
    }

    /// A test cable named after its anchor, from arrays.
    #[cfg(test)]
    pub(crate) fn at(anchor: [f64; 3], attach: [f64; 3], length: f64) -> Self {
        Cable::new(
            format!("{anchor:?}"),
            Vector3::from(anchor),
            Vector3::from(attach),
            Some(length),
        )
    }
}

/// A crane-type cable robot: a rigid platform hanging from `n` cables under a constant force.
///
/// Build it with [`Robot::new`], which validates everything.
///
/// ```
/// use cablestatics_core::{Cable, Robot};
/// use nalgebra::Vector3;
/// let cables = vec![
///     Cable::new("1", Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 0.0, 0.0), Some(7.5)),
///     Cable::new("2", Vector3::new(10.0, 0.0, 0.0), Vector3::new(0.0, 1.0, 0.0), Some(10.0)),
///     Cable::new("3", Vector3::new(0.0, 12.0, 0.0), Vector3::new(0.0, 0.0, 1.0), Some(9.5)),
/// ];
/// let robot = Robot::new("Table III", cables, 10.0, Vector3::z(), Vector3::zeros()).unwrap();
/// assert_eq!(robot.n_cables(), 3);
/// assert!(Robot::new("bad", vec![], 10.0, Vector3::z(), Vector3::zeros()).is_err());
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Robot {
    name: String,
    cables: Vec<Cable>,
    weight: f64,
    gravity: Vector3<f64>,
    center_of_mass: Vector3<f64>,
    /// Attach points relative to `G`, platform frame.
    attach_g: Vec<Vector3<f64>>,
    length_scale: f64,
    size: f64,
}

/// Largest magnitude of a coordinate, a cable length or the weight that [`Robot::new`] accepts.
pub const MAX_MAGNITUDE: f64 = 1e20;
/// Smallest cable length, weight and non-zero robot size that [`Robot::new`] accepts.
pub const MIN_MAGNITUDE: f64 = 1e-20;
/// A platform whose attach points all lie within this fraction of the robot's size from `G` is a
/// point mass ([`Robot::is_point_mass`]).
pub const POINT_MASS_TOL: f64 = 1e-9;

fn finite3(v: &Vector3<f64>) -> bool {
    v.iter().all(|c| c.is_finite())
}

fn in_range3(v: &Vector3<f64>) -> bool {
    v.iter().all(|c| c.abs() <= MAX_MAGNITUDE)
}

/// A number as people write it: plain for ordinary magnitudes, with an exponent otherwise (Rust
/// prints `1e300` with 301 digits).
pub(crate) fn fmt_num(v: f64) -> String {
    if v == 0.0 || (1e-4..1e16).contains(&v.abs()) {
        format!("{v}")
    } else {
        format!("{v:e}")
    }
}

fn fmt3(v: &Vector3<f64>) -> String {
    format!("[{}, {}, {}]", fmt_num(v[0]), fmt_num(v[1]), fmt_num(v[2]))
}

/// `|v|` without spurious underflow: the plain formula, unless its squares underflow.
pub(crate) fn norm3(v: &Vector3<f64>) -> f64 {
    let n = v.norm();
    if n >= 1e-150 {
        return n;
    }
    let m = v.amax();
    if m == 0.0 {
        0.0
    } else {
        m * (v / m).norm()
    }
}

/// "must be from MIN to MAX (got v)", with the unit to change.
fn range_err(field: &str, v: f64, unit: &str) -> ModelError {
    let advice = if v > MAX_MAGNITUDE {
        "larger"
    } else {
        "smaller"
    };
    model_err(format!(
        "{field} must be from {} to {} (got {}): use a {advice} unit of {unit}",
        fmt_num(MIN_MAGNITUDE),
        fmt_num(MAX_MAGNITUDE),
        fmt_num(v)
    ))
}

/// "coordinates must be at most MAX in magnitude (got [..])".
fn coordinates_err(field: &str, v: &Vector3<f64>) -> ModelError {
    model_err(format!(
        "{field} coordinates must be at most {} in magnitude (got {}): use a larger unit of length",
        fmt_num(MAX_MAGNITUDE),
        fmt3(v)
    ))
}

impl Robot {
    /// Validate and build a robot.
    ///
    /// Errors (one line each, naming the field): no cables; non-finite coordinates; weight not
    /// finite and positive; zero or non-finite gravity; a length not finite and positive; some
    /// cables with a length and some without; two cables with the same name; two cables with the
    /// same anchor and the same attach point (they are one constraint, counted twice); a value
    /// outside the supported range (see the module documentation): a coordinate above
    /// [`MAX_MAGNITUDE`] in magnitude, a length or weight outside `MIN_MAGNITUDE..=MAX_MAGNITUDE`,
    /// a robot smaller than `MIN_MAGNITUDE` but not of zero size. Gravity is a direction: any
    /// non-zero finite vector is normalised, however large or small its components.
    pub fn new(
        name: impl Into<String>,
        cables: Vec<Cable>,
        weight: f64,
        gravity: Vector3<f64>,
        center_of_mass: Vector3<f64>,
    ) -> Result<Robot, ModelError> {
        if cables.is_empty() {
            return Err(model_err("a robot needs at least one cable"));
        }
        if !(weight.is_finite() && weight > 0.0) {
            return Err(model_err(format!(
                "weight must be finite and > 0 (got {})",
                fmt_num(weight)
            )));
        }
        if !(MIN_MAGNITUDE..=MAX_MAGNITUDE).contains(&weight) {
            return Err(range_err("weight", weight, "force"));
        }
        if !finite3(&gravity) {
            return Err(model_err(format!(
                "gravity must be finite (got {})",
                fmt3(&gravity)
            )));
        }
        if gravity.amax() == 0.0 {
            return Err(model_err("gravity must be a non-zero vector"));
        }
        // A direction: the plain normalisation when its squares are representable, else after
        // dividing by the largest component (a unit vector stays bit for bit the same).
        let gnorm = gravity.norm();
        let gravity = if gnorm.is_finite() && gnorm >= 1e-150 {
            gravity / gnorm
        } else {
            let g = gravity / gravity.amax();
            g / g.norm()
        };
        if !finite3(&center_of_mass) {
            return Err(model_err(format!(
                "center_of_mass must be finite (got {})",
                fmt3(&center_of_mass)
            )));
        }
        if !in_range3(&center_of_mass) {
            return Err(coordinates_err("center_of_mass", &center_of_mass));
        }
        for c in &cables {
            if !finite3(&c.anchor) {
                return Err(model_err(format!(
                    "cable \"{}\": anchor must be finite (got {})",
                    c.name,
                    fmt3(&c.anchor)
                )));
            }
            if !finite3(&c.attach) {
                return Err(model_err(format!(
                    "cable \"{}\": attach must be finite (got {})",
                    c.name,
                    fmt3(&c.attach)
                )));
            }
            if !in_range3(&c.anchor) {
                return Err(coordinates_err(
                    &format!("cable \"{}\": anchor", c.name),
                    &c.anchor,
                ));
            }
            if !in_range3(&c.attach) {
                return Err(coordinates_err(
                    &format!("cable \"{}\": attach", c.name),
                    &c.attach,
                ));
            }
            if let Some(l) = c.length {
                if !(l.is_finite() && l > 0.0) {
                    return Err(model_err(format!(
                        "cable \"{}\": length must be finite and > 0 (got {})",
                        c.name,
                        fmt_num(l)
                    )));
                }
                if !(MIN_MAGNITUDE..=MAX_MAGNITUDE).contains(&l) {
                    return Err(range_err(
                        &format!("cable \"{}\": length", c.name),
                        l,
                        "length",
                    ));
                }
            }
        }
        let with_length = cables.iter().filter(|c| c.length.is_some()).count();
        if with_length != 0 && with_length != cables.len() {
            let missing = cables.iter().find(|c| c.length.is_none()).unwrap();
            return Err(model_err(format!(
                "cable \"{}\" has no length while other cables have one: give all or none",
                missing.name
            )));
        }
        for (i, ci) in cables.iter().enumerate() {
            for cj in &cables[i + 1..] {
                if ci.name == cj.name {
                    return Err(model_err(format!(
                        "two cables are named \"{}\": names must be unique",
                        ci.name
                    )));
                }
                if ci.anchor == cj.anchor && ci.attach == cj.attach {
                    return Err(model_err(format!(
                        "cables \"{}\" and \"{}\" have the same anchor and the same attach point",
                        ci.name, cj.name
                    )));
                }
            }
        }
        let attach_g: Vec<Vector3<f64>> =
            cables.iter().map(|c| c.attach - center_of_mass).collect();
        let centroid = cables.iter().map(|c| c.anchor).sum::<Vector3<f64>>() / cables.len() as f64;
        let base_size = cables
            .iter()
            .map(|c| norm3(&(c.anchor - centroid)))
            .fold(0.0, f64::max);
        let platform_radius = attach_g.iter().map(norm3).fold(0.0, f64::max);
        let lengths_max = cables.iter().filter_map(|c| c.length).fold(0.0, f64::max);
        let size = base_size.max(platform_radius).max(lengths_max);
        if size > 0.0 && size < MIN_MAGNITUDE {
            return Err(model_err(format!(
                "the robot is only {} across (anchors and attach points), less than {}: \
                 use a smaller unit of length",
                fmt_num(size),
                fmt_num(MIN_MAGNITUDE)
            )));
        }
        let size = if size > 0.0 { size } else { 1.0 };
        // The platform radius is the natural unit for rotations; a point-mass platform has none,
        // so fall back to the size of the whole robot (with the same threshold as
        // `is_point_mass`: a platform between the two would be a point mass whose rotations are
        // measured in a unit that vanishes).
        let length_scale = if platform_radius > POINT_MASS_TOL * size {
            platform_radius
        } else {
            size
        };
        Ok(Robot {
            name: name.into(),
            cables,
            weight,
            gravity,
            center_of_mass,
            attach_g,
            length_scale,
            size,
        })
    }

    /// A copy with other cable lengths (validated).
    pub fn with_lengths(&self, lengths: &[f64]) -> Result<Robot, ModelError> {
        if lengths.len() != self.cables.len() {
            return Err(model_err(format!(
                "lengths: expected {} values, one per cable (got {})",
                self.cables.len(),
                lengths.len()
            )));
        }
        let cables = self
            .cables
            .iter()
            .zip(lengths)
            .map(|(c, &l)| Cable {
                length: Some(l),
                ..c.clone()
            })
            .collect();
        Robot::new(
            self.name.clone(),
            cables,
            self.weight,
            self.gravity,
            self.center_of_mass,
        )
    }

    /// Robot name.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// The cables, as given.
    pub fn cables(&self) -> &[Cable] {
        &self.cables
    }
    /// Number of cables `n`.
    pub fn n_cables(&self) -> usize {
        self.cables.len()
    }
    /// Weight magnitude `Q > 0`.
    pub fn weight(&self) -> f64 {
        self.weight
    }
    /// Unit direction in which the weight acts.
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }
    /// The applied force `g = Q * gravity`.
    pub fn load(&self) -> Vector3<f64> {
        self.gravity * self.weight
    }
    /// Centre of mass in the platform frame, as given.
    pub fn center_of_mass(&self) -> Vector3<f64> {
        self.center_of_mass
    }
    /// Anchor `a_i`.
    pub fn anchor(&self, i: usize) -> Vector3<f64> {
        self.cables[i].anchor
    }
    /// Attach point relative to `G` in the platform frame (`b_i - center_of_mass`).
    pub fn attach_from_g(&self, i: usize) -> Vector3<f64> {
        self.attach_g[i]
    }
    /// Length `rho_i`, if the robot has lengths.
    pub fn length(&self, i: usize) -> Option<f64> {
        self.cables[i].length
    }
    /// All lengths, if the robot has them.
    pub fn lengths(&self) -> Option<Vec<f64>> {
        self.cables.iter().map(|c| c.length).collect()
    }
    /// Length unit used to make rotations commensurate with translations in the stability test:
    /// the platform radius `max |b_i - G|`, or the robot size for a point-mass platform.
    pub fn length_scale(&self) -> f64 {
        self.length_scale
    }
    /// Whether every attach point is at the centre of mass (within [`POINT_MASS_TOL`] of the
    /// robot's size): a point-mass platform, whose orientation is immaterial.
    pub fn is_point_mass(&self) -> bool {
        self.attach_g
            .iter()
            .all(|b| norm3(b) <= POINT_MASS_TOL * self.size)
    }
    /// Overall size of the robot (base radius, platform radius, longest cable): the unit of the
    /// geometric tolerances.
    pub fn size(&self) -> f64 {
        self.size
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cable(name: &str, a: [f64; 3], b: [f64; 3], l: Option<f64>) -> Cable {
        Cable::new(name, Vector3::from(a), Vector3::from(b), l)
    }

    fn two() -> Vec<Cable> {
        vec![
            cable("1", [0.0, 0.0, 0.0], [-1.0, 0.0, 0.0], Some(6.5)),
            cable("2", [5.0, 0.0, 0.0], [1.0, 0.0, 0.0], Some(6.5)),
        ]
    }

    fn build(cables: Vec<Cable>, w: f64, g: [f64; 3]) -> Result<Robot, ModelError> {
        Robot::new("r", cables, w, Vector3::from(g), Vector3::zeros())
    }

    #[test]
    fn valid_robot_normalises_gravity() {
        let r = build(two(), 10.0, [0.0, 0.0, 2.0]).unwrap();
        assert_eq!(r.gravity(), Vector3::z());
        assert_eq!(r.load(), Vector3::new(0.0, 0.0, 10.0));
        assert_eq!(r.lengths(), Some(vec![6.5, 6.5]));
        assert_eq!(r.length_scale(), 1.0);
    }

    #[test]
    fn rejects_bad_values() {
        let msg = |r: Result<Robot, ModelError>| r.unwrap_err().0;
        assert!(msg(build(two(), 0.0, [0.0, 0.0, 1.0])).contains("weight"));
        assert!(msg(build(two(), f64::NAN, [0.0, 0.0, 1.0])).contains("weight"));
        assert!(msg(build(two(), 1.0, [0.0, 0.0, 0.0])).contains("gravity"));
        let mut c = two();
        c[1].length = Some(-1.0);
        assert!(msg(build(c, 1.0, [0.0, 0.0, 1.0])).contains("cable \"2\": length"));
        let mut c = two();
        c[0].anchor[1] = f64::INFINITY;
        assert!(msg(build(c, 1.0, [0.0, 0.0, 1.0])).contains("cable \"1\": anchor"));
        let mut c = two();
        c[1].length = None;
        assert!(msg(build(c, 1.0, [0.0, 0.0, 1.0])).contains("give all or none"));
        let mut c = two();
        c[1].anchor = c[0].anchor;
        c[1].attach = c[0].attach;
        assert!(msg(build(c, 1.0, [0.0, 0.0, 1.0])).contains("same anchor"));
        let mut c = two();
        c[1].name = "1".into();
        assert!(msg(build(c, 1.0, [0.0, 0.0, 1.0])).contains("named"));
        assert!(msg(build(vec![], 1.0, [0.0, 0.0, 1.0])).contains("at least one"));
    }

    #[test]
    fn center_of_mass_shifts_attach_points() {
        let r = Robot::new("r", two(), 1.0, Vector3::z(), Vector3::new(0.5, 0.0, 0.0)).unwrap();
        assert_eq!(r.attach_from_g(0), Vector3::new(-1.5, 0.0, 0.0));
        assert_eq!(r.cables()[0].attach, Vector3::new(-1.0, 0.0, 0.0));
    }

    #[test]
    fn with_lengths_validates() {
        let r = build(two(), 1.0, [0.0, 0.0, 1.0]).unwrap();
        assert!(r.with_lengths(&[1.0]).is_err());
        assert!(r.with_lengths(&[1.0, 0.0]).is_err());
        assert_eq!(r.with_lengths(&[1.0, 2.0]).unwrap().length(1), Some(2.0));
        let msg = r.with_lengths(&[1.0, 1e300]).unwrap_err().0;
        assert!(
            msg.starts_with("cable \"2\": length must be from 1e-20 to 1e20"),
            "{msg}"
        );
    }

    /// The next float above and below a positive `x` (`f64::next_up` is newer than our MSRV).
    fn above(x: f64) -> f64 {
        f64::from_bits(x.to_bits() + 1)
    }
    fn below(x: f64) -> f64 {
        f64::from_bits(x.to_bits() - 1)
    }

    /// `two()` with every coordinate and length times `unit`.
    fn two_scaled(unit: f64) -> Vec<Cable> {
        two()
            .into_iter()
            .map(|c| Cable {
                anchor: c.anchor * unit,
                attach: c.attach * unit,
                length: c.length.map(|l| l * unit),
                ..c
            })
            .collect()
    }

    #[test]
    fn accepts_the_edges_of_the_supported_range() {
        let g = [0.0, 0.0, 1.0];
        for w in [MIN_MAGNITUDE, MAX_MAGNITUDE] {
            assert_eq!(build(two(), w, g).unwrap().weight(), w);
        }
        let r = build(two_scaled(1e19), MAX_MAGNITUDE, g).unwrap();
        assert_eq!(r.size(), 6.5e19);
        let mut c = two();
        c[0].length = Some(MAX_MAGNITUDE);
        c[1].length = Some(MIN_MAGNITUDE);
        c[0].anchor = Vector3::new(-MAX_MAGNITUDE, MAX_MAGNITUDE, -MAX_MAGNITUDE);
        assert!(build(c, 1.0, g).is_ok());
        let mut c = two_scaled(MIN_MAGNITUDE / 6.5);
        c[0].length = Some(MIN_MAGNITUDE);
        c[1].length = Some(MIN_MAGNITUDE);
        assert!(build(c, 1.0, g).is_ok());
        // Tiny coordinates are fine: only the robot as a whole has a smallest size.
        let mut c = two();
        c[0].attach = Vector3::new(5e-324, -1e-300, 0.0);
        assert!(build(c, 1.0, g).is_ok());
        // A robot without lengths whose size is exactly the smallest, or zero (unit size).
        let one = |b: [f64; 3]| vec![cable("1", [0.0, 0.0, 1.0], b, None)];
        assert!(build(one([MIN_MAGNITUDE, 0.0, 0.0]), 1.0, g).is_ok());
        assert_eq!(build(one([0.0; 3]), 1.0, g).unwrap().size(), 1.0);
    }

    #[test]
    fn rejects_values_outside_the_supported_range() {
        let msg = |r: Result<Robot, ModelError>| r.unwrap_err().0;
        let g = [0.0, 0.0, 1.0];
        let mut far = two();
        far[1].anchor[0] = 2e20;
        let cases: Vec<(Result<Robot, ModelError>, &str)> = vec![
            (build(two(), above(MAX_MAGNITUDE), g), "weight must be from 1e-20 to 1e20 (got 1.0000000000000002e20): use a larger unit of force"),
            (build(two(), f64::MAX, g), "weight must be from 1e-20 to 1e20 (got 1.7976931348623157e308)"),
            (build(two(), below(MIN_MAGNITUDE), g), "weight must be from 1e-20 to 1e20 (got 9.999999999999998e-21): use a smaller unit of force"),
            (build(two(), 5e-324, g), "weight must be from 1e-20 to 1e20 (got 5e-324)"),
            (build(two_scaled(1e300), 1.0, g), "cable \"1\": attach coordinates must be at most 1e20 in magnitude (got [-1e300, 0, 0]): use a larger unit of length"),
            (build(two_scaled(1e-300), 1.0, g), "cable \"1\": length must be from 1e-20 to 1e20 (got 6.5e-300): use a smaller unit of length"),
            (build(far, 1.0, g), "cable \"2\": anchor coordinates must be at most 1e20 in magnitude (got [2e20, 0, 0])"),
            (Robot::new("r", two(), 1.0, Vector3::z(), Vector3::new(0.0, -1e21, 0.0)), "center_of_mass coordinates must be at most 1e20 in magnitude (got [0, -1e21, 0])"),
            (build(vec![cable("1", [0.0; 3], [0.0, 0.0, 1e-21], None)], 1.0, g), "the robot is only 1e-21 across"),
        ];
        for (result, expected) in cases {
            let m = msg(result);
            assert!(m.starts_with(expected), "{m}");
            assert!(!m.contains('\n') && m.len() < 200, "{m}");
        }
        let mut c = two();
        c[1].length = Some(above(MAX_MAGNITUDE));
        assert!(msg(build(c, 1.0, g)).starts_with("cable \"2\": length must be from"));
        let mut c = two();
        c[0].length = Some(below(MIN_MAGNITUDE));
        assert!(msg(build(c, 1.0, g)).starts_with("cable \"1\": length must be from"));
        let mut c = two();
        c[0].attach[2] = above(MAX_MAGNITUDE);
        assert!(msg(build(c, 1.0, g)).starts_with("cable \"1\": attach coordinates"));
    }

    #[test]
    fn gravity_is_a_direction_of_any_scale() {
        for g in [
            [0.0, 0.0, 1e300],
            [0.0, 0.0, 5e-324],
            [0.0, 3e-200, 4e-200],
            [f64::MAX; 3],
        ] {
            let r = build(two(), 1.0, g).unwrap();
            let k = r.gravity();
            assert!((k.norm() - 1.0).abs() < 1e-15, "{g:?}: {k}");
            let g = Vector3::from(g);
            assert!((k - g / g.amax() / (g / g.amax()).norm()).amax() < 1e-15);
        }
        // A unit vector is kept bit for bit.
        let k = [0.36, -0.48, 0.8];
        let plain = Vector3::from(k) / Vector3::from(k).norm();
        assert_eq!(build(two(), 1.0, k).unwrap().gravity(), plain);
    }

    #[test]
    fn a_platform_far_smaller_than_the_robot_is_a_point_mass() {
        let with_platform = |radius: f64| {
            let mut c = two();
            c[0].attach = Vector3::new(-radius, 0.0, 0.0);
            c[1].attach = Vector3::new(radius, 0.0, 0.0);
            build(c, 1.0, [0.0, 0.0, 1.0]).unwrap()
        };
        // Size 6.5 (the cables); the point-mass limit is 6.5e-9.
        for radius in [6e-9, 1e-10, 1e-11, 1e-200, 0.0] {
            let r = with_platform(radius);
            assert!(r.is_point_mass(), "{radius}");
            assert_eq!(r.length_scale(), r.size(), "{radius}");
        }
        let r = with_platform(7e-9);
        assert!(!r.is_point_mass());
        assert_eq!(r.length_scale(), 7e-9);
    }
}
