//! Generic numerical building blocks, each in its own file. The physics lives in
//! [`crate::structure`] and [`crate::aero`]; nothing here knows about wings.

pub mod arclength;
pub mod dopri5;
pub mod forced;
pub mod linalg;
pub mod math;
pub mod newton;
pub mod periodic;
pub mod periodic_orbit;
pub mod quadrature;
pub mod roots;
pub mod sdirk;
pub mod shooting;
