//! The replication report: every headline number of both configurations beside the paper's
//! value (`data/headline.csv`), the option searches and the ablation, and the Markdown
//! fragments the book includes (`book/src/generated/`). Numbers are formatted once, in
//! [`format`].

mod air_fragments;
pub mod assumptions;
pub mod beyond;
pub mod check_words;
mod design_fragments;
pub mod format;
pub mod fragments;
mod search_fragments;
mod sensitivity_fragments;
pub mod survival;
mod uvlm_fragments;
pub mod validity;
pub mod verdict;
pub mod verification;
pub mod wing_count;

use rayon::prelude::*;

use piezowing_model::aero::flight::{flight_sweeps, headline as aero_headline, ThetaSweeps};
use piezowing_model::aero::options::AeroOptions;
use piezowing_model::choice::Choice;
use piezowing_model::error::Result;

use crate::io::table::Table;
use crate::product::Product;
use piezowing_core::context::{Context, CONFIGURATIONS};
use piezowing_core::headline::{aero_values, structural_values, HeadlineValue};
use piezowing_core::inputs::case::DampingSpec;
use piezowing_core::search::aero::{self as aero_search, AeroTrial};
use piezowing_core::search::structure::{self as structure_search, StructuralTrial};

/// One row of the ablation: one aerodynamic option changed from the `paper` configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct AblationRow {
    /// The option changed ("" for the base row).
    pub option: String,
    /// Its new spelling.
    pub value: String,
    pub values: Vec<HeadlineValue>,
}

/// Everything the report needs, computed once.
#[derive(Debug, Clone)]
pub struct Report {
    /// The headline values of both configurations.
    pub values: Vec<HeadlineValue>,
    pub structure_trials: Vec<StructuralTrial>,
    pub aero_trials: Vec<AeroTrial>,
    pub ablation: Vec<AblationRow>,
}

/// The headline values of one configuration (structural and aerodynamic).
pub fn configuration_values(ctx: &Context, name: &str) -> Result<Vec<HeadlineValue>> {
    let case = &ctx.inputs.wing;
    let aero = case.aero()?;
    let truncation = |volt: f64| Ok(ctx.single_mode_truncation(name, volt)?.check.clone());
    let mut out = structural_values(
        ctx.variant(name)?,
        &case.drive.voltages_v,
        &ctx.inputs.targets,
        &truncation,
    )?;
    let h = aero_headline(ctx.flight(name)?, case.pair_weight_g())?;
    let mut aero_out = aero_values(
        &h,
        name,
        aero.operating.flight_speed_m_s,
        aero.operating.theta_a_check_rad,
    );
    piezowing_core::headline::attach_aero_validity(&mut aero_out, &out, ctx, name)?;
    out.extend(aero_out);
    piezowing_core::headline::mark_selected(&mut out, &ctx.inputs.targets);
    Ok(out)
}

/// The headline values of every configuration, in [`CONFIGURATIONS`] order.
fn all_configuration_values(ctx: &Context) -> Result<Vec<HeadlineValue>> {
    CONFIGURATIONS
        .par_iter()
        .map(|name| configuration_values(ctx, name))
        .collect::<Result<Vec<_>>>()
        .map(|v| v.concat())
}

/// The aerodynamic values of `paper` with one option changed.
fn ablation_row(
    ctx: &Context,
    option: &str,
    value: &str,
    options: AeroOptions,
) -> Result<AblationRow> {
    let case = &ctx.inputs.wing;
    let aero = case.aero()?;
    let structure = ctx.variant("paper")?;
    let tips = ctx.tips(structure)?;
    let wa = ctx.wing_aerodynamics(structure, options)?;
    let sweeps = flight_sweeps(&wa, &aero.operating, &tips, ThetaSweeps::HighestVoltage)?;
    let h = aero_headline(&sweeps, case.pair_weight_g())?;
    Ok(AblationRow {
        option: option.into(),
        value: value.into(),
        values: aero_values(
            &h,
            "paper",
            aero.operating.flight_speed_m_s,
            aero.operating.theta_a_check_rad,
        )
        .into_iter()
        .filter(|v| ctx.inputs.targets.get(v.quantity).is_some())
        .collect(),
    })
}

/// Compute the whole report.
pub fn compute(ctx: &Context) -> Result<Report> {
    let case = &ctx.inputs.wing;
    let aero = case.aero()?;
    let base = aero.variant("paper", &case.file)?.options;
    let paper = case.variant("paper")?;
    let (fit, bracket) = match &paper.damping {
        DampingSpec::Calibrated { target, bracket } => (*target, *bracket),
        DampingSpec::Fixed { .. } => {
            return Err(piezowing_model::Error::InvalidParameter {
                file: case.file.clone(),
                key: "variants.paper.damping".into(),
                value: "fixed".into(),
                rule: "the `paper` configuration must calibrate its damping (the structural search fits it)".into(),
            })
        }
    };
    let mut ablation_jobs = vec![(String::new(), String::new(), base)];
    ablation_jobs.extend(
        base.alternatives()
            .into_iter()
            .map(|(k, v, o)| (k.to_string(), v.to_string(), o)),
    );
    let ((values, structure_trials), (aero_trials, ablation)) = rayon::join(
        || {
            rayon::join(
                || all_configuration_values(ctx),
                || {
                    piezowing_core::context::timed("report: structural search", || {
                        structure_search::search(
                            case,
                            &paper.options,
                            fit,
                            bracket,
                            &ctx.inputs.targets,
                        )
                    })
                },
            )
        },
        || {
            rayon::join(
                || {
                    piezowing_core::context::timed("report: aerodynamic search", || {
                        aero_search::search(ctx, "paper")
                    })
                },
                || {
                    piezowing_core::context::timed("report: ablation", || {
                        ablation_jobs
                            .par_iter()
                            .map(|(k, v, o)| ablation_row(ctx, k, v, *o))
                            .collect::<Result<Vec<_>>>()
                    })
                },
            )
        },
    );
    Ok(Report {
        values: values?,
        structure_trials: structure_trials?,
        aero_trials: aero_trials?,
        ablation: ablation?,
    })
}

/// Where the file's `paper` configurations differ from the searches' winners (empty when
/// they agree; a test asserts it).
pub fn configuration_mismatches(report: &Report, ctx: &Context) -> Result<Vec<String>> {
    let case = &ctx.inputs.wing;
    let mut out = vec![];
    if let Some(best) = aero_search::best(&report.aero_trials) {
        let p = case.aero()?.variant("paper", &case.file)?.options;
        if p != best.options {
            out.push(format!(
                "[aero.variants.paper.options] = {} but the search's winner is {}",
                p.describe(),
                best.options.describe()
            ));
        }
    }
    if let Some(best) = structure_search::best(&report.structure_trials) {
        let p = case.variant("paper")?.options;
        if p != best.options {
            out.push(format!(
                "[variants.paper.options] = {} but the structural search's winner is {}",
                p.describe(),
                best.options.describe()
            ));
        }
    }
    Ok(out)
}

/// The registry entry `beyond_report`: the numbers beyond the paper (`data/beyond.csv`, with
/// their verdicts), the fragments of the chapter "How far the model holds", and the opening
/// verdict, which weighs the paper's numbers against them.
pub fn build_beyond(ctx: &Context) -> Result<Vec<Product>> {
    use piezowing_core::context::timed;
    let (beyond, values) = rayon::join(
        || {
            CONFIGURATIONS
                .par_iter()
                .map(|name| {
                    timed(&format!("report: beyond values {name}"), || {
                        piezowing_core::headline::beyond_values(ctx, name)
                    })
                })
                .collect::<Result<Vec<_>>>()
                .map(|v| v.concat())
        },
        || all_configuration_values(ctx),
    );
    let (mut beyond, values) = (beyond?, values?);
    beyond.extend(timed("report: vortex lattice", || {
        piezowing_core::uvlm::uvlm_rows(ctx)
    })?);
    for name in CONFIGURATIONS {
        beyond.extend(timed(&format!("report: the air's damping {name}"), || {
            piezowing_core::air::air_rows(ctx, name)
        })?);
    }
    // The design search is too slow for this run: its committed record supplies its rows.
    let committed = piezowing_core::design::record::committed(&ctx.inputs)?;
    if let piezowing_core::design::record::Committed::Current { rows, .. } = &committed {
        beyond.extend(rows.iter().cloned());
    }
    // The verdict names how many readings the structural search chose among: its distinct
    // combinations (the search's cost is a few hundredths of a second).
    let case = &ctx.inputs.wing;
    let combinations = match &case.variant("paper")?.damping {
        DampingSpec::Calibrated { target, bracket } => structure_search::search(
            case,
            &case.variant("paper")?.options,
            *target,
            *bracket,
            &ctx.inputs.targets,
        )?
        .len(),
        DampingSpec::Fixed { .. } => 0,
    };
    let mut out = vec![
        Product::Table(values_table("beyond", &beyond, ctx)),
        Product::Fragment {
            name: "beyond_table".into(),
            text: fragments::beyond_markdown(&beyond),
        },
        Product::Fragment {
            name: "verdict".into(),
            text: verdict::verdict_markdown(&values, combinations, &beyond, ctx)?,
        },
        Product::Fragment {
            name: "survival".into(),
            text: timed("report: survival table", || {
                survival::survival_markdown(&values, &beyond, ctx)
            })?,
        },
        Product::Fragment {
            name: "aero_survival".into(),
            text: uvlm_fragments::aero_survival_markdown(&values, &beyond, ctx)?,
        },
        Product::Fragment {
            name: "air_damping".into(),
            text: air_fragments::air_damping_markdown(&beyond, ctx)?,
        },
        Product::Fragment {
            name: "aero_baseline".into(),
            text: survival::baseline_markdown(ctx)?,
        },
        Product::Fragment {
            name: "design_record".into(),
            text: design_fragments::design_record_markdown(&committed),
        },
        Product::Fragment {
            name: "wing_count".into(),
            text: wing_count::wing_count_markdown(&values, ctx)?,
        },
        Product::Fragment {
            name: "design_assumptions".into(),
            text: design_fragments::design_assumptions_markdown(ctx, &committed)?,
        },
    ];
    out.extend(timed("report: beyond fragments", || {
        beyond::fragments(ctx)
    })?);
    // The design's trade-off, drawn from the committed record.
    if let Some(f) = design_fragments::tradeoff_figure(&committed) {
        out.push(Product::Figure(f));
    }
    Ok(out)
}

/// The registry entry `headline`: the report's tables and every generated fragment.
pub fn build(ctx: &Context) -> Result<Vec<Product>> {
    use piezowing_core::context::timed;
    let report = timed("report: numbers, searches, ablation", || compute(ctx))?;
    let mismatches = configuration_mismatches(&report, ctx)?;
    let mut out = vec![
        Product::Table(values_table("headline", &report.values, ctx)),
        Product::Table(structure_search_table(&report.structure_trials)),
        Product::Table(aero_search_table(&report.aero_trials)),
        Product::Table(ablation_table(&report.ablation)),
    ];
    out.extend(timed("report: fragments", || {
        fragments::all(&report, ctx, &mismatches)
    })?);
    out.extend(timed("report: validity fragments", || {
        validity::fragments(ctx)
    })?);
    out.extend(sensitivity_fragments::fragments(&ctx.inputs)?);
    out.push(Product::Fragment {
        name: "assumptions".into(),
        text: timed("report: assumption register", || assumptions::register(ctx))?,
    });
    Ok(out)
}

/// A table of values with their kinds, the paper's values and the verdicts
/// (`data/NAME.csv`).
fn values_table(name: &str, r: &[HeadlineValue], ctx: &Context) -> Table {
    // The paper's values are compared only with the paper's wing: for a wing of the user's
    // own, the columns stay empty.
    let none = piezowing_core::inputs::targets::PaperTargets {
        file: String::new(),
        targets: Default::default(),
    };
    let targets = match ctx.inputs.own_wing {
        None => &ctx.inputs.targets,
        Some(_) => &none,
    };
    Table::new(name)
        .text("quantity", r.iter().map(|x| x.quantity.key()).collect())
        .text("claim", r.iter().map(|x| x.quantity.claim()).collect())
        .text("config", r.iter().map(|x| x.config.clone()).collect())
        .optional("value", r.iter().map(|x| x.value).collect())
        .text(
            "unit",
            r.iter().map(|x| x.quantity.unit().to_string()).collect(),
        )
        .text(
            "kind",
            r.iter().map(|x| x.kind.spelling().to_string()).collect(),
        )
        .text(
            "paper",
            r.iter()
                .map(|x| match targets.get(x.quantity) {
                    Some(t)
                        if t.tolerance_kind
                            == piezowing_core::inputs::targets::ToleranceKind::Sign =>
                    {
                        if t.value < 0.0 {
                            "negative"
                        } else {
                            "positive"
                        }
                        .to_string()
                    }
                    Some(t) => format!("{}", t.value),
                    None => String::new(),
                })
                .collect(),
        )
        .text(
            "reproduced",
            r.iter()
                .map(|x| match targets.get(x.quantity) {
                    Some(t) => if x.reproduces(t) { "yes" } else { "no" }.to_string(),
                    None => String::new(),
                })
                .collect(),
        )
        .text(
            "model_holds",
            r.iter()
                .map(|x| match &x.validity {
                    Some(v) => if v.ok { "yes" } else { "no" }.to_string(),
                    None => "not checked".into(),
                })
                .collect(),
        )
        .text(
            "failed_checks",
            r.iter()
                .map(|x| {
                    x.validity
                        .iter()
                        .flat_map(|v| v.failures().map(|c| c.name))
                        .collect::<Vec<_>>()
                        .join(" ")
                })
                .collect(),
        )
}

fn structure_search_table(st: &[StructuralTrial]) -> Table {
    let mut t = Table::new("structure_option_search");
    for (i, field) in piezowing_model::structure::options::StructuralOptions::FIELDS
        .iter()
        .enumerate()
    {
        t = t.text(
            field,
            st.iter()
                .map(|x| x.options.spellings()[i].1.to_string())
                .collect(),
        );
    }
    t = t
        .float("f1_hz", st.iter().map(|x| x.f1_hz).collect())
        .optional(
            "damping_ratio",
            st.iter()
                .map(|x| x.damping_ratio.as_ref().ok().copied())
                .collect(),
        );
    let claims: Vec<String> = st
        .iter()
        .find(|x| !x.residuals.is_empty())
        .map(|x| x.residuals.iter().map(|r| r.0.key()).collect())
        .unwrap_or_default();
    for (i, c) in claims.iter().enumerate() {
        t = t
            .optional(
                c,
                st.iter()
                    .map(|x| x.residuals.get(i).map(|r| r.1).filter(|v| v.is_finite()))
                    .collect(),
            )
            .optional(
                &format!("residual_{c}"),
                st.iter().map(|x| x.residuals.get(i).map(|r| r.2)).collect(),
            );
    }
    t.optional("score", st.iter().map(|x| x.score).collect())
}

fn aero_search_table(at: &[AeroTrial]) -> Table {
    let mut t = Table::new("aero_option_search");
    for (i, field) in AeroOptions::FIELDS.iter().enumerate() {
        t = t.text(
            field,
            at.iter()
                .map(|x| x.options.spellings()[i].1.to_string())
                .collect(),
        );
    }
    t = t.float("score", at.iter().map(|x| x.score).collect());
    let claims: Vec<String> = at
        .first()
        .map(|x| x.residuals.iter().map(|r| r.0.clone()).collect())
        .unwrap_or_default();
    for (i, c) in claims.iter().enumerate() {
        t = t.optional(
            &format!("residual_{c}"),
            at.iter().map(|x| x.residuals.get(i).map(|r| r.2)).collect(),
        );
    }
    t
}

fn ablation_table(ab: &[AblationRow]) -> Table {
    let mut t = Table::new("aero_ablation")
        .text("option", ab.iter().map(|a| a.option.clone()).collect())
        .text("value", ab.iter().map(|a| a.value.clone()).collect());
    let keys: Vec<String> = ab
        .first()
        .map(|a| a.values.iter().map(|v| v.quantity.key()).collect())
        .unwrap_or_default();
    for (i, k) in keys.iter().enumerate() {
        t = t
            .optional(
                k,
                ab.iter()
                    .map(|a| a.values.get(i).and_then(|v| v.value))
                    .collect(),
            )
            .text(
                &format!("kind_{k}"),
                ab.iter()
                    .map(|a| {
                        a.values
                            .get(i)
                            .map(|v| v.kind.spelling().to_string())
                            .unwrap_or_default()
                    })
                    .collect(),
            );
    }
    t
}
