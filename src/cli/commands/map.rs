//! `piezowing map`: the response over drive frequency × voltage, swept up and down, with the
//! verdict of every cell, written as CSV and a heat map; a summary (or the whole map as JSON)
//! on standard output.

use std::path::PathBuf;

use piezowing_core::api::enforce_parts;
use piezowing_core::api::map::{map, MapAnswer, MapQuestion};
use piezowing_core::map::{progress_total, FieldNames, MapModel, MapRequest};
use piezowing_replication::map_files::write_map;
use piezowing_replication::model::error::{Error, Result};

use super::answer::answer;
use super::request::{configuration, inputs};
use crate::{ConfigArgs, InputArgs, MapArgs};

/// The map's grid and model as given on the command line.
pub struct Grid {
    pub frequency: (f64, f64, usize),
    pub voltage: (f64, f64, usize),
    pub speed: Option<f64>,
    pub theta_a_deg: Option<f64>,
    pub aero_variant: Option<String>,
    pub model: String,
    pub out: Option<PathBuf>,
    pub stem: String,
}

/// `piezowing map` from its parsed arguments.
pub fn run_args(json: bool, a: MapArgs) -> Result<()> {
    let grid = Grid {
        frequency: (a.from, a.to, a.frequencies),
        voltage: (a.from_voltage, a.to_voltage, a.voltages),
        speed: a.speed,
        theta_a_deg: a.theta_a_deg,
        aero_variant: a.aero_variant,
        model: a.model,
        out: a.out,
        stem: a.stem,
    };
    run(json, &a.inputs, &a.config, grid)
}

/// `single` (or `cubic`, the same), `exact` or `exact:LINKS`.
fn model(spelling: &str) -> Result<MapModel> {
    match spelling.split_once(':') {
        None if spelling == "single" || spelling == "cubic" => Ok(MapModel::Cubic),
        None if spelling == "exact" => Ok(MapModel::Exact {
            links: piezowing_replication::model::structure::exact::ExactSettings::default().links,
        }),
        Some(("exact", n)) => n
            .parse()
            .map(|links| MapModel::Exact { links })
            .map_err(|_| {
                Error::invalid(
                    "--model",
                    spelling,
                    "exact:LINKS needs a whole number of links",
                )
            }),
        _ => Err(Error::invalid(
            "--model",
            spelling,
            "must be single (or cubic), exact or exact:LINKS",
        )),
    }
}

pub fn run(json: bool, input: &InputArgs, config: &ConfigArgs, g: Grid) -> Result<()> {
    let mut request = MapRequest::new(g.frequency, g.voltage);
    request.speed_m_s = g.speed;
    request.theta_a_rad = g.theta_a_deg.map(f64::to_radians);
    request.aero_variant = g.aero_variant;
    request.model = model(&g.model)?;
    request.origin = "piezowing map".into();
    request.names = FieldNames::FLAGS;
    let question = MapQuestion {
        inputs: inputs(input, &[]),
        configuration: configuration(config, None),
        request,
    };
    let out = piezowing::output_folder(g.out)?;
    piezowing_core::files::atomic::check_output_folder(&out)?;
    let bar = piezowing::progress::Progress::new(
        progress_total(&question.request),
        "map cells",
        json,
        2000,
    );
    let a = map(&question, &|n| {
        for _ in 0..n {
            bar.step()
        }
    })?;
    drop(bar);
    let written = write_map(&a.map, &out, &g.stem)?;
    answer("map", json, &a, Some(&a.provenance), || text(&a, &written))?;
    let failed = a.map.cells().map(|c| {
        let mut names = c.up.failed_checks.clone();
        names.extend(c.down.iter().flat_map(|d| d.failed_checks.iter().copied()));
        names
    });
    enforce_parts(config.strict, "map cells", failed)
}

fn text(a: &MapAnswer, written: &[String]) -> String {
    let m = &a.map;
    let cells: usize = m.rows.iter().map(|r| r.cells.len()).sum();
    let holding: usize = m
        .rows
        .iter()
        .flat_map(|r| &r.cells)
        .filter(|c| c.model_holds())
        .count();
    let hysteresis: usize = m
        .rows
        .iter()
        .flat_map(|r| &r.cells)
        .filter(|c| c.down.is_some())
        .count();
    let mut s = format!(
        "response map of `{}` ({}): {} frequencies x {} voltages, {cells} cells; the model holds in {holding}; up and down sweeps differ in {hysteresis}\n",
        a.variant,
        a.provenance.file,
        m.frequencies_hz.len(),
        m.voltages_v.len()
    );
    for r in &m.rows {
        if r.folds.upper_hz.is_some() || r.sweep_jumps.up_hz.is_some() {
            s += &format!(
                "  {} V: folds {} / {} Hz, jumps up {} / down {} Hz\n",
                r.voltage_v,
                fmt(r.folds.lower_hz),
                fmt(r.folds.upper_hz),
                fmt(r.sweep_jumps.up_hz),
                fmt(r.sweep_jumps.down_hz)
            );
        }
    }
    for w in written {
        s += &format!("wrote {w}\n");
    }
    s
}

fn fmt(x: Option<f64>) -> String {
    x.map(|v| format!("{v:.3}")).unwrap_or_else(|| "-".into())
}
