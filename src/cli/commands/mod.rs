//! The subcommands of `piezowing`: each turns its arguments into the library's typed request,
//! calls the one function that answers it, and prints the answer as text or as its JSON
//! document (schema: `schema/piezowing-output.schema.json`).

mod aero;
mod answer;
mod design;
mod figures;
mod map;
mod params;
mod request;
mod response;
mod sensitivity;
mod structure;
mod uvlm;

use piezowing_replication::model::error::Result;

use crate::{Cli, Command};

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
        Command::Map(args) => map::run_args(json, args),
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
