//! A subcommand's arguments as the library's typed request: its inputs, its configuration,
//! and the command line a record names.

use piezowing_core::api::{Configuration, Damping, Inputs};
use piezowing_core::inputs::flags::file_override;
use piezowing_core::inputs::overrides::Overrides;

use crate::{AmplitudeArgs, ConfigArgs, InputArgs};

/// The command line as a record names it: `piezowing` and the arguments as given.
pub fn command_line() -> String {
    std::iter::once("piezowing".to_string())
        .chain(std::env::args().skip(1))
        .collect::<Vec<_>>()
        .join(" ")
}

/// The request's inputs: the file, the `--set` assignments, and each flag that sets a key of
/// the file (`(flag, value)`), so that the file's rules check it.
pub fn inputs(args: &InputArgs, flags: &[(&'static str, Option<f64>)]) -> Inputs {
    Inputs {
        config: args.config.clone(),
        overrides: Overrides {
            sets: args.set.clone(),
            flags: flags
                .iter()
                .filter_map(|(flag, v)| v.and_then(|v| file_override(flag, v)))
                .collect(),
        },
    }
}

/// The request's configuration.
pub fn configuration(args: &ConfigArgs, amplitude: Option<&AmplitudeArgs>) -> Configuration {
    Configuration {
        variant: args.variant.clone(),
        damping: match (args.damping_ratio, args.keep_damping) {
            (Some(z), _) => Damping::Given(z),
            (None, true) => Damping::KeepUnchanged,
            (None, false) => Damping::AsConfigured,
        },
        amplitude_source: amplitude.and_then(|a| a.amplitude_source),
        strict: args.strict,
    }
}
