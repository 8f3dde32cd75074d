//! The opening page's verdict, written for a referee: the bottom line first, then what the
//! paper claims, what reproduces (each claim counted once, the calibration target and what is
//! computed from it apart from the predictions, within tolerances that are ours), under which
//! readings, the main finding, what to trust, and where the model holds (each failed check
//! with its size against its limit).

use std::fmt::Write as _;

use piezowing_model::choice::Choice;
use piezowing_model::error::Result;
use piezowing_model::structure::model::StructuralModel;

use piezowing_model::aero::options::AeroOptions;
use piezowing_model::structure::options::StructuralOptions;

use super::check_words::worst_failures;
use super::format::shown;
use super::format::{fmt_percent, fmt_plain, fmt_sig, markdown_table};
use super::fragments::{counts, tolerance_groups};
use super::survival::{baseline, still_share, Baseline};
use piezowing_core::context::{Context, CONFIGURATIONS};
use piezowing_core::headline::{HeadlineValue, ValueKind};
use piezowing_core::inputs::aero::AeroInputs;
use piezowing_core::inputs::case::Case;
use piezowing_core::inputs::targets::{PaperTargets, ToleranceKind};
use piezowing_core::quantities::{Quantity, Tenths, Volts};
use piezowing_core::resolve::ResolvedVariant;

/// How many of a configuration's predictions with a paper value are maxima that lie at the
/// end of their sweep (counted among the predictions, never as reproduced).
pub fn sweep_end_count(values: &[HeadlineValue], config: &str, targets: &PaperTargets) -> usize {
    values
        .iter()
        .filter(|v| v.config == config && v.kind == ValueKind::SweepEnd)
        .filter(|v| targets.get(v.quantity).is_some())
        .count()
}

/// A count as the opening page shows it, marked so that the book check can find it:
/// `<span class="count" data-config=… data-kind=…>1 of 10</span>`.
fn count_span(config: &str, kind: ValueKind, (reproduced, of): (usize, usize)) -> String {
    format!(
        "<span class=\"count\" data-config=\"{config}\" data-kind=\"{}\">{reproduced} of {of}</span>",
        kind.spelling()
    )
}

/// The multiple-scales amplitude at the peak of the resonance curve (m): where the forced
/// curve meets the backbone, σ = κa²/ω, Eq. (13) (derived) leaves (½μωa)² = (½k4F)², so
/// a_peak = |k4| F/(μ ω), whatever κ.
pub fn resonance_peak_amplitude_m(model: &StructuralModel, voltage_v: f64) -> f64 {
    let c = &model.coefficients;
    c.k4.abs() * voltage_v / (model.mu_per_s() * c.omega_rad_s)
}

/// The readings in which the `paper` configuration differs from the `consistent` one, in
/// words (the source of the amplitude is a method, not a reading, and is left out).
fn differing_readings(paper: &[(&str, &str)], consistent: &[(&str, &str)]) -> Vec<String> {
    let catalogue: Vec<(&str, Vec<(&str, &str)>)> = StructuralOptions::catalogue()
        .into_iter()
        .chain(AeroOptions::catalogue())
        .collect();
    paper
        .iter()
        .zip(consistent)
        .filter(|(p, c)| p.1 != c.1 && p.0 != "amplitude_source")
        .map(|(p, _)| match (p.0, p.1) {
            ("inertia_nonlinearity", "false") => {
                "the inertia nonlinearity of Eq. (11) (the term k₃(q²q̈ + qq̇²)) dropped".to_string()
            }
            ("separated_flow", "false") => "no separated-flow (post-stall) regime".to_string(),
            (key, spelling) => catalogue
                .iter()
                .find(|(k, _)| *k == key)
                .and_then(|(_, values)| values.iter().find(|(s, _)| *s == spelling))
                .map(|(_, meaning)| meaning.to_string())
                .unwrap_or_else(|| format!("{key} = {spelling}")),
        })
        .collect()
}

/// The opening page of the book, for a referee: the bottom line; what the paper claims; what
/// reproduces within our tolerances (each claim once; the calibration target with what is
/// computed from it alone apart from the predictions); under which readings; the main
/// physical finding; how much of the lift the flapping adds; what to trust; and where the
/// model holds, each failed check with its size. Every number comes from the run.
pub fn verdict_markdown(
    values: &[HeadlineValue],
    combinations: usize,
    beyond: &[HeadlineValue],
    ctx: &Context,
) -> Result<String> {
    let page = VerdictPage::new(values, beyond, ctx)?;
    let mut s = String::new();
    page.bottom_line(&mut s);
    page.claims(&mut s);
    page.reproduced_table(&mut s);
    page.tolerance_and_reproduced(&mut s);
    page.readings(&mut s)?;
    page.finding(&mut s);
    page.lift(&mut s);
    page.what_to_trust(&mut s, combinations);
    page.where_the_model_holds(&mut s);
    Ok(s)
}

/// What the sections of the opening page share: the run's headline values, its inputs, the
/// two configurations, and the numbers that more than one section quotes.
struct VerdictPage<'a> {
    values: &'a [HeadlineValue],
    beyond: &'a [HeadlineValue],
    targets: &'a PaperTargets,
    case: &'a Case,
    aero: &'a AeroInputs,
    paper: &'a ResolvedVariant,
    consistent: &'a ResolvedVariant,
    /// The highest and the lowest drive voltage (V).
    top: f64,
    low: f64,
    top_v: Volts,
    /// The `consistent` configuration's tip at the top voltage, and the paper's (mm).
    tip_consistent: Option<f64>,
    tip_quoted: Option<f64>,
    /// What the damping is fitted to, in words.
    fitted: String,
    /// The `paper` configuration's lift without flapping, and with it at each voltage.
    still: Baseline,
}

/// A missing number as a dash.
fn or_dash(s: Option<String>) -> String {
    s.unwrap_or_else(|| "—".into())
}

impl<'a> VerdictPage<'a> {
    /// Gather what the sections share from the run.
    fn new(
        values: &'a [HeadlineValue],
        beyond: &'a [HeadlineValue],
        ctx: &'a Context,
    ) -> Result<Self> {
        let targets = &ctx.inputs.targets;
        let case = &ctx.inputs.wing;
        let paper = ctx.variant("paper")?;
        let voltages = &case.drive.voltages_v;
        let top = voltages.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let low = voltages.iter().copied().fold(f64::INFINITY, f64::min);
        let top_v = Volts::of(top);
        let tip_consistent = values
            .iter()
            .find(|v| v.quantity == Quantity::TipAmplitude(top_v) && v.config == "consistent")
            .and_then(|v| v.value);
        let fitted = paper
            .calibration()
            .map(|c| format!("{} mm at {:.0} V", fmt_plain(c.target_m * 1e3), c.voltage_v))
            .unwrap_or_else(|| "the paper's tip".into());
        Ok(Self {
            values,
            beyond,
            targets,
            case,
            aero: case.aero()?,
            paper,
            consistent: ctx.variant("consistent")?,
            top,
            low,
            top_v,
            tip_consistent,
            tip_quoted: targets.get(Quantity::TipAmplitude(top_v)).map(|t| t.value),
            fitted,
            still: baseline(ctx, "paper")?,
        })
    }

    /// The paper's value of `q`, as it prints it.
    fn quoted(&self, q: Quantity) -> Option<String> {
        self.targets.get(q).map(|t| fmt_plain(t.value))
    }

    /// The bottom line: the tips need a PZT without stiffness and a fitted damping; how many
    /// aerodynamic numbers reproduce; the share of the lift a still wing has.
    fn bottom_line(&self, s: &mut String) {
        let (top, fitted) = (self.top, &self.fitted);
        let tip_ratio = match (self.tip_consistent, self.tip_quoted) {
            (Some(a), Some(b)) => fmt_percent(a / b).trim_start_matches('+').to_string(),
            _ => "—".into(),
        };
        let still_pct = still_share(&self.still)
            .map(|x| fmt_percent(x).trim_start_matches('+').to_string())
            .unwrap_or_else(|| "—".into());
        let aero_claims: Vec<&HeadlineValue> = self
            .values
            .iter()
            .filter(|v| v.config == "paper" && self.targets.get(v.quantity).is_some())
            .filter(|v| {
                !matches!(
                    v.quantity,
                    Quantity::TipAmplitude(_) | Quantity::FlapAngle(_)
                )
            })
            .collect();
        let aero_reproduced = aero_claims
            .iter()
            .filter(|v| {
                self.targets
                    .get(v.quantity)
                    .is_some_and(|t| v.reproduces(t))
            })
            .count();
        let _ = writeln!(
            s,
            "**Bottom line.** The paper's tip amplitudes are reproduced only by a reading of its \
             model in which the PZT layer adds no stiffness to the root and the damping is fitted \
             to the paper's {fitted}; with the stiffness that Table 2 implies, the tip moves {} mm \
             at {top:.0} V, {tip_ratio} of the paper's {} mm. {} of the paper's aerodynamic numbers \
             {} reproduced, and {still_pct} of the lift the model computes at {top:.0} V is that of \
             a wing that does not flap.\n",
            or_dash(self.tip_consistent.map(fmt_sig)),
            or_dash(self.tip_quoted.map(fmt_plain)),
            if aero_reproduced == 0 {
                "None".to_string()
            } else {
                format!("{aero_reproduced} of {}", aero_claims.len())
            },
            if aero_reproduced == 1 { "is" } else { "are" },
        );
    }

    /// What the paper claims: the wing, its drive, its flapping angles and its payload.
    fn claims(&self, s: &mut String) {
        let flap: Vec<String> = self
            .case
            .drive
            .voltages_v
            .iter()
            .filter_map(|&v| {
                self.quoted(Quantity::FlapAngle(Volts::of(v)))
                    .map(|a| format!("{a}° ({v:.0} V)"))
            })
            .collect();
        let u = Tenths::of(self.aero.operating.flight_speed_m_s);
        let _ = writeln!(
            s,
            "**The paper claims** that a {} × {} mm Mylar wing with a PZT-5H unimorph at its root, \
             driven at {} Hz, flaps through {} like a dragonfly, and that two such wings at {} m/s \
             carry a payload of {} g. It quotes {} numbers ([each of them](report.md#the-numbers)); \
             the page counts each claim once.\n",
            fmt_plain(self.case.length_m() * 1e3),
            fmt_plain(self.case.beam.substrate.width_m * 1e3),
            fmt_plain(self.paper.model.drive_hz()),
            flap.join(" and "),
            fmt_plain(self.aero.operating.flight_speed_m_s),
            or_dash(self.quoted(Quantity::Payload(self.top_v, u))),
            self.targets.targets.len(),
        );
    }

    /// The table of what reproduces, per kind of number and configuration.
    fn reproduced_table(&self, s: &mut String) {
        let [pp, pc, pd, ps] = counts(self.values, "paper", self.targets);
        let [cp, cc, cd, cs] = counts(self.values, "consistent", self.targets);
        let calibrated_cell = |config: &str, c: (usize, usize)| {
            let span = count_span(config, ValueKind::Calibrated, c);
            if c.1 == 0 {
                format!("{span} (no calibration)")
            } else {
                span
            }
        };
        s.push_str(&markdown_table(
            &[
                "claims reproduced within our tolerance",
                "the `paper` configuration",
                "the `consistent` configuration",
            ],
            &[
                vec![
                    "**independent predictions** (a sweep end is a miss)".into(),
                    count_span("paper", ValueKind::Prediction, pp),
                    count_span("consistent", ValueKind::Prediction, cp),
                ],
                vec![
                    "selected: scored by the option search that chose the reading (not independent)"
                        .into(),
                    count_span("paper", ValueKind::Selected, ps),
                    count_span("consistent", ValueKind::Selected, cs),
                ],
                vec![
                    "the calibration target and what is computed from it alone (equal by construction)"
                        .into(),
                    calibrated_cell("paper", pc),
                    calibrated_cell("consistent", cc),
                ],
                vec![
                    "derived from a prediction (flapping angles, payload)".into(),
                    count_span("paper", ValueKind::Derived, pd),
                    count_span("consistent", ValueKind::Derived, cd),
                ],
            ],
        ));
    }

    /// The `paper` configuration's reproduced predictions in words: "the tip amplitude (… mm
    /// against … mm, +3.2%, selected)".
    fn reproduced_predictions(&self) -> Vec<String> {
        self.values
            .iter()
            .filter(|v| {
                v.config == "paper" && matches!(v.kind, ValueKind::Prediction | ValueKind::Selected)
            })
            .filter_map(|v| {
                let t = self.targets.get(v.quantity)?;
                v.reproduces(t).then(|| {
                    let err = match (t.tolerance_kind, v.value) {
                        (ToleranceKind::Relative, Some(x)) => {
                            format!(", {}", fmt_percent((x - t.value) / t.value))
                        }
                        _ => String::new(),
                    };
                    let selected = if v.kind == ValueKind::Selected {
                        ", selected"
                    } else {
                        ""
                    };
                    format!(
                        "the {} ({} {} against {} {}{err}{selected})",
                        v.quantity.describe(),
                        shown(v),
                        v.quantity.unit(),
                        self.quoted(v.quantity).unwrap_or_default(),
                        t.unit
                    )
                })
            })
            .collect()
    }

    /// The spread of the `consistent` configuration's thrust at the check angle over the
    /// voltages, (max − min)/|mean|.
    fn thrust_check_spread(&self) -> f64 {
        let thrust_check: Vec<f64> = self
            .values
            .iter()
            .filter(|v| {
                v.config == "consistent" && matches!(v.quantity, Quantity::ThrustAtAngle(..))
            })
            .filter_map(|v| v.value)
            .collect();
        let (lo, hi) = thrust_check
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| {
                (a.min(x), b.max(x))
            });
        let mean = thrust_check.iter().sum::<f64>() / thrust_check.len().max(1) as f64;
        (hi - lo) / mean.abs()
    }

    /// Our tolerances, and what each configuration reproduces within them.
    fn tolerance_and_reproduced(&self, s: &mut String) {
        let (low, top) = (self.low, self.top);
        let reproduced_predictions = self.reproduced_predictions();
        let _ = writeln!(
            s,
            "\nOur tolerance, not the paper's (it states none): {}. The `paper` configuration \
             reproduces {}; {} of its predictions are maxima the model puts at a sweep's end. The \
             `consistent` configuration's reproduced claim is the sign of the thrust at {}° (one \
             sentence of the paper, at three voltages): the drag of an almost still plate ({} \
             change from {low:.0} to {top:.0} V).\n",
            tolerance_groups(self.targets),
            if reproduced_predictions.is_empty() {
                "no prediction".to_string()
            } else {
                reproduced_predictions.join(", ")
            },
            sweep_end_count(self.values, "paper", self.targets),
            fmt_plain(self.aero.operating.theta_a_check_rad.to_degrees()),
            fmt_percent(self.thrust_check_spread()).trim_start_matches('+'),
        );
    }

    /// Under which readings: where the `paper` configuration differs from the `consistent` one.
    fn readings(&self, s: &mut String) -> Result<()> {
        let file = &self.case.file;
        let pa = self.aero.variant("paper", file)?.options;
        let ca = self.aero.variant("consistent", file)?.options;
        let mut readings = differing_readings(
            &self.paper.model.options.spellings(),
            &self.consistent.model.options.spellings(),
        );
        readings.extend(differing_readings(&pa.spellings(), &ca.spellings()));
        let fitted = &self.fitted;
        let _ = writeln!(
            s,
            "**Readings.** The `paper` configuration is the reading of the printed model that the \
             coded searches find closest to the paper ([structure](structure.md#the-option-search), \
             [aerodynamics](aerodynamics.md#the-option-search-and-the-ablation)): {}; and ζ fitted \
             to {fitted}. The `consistent` configuration reads Table 2 as physics: the PZT stiffens \
             the root, every nonlinear term is kept, DeLaurier's defaults.\n",
            readings.join("; "),
        );
        Ok(())
    }

    /// The main physical finding: with the PZT's stiffness the wing is driven far below its
    /// resonance, where the peak amplitude is that of Eq. (13) (`resonance_peak_amplitude_m`).
    fn finding(&self, s: &mut String) {
        let (model, top) = (&self.consistent.model, self.top);
        let f1 = model.coefficients.frequency_hz();
        let peak_mm = resonance_peak_amplitude_m(model, top) * 1e3;
        let _ = writeln!(
            s,
            "**The finding.** With the PZT's stiffness the first natural frequency is {} Hz, {}× \
             the {} Hz drive: far below resonance, the tip moves {} mm at {top:.0} V, and even at \
             its own resonance only {} mm (ζ = {}, multiple scales). The paper's numbers need a PZT \
             without stiffness and without the inertia nonlinearity \
             ([why](wing.md#the-two-configurations-and-why-they-differ)).\n",
            fmt_sig(f1),
            fmt_sig(f1 / model.drive_hz()),
            fmt_plain(model.drive_hz()),
            or_dash(self.tip_consistent.map(fmt_sig)),
            fmt_sig(peak_mm),
            fmt_plain(model.damping_ratio),
        );
    }

    /// The lift without flapping, and what the flapping adds at each voltage.
    fn lift(&self, s: &mut String) {
        let still = &self.still;
        let added: Vec<String> = still
            .flapping
            .iter()
            .map(|&(v, _, lift)| {
                format!(
                    "{} g at {v:.0} V ({})",
                    fmt_sig(lift - still.still_g),
                    fmt_percent((lift - still.still_g) / lift).trim_start_matches('+')
                )
            })
            .collect();
        let _ = writeln!(
            s,
            "**The lift.** A wing of the `paper` configuration that does not flap carries {} g at \
             {} m/s and θa = {}°; the flapping adds {} ([the lift without \
             flapping](aerodynamics.md#the-lift-without-flapping)).\n",
            fmt_sig(still.still_g),
            fmt_plain(self.aero.operating.flight_speed_m_s),
            fmt_plain(self.aero.operating.theta_a_rad.to_degrees()),
            added.join(", "),
        );
    }

    /// What to trust: the numerics, the `paper` configuration's structural match after a
    /// choice among `combinations` readings, the aerodynamics, the finding.
    fn what_to_trust(&self, s: &mut String, combinations: usize) {
        let structural_predictions = self
            .values
            .iter()
            .filter(|v| v.config == "paper" && v.kind == ValueKind::Prediction)
            .filter(|v| matches!(v.quantity, Quantity::TipAmplitude(_)))
            .filter(|v| self.targets.get(v.quantity).is_some())
            .count();
        let _ = writeln!(
            s,
            "**What to trust.** *The numerics*: verified against closed forms and independent \
             methods ([Verification](verification.md)). *The `paper` configuration's structural \
             match*: {} independent {}, after a choice among {} distinct combinations of \
             readings (scored on the other quoted tips and angles) and one fitted ζ: it shows how \
             the paper's numbers can arise, not how the wing behaves. *The aerodynamics*: an illustration of DeLaurier's model, no lift \
             maximum inside any sweep. *The finding*: Table 2 with an Euler–Bernoulli beam; see \
             [where](validity.md) and [how far](beyond.md) the model holds, and [what survives a \
             better model](#what-survives-a-better-model).\n",
            structural_predictions,
            if structural_predictions == 1 {
                "number"
            } else {
                "numbers"
            },
            combinations,
        );
    }

    /// Per configuration: how many of its quoted numbers are computed where every check
    /// passes, and the failed checks at their worst.
    fn held_per_configuration(&self) -> Vec<String> {
        let mut held = vec![];
        for config in CONFIGURATIONS {
            let quoted: Vec<&HeadlineValue> = self
                .values
                .iter()
                .filter(|v| v.config == config && self.targets.get(v.quantity).is_some())
                .collect();
            let trusted = quoted
                .iter()
                .filter(|v| v.validity.as_ref().is_some_and(|x| x.ok))
                .count();
            let failed = worst_failures(quoted.iter().copied());
            held.push(format!(
                "the `{config}` configuration: {trusted} of its {} numbers are computed where every \
                 check passes{}",
                quoted.len(),
                if failed.is_empty() {
                    String::new()
                } else {
                    format!(
                        "; failed, each at its worst against its limit: {}",
                        failed.join("; ")
                    )
                }
            ));
        }
        held
    }

    /// The sentence on the geometrically exact wing calibrated as the paper's model is (empty
    /// where it was not computed).
    fn exact_wing_sentence(&self) -> String {
        let top = self.top;
        let calibrated_tip = self.beyond.iter().find(|v| {
            v.quantity == Quantity::TipAmplitudeExactCalibrated(self.top_v) && v.config == "paper"
        });
        match (
            self.beyond
                .iter()
                .find(|v| v.quantity == Quantity::DampingExactCalibrated && v.config == "paper")
                .and_then(|v| v.value),
            calibrated_tip.and_then(|v| v.value),
            self.tip_quoted,
        ) {
            (Some(zeta), Some(tip), Some(t)) => {
                let failed = worst_failures(calibrated_tip.into_iter());
                format!(
                    " The geometrically exact wing, given its own damping ratio for the same \
                     calibration target (ζ = {}), deflects {} mm at {top:.0} V ({} against the \
                     paper's {} mm); {} ([how far the model \
                     holds](beyond.md#the-exact-wing-calibrated-as-the-papers-model-is)).",
                    fmt_sig(zeta),
                    fmt_sig(tip),
                    fmt_percent(tip / t - 1.0),
                    fmt_plain(t),
                    if failed.is_empty() {
                        "its discretisation is converged".to_string()
                    } else {
                        format!("not converged: {}", failed.join("; "))
                    },
                )
            }
            _ => String::new(),
        }
    }

    /// Where the model holds: the exact wing's sentence and the per-configuration counts.
    fn where_the_model_holds(&self, s: &mut String) {
        let exact_sentence = self.exact_wing_sentence();
        let _ = writeln!(
            s,
            "**Where the model holds.** Each number carries the verdict of the result it comes \
             from ([the checks](validity.md)).{exact_sentence}\n\n- {}.",
            self.held_per_configuration().join(".\n- "),
        );
    }
}
