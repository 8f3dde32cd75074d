//! One wing or the pair: the two readings of the paper's quoted lift, and what each gives.
//!
//! The paper calls its lift that "pertaining to single wing" and makes its payload as
//! 2 × lift − weight of two wings, a pair made of one wing doubled; its Eq. (24), as printed,
//! integrates twice over one wing, which is the pair already. The `paper` configuration reads
//! Eq. (24) as printed, so its reported lift is the pair's, and the payload formula doubles it
//! again. This fragment states both readings of the quoted number with the model's value under
//! each, so that no page has to.

use std::fmt::Write as _;

use piezowing_model::aero::options::SpanIntegral;
use piezowing_model::choice::Choice;
use piezowing_model::error::Result;

use super::format::{fmt_percent, fmt_sig};
use piezowing_core::context::Context;
use piezowing_core::headline::HeadlineValue;
use piezowing_core::quantities::{Quantity, Tenths, Volts};

/// The fragment `wing_count.md` for the `paper` configuration's headline values.
pub fn wing_count_markdown(values: &[HeadlineValue], ctx: &Context) -> Result<String> {
    let aero = ctx.inputs.wing.aero()?;
    let config = "paper";
    let spec = aero.variant(config, &ctx.inputs.wing.file)?;
    let reports_pair = spec.options.span_integral == SpanIntegral::Eq24FactorTwo;
    let u = Tenths::of(aero.operating.flight_speed_m_s);
    let weight = ctx.inputs.wing.pair_weight_g();
    let mut s = String::new();
    for &v in &ctx.inputs.wing.drive.voltages_v {
        let (lift_q, payload_q) = (
            Quantity::Lift(Volts::of(v), u),
            Quantity::Payload(Volts::of(v), u),
        );
        let (Some(quoted_lift), Some(quoted_payload)) = (
            ctx.inputs.targets.get(lift_q),
            ctx.inputs.targets.get(payload_q),
        ) else {
            continue;
        };
        let Some(reported) = values
            .iter()
            .find(|h| h.config == config && h.quantity == lift_q)
            .and_then(|h| h.value)
        else {
            continue;
        };
        let (p, q) = (quoted_lift.value, quoted_payload.value);
        // The model's one wing and pair under its own span integral.
        let (one_wing, pair) = if reports_pair {
            (reported / 2.0, reported)
        } else {
            (reported, 2.0 * reported)
        };
        let miss = |model: f64, paper: f64| fmt_percent(model / paper - 1.0);
        let _ = writeln!(
            s,
            "At {v:.0} V and {u} m/s the `{config}` configuration reports {} g, which is {} \
             (its span integral: `{}`). The paper's {} g has two readings:\n",
            fmt_sig(reported),
            if reports_pair {
                "the pair's lift (Eq. (24)'s factor two, as printed)"
            } else {
                "one wing's lift"
            },
            spec.options.span_integral.spelling(),
            fmt_sig(p),
        );
        let _ = writeln!(
            s,
            "- **One wing**, as the paper says (\"pertaining to single wing\") and as its payload \
             arithmetic uses it ({} × 2 − {} = {} g, so the two wings weigh {} g in the paper): \
             the model's one wing is {} g, {} from the paper's; the model's pair, {} g, less the \
             pair's weight {} g leaves {} g against the quoted {} g ({}).",
            fmt_sig(p),
            fmt_sig(2.0 * p - q),
            fmt_sig(q),
            fmt_sig(2.0 * p - q),
            fmt_sig(one_wing),
            miss(one_wing, p),
            fmt_sig(pair),
            fmt_sig(weight),
            fmt_sig(pair - weight),
            fmt_sig(q),
            miss(pair - weight, q),
        );
        let _ = writeln!(
            s,
            "- **The pair**, as Eq. (24) is printed: the model's pair is {} g, {} from the \
             paper's; the paper's payload on this reading would be {} − {} = {} g, and the \
             model's {} g ({}). The headline table compares the reported {} g with {} g, and \
             its payload, twice the reported lift less the weight ({} g), with {} g: the \
             paper's arithmetic applied to a pair, that is four wings' lift.\n",
            fmt_sig(pair),
            miss(pair, p),
            fmt_sig(p),
            fmt_sig(2.0 * p - q),
            fmt_sig(q - p),
            fmt_sig(pair - weight),
            miss(pair - weight, q - p),
            fmt_sig(reported),
            fmt_sig(p),
            fmt_sig(2.0 * reported - weight),
            fmt_sig(q),
        );
    }
    Ok(s)
}
