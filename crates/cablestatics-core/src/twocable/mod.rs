//! The paper's 2-2 robot (section IV), solved by its own closed-form method: the paper's frames and
//! operation modes, the direct problem through the degree-12 eliminant of eq. 29, and the inverse
//! problem of section IV-B. It is kept as an independent check of the general solver.

pub mod dgp;
pub mod frame;
pub mod igp;

pub use dgp::{solve, ModeReport, PlanarSolution, TwoCableReport};
pub use frame::{Mode, PlanarFrame};
pub use igp::{inverse, IgpFamily, IgpInput, IgpSolution};
