//! `piezowing design`: search the unimorph and wing within the bounds of a design file for
//! the target flapping angle under the `consistent` physics, confirm it with the exact wing,
//! and write its parameter file; with no design within the bounds, the best reachable angle
//! and what binds it (exit 1).

use std::path::PathBuf;

use piezowing_core::api::design::{design, DesignAnswer, DesignQuestion};
use piezowing_core::api::document::{document, to_json, ErrorBody};
use piezowing_core::api::enforce_parts;
use piezowing_core::design::DesignOutcome;
use piezowing_replication::model::error::Result;

use super::answer::answer;
use super::request::inputs;
use crate::InputArgs;

pub fn run(
    json: bool,
    input: &InputArgs,
    bounds: Option<PathBuf>,
    write_to: Option<PathBuf>,
    record_to: Option<PathBuf>,
    strict: bool,
) -> Result<()> {
    let question = DesignQuestion {
        inputs: inputs(input, &[]),
        bounds,
        write_to,
        record_to,
        command: super::request::command_line(),
    };
    let bar = piezowing::progress::Progress::new(1000, "design search", json, 2);
    let a = design(&question, &|n| {
        for _ in 0..n {
            bar.step()
        }
    })?;
    drop(bar);
    match &a.outcome {
        DesignOutcome::Found(d) => {
            answer("design", json, &a, Some(&a.provenance), || text(&a))?;
            let failed = d.validity.failures().chain(d.aero.validity.failures());
            enforce_parts(strict, "design results", [failed.map(|c| c.name).collect()])
        }
        DesignOutcome::Unreachable { .. } => {
            let e = a.outcome.clone().into_result().unwrap_err();
            if json {
                // One document: the best reachable design and the error (exit 1).
                #[derive(serde::Serialize)]
                struct WithError<'a> {
                    #[serde(flatten)]
                    answer: &'a DesignAnswer,
                    error: ErrorBody,
                }
                let with_error = WithError {
                    answer: &a,
                    error: ErrorBody::of(&e),
                };
                let doc = document("design", &with_error)?;
                piezowing::emit(&to_json(&doc)?)?;
                piezowing::mark_document_emitted();
            } else {
                piezowing::emit(&text(&a))?;
            }
            Err(e)
        }
    }
}

fn text(a: &DesignAnswer) -> String {
    let (d, head) = match &a.outcome {
        DesignOutcome::Found(d) => (d, "design found".to_string()),
        DesignOutcome::Unreachable { best, binding } => (
            best,
            format!(
                "no design within the bounds of {}; the best reachable (bound by {})",
                a.bounds_file,
                binding.join(", ")
            ),
        ),
    };
    let p = &d.params;
    let mut s = format!("{head}:\n");
    s += &format!(
        "  patch {:.2} mm, PZT {:.1} um, substrate {:.1} um, length {:.1} mm, width {:.1} mm, {:.1} V\n",
        p.patch_length_m * 1e3,
        p.piezo_thickness_m * 1e6,
        p.substrate_thickness_m * 1e6,
        p.wing_length_m * 1e3,
        p.width_m * 1e3,
        p.voltage_v
    );
    s += &format!(
        "  f1 {:.3} Hz, response peak {:.3} Hz at the {:.1} Hz drive\n",
        d.f1_hz, d.response_peak_hz, d.drive_hz
    );
    s += &format!(
        "  tip {:.3} mm, flapping angle {:.2} deg (target {:.2}; tan b = v/l {:.2}, chord {:.2})\n",
        d.tip_amplitude_m * 1e3,
        d.flap_angle_deg,
        d.target_flap_angle_deg,
        d.flap_angle_tip_over_length_deg,
        d.flap_angle_chord_deg
    );
    s += &format!(
        "  drive field {:.3} V/um (limit {:.3}; the file's own {:.3}), mass {:.1} mg (budget {:.1})\n",
        d.drive_field_v_m * 1e-6,
        d.field_limit_v_m * 1e-6,
        d.case_field_v_m * 1e-6,
        d.mass_kg * 1e6,
        d.mass_budget_kg * 1e6
    );
    if let Some(w) = &a.written {
        let what = if a.replaced_written {
            " (replaced the file there)"
        } else {
            ""
        };
        s += &format!("wrote {w}{what}\n");
    }
    if let Some(r) = &a.recorded {
        s += &format!("recorded {r}\n");
    }
    s
}
