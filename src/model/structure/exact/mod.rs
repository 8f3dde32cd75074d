//! The geometrically exact wing (beyond the paper): the planar inextensible cantilever of
//! Section 2 with its kinematics kept exact — no truncation of the rotation ψ of Eq. (1) —
//! discretised as a chain of rigid links with rotational springs that converges to the
//! stepped Euler–Bernoulli beam of the configuration's [`SectionModel`]. The same piezo
//! couple Γ V(t) acts over the patch, the damping is stiffness-proportional with the
//! configuration's ζ on mode 1.
//!
//! | file | content |
//! |---|---|
//! | [`chain`] | links, joint springs from the stepped EI, piezo weights, linear modes |
//! | [`dynamics`] | Lagrange's equations of the chain, the forced system, its period map |
//! | [`recursive`] | the O(M) articulated-body solve of the stage equations |
//! | [`response`] | steady states, tip path, flapping angles, energy, frequency responses |
//! | [`linear`] | the linear forced response in closed form |
//! | [`backbone`] | a point of the backbone by phase resonance |
//! | [`calibrate`] | the damping ratio ζ that meets a target tip amplitude |
//! | [`convergence`] | the tip on a ladder of link counts and its Richardson limit |
//!
//! [`SectionModel`]: crate::structure::section::SectionModel

pub mod backbone;
pub mod calibrate;
pub mod chain;
pub mod convergence;
pub mod dynamics;
pub mod linear;
pub mod recursive;
pub mod response;

pub use backbone::PhaseResonance;
pub use calibrate::{calibrate_exact_damping, ExactCalibration};
pub use chain::{ChainModes, LinkChain};
pub use convergence::{link_convergence, link_rung, LinkConvergence};
pub use dynamics::{ForcedChain, StageSolver};
pub use linear::LinearTipResponse;
pub use response::{
    EnergyBalance, ExactFrequencyPoint, ExactResponse, ExactSettings, ExactWing, Range, TipSample,
};
