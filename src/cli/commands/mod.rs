//! The subcommands of `piezowing`: each turns its arguments into the library's typed request,
//! calls the one function that answers it, and prints the answer as text or as its JSON
//! document (schema: `schema/piezowing-output.schema.json`).

mod aero;
mod design;
mod figures;
mod map;
mod params;
mod response;
mod sensitivity;
mod structure;
mod uvlm;

use serde::Serialize;

use piezowing::emit;
use piezowing_replication::api::document::{document, to_json};
use piezowing_replication::api::{Configuration, Damping, Inputs, Provenance};
use piezowing_replication::inputs::flags::file_override;
use piezowing_replication::inputs::overrides::Overrides;
use piezowing_replication::model::error::Result;
use piezowing_replication::model::validity::Validity;

use crate::{AmplitudeArgs, Cli, Command, ConfigArgs, InputArgs};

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

/// Print the answer of `command`: its JSON document, or `text` after its warnings and notes
/// on standard error.
pub fn answer<T: Serialize>(
    command: &str,
    json: bool,
    value: &T,
    provenance: Option<&Provenance>,
    text: impl FnOnce() -> String,
) -> Result<()> {
    let doc = document(command, value)?;
    if json {
        return emit(&to_json(&doc)?);
    }
    if let Some(p) = provenance {
        for w in &p.warnings {
            piezowing::warn("piezowing", w);
        }
        for n in &p.notes {
            piezowing::note("piezowing", n);
        }
    }
    emit(&text())
}

/// Lines under a result whose checks failed.
pub fn validity_lines(v: &Validity) -> String {
    v.failures()
        .map(|c| {
            format!(
                "      warning: {} = {:.4} exceeds {} — {}\n",
                c.name,
                c.value,
                piezowing_replication::report::format::fmt_sig(c.limit),
                c.meaning
            )
        })
        .collect()
}

pub fn execute(cli: Cli) -> Result<()> {
    let json = cli.json;
    match cli.command {
        Command::Uvlm {
            inputs,
            config,
            uvlm,
        } => uvlm::run(json, &inputs, &config, &uvlm),
        Command::Structure {
            inputs,
            config,
            amplitude,
            voltage,
            form,
        } => structure::run(json, &inputs, &config, &amplitude, voltage, &form.model),
        Command::FrequencyResponse {
            inputs,
            config,
            from,
            to,
            points,
            voltage,
            form,
        } => response::run(
            json,
            &inputs,
            &config,
            (from, to, points),
            voltage,
            &form.model,
        ),
        Command::Aero {
            inputs,
            config,
            amplitude,
            speed,
            theta_a_deg,
            voltage,
            aero_variant,
            tip_amplitude,
            frequency_hz,
            form,
        } => aero::run(
            json,
            &inputs,
            &config,
            &amplitude,
            aero::Point {
                speed,
                theta_a_deg,
                voltage,
                aero_variant,
                tip_amplitude,
                frequency_hz,
                model: form.model,
            },
        ),
        Command::Figures {
            inputs,
            keep_damping,
            only,
            out,
            list,
        } => figures::run(json, &inputs, keep_damping, only, out, list),
        Command::Params { inputs, out, keys } => params::run(json, &inputs, &out, keys),
        Command::Map {
            inputs,
            config,
            from,
            to,
            frequencies,
            from_voltage,
            to_voltage,
            voltages,
            speed,
            theta_a_deg,
            aero_variant,
            model,
            out,
            stem,
        } => map::run(
            json,
            &inputs,
            &config,
            map::Grid {
                frequency: (from, to, frequencies),
                voltage: (from_voltage, to_voltage, voltages),
                speed,
                theta_a_deg,
                aero_variant,
                model,
                out,
                stem,
            },
        ),
        Command::Design {
            inputs,
            bounds,
            write,
            record,
            strict,
        } => design::run(json, &inputs, bounds, write, record, strict),
        Command::Sensitivity {
            inputs,
            uncertainty,
            variant,
            base_samples,
            seed,
            phase_points,
            strips,
            model,
            shard,
            shard_out,
            merge,
            out,
            strict,
        } => sensitivity::run(
            json,
            &inputs,
            sensitivity::Args {
                uncertainty,
                variant,
                settings: (base_samples, seed, phase_points, strips),
                model,
                shard: shard.zip(shard_out),
                merge,
                out,
                strict,
            },
        ),
    }
}
