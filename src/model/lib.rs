//! # piezowing-model
//!
//! The physics and numerics of S. Mukherjee and R. Ganguli, *Piezoelectrically actuated insect
//! scale flapping wing*, as pure functions over plain SI data: no files, no plots, no command
//! line, so the same code runs natively and in the book's WebAssembly explorer.
//!
//! | module | paper |
//! |---|---|
//! | [`structure`] | Section 2: section properties, mode shapes, Galerkin reduction, Eq. (11), multiple scales; beyond it, N modes and the geometrically exact wing |
//! | [`aero`] | Section 3: DeLaurier's modified strip theory, Eqs. (15)–(28); the flight of Section 4 |
//! | [`motion`] | where the two meet: the motion of the span |
//! | [`numerics`] | quadrature, roots, linear algebra, Dormand–Prince, SDIRK4, periodic steady states, shooting, continuation |
//! | [`validity`] | the checks every result carries, and their limits |
//! | [`finite`] | no answer with a NaN in it |
//! | [`choice`] | the named modelling options and their spellings |
//! | [`error`] | the one error type, with its kind |

pub mod aero;
pub mod choice;
pub mod error;
pub mod finite;
pub mod motion;
pub mod numerics;
pub mod structure;
pub mod validity;

pub use error::{Error, ErrorKind, Result};
