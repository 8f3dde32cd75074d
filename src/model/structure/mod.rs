//! The structural model of Section 2, in the order of the paper.
//!
//! | file | paper |
//! |---|---|
//! | [`beam`] | the structure of Figs. 1–2 and 5, Tables 1–2 |
//! | [`options`] | the named readings of the ambiguous passages |
//! | [`section`] | Eqs. (4), (6): neutral axis, mass, stiffness, piezo moment |
//! | [`modes`] | the companion function φ of Eq. (10): uniform and exact stepped modes |
//! | [`galerkin`] | the reduction of Eq. (8) to Eq. (11) |
//! | [`reduced`] | Eq. (11) as a forced dynamical system |
//! | [`mms`] | the method of multiple scales, Eqs. (12)–(13) |
//! | [`multimode`] | Eq. (10) kept to N terms (exact stepped modes and the static correction), every cubic coupling, its convergence in N and the single-mode truncation check (beyond the paper) |
//! | [`model`] | a configuration assembled and solved, Eq. (14) |
//! | [`steady`] | the steady response with its method and validity checks |
//! | [`frequency_point`] | every multiple-scales branch at one frequency, with its checks |
//! | [`calibrate`] | the one calibrated parameter, the damping ratio |
//! | [`continuation`] | the periodic orbits of Eq. (11) over the drive frequency, their stability and folds |
//! | [`sweep`] | stepped-sine sweeps up and down, and their jumps (hysteresis) |
//! | [`variational`] | the derivatives of Eq. (11) for the variational equations |
//! | [`exact`] | the geometrically exact wing: a link chain with exact kinematics (beyond the paper) |
//! | [`verdict`] | the verdict of a structural answer in any model form, and the disagreement of two forms |

pub mod beam;
pub mod calibrate;
pub mod continuation;
pub mod exact;
#[doc(hidden)]
pub mod fixtures;
pub mod frequency_point;
pub mod galerkin;
pub mod mms;
pub mod model;
pub mod modes;
pub mod multimode;
pub mod options;
pub mod reduced;
pub mod section;
pub mod steady;
pub mod sweep;
pub mod variational;
pub mod verdict;
