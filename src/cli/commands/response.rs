//! `piezowing frequency-response`: every multiple-scales branch with its stability over a
//! range of drive frequencies, each point with its validity.

use piezowing_core::api::response::{response, ResponseAnswer, ResponseRequest};
use piezowing_core::model_forms::ModelForm;
use piezowing_replication::model::error::Result;

use super::answer::answer;
use super::request::{configuration, inputs};
use crate::{ConfigArgs, InputArgs};

pub fn run(
    json: bool,
    input: &InputArgs,
    config: &ConfigArgs,
    (from_hz, to_hz, points): (f64, f64, usize),
    voltage: Option<f64>,
    model: &str,
) -> Result<()> {
    let request = ResponseRequest {
        inputs: inputs(input, &[("--voltage", voltage)]),
        configuration: configuration(config, None),
        from_hz,
        to_hz,
        points,
        form: ModelForm::parse("--model", model)?,
    };
    // Thousands of points take a noticeable time: a bar on a terminal.
    let bar = std::cell::OnceCell::new();
    let a = response(&request, &|total| {
        bar.get_or_init(|| {
            piezowing::progress::Progress::new(total as u64, "frequencies", json, 2000)
        })
        .step()
    })?;
    drop(bar);
    answer("frequency-response", json, &a, Some(&a.provenance), || {
        text(&a)
    })
}

fn text(a: &ResponseAnswer) -> String {
    let mut text = branches_text(a);
    if let Some(f) = &a.model_form {
        text += &format!(
            "--model {}: {}\nvoltage_V,frequency_Hz,direction,tip_mm (* stable, ! failed checks)\n",
            f.form.spelling(),
            f.description
        );
        for p in &f.points {
            text += &format!(
                "{},{:.4},{},{:.4}{}{}\n",
                p.voltage_v,
                p.drive_hz,
                p.direction,
                p.tip_amplitude_m * 1e3,
                if p.spectral_radius < 1.0 { "*" } else { "" },
                if p.validity.ok { "" } else { "!" }
            );
        }
    }
    text
}

fn branches_text(a: &ResponseAnswer) -> String {
    let mut text =
        String::from("voltage_V,frequency_Hz,amplitudes_mm (* stable, ! failed checks)\n");
    for p in &a.results {
        let cells: Vec<String> = p
            .branches
            .iter()
            .map(|b| {
                format!(
                    "{:.4}{}{}",
                    b.amplitude_m * 1e3,
                    if b.stable { "*" } else { "" },
                    if b.validity.ok { "" } else { "!" }
                )
            })
            .collect();
        text += &format!(
            "{},{:.4},{}\n",
            p.voltage_v,
            p.frequency_hz,
            cells.join(" ")
        );
    }
    text
}
