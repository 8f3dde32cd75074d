//! The headline values moved to the crate's [`headline`](crate::headline) module, below the
//! report, the searches and the design that read them; this path remains only for the
//! modules of the vortex lattice and of the air's damping, which still name them here.

pub use crate::headline::*;
