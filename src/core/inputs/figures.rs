//! Presentation settings of the figures (`figures.toml`): what is drawn, not the model. Read
//! through the same checker as the other files, with bounded sizes.

use serde::{Deserialize, Serialize};

use piezowing_model::error::{Error, Result};

use crate::inputs::overrides::{parse_table, EXCERPT_CHARS};
use crate::inputs::quantity::{envelope, Checker, Quantity};
use crate::inputs::source::{excerpt, SourceText};

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct HistoryFile {
    cycles_shown: usize,
    samples_per_cycle: usize,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct Fig10File {
    dragonfly_frequency: Quantity,
    dragonfly_amplitude: Quantity,
    samples_per_cycle: usize,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct FrequencyResponseFile {
    from: Quantity,
    to: Quantity,
    consistent_to: Quantity,
    points: usize,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct BeyondFile {
    continuation_from: Quantity,
    continuation_to: Quantity,
    sweep_step: Quantity,
    sweep_from_paper: Quantity,
    sweep_to_paper: Quantity,
    sweep_from_consistent: Quantity,
    sweep_to_consistent: Quantity,
    response_step: Quantity,
    window_from_paper: Quantity,
    window_to_paper: Quantity,
    window_from_consistent: Quantity,
    window_to_consistent: Quantity,
    voltage_step: Quantity,
    voltage_to: Quantity,
    cubic_voltage_step: Quantity,
    links: usize,
    response_links: usize,
    modes: usize,
    max_modes: usize,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct ValidityMapFile {
    from: Quantity,
    to: Quantity,
    frequencies: usize,
    voltage_to: Quantity,
    voltages: usize,
}

#[derive(Debug, Clone, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct FiguresFile {
    fig06_07: HistoryFile,
    fig08: HistoryFile,
    fig10: Fig10File,
    frequency_response: FrequencyResponseFile,
    beyond: BeyondFile,
    validity_map: ValidityMapFile,
}

/// Cycles and samples of a time history.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistorySettings {
    pub cycles_shown: usize,
    pub samples_per_cycle: usize,
}

/// Fig. 10's stand-in for the dragonfly of Zeng et al.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fig10Settings {
    pub dragonfly_frequency_hz: f64,
    pub dragonfly_amplitude_rad: f64,
    pub samples_per_cycle: usize,
}

/// The frequency-response figures' range.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FrequencyResponseSettings {
    pub from_hz: f64,
    pub to_hz: f64,
    pub consistent_to_hz: f64,
    pub points: usize,
}

/// A frequency range (Hz).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Window {
    pub from_hz: f64,
    pub to_hz: f64,
}

impl Window {
    /// Equal steps of at most `step_hz` from `from_hz` to `to_hz`, both included.
    pub fn grid(&self, step_hz: f64) -> Vec<f64> {
        let n = ((self.to_hz - self.from_hz) / step_hz).ceil().max(1.0) as usize;
        (0..=n)
            .map(|i| self.from_hz + (self.to_hz - self.from_hz) * i as f64 / n as f64)
            .collect()
    }
}

/// The settings of the model-form comparisons (continuation, sweeps, N modes, exact wing).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BeyondSettings {
    pub continuation: Window,
    pub sweep_step_hz: f64,
    /// Sweep ranges of `paper` and `consistent`.
    pub sweep: [Window; 2],
    pub response_step_hz: f64,
    /// Response windows of `paper` and `consistent`.
    pub window: [Window; 2],
    pub voltage_step_v: f64,
    pub voltage_to_v: f64,
    pub cubic_voltage_step_v: f64,
    pub links: usize,
    pub response_links: usize,
    pub modes: usize,
    pub max_modes: usize,
}

impl BeyondSettings {
    /// The voltage grid of the comparison at the drive: voltage_step, 2·voltage_step, … up to
    /// voltage_to, with the file's voltages added.
    pub fn voltages(&self, file_voltages: &[f64]) -> Vec<f64> {
        Self::grid(self.voltage_step_v, self.voltage_to_v, file_voltages)
    }

    /// The finer grid of the cubic single-mode curves, with the file's voltages added.
    pub fn cubic_voltages(&self, file_voltages: &[f64]) -> Vec<f64> {
        Self::grid(self.cubic_voltage_step_v, self.voltage_to_v, file_voltages)
    }

    fn grid(step: f64, to: f64, file_voltages: &[f64]) -> Vec<f64> {
        let n = (to / step).floor() as usize;
        let mut v: Vec<f64> = (1..=n).map(|i| step * i as f64).collect();
        v.extend_from_slice(file_voltages);
        v.sort_by(f64::total_cmp);
        v.dedup_by(|a, b| (*a - *b).abs() <= 1e-9 * b.abs());
        v
    }
}

/// The grid of the validity map: frequencies over a window, voltages from to/n to `to`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ValidityMapSettings {
    pub window: Window,
    pub frequencies: usize,
    pub voltage_to_v: f64,
    pub voltages: usize,
}

/// The validated presentation settings.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FigureSettings {
    pub fig06_07: HistorySettings,
    pub fig08: HistorySettings,
    pub fig10: Fig10Settings,
    pub frequency_response: FrequencyResponseSettings,
    pub beyond: BeyondSettings,
    pub validity_map: ValidityMapSettings,
}

/// Most frequencies of a frequency-response figure.
pub const MAX_FREQUENCY_POINTS: usize = 20_001;
/// Most samples drawn of one time history.
pub const MAX_HISTORY_SAMPLES: usize = 200_000;

impl FigureSettings {
    pub fn load(source: &SourceText) -> Result<Self> {
        let (text, _) = parse_table(source, &[])?;
        let raw: FiguresFile = toml::from_str(&text).map_err(|e| Error::Unreadable {
            file: source.name.clone(),
            message: excerpt(&e.to_string(), EXCERPT_CHARS),
        })?;
        let c = Checker::new(&source.name);
        let f = &raw.frequency_response;
        let (from, to, consistent_to) = frequency_range(&c, f)?;
        let beyond = beyond_settings(&c, &raw.beyond)?;
        let settings = Self {
            fig06_07: history(&c, "fig06_07", &raw.fig06_07)?,
            fig08: history(&c, "fig08", &raw.fig08)?,
            fig10: fig10_settings(&c, &raw.fig10)?,
            frequency_response: FrequencyResponseSettings {
                from_hz: from,
                to_hz: to,
                consistent_to_hz: consistent_to,
                points: c.count(
                    "frequency_response.points",
                    f.points,
                    2,
                    MAX_FREQUENCY_POINTS,
                    "frequencies of the figure",
                )?,
            },
            beyond,
            validity_map: validity_map_settings(&c, &raw.validity_map)?,
        };
        Ok(settings)
    }
}

/// A time history's settings (`key` names its table): cycles and samples per cycle, their
/// product at most [`MAX_HISTORY_SAMPLES`].
fn history(c: &Checker, key: &str, h: &HistoryFile) -> Result<HistorySettings> {
    let cycles = c.count(
        &format!("{key}.cycles_shown"),
        h.cycles_shown,
        1,
        10_000,
        "cycles drawn",
    )?;
    let samples = c.count(
        &format!("{key}.samples_per_cycle"),
        h.samples_per_cycle,
        8,
        4096,
        "samples per drawn cycle",
    )?;
    if cycles * samples > MAX_HISTORY_SAMPLES {
        return Err(c.fail(
            &format!("{key}.cycles_shown"),
            cycles,
            format!("cycles_shown x samples_per_cycle must be at most {MAX_HISTORY_SAMPLES}"),
        ));
    }
    Ok(HistorySettings {
        cycles_shown: cycles,
        samples_per_cycle: samples,
    })
}

/// The frequency response's range (Hz): from, to, and the `consistent` configuration's end,
/// both ends above the start.
fn frequency_range(c: &Checker, f: &FrequencyResponseFile) -> Result<(f64, f64, f64)> {
    let from = c.quantity("frequency_response.from", &f.from, &envelope::FREQUENCY)?;
    let to = c.quantity("frequency_response.to", &f.to, &envelope::FREQUENCY)?;
    let consistent_to = c.quantity(
        "frequency_response.consistent_to",
        &f.consistent_to,
        &envelope::FREQUENCY,
    )?;
    for (key, end) in [
        ("frequency_response.to", to),
        ("frequency_response.consistent_to", consistent_to),
    ] {
        if end <= from {
            return Err(c.fail(
                key,
                end,
                format!("must be above frequency_response.from = {from} Hz"),
            ));
        }
    }
    Ok((from, to, consistent_to))
}

/// A frequency of the `[beyond]` table (Hz).
fn beyond_hz(c: &Checker, key: &str, q: &Quantity) -> Result<f64> {
    c.quantity(&format!("beyond.{key}"), q, &envelope::FREQUENCY)
}

/// A window of the `[beyond]` table from its two keys, its end above its start.
fn beyond_window(c: &Checker, from: (&str, &Quantity), to: (&str, &Quantity)) -> Result<Window> {
    let (f, t) = (beyond_hz(c, from.0, from.1)?, beyond_hz(c, to.0, to.1)?);
    if t <= f {
        return Err(c.fail(
            &format!("beyond.{}", to.0),
            t,
            format!("must be above beyond.{} = {f} Hz", from.0),
        ));
    }
    Ok(Window {
        from_hz: f,
        to_hz: t,
    })
}

/// A frequency step of the `[beyond]` table over `w`: at most 5000 steps.
fn beyond_step(c: &Checker, key: &str, q: &Quantity, w: &Window) -> Result<f64> {
    let s = beyond_hz(c, key, q)?;
    if (w.to_hz - w.from_hz) / s > 5000.0 {
        return Err(c.fail(
            &format!("beyond.{key}"),
            s,
            "gives more than 5000 steps over its range",
        ));
    }
    Ok(s)
}

/// The voltages of the `[beyond]` table (V): the step, the end and the cubic model's step,
/// each step giving at most 200 voltages.
fn beyond_voltages(c: &Checker, b: &BeyondFile) -> Result<(f64, f64, f64)> {
    let voltage_step_v = c.quantity("beyond.voltage_step", &b.voltage_step, &envelope::VOLTAGE)?;
    let voltage_to_v = c.quantity("beyond.voltage_to", &b.voltage_to, &envelope::VOLTAGE)?;
    let cubic_voltage_step_v = c.quantity(
        "beyond.cubic_voltage_step",
        &b.cubic_voltage_step,
        &envelope::VOLTAGE,
    )?;
    for (key, step) in [
        ("beyond.voltage_step", voltage_step_v),
        ("beyond.cubic_voltage_step", cubic_voltage_step_v),
    ] {
        if voltage_to_v / step > 200.0 {
            return Err(c.fail(key, step, "gives more than 200 voltages"));
        }
    }
    Ok((voltage_step_v, voltage_to_v, cubic_voltage_step_v))
}

/// The `[beyond]` table: the windows of the continuation, the sweeps and the responses, their
/// steps, the voltages, and the links and modes of the models beyond the cubic single mode.
fn beyond_settings(c: &Checker, b: &BeyondFile) -> Result<BeyondSettings> {
    let window = |from, to| beyond_window(c, from, to);
    let step = |key: &str, q: &Quantity, w: &Window| beyond_step(c, key, q, w);
    let continuation = window(
        ("continuation_from", &b.continuation_from),
        ("continuation_to", &b.continuation_to),
    )?;
    let sweep = [
        window(
            ("sweep_from_paper", &b.sweep_from_paper),
            ("sweep_to_paper", &b.sweep_to_paper),
        )?,
        window(
            ("sweep_from_consistent", &b.sweep_from_consistent),
            ("sweep_to_consistent", &b.sweep_to_consistent),
        )?,
    ];
    let win = [
        window(
            ("window_from_paper", &b.window_from_paper),
            ("window_to_paper", &b.window_to_paper),
        )?,
        window(
            ("window_from_consistent", &b.window_from_consistent),
            ("window_to_consistent", &b.window_to_consistent),
        )?,
    ];
    let (voltage_step_v, voltage_to_v, cubic_voltage_step_v) = beyond_voltages(c, b)?;
    Ok(BeyondSettings {
        continuation,
        sweep_step_hz: step("sweep_step", &b.sweep_step, &sweep[0])
            .and_then(|s| step("sweep_step", &b.sweep_step, &sweep[1]).map(|_| s))?,
        sweep,
        response_step_hz: step("response_step", &b.response_step, &win[0])
            .and_then(|s| step("response_step", &b.response_step, &win[1]).map(|_| s))?,
        window: win,
        voltage_step_v,
        voltage_to_v,
        cubic_voltage_step_v,
        links: c.count("beyond.links", b.links, 4, 256, "links of the exact wing")?,
        response_links: c.count(
            "beyond.response_links",
            b.response_links,
            4,
            256,
            "links of the exact wing's responses",
        )?,
        modes: c.count(
            "beyond.modes",
            b.modes,
            1,
            8,
            "modes of the N-mode responses",
        )?,
        // At least 3: the convergence check compares N with N − 1 from N = 3 (the change
        // from 1 to 2 is the single-mode truncation itself).
        max_modes: c.count(
            "beyond.max_modes",
            b.max_modes,
            piezowing_model::structure::multimode::convergence::CONVERGENCE_FIRST_CHECKED,
            piezowing_model::structure::multimode::MAX_MODES,
            "modes of the convergence table",
        )?,
    })
}

/// Fig. 10's dragonfly reference: its frequency, its amplitude and the drawn cycle's samples.
fn fig10_settings(c: &Checker, f: &Fig10File) -> Result<Fig10Settings> {
    Ok(Fig10Settings {
        dragonfly_frequency_hz: c.quantity(
            "fig10.dragonfly_frequency",
            &f.dragonfly_frequency,
            &envelope::FREQUENCY,
        )?,
        dragonfly_amplitude_rad: c.quantity(
            "fig10.dragonfly_amplitude",
            &f.dragonfly_amplitude,
            &envelope::ANGLE,
        )?,
        samples_per_cycle: c.count(
            "fig10.samples_per_cycle",
            f.samples_per_cycle,
            8,
            4096,
            "samples of the drawn cycle",
        )?,
    })
}

/// The validity map's frequency window, its columns, its voltages and its rows.
fn validity_map_settings(c: &Checker, m: &ValidityMapFile) -> Result<ValidityMapSettings> {
    let from = c.quantity("validity_map.from", &m.from, &envelope::FREQUENCY)?;
    let to = c.quantity("validity_map.to", &m.to, &envelope::FREQUENCY)?;
    if to <= from {
        return Err(c.fail(
            "validity_map.to",
            to,
            format!("must be above validity_map.from = {from} Hz"),
        ));
    }
    Ok(ValidityMapSettings {
        window: Window {
            from_hz: from,
            to_hz: to,
        },
        frequencies: c.count(
            "validity_map.frequencies",
            m.frequencies,
            2,
            200,
            "columns of the map",
        )?,
        voltage_to_v: c.quantity("validity_map.voltage_to", &m.voltage_to, &envelope::VOLTAGE)?,
        voltages: c.count(
            "validity_map.voltages",
            m.voltages,
            2,
            200,
            "rows of the map",
        )?,
    })
}
