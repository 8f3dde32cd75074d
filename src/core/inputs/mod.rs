//! The inputs: parameter files found at run time, parsed, overridden and validated once into
//! the model's plain SI types.
//!
//! | file | content |
//! |---|---|
//! | [`source`] | where the files come from (run-time discovery, embedded copies, size limits) |
//! | [`overrides`] | parsing, `--set` overrides and the flags that set a file key |
//! | [`flags`] | every dedicated flag of the command line and the rule it passes |
//! | [`quantity`] | `{ value, unit, source }`, the checker and the plausibility envelope |
//! | [`case`] | a case file: structure, drive, integration, configurations |
//! | [`structure`] | its `[structure]` table: the substrate and the patch |
//! | [`aero`] | its `[aero]` table |
//! | [`targets`] | the paper's quoted numbers |
//! | [`uncertainty`] | the uncertain inputs of a sensitivity study |
//! | [`figures`] | presentation settings |
//! | [`explorer`] | presentation settings of the book's explorer |

pub mod aero;
pub mod case;
pub mod edit;
pub mod explorer;
pub mod figures;
pub mod flags;
pub mod overrides;
pub mod quantity;
pub mod source;
pub mod structure;
pub mod targets;
pub mod uncertainty;
