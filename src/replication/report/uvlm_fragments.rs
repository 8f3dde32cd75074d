//! The fragment `aero_survival`: what survives the vortex lattice (issue 30). The lift,
//! thrust and payload of the pair under each DeLaurier reading beside the vortex lattice's
//! rigid flapping at the paper's quoted angles, each with its verdict, and the payload under
//! both readings of the paper's wing count.

use piezowing_model::error::Result;

use super::format::{fmt_sig, markdown_table};
use super::fragments::holds;
use piezowing_core::context::{Context, CONFIGURATIONS};
use piezowing_core::headline::HeadlineValue;
use piezowing_core::quantities::{Quantity, Tenths, UvlmQuantity as U, Volts};

/// The value of `q` for configuration `config` among `values`.
fn find<'a>(values: &'a [HeadlineValue], q: Quantity, config: &str) -> Option<&'a HeadlineValue> {
    values
        .iter()
        .find(|v| v.quantity == q && v.config == config)
}

/// "value" of a number scaled to the pair (`to_pair`) and in the table's unit (`scale`),
/// plus `offset`, with "(**no**)" where its model does not hold; "—" where there is none.
fn marked_cell(v: Option<&HeadlineValue>, to_pair: f64, scale: f64, offset: f64) -> String {
    match v.and_then(|v| v.value.map(|x| (v, x))) {
        None => "—".into(),
        Some((v, x)) => {
            let verdict = match &v.validity {
                Some(c) if !c.ok => " (**no**)",
                _ => "",
            };
            format!("{}{verdict}", fmt_sig(x * to_pair * scale + offset))
        }
    }
}

/// The bending lattice's counterpart of a DeLaurier number (lift or thrust at a voltage).
fn bending_quantity(q: Quantity) -> Option<Quantity> {
    match q {
        Quantity::Lift(v, _) => Some(Quantity::UvlmFlexibleLift(v)),
        Quantity::Thrust(v, _) => Some(Quantity::UvlmFlexibleThrust(v)),
        _ => None,
    }
}

/// One row of the vortex lattice: its value (scaled) and its verdict.
fn uvlm_cells(beyond: &[HeadlineValue], q: U, scale: f64) -> [String; 2] {
    match find(beyond, Quantity::Uvlm(q), CONFIGURATIONS[0]) {
        Some(v) => [v.value.map_or("—".into(), |x| fmt_sig(x * scale)), holds(v)],
        None => ["—".into(), "—".into()],
    }
}

/// The fragment `aero_survival`.
pub fn aero_survival_markdown(
    values: &[HeadlineValue],
    beyond: &[HeadlineValue],
    ctx: &Context,
) -> Result<String> {
    let case = &ctx.inputs.wing;
    let aero = case.aero()?;
    let u = Tenths::of(aero.operating.flight_speed_m_s);
    let weight = case.pair_weight_g();
    let targets = &ctx.inputs.targets;
    // Each reading's factor from its own lift to the pair's (Eq. 24's factor two is the pair).
    let mut to_pair = vec![];
    let mut still = vec![];
    for name in CONFIGURATIONS {
        let spec = aero.variant(name, &case.file)?;
        to_pair.push(2.0 / spec.options.span_integral.factor());
        still.push(super::survival::baseline(ctx, name)?.still_g);
    }
    let paper = |q: Quantity| targets.get(q).map(|t| t.value);
    let (lift90, lift120) = (Quantity::Lift(Volts(90), u), Quantity::Lift(Volts(120), u));
    let thrust120 = Quantity::Thrust(Volts(120), u);
    let mut rows = vec![];
    let mut row = |label: &str, paper_cell: String, q: Option<Quantity>, uq: U, scale: f64| {
        let mut r = vec![label.to_string(), paper_cell];
        for (i, name) in CONFIGURATIONS.iter().enumerate() {
            r.push(match q {
                Some(q) => marked_cell(find(values, q, name), to_pair[i], scale, 0.0),
                None => fmt_sig(still[i] * to_pair[i]),
            });
        }
        r.extend(uvlm_cells(beyond, uq, scale));
        for name in CONFIGURATIONS {
            let bending = q.and_then(bending_quantity);
            r.push(bending.map_or("—".into(), |b| {
                marked_cell(find(beyond, b, name), 1.0, scale, 0.0)
            }));
        }
        rows.push(r);
    };
    let quoted = |q: Quantity| paper(q).map_or("—".into(), fmt_sig);
    row(
        "lift without flapping (g)",
        "—".into(),
        None,
        U::SteadyLift,
        1.0,
    );
    row(
        "lift at 90 V (g)",
        quoted(lift90),
        Some(lift90),
        U::Rigid31Lift,
        1.0,
    );
    row(
        "lift at 120 V (g)",
        quoted(lift120),
        Some(lift120),
        U::Rigid34Lift,
        1.0,
    );
    row(
        "thrust at 120 V (mN)",
        paper(thrust120).map_or("—".into(), |t| fmt_sig(t * 1e3)),
        Some(thrust120),
        U::Rigid34Thrust,
        1e3,
    );
    rows.push(payload_row(
        values,
        beyond,
        paper(lift120),
        lift120,
        &to_pair,
        weight,
    ));
    let header = survival_header();
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    Ok(format!(
        "{}\nEvery number is the pair's: each DeLaurier reading's lift times two over its span \
         integral's factor (Eq. 24's factor two already integrates the pair), the vortex \
         lattice's two plates root to root (inviscid: no skin friction). The DeLaurier columns \
         fly each configuration's own tip at that voltage; the vortex lattice flies the \
         paper's quoted flapping angles as rigid flapping about the root chord at the drive \
         frequency, and bending: each wing in its configuration's single mode at that \
         configuration's tip at the voltage (the structure's motion, inextensible). \"(**no**)\": \
         the number's model does not hold there (for the bending lattice, the structure's or the \
         lattice's checks). The payload \
         is the pair's lift less the pair's weight, {} g; the paper's column reads its lift \
         both ways (one wing's, as the paper says, and the pair's, as its Eq. 24 computes). \
         Data: `data/beyond.csv` (`uvlm_*`), `data/headline.csv`.\n",
        markdown_table(&header, &rows),
        fmt_sig(weight)
    ))
}

/// The payload at 120 V, the pair's lift less the pair's `weight` (g), in each column of
/// [`aero_survival_markdown`]: the paper's quoted lift (`quoted`) read both ways, each
/// DeLaurier reading's (its lift times `to_pair`), the rigid lattice's and the bending ones'.
fn payload_row(
    values: &[HeadlineValue],
    beyond: &[HeadlineValue],
    quoted: Option<f64>,
    lift120: Quantity,
    to_pair: &[f64],
    weight: f64,
) -> Vec<String> {
    let mut payload = vec!["payload at 120 V (g)".to_string()];
    payload.push(match quoted {
        Some(l) => format!(
            "{} if its {} g is one wing's, {} if the pair's",
            fmt_sig(2.0 * l - weight),
            fmt_sig(l),
            fmt_sig(l - weight)
        ),
        None => "—".into(),
    });
    for (i, name) in CONFIGURATIONS.iter().enumerate() {
        payload.push(match find(values, lift120, name).and_then(|v| v.value) {
            Some(l) => fmt_sig(l * to_pair[i] - weight),
            None => "—".into(),
        });
    }
    let lattice = find(beyond, Quantity::Uvlm(U::Rigid34Lift), CONFIGURATIONS[0]);
    payload.push(
        lattice
            .and_then(|v| v.value)
            .map_or("—".into(), |l| fmt_sig(l - weight)),
    );
    payload.push(lattice.map_or("—".into(), holds));
    for name in CONFIGURATIONS {
        let bending = find(beyond, Quantity::UvlmFlexibleLift(Volts(120)), name);
        payload.push(marked_cell(bending, 1.0, 1.0, -weight));
    }
    payload
}

/// The columns of [`aero_survival_markdown`]'s table.
fn survival_header() -> Vec<String> {
    ["number (the pair)".to_string(), "the paper".to_string()]
        .into_iter()
        .chain(CONFIGURATIONS.iter().map(|n| format!("DeLaurier, `{n}`")))
        .chain([
            "vortex lattice, rigid (±31° at 90 V, ±34° at 120 V)".to_string(),
            "vortex lattice holds".to_string(),
        ])
        .chain(
            CONFIGURATIONS
                .iter()
                .map(|n| format!("vortex lattice, bending in `{n}`'s mode at its tip")),
        )
        .collect()
}
