//! The fragment `air_damping`: the air's own damping of each configuration (issue 30) beside
//! its structural damping ratio, the tip with both, and what structural ratio would still
//! give the configuration's own tip; every number with its verdict, and the sentences
//! drawn from the numbers.

use piezowing_model::error::Result;

use super::format::{fmt_sig, markdown_table};
use super::fragments::holds;
use piezowing_core::context::{Context, CONFIGURATIONS};
use piezowing_core::headline::HeadlineValue;
use piezowing_core::quantities::{Quantity, Volts};

fn find(values: &[HeadlineValue], q: Quantity, config: &str) -> Option<HeadlineValue> {
    values
        .iter()
        .find(|v| v.quantity == q && v.config == config)
        .cloned()
}

/// The lattice's air against DeLaurier's for configuration `name`: its ratio `z`, DeLaurier's
/// `air_ratio`, and its tip with both dampings `tip_mm` (mm).
fn lattice_sentence(name: &str, z: f64, air_ratio: f64, tip_mm: f64) -> String {
    format!(
        "The vortex lattice, its wing bending in \"{name}\"'s mode at the same \
         tip, takes {} work from it: its ratio is {} ({} of DeLaurier's), and \
         its tip with both is {} mm.",
        if z < air_ratio { "less" } else { "more" },
        fmt_sig(z),
        fmt_sig(z / air_ratio),
        fmt_sig(tip_mm)
    )
}

/// The air's damping ratio `air` of configuration `name` at `v` V against its structural
/// `zeta`: the tip with both, and the structural ζ (`left`) that keeps the vacuum tip `tip`
/// (mm), or that none does.
fn air_sentence(
    name: &str,
    v: i64,
    zeta: f64,
    tip: f64,
    air: f64,
    coupled: Option<f64>,
    left: Option<f64>,
) -> String {
    let coupled = coupled.map_or("—".into(), fmt_sig);
    match left {
        Some(l) => format!(
            "For \"{name}\" at {v} V the air's ratio, {}, is {} times its structural \
             ζ = {}: with the air in it a structural ζ of {} gives the same {} mm tip, \
             and the tip with both ratios is {coupled} mm.",
            fmt_sig(air),
            fmt_sig(air / zeta),
            fmt_sig(zeta),
            fmt_sig(l),
            fmt_sig(tip)
        ),
        None => format!(
            "For \"{name}\" at {v} V the air alone damps {} times as much as its \
             structural ζ = {} (its ratio is {}): no structural damping gives its {} mm \
             tip once the air is in the equation, and the tip with both ratios is \
             {coupled} mm.",
            fmt_sig(air / zeta),
            fmt_sig(zeta),
            fmt_sig(air),
            fmt_sig(tip)
        ),
    }
}

/// The fragment `air_damping`.
pub fn air_damping_markdown(beyond: &[HeadlineValue], ctx: &Context) -> Result<String> {
    let mut rows = vec![];
    let mut lattice_rows = vec![];
    let mut sentences = vec![];
    let mut lattice_sentences = vec![];
    for name in CONFIGURATIONS {
        let variant = ctx.variant(name)?;
        let zeta = variant.model.damping_ratio;
        let mut first = None;
        for v in ctx.comparison_voltages() {
            let volts = Volts::of(v);
            let (Some(air), Some(coupled), Some(left)) = (
                find(beyond, Quantity::AirDamping(volts), name),
                find(beyond, Quantity::TipAmplitudeCoupled(volts), name),
                find(beyond, Quantity::StructuralDampingWithAir(volts), name),
            ) else {
                continue;
            };
            let tip_mm = variant.amplitude(v)? * 1e3;
            let air_ratio = air.value.unwrap_or(f64::NAN);
            let lattice = find(beyond, Quantity::UvlmAirDamping(volts), name);
            let lattice_tip = find(beyond, Quantity::UvlmTipCoupled(volts), name);
            let value_and_verdict = |v: &Option<HeadlineValue>| match v {
                Some(v) => [v.value.map_or("—".into(), fmt_sig), holds(v)],
                None => ["—".into(), "—".into()],
            };
            rows.push(vec![
                format!("\"{name}\""),
                format!("{}", volts.0),
                fmt_sig(tip_mm),
                fmt_sig(zeta),
                fmt_sig(air_ratio),
                holds(&air),
                coupled.value.map_or("—".into(), fmt_sig),
                holds(&coupled),
                left.value.map_or("none".into(), fmt_sig),
            ]);
            if lattice.is_some() || lattice_tip.is_some() {
                let mut row = vec![format!("\"{name}\""), format!("{}", volts.0)];
                row.push(fmt_sig(air_ratio));
                row.extend(value_and_verdict(&lattice));
                row.extend(value_and_verdict(&lattice_tip));
                lattice_rows.push(row);
            }
            if first.is_none()
                && ctx
                    .inputs
                    .targets
                    .get(Quantity::TipAmplitude(volts))
                    .is_some()
            {
                first = Some((volts.0, tip_mm, air_ratio, coupled.value, left.value));
                if let (Some(z), Some(t)) = (
                    lattice.and_then(|l| l.value),
                    lattice_tip.and_then(|l| l.value),
                ) {
                    lattice_sentences.push(lattice_sentence(name, z, air_ratio, t));
                }
            }
        }
        if let Some((v, tip, air, coupled, left)) = first {
            sentences.push(air_sentence(name, v, zeta, tip, air, coupled, left));
        }
    }
    let header = [
        "configuration",
        "V",
        "tip in vacuum (mm)",
        "structural ζ",
        "air's ζ",
        "holds",
        "tip with both (mm)",
        "holds",
        "structural ζ for the same tip",
    ];
    let lattice_header = [
        "configuration",
        "V",
        "air's ζ, DeLaurier",
        "air's ζ, vortex lattice",
        "holds",
        "tip with the lattice's air (mm)",
        "holds",
    ];
    Ok(format!(
        "{}\n{}\n\n{}\n{}\n\nThe air's ζ is one wing's cycle-mean input power in DeLaurier's section model \
         (dP_in = dN ḣ cos(θ − θa) + dF_X ḣ sin(θ − θa), over the span) over M ω_n ω² a², the \
         power the single mode's viscous term 2ζMω_n q̇ would dissipate at the same tip a; the \
         tip with both is the fixed point a = A(ζ + ζ_air(a)). The vortex lattice's ζ is the same \
         ratio of the power its loads take from the wing bending in the single mode (−Σ F · v \
         over its segments and panels, one wing), and its tip with both the same fixed point, \
         a root found by Brent's method to a thousandth of the tip, at the lowest voltage whose \
         tip the paper quotes. Data: `data/beyond.csv` (`air_damping_ratio_*`, \
         `tip_amplitude_*_coupled`, `structural_damping_ratio_with_air_*`, \
         `uvlm_air_damping_ratio_*`, `uvlm_tip_amplitude_*_coupled`).\n",
        markdown_table(&header, &rows),
        sentences.join(" "),
        markdown_table(&lattice_header, &lattice_rows),
        lattice_sentences.join(" ")
    ))
}
