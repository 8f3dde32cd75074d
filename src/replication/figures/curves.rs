//! The curves of the figures beyond the paper as one long table (curve, voltage, frequency
//! or voltage, amplitude, stable), and the runs of equal stability they are drawn in.

use crate::io::table::Table;

/// A long table of curves: (curve, voltage, frequency, amplitude, stable) rows.
#[derive(Default)]
pub(super) struct Rows {
    curve: Vec<String>,
    voltage: Vec<f64>,
    x: Vec<f64>,
    amplitude_mm: Vec<f64>,
    stable: Vec<Option<f64>>,
}

impl Rows {
    pub(super) fn push(
        &mut self,
        curve: &str,
        voltage: f64,
        x: f64,
        amplitude_m: f64,
        stable: Option<bool>,
    ) {
        self.curve.push(curve.into());
        self.voltage.push(voltage);
        self.x.push(x);
        self.amplitude_mm.push(amplitude_m * 1e3);
        self.stable.push(stable.map(|s| if s { 1.0 } else { 0.0 }));
    }

    pub(super) fn table(self, name: &str, x_column: &str) -> Table {
        Table::new(name)
            .text("curve", self.curve)
            .float("voltage_v", self.voltage)
            .float(x_column, self.x)
            .float("amplitude_mm", self.amplitude_mm)
            .optional("stable", self.stable)
    }
}

/// Split (x, y, stable) into polylines of equal stability.
pub(super) fn runs(points: &[(f64, f64, bool)]) -> Vec<(bool, Vec<(f64, f64)>)> {
    let mut out: Vec<(bool, Vec<(f64, f64)>)> = vec![];
    for &(x, y, s) in points {
        match out.last_mut() {
            Some((stable, run)) if *stable == s => run.push((x, y)),
            _ => {
                // Start the new run at the previous point so the curve is continuous.
                let mut run = out
                    .last()
                    .and_then(|(_, r)| r.last().copied())
                    .into_iter()
                    .collect::<Vec<_>>();
                run.push((x, y));
                out.push((s, run));
            }
        }
    }
    out
}
