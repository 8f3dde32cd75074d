//! What survives a better model, in one table, and where the lift comes from: the fragments
//! `survival` (the paper's structural numbers and the lift at the highest voltage under every
//! structural model of this replication) and `aero_baseline` (the lift of the wing that does
//! not flap against the lift at each voltage).

use std::fmt::Write as _;

use piezowing_model::aero::flight::{aero_validity, grams_force};
use piezowing_model::error::Result;
use piezowing_model::motion::tip_over_length_angle_rad;
use piezowing_model::structure::options::Stiffness;
use piezowing_model::validity::Validity;

use super::check_words::plain_checks;
use super::format::{fmt_percent, fmt_plain, fmt_sig, markdown_table};
use piezowing_core::context::{Context, CONFIGURATIONS};
use piezowing_core::headline::HeadlineValue;
use piezowing_core::inputs::targets::PaperTargets;
use piezowing_core::quantities::{Quantity, Tenths, Volts};
use piezowing_core::resolve::ResolvedVariant;

/// The lift of one wing (g) of aerodynamic configuration `name` at a tip amplitude (m), at the
/// operating point (flight speed, θ_a), with the aerodynamic checks of that cycle average.
fn lift_at_tip(ctx: &Context, name: &str, tip_m: f64) -> Result<(f64, Validity)> {
    let case = &ctx.inputs.wing;
    let aero = case.aero()?;
    let spec = aero.variant(name, &case.file)?;
    let structure = ctx.variant(&spec.structure)?;
    let wa = ctx.wing_aerodynamics(structure, spec.options)?;
    let op = &aero.operating;
    let a = wa.average(tip_m, op.flight_speed_m_s, op.theta_a_rad)?;
    let checks = aero_validity(&a, tip_m, case.length_m(), &aero.constants);
    Ok((grams_force(a.mean_lift_n), checks))
}

/// The lift of one wing (g), without its checks (the baseline's comparison of lifts).
fn lift_at_tip_g(ctx: &Context, name: &str, tip_m: f64) -> Result<f64> {
    Ok(lift_at_tip(ctx, name, tip_m)?.0)
}

/// The lift of a wing that does not flap (tip amplitude 0) and, at each voltage of the file,
/// the lift of the flapping wing: (voltage V, tip m, lift g).
pub struct Baseline {
    pub config: String,
    pub still_g: f64,
    pub flapping: Vec<(f64, f64, f64)>,
}

/// The zero-flapping baseline of aerodynamic configuration `name`.
pub fn baseline(ctx: &Context, name: &str) -> Result<Baseline> {
    let aero = ctx.inputs.wing.aero()?;
    let spec = aero.variant(name, &ctx.inputs.wing.file)?;
    let tips = ctx.tips(ctx.variant(&spec.structure)?)?;
    let mut flapping = vec![];
    for (v, tip) in tips {
        flapping.push((v, tip, lift_at_tip_g(ctx, name, tip)?));
    }
    Ok(Baseline {
        config: name.into(),
        still_g: lift_at_tip_g(ctx, name, 0.0)?,
        flapping,
    })
}

/// The share of the lift at the highest voltage that the wing has without flapping.
pub fn still_share(b: &Baseline) -> Option<f64> {
    b.flapping.last().map(|&(_, _, lift)| b.still_g / lift)
}

/// The fragment `aero_baseline`: per configuration, the lift without flapping and what the
/// flapping adds at each voltage.
pub fn baseline_markdown(ctx: &Context) -> Result<String> {
    let aero = ctx.inputs.wing.aero()?;
    let op = &aero.operating;
    let mut rows = vec![];
    let mut shares = vec![];
    for name in CONFIGURATIONS {
        let b = baseline(ctx, name)?;
        rows.push(vec![
            format!("the `{name}` configuration"),
            "0 (no flapping)".into(),
            "0".into(),
            fmt_sig(b.still_g),
            "—".into(),
        ]);
        for &(v, tip, lift) in &b.flapping {
            rows.push(vec![
                String::new(),
                format!("{v:.0}"),
                fmt_sig(tip * 1e3),
                fmt_sig(lift),
                format!(
                    "{} g ({})",
                    fmt_sig(lift - b.still_g),
                    fmt_percent((lift - b.still_g) / lift)
                ),
            ]);
        }
        if let Some(share) = still_share(&b) {
            shares.push(format!(
                "the `{name}` configuration {} of its lift at {:.0} V",
                fmt_percent(share).trim_start_matches('+'),
                b.flapping.last().map_or(0.0, |x| x.0),
            ));
        }
    }
    let mut s = markdown_table(
        &[
            "configuration",
            "voltage (V)",
            "tip (mm)",
            "lift, one wing (g)",
            "added by flapping (share of the lift)",
        ],
        &rows,
    );
    let _ = writeln!(
        s,
        "\nAt {} m/s and θ_a = {}° a wing that does not flap already carries, by the same \
         model, {}: that part of the lift is a flat plate gliding at a small angle of attack, \
         and only the rest is the flapping's. The flapping's chief contribution is thrust.",
        fmt_plain(op.flight_speed_m_s),
        fmt_plain(op.theta_a_rad.to_degrees()),
        shares.join("; "),
    );
    Ok(s)
}

/// One model's row of the survival table.
struct Row {
    model: String,
    stiffness: &'static str,
    zeta: String,
    /// Tip (mm) at each voltage with a quoted tip, in the file's order.
    tips_mm: Vec<Option<f64>>,
    /// The lift of one wing at the highest voltage (g).
    lift_g: Option<f64>,
    holds: String,
    /// The voltage whose tip the row's ζ is fitted to (equal to the paper by construction).
    fitted_at_v: Option<f64>,
}

fn stiffness(v: &ResolvedVariant) -> &'static str {
    match v.model.options.stiffness {
        Stiffness::SubstrateOnly => "left out",
        _ => "included",
    }
}

/// "yes", or "**no**" with the failed checks of the values a row is built from and of the
/// numbers it computes from them (`derived`: the lift at a tip, with its aerodynamic checks).
fn verdict_of(values: &[&HeadlineValue], derived: &[&Validity]) -> String {
    let mut parents: Vec<&Validity> = values.iter().filter_map(|v| v.validity.as_ref()).collect();
    if parents.is_empty() && derived.is_empty() {
        return "not checked".into();
    }
    parents.extend(derived.iter().copied());
    let verdict = Validity::inherit(&parents, vec![]);
    let mut failed: Vec<&str> = verdict.failures().map(|c| c.name).collect();
    failed.sort_unstable();
    if failed.is_empty() {
        "yes".into()
    } else {
        format!("**no**: {}", plain_checks(&failed))
    }
}

/// The headline value of quantity `q` for configuration `config` in `set`, if the run has it.
fn find(set: &[HeadlineValue], q: Quantity, config: &str) -> Option<HeadlineValue> {
    set.iter()
        .find(|v| v.quantity == q && v.config == config)
        .cloned()
}

/// What the rows of the survival table are built from: the run's headline and beyond values,
/// its two configurations, and the voltages at which the paper quotes a tip.
struct SurvivalTable<'a> {
    values: &'a [HeadlineValue],
    beyond: &'a [HeadlineValue],
    ctx: &'a Context,
    targets: &'a PaperTargets,
    paper: &'a ResolvedVariant,
    consistent: &'a ResolvedVariant,
    /// The voltages with a quoted tip, in the file's order (V).
    voltages: Vec<f64>,
    /// The highest voltage (V) and the lift quoted there.
    top: f64,
    lift_q: Quantity,
    /// The wing's length (m).
    length: f64,
}

impl<'a> SurvivalTable<'a> {
    /// Gather what the rows read from the run.
    fn new(
        values: &'a [HeadlineValue],
        beyond: &'a [HeadlineValue],
        ctx: &'a Context,
    ) -> Result<Self> {
        let targets = &ctx.inputs.targets;
        let case = &ctx.inputs.wing;
        let top = ctx.top_voltage();
        let u = Tenths::of(case.aero()?.operating.flight_speed_m_s);
        let voltages: Vec<f64> = case
            .drive
            .voltages_v
            .iter()
            .copied()
            .filter(|&v| targets.get(Quantity::TipAmplitude(Volts::of(v))).is_some())
            .collect();
        Ok(Self {
            values,
            beyond,
            ctx,
            targets,
            paper: ctx.variant("paper")?,
            consistent: ctx.variant("consistent")?,
            voltages,
            top,
            lift_q: Quantity::Lift(Volts::of(top), u),
            length: case.length_m(),
        })
    }

    /// The paper's flapping angle of a tip, atan(tip/length) (°; the tip in mm).
    fn angle(&self, tip_mm: f64) -> f64 {
        tip_over_length_angle_rad(tip_mm * 1e-3, self.length).to_degrees()
    }

    /// Every row: the paper, the single mode, N modes and the exact wing (at the same ζ and
    /// calibrated) of the `paper` configuration, and the single mode of the `consistent` one.
    fn rows(&self) -> Result<Vec<Row>> {
        let pv = self.paper;
        let mut rows = vec![self.paper_row()];
        rows.push(self.cubic_row(
            "paper",
            pv,
            "the single mode of the `paper` configuration".into(),
        ));
        rows.push(self.modes_row()?);
        rows.push(self.exact_row(
            "the exact wing at the same ζ".into(),
            fmt_sig(pv.model.damping_ratio),
            Quantity::TipAmplitudeExact,
            None,
        )?);
        let calibrated = find(self.beyond, Quantity::DampingExactCalibrated, "paper");
        if let Some(z) = calibrated.and_then(|z| z.value) {
            let target = pv
                .calibration()
                .map(|c| format!(" to {} mm", fmt_plain(c.target_m * 1e3)))
                .unwrap_or_default();
            rows.push(self.exact_row(
                format!("the exact wing with ζ calibrated{target}"),
                fmt_sig(z),
                Quantity::TipAmplitudeExactCalibrated,
                pv.calibration().map(|c| c.voltage_v),
            )?);
        }
        rows.push(self.cubic_row(
            "consistent",
            self.consistent,
            "the single mode of the `consistent` configuration".into(),
        ));
        Ok(rows)
    }

    /// The paper's own row: its quoted tips and lift.
    fn paper_row(&self) -> Row {
        Row {
            model: "the paper".into(),
            stiffness: "not stated",
            zeta: "not stated".into(),
            tips_mm: self
                .voltages
                .iter()
                .map(|&v| {
                    self.targets
                        .get(Quantity::TipAmplitude(Volts::of(v)))
                        .map(|t| t.value)
                })
                .collect(),
            lift_g: self.targets.get(self.lift_q).map(|t| t.value),
            holds: "—".into(),
            fitted_at_v: None,
        }
    }

    /// The cubic single mode of configuration `name`, from the headline values.
    fn cubic_row(&self, name: &str, v: &ResolvedVariant, label: String) -> Row {
        let tips: Vec<Option<HeadlineValue>> = self
            .voltages
            .iter()
            .map(|&x| find(self.values, Quantity::TipAmplitude(Volts::of(x)), name))
            .collect();
        let lift = find(self.values, self.lift_q, name);
        let used: Vec<&HeadlineValue> = tips.iter().flatten().chain(lift.iter()).collect();
        Row {
            model: label,
            stiffness: stiffness(v),
            zeta: fmt_sig(v.model.damping_ratio),
            tips_mm: tips
                .iter()
                .map(|t| t.as_ref().and_then(|t| t.value))
                .collect(),
            lift_g: lift.as_ref().and_then(|l| l.value),
            holds: verdict_of(&used, &[]),
            fitted_at_v: v.calibration().map(|c| c.voltage_v),
        }
    }

    /// N modes at the cubic model's ζ: the beyond rows where the run reports them, else the
    /// N-mode model at the drive.
    fn modes_row(&self) -> Result<Row> {
        let (ctx, pv) = (self.ctx, self.paper);
        let drive_voltages = &ctx.inputs.wing.drive.voltages_v;
        let modes = ctx.modes_at_drive("paper")?.last();
        let mut used = vec![];
        let mut tips = vec![];
        for &x in &self.voltages {
            let row = find(
                self.beyond,
                Quantity::TipAmplitudeModes(Volts::of(x)),
                "paper",
            );
            let tip = row.as_ref().and_then(|r| r.value).or_else(|| {
                let (_, at) = modes?;
                let i = drive_voltages.iter().position(|&w| w == x)?;
                at.get(i).map(|a| a * 1e3)
            });
            used.extend(row);
            tips.push(tip);
        }
        let n = modes.map_or(0, |m| m.0);
        let lift = tips
            .last()
            .copied()
            .flatten()
            .map(|t| lift_at_tip(ctx, "paper", t * 1e-3))
            .transpose()?;
        Ok(Row {
            model: format!("{n} modes at the same ζ"),
            stiffness: stiffness(pv),
            zeta: fmt_sig(pv.model.damping_ratio),
            lift_g: lift.as_ref().map(|l| l.0),
            tips_mm: tips,
            holds: verdict_of(
                &used.iter().collect::<Vec<_>>(),
                &lift.iter().map(|l| &l.1).collect::<Vec<_>>(),
            ),
            fitted_at_v: None,
        })
    }

    /// The exact wing of the `paper` configuration with damping `zeta`, its tips the beyond
    /// values of `tip_q`.
    fn exact_row(
        &self,
        label: String,
        zeta: String,
        tip_q: fn(Volts) -> Quantity,
        fitted_at_v: Option<f64>,
    ) -> Result<Row> {
        let tips: Vec<Option<HeadlineValue>> = self
            .voltages
            .iter()
            .map(|&x| find(self.beyond, tip_q(Volts::of(x)), "paper"))
            .collect();
        let top_tip = tips.last().cloned().flatten().and_then(|t| t.value);
        let used: Vec<&HeadlineValue> = tips.iter().flatten().collect();
        let lift = top_tip
            .map(|t| lift_at_tip(self.ctx, "paper", t * 1e-3))
            .transpose()?;
        Ok(Row {
            model: label,
            stiffness: stiffness(self.paper),
            zeta,
            lift_g: lift.as_ref().map(|l| l.0),
            tips_mm: tips
                .iter()
                .map(|t| t.as_ref().and_then(|t| t.value))
                .collect(),
            holds: verdict_of(&used, &lift.iter().map(|l| &l.1).collect::<Vec<_>>()),
            fitted_at_v,
        })
    }

    /// The table: tips and the paper's flapping angle atan(tip/length) at each quoted voltage,
    /// the lift at the highest and the verdict; a failed verdict is a numbered note below.
    fn table(&self, rows: &[Row]) -> String {
        let mut header: Vec<String> = vec!["model".into(), "PZT stiffness".into(), "ζ".into()];
        for &v in &self.voltages {
            header.push(format!("tip {v:.0} V (mm)"));
        }
        for &v in &self.voltages {
            header.push(format!("angle {v:.0} V (°)"));
        }
        header.push(format!("lift {:.0} V (g)", self.top));
        header.push("model holds".into());
        let mut cells = vec![];
        let mut notes: Vec<String> = vec![];
        for (i, r) in rows.iter().enumerate() {
            let mut row = vec![r.model.clone(), r.stiffness.into(), r.zeta.clone()];
            let show = |x: Option<f64>| x.map(fmt_sig).unwrap_or_else(|| "—".into());
            row.extend(r.tips_mm.iter().map(|&t| show(t)));
            if i == 0 {
                row.extend(self.voltages.iter().map(|&v| {
                    show(
                        self.targets
                            .get(Quantity::FlapAngle(Volts::of(v)))
                            .map(|t| t.value),
                    )
                }));
            } else {
                row.extend(r.tips_mm.iter().map(|&t| show(t.map(|x| self.angle(x)))));
            }
            row.push(show(r.lift_g));
            // A failed verdict is a numbered note below the table, so that the table fits the page.
            row.push(match r.holds.strip_prefix("**no**: ") {
                Some(why) => {
                    notes.push(format!("{}: {why}", r.model));
                    format!("**no** ({})", notes.len())
                }
                None => r.holds.clone(),
            });
            cells.push(row);
        }
        let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
        let mut s = markdown_table(&header_refs, &cells);
        if !notes.is_empty() {
            s.push_str("\nFailed checks: ");
            let numbered: Vec<String> = notes
                .iter()
                .enumerate()
                .map(|(i, n)| format!("({}) {n}", i + 1))
                .collect();
            s.push_str(&numbered.join("; "));
            s.push_str(".\n");
        }
        s
    }

    /// What survives in one model's row: of the paper's numbers, which it keeps within our
    /// tolerance, said with its verdict where it fails.
    fn kept(&self, r: &Row) -> String {
        let targets = self.targets;
        let mut names = vec![];
        for (k, &v) in self.voltages.iter().enumerate() {
            let volts = Volts::of(v);
            let fitted = if r.fitted_at_v == Some(v) {
                " (fitted)"
            } else {
                ""
            };
            if let (Some(t), Some(x)) = (targets.get(Quantity::TipAmplitude(volts)), r.tips_mm[k]) {
                if t.reproduced_by(x) {
                    names.push(format!("{} mm{fitted}", fmt_plain(t.value)));
                }
            }
            if let (Some(t), Some(x)) = (targets.get(Quantity::FlapAngle(volts)), r.tips_mm[k]) {
                if t.reproduced_by(self.angle(x)) {
                    names.push(format!("{}°{fitted}", fmt_plain(t.value)));
                }
            }
        }
        if let (Some(t), Some(x)) = (targets.get(self.lift_q), r.lift_g) {
            if t.reproduced_by(x) {
                names.push(format!("{} g", fmt_plain(t.value)));
            }
        }
        // A kept number outside its model's assumptions is no prediction: said with it.
        let outside = if !names.is_empty() && r.holds.starts_with("**no**") {
            ", outside its model's assumptions (its row's verdict)"
        } else {
            ""
        };
        format!(
            "{} keeps {}{outside}",
            r.model,
            if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            }
        )
    }
}

/// The fragment `survival`: for the paper's tips and flapping angles and its lift at the
/// highest voltage, the paper's value and that of every structural model of this run — the
/// cubic single mode, N modes and the exact wing of the `paper` configuration, at the cubic
/// model's ζ and calibrated to the same target, and the `consistent` configuration — with the
/// PZT's stiffness of each, its verdict, and a sentence on what survives. From the headline
/// and beyond values of the run (`data/headline.csv`, `data/beyond.csv`).
pub fn survival_markdown(
    values: &[HeadlineValue],
    beyond: &[HeadlineValue],
    ctx: &Context,
) -> Result<String> {
    let table = SurvivalTable::new(values, beyond, ctx)?;
    let rows = table.rows()?;
    let mut s = table.table(&rows);
    let kept: Vec<String> = rows[1..].iter().map(|r| table.kept(r)).collect();
    let _ = writeln!(
        s,
        "\nWhat survives, within our tolerance: {}. The angle is the paper's reading \
         atan(tip/length) of each tip; the lift is one wing's, computed by the `paper` \
         configuration's aerodynamics at each model's tip (the `consistent` configuration's by \
         its own). \"PZT stiffness\": whether the piezoelectric layer stiffens the root in that \
         model. Each row's verdict is that of the numbers it is built from \
         ([the checks](validity.md), [the convergence](beyond.md)).",
        kept.join("; "),
    );
    Ok(s)
}
