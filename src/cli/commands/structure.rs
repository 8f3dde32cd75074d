//! `piezowing structure`: the single-mode model of one configuration and its steady response
//! at each voltage, with the method used and the validity checks.

use piezowing_core::api::structure::{structure, StructureAnswer, StructureRequest};
use piezowing_core::model_forms::ModelForm;
use piezowing_core::resolve::DampingOrigin;
use piezowing_replication::model::choice::Choice;
use piezowing_replication::model::error::Result;
use piezowing_replication::model::structure::steady::Method;

use super::answer::{answer, validity_lines};
use super::request::{configuration, inputs};
use crate::{AmplitudeArgs, ConfigArgs, InputArgs};

pub fn run(
    json: bool,
    input: &InputArgs,
    config: &ConfigArgs,
    amplitude: &AmplitudeArgs,
    voltage: Option<f64>,
    model: &str,
) -> Result<()> {
    let request = StructureRequest {
        inputs: inputs(input, &[("--voltage", voltage)]),
        configuration: configuration(config, Some(amplitude)),
        form: ModelForm::parse("--model", model)?,
    };
    let a = structure(&request)?;
    answer("structure", json, &a, Some(&a.provenance), || text(&a))
}

fn text(a: &StructureAnswer) -> String {
    let m = &a.model;
    let c = &m.coefficients;
    let mut s = format!(
        "{} — configuration `{}` ({})\n",
        m.title, a.variant, a.provenance.file
    );
    s += &format!(
        "  first natural frequency  {:.3} Hz (Galerkin)\n",
        m.first_natural_frequency_hz
    );
    s += &format!(
        "  drive                    {:.3} Hz\n",
        m.drive_frequency_hz
    );
    let z = m.damping_ratio;
    s += &match &m.damping {
        DampingOrigin::Calibrated(cal) => format!(
            "  damping ratio            {z:.5} (calibrated to {}, relative residual {:.1e})\n",
            cal.target, cal.relative_residual
        ),
        DampingOrigin::KeptFromCalibration(cal) => format!(
            "  damping ratio            {z:.5} (kept from the calibration of the paper's file to {})\n",
            cal.target
        ),
        DampingOrigin::Given => format!("  damping ratio            {z:.5} (given by --damping-ratio)\n"),
        DampingOrigin::Assumed => format!("  damping ratio            {z:.5} (assumed in the file)\n"),
    };
    s += &format!(
        "  k1 {:.5e} 1/(V m s^2)  k2 {:.5e} 1/(m^2 s^2)  k3 {:.5e} 1/m^2  k4 {:.5e} m/(V s^2)\n",
        c.k1, c.k2, c.k3, c.k4
    );
    for r in &a.results {
        let other = match r.method {
            Method::MultipleScales => match (&r.integration, &r.integration_error) {
                (Some(i), _) => format!("time integration {:.4} mm", i.first_harmonic_m * 1e3),
                (None, e) => format!("time integration failed: {}", e.as_deref().unwrap_or("")),
            },
            Method::TimeIntegration => r
                .mms_amplitude_m
                .map(|a| format!("multiple scales {:.4} mm", a * 1e3))
                .unwrap_or_else(|| "no stable multiple-scales branch".into()),
        };
        s += &format!(
            "  {:>9} V: tip amplitude {:.4} mm ({}; {other}), flapping angle {:.2} deg ({}; tan b = v/l {:.2}, chord {:.2})\n",
            format!("{}", r.voltage_v),
            r.tip_amplitude_m * 1e3,
            r.method.spelling(),
            r.flapping_angle_deg,
            a.options.flapping_angle.spelling(),
            r.flapping_angle_tip_over_length_deg,
            r.flapping_angle_chord_deg,
        );
        if !r.other_stable_amplitudes_m.is_empty() {
            s += &format!(
                "      other stable states at this drive: {} mm\n",
                r.other_stable_amplitudes_m
                    .iter()
                    .map(|a| format!("{:.4}", a * 1e3))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
        }
        s += &validity_lines(&r.validity);
    }
    if let Some(f) = &a.model_form {
        s += &format!("  --model {}: {}\n", f.form.spelling(), f.description);
        for r in &f.results {
            let chord = r
                .flapping_angle_chord_deg
                .map(|c| format!(", chord {c:.2}"))
                .unwrap_or_default();
            s += &format!(
                "  {:>9} V: tip amplitude {:.4} mm, flapping angle tan b = v/l {:.2} deg{chord}\n",
                format!("{}", r.voltage_v),
                r.tip_amplitude_m * 1e3,
                r.flapping_angle_tip_over_length_deg,
            );
            s += &validity_lines(&r.validity);
        }
    }
    s
}
