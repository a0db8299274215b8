//! The robot model: cables, weight, gravity direction and centre of mass.
//!
//! Conventions (DESIGN.md section 1): anchors `a_i` are in the base frame, attach points `b_i` in
//! the platform frame. The platform frame may have its origin anywhere; `center_of_mass` gives `G`
//! in that frame and the model stores the attach points relative to `G`, so that internally `G`
//! is the platform origin. `gravity` is the unit direction in which the weight acts.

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

fn finite3(v: &Vector3<f64>) -> bool {
    v.iter().all(|c| c.is_finite())
}

fn fmt3(v: &Vector3<f64>) -> String {
    format!("[{}, {}, {}]", v[0], v[1], v[2])
}

impl Robot {
    /// Validate and build a robot.
    ///
    /// Errors (one line each, naming the field): no cables; non-finite coordinates; weight not
    /// finite and positive; zero or non-finite gravity; a length not finite and positive; some
    /// cables with a length and some without; two cables with the same name; two cables with the
    /// same anchor and the same attach point (they are one constraint, counted twice).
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
                "weight must be finite and > 0 (got {weight})"
            )));
        }
        if !finite3(&gravity) {
            return Err(model_err(format!(
                "gravity must be finite (got {})",
                fmt3(&gravity)
            )));
        }
        let gnorm = gravity.norm();
        if gnorm == 0.0 || !gnorm.is_finite() {
            return Err(model_err("gravity must be a non-zero vector"));
        }
        if !finite3(&center_of_mass) {
            return Err(model_err(format!(
                "center_of_mass must be finite (got {})",
                fmt3(&center_of_mass)
            )));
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
            if let Some(l) = c.length {
                if !(l.is_finite() && l > 0.0) {
                    return Err(model_err(format!(
                        "cable \"{}\": length must be finite and > 0 (got {l})",
                        c.name
                    )));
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
            .map(|c| (c.anchor - centroid).norm())
            .fold(0.0, f64::max);
        let platform_radius = attach_g.iter().map(|b| b.norm()).fold(0.0, f64::max);
        let lengths_max = cables.iter().filter_map(|c| c.length).fold(0.0, f64::max);
        let size = base_size.max(platform_radius).max(lengths_max);
        let size = if size > 0.0 { size } else { 1.0 };
        // The platform radius is the natural unit for rotations; a point-mass platform has none,
        // so fall back to the size of the whole robot.
        let length_scale = if platform_radius > 1e-12 * size {
            platform_radius
        } else {
            size
        };
        Ok(Robot {
            name: name.into(),
            cables,
            weight,
            gravity: gravity / gnorm,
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
    /// Whether every attach point is at the centre of mass (within `1e-9` of the robot's size): a
    /// point-mass platform, whose orientation is immaterial.
    pub fn is_point_mass(&self) -> bool {
        self.attach_g.iter().all(|b| b.norm() <= 1e-9 * self.size)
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
    }
}
