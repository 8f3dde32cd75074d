//! The inputs of the book's explorer (chapter "Explore the wing"): both wing configurations as
//! this run resolved them — the validated SI values, the options, the damping (the calibrated
//! ζ of `paper` with its fit), the aerodynamic configuration named like each — the aerodynamic
//! options a reader may change, and the presentation settings of `explorer.toml`, written as
//! `book/src/explorer/configurations.js`. The WebAssembly module reads them back with the same
//! types ([`piezowing_core::api::explore::schema`]), so the explorer starts from exactly these values.

use piezowing_core::api::explore::schema::{
    AeroConfiguration, ChoiceText, Configuration, Damping, DampingCalibration, ExplorerData,
    OptionChoices, SCHEMA_VERSION,
};
use piezowing_model::aero::options::AeroOptions;
use piezowing_model::error::{Error, Result};
use piezowing_model::structure::model::DriveFrequency;

use crate::product::Product;
use piezowing_core::context::{Context, CONFIGURATIONS};
use piezowing_core::inputs::explorer::load_presentation;
use piezowing_core::resolve::ResolvedVariant;

/// The file the explorer's page loads before the module.
pub const SCRIPT_NAME: &str = "configurations";

/// The global the script sets.
pub const SCRIPT_GLOBAL: &str = "PIEZOWING_EXPLORER_DATA";

/// Every aerodynamic option with its values and meanings, from the model's own lists.
fn aero_options() -> Vec<OptionChoices> {
    AeroOptions::catalogue()
        .into_iter()
        .map(|(key, values)| OptionChoices {
            key: key.into(),
            values: values
                .into_iter()
                .map(|(spelling, meaning)| ChoiceText {
                    spelling: spelling.into(),
                    meaning: meaning.into(),
                })
                .collect(),
        })
        .collect()
}

fn damping(v: &ResolvedVariant) -> Damping {
    match v.calibration() {
        Some(c) => Damping {
            ratio: v.model.damping_ratio,
            origin: "calibrated".into(),
            calibration: Some(DampingCalibration {
                target: c.target.clone(),
                voltage_v: c.voltage_v,
                target_m: c.target_m,
                relative_residual: c.relative_residual,
            }),
        },
        None => Damping {
            ratio: v.model.damping_ratio,
            origin: "assumed".into(),
            calibration: None,
        },
    }
}

/// Both configurations, resolved, with the aerodynamic configuration named like each.
pub fn explorer_data(ctx: &Context) -> Result<ExplorerData> {
    let wing = &ctx.inputs.wing;
    let aero = wing.aero()?;
    let drive_hz = match wing.drive.frequency {
        DriveFrequency::Hz(f) => f,
        DriveFrequency::RatioToFirstNatural(_) => {
            return Err(Error::invalid(
                "drive.frequency_ratio",
                &wing.file,
                "the explorer needs the wing's drive frequency in Hz (drive.frequency)",
            ))
        }
    };
    let mut configurations = vec![];
    for name in CONFIGURATIONS {
        let v = ctx.variant(name)?;
        let spec = aero.variant(name, &wing.file)?;
        if spec.structure != name {
            return Err(Error::invalid(
                format!("aero.variants.{name}.structure"),
                &spec.structure,
                format!("the explorer flies [aero.variants.{name}] on the structure `{name}`, as `piezowing aero --variant {name}` does"),
            ));
        }
        configurations.push(Configuration {
            name: name.to_string(),
            description: v.description.clone(),
            beam: wing.beam,
            quoted_masses_kg: wing.quoted_masses_kg,
            options: v.model.options,
            drive_hz,
            voltages_v: wing.drive.voltages_v.clone(),
            integration: wing.integration,
            damping: damping(v),
            aero: AeroConfiguration {
                name: name.to_string(),
                description: spec.description.clone(),
                constants: aero.constants.clone(),
                options: spec.options,
                sampling: aero.sampling,
                phase_points: aero.phase_points,
                flight_speed_m_s: aero.operating.flight_speed_m_s,
                theta_a_rad: aero.operating.theta_a_rad,
                theta_a_deg: aero.operating.theta_a_rad.to_degrees(),
            },
        });
    }
    Ok(ExplorerData {
        schema_version: SCHEMA_VERSION,
        sources: vec![
            "data/params/wing.toml".into(),
            "data/params/paper_targets.toml".into(),
            "data/params/explorer.toml".into(),
        ],
        title: wing.title.clone(),
        configurations,
        aero_options: aero_options(),
        presentation: load_presentation(&ctx.inputs.source.read("explorer.toml")?)?,
    })
}

/// `book/src/explorer/configurations.js`.
pub fn explorer(ctx: &Context) -> Result<Vec<Product>> {
    let data = explorer_data(ctx)?;
    let json = serde_json::to_string_pretty(&data).map_err(|e| Error::Write {
        path: format!("book/src/explorer/{SCRIPT_NAME}.js"),
        message: e.to_string(),
    })?;
    Ok(vec![Product::BookScript {
        name: SCRIPT_NAME.into(),
        text: format!(
            "// The inputs of the explorer (chapter \"Explore the wing\"), generated by `piezowing figures`\n\
             // (registry entry `explorer`) from the parameter files below; do not edit.\n\
             window.{SCRIPT_GLOBAL} = {json};\n"
        ),
    }])
}
