//! One sample of the wing study: the wing file with the sample's values applied, validated by
//! the file's own rules, the configuration resolved (for `paper` its damping calibrated again,
//! as the paper's procedure implies), and the headline numbers computed through the library
//! the way `piezowing aero` computes one operating point.

use serde::{Deserialize, Serialize};

use piezowing_model::aero::flight::{aero_validity, grams_force, payload_g};
use piezowing_model::aero::options::AeroOptions;
use piezowing_model::error::{Error, Result};
use piezowing_model::structure::mms::{self, Branch};
use piezowing_model::structure::options::AmplitudeSource;
use piezowing_model::structure::steady::steady_result;
use piezowing_model::structure::verdict::{structural_verdict, StructuralPoint};
use piezowing_model::validity::{Validity, COEXISTING, MMS_DETUNING, MMS_NONLINEAR_SHIFT};

use crate::context::wing_aerodynamics;
use crate::inputs::case::{validate_case, CaseFile};
use crate::inputs::targets::PaperTargets;
use crate::inputs::uncertainty::quantity_mut;
use crate::model_forms::{form_answer, ModelForm};
use crate::quantities::{Quantity, Tenths, Volts};
use crate::resolve::{resolve_variant, ResolvedVariant};

/// Which stable state a sample's amplitude is on, at one voltage.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BranchKind {
    /// The only stable state at the drive.
    Single,
    /// The largest of several coexisting stable states (jump region).
    Upper,
    /// A smaller one of several coexisting stable states (jump region).
    Lower,
}

/// The evaluation of one row of the design.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Row of the design.
    pub index: usize,
    /// Per output (in [`Outputs`] order); all absent when the sample failed.
    pub values: Vec<Option<f64>>,
    /// Per output: whether every validity check of the result it comes from passed.
    pub valid: Vec<bool>,
    /// Per structural voltage: the branch of the amplitude.
    pub branches: Vec<BranchKind>,
    /// Why the sample has no values (an invalid wing, a failed calibration or solve).
    pub error: Option<String>,
}

/// The headline numbers of a study: keys, units, and how to compute them.
#[derive(Debug, Clone, PartialEq)]
pub struct Outputs {
    pub keys: Vec<Quantity>,
    /// The voltages of the tip amplitudes (V), ascending; the last is the highest.
    pub voltages_v: Vec<f64>,
    pub speed_m_s: f64,
}

impl Outputs {
    /// f1; tip amplitude and flapping angle at each voltage the paper quotes a tip for; lift at
    /// each of those voltages, thrust and payload at the highest, at the flight speed.
    pub fn new(voltages_v: &[f64], targets: &PaperTargets, speed_m_s: f64) -> Result<Self> {
        let mut v: Vec<f64> = voltages_v
            .iter()
            .copied()
            .filter(|&v| targets.get(Quantity::TipAmplitude(Volts::of(v))).is_some())
            .collect();
        v.sort_by(f64::total_cmp);
        let top = *v.last().ok_or_else(|| {
            Error::invalid(
                "drive.voltages",
                "",
                "no voltage with a quoted tip amplitude",
            )
        })?;
        let u = Tenths::of(speed_m_s);
        let mut keys = vec![Quantity::FirstNaturalFrequency];
        for &x in &v {
            keys.push(Quantity::TipAmplitude(Volts::of(x)));
            keys.push(Quantity::FlapAngle(Volts::of(x)));
        }
        for &x in &v {
            keys.push(Quantity::Lift(Volts::of(x), u));
        }
        keys.push(Quantity::Thrust(Volts::of(top), u));
        keys.push(Quantity::Payload(Volts::of(top), u));
        Ok(Self {
            keys,
            voltages_v: v,
            speed_m_s,
        })
    }
}

/// Everything a sample needs besides its values: the parsed wing file (its quoted masses
/// removed, so the weight of a sampled wing is its density times volume), the keys sampled,
/// the configuration, the targets and the aerodynamic options.
pub struct Evaluator<'a> {
    pub file: String,
    pub base: CaseFile,
    pub keys: Vec<String>,
    pub variant: String,
    pub targets: &'a PaperTargets,
    pub outputs: Outputs,
    pub aero_options: AeroOptions,
    /// Phase points of each cycle average (the wing file's unless the settings change it).
    pub phase_points: Option<usize>,
    /// Strips of strip integration (the wing file's unless the settings change it).
    pub strips: Option<usize>,
    /// The model form of the tip amplitudes.
    pub form: ModelForm,
}

impl Evaluator<'_> {
    /// Evaluate the headline numbers with the inputs at `values` (in `keys` order); a failure
    /// is returned as a row with an error and no values.
    pub fn row(&self, index: usize, values: &[f64]) -> Row {
        match self.headline(values) {
            Ok((values, valid, branches)) => Row {
                index,
                values: values.into_iter().map(Some).collect(),
                valid,
                branches,
                error: None,
            },
            Err(e) => Row {
                index,
                values: vec![None; self.outputs.keys.len()],
                valid: vec![false; self.outputs.keys.len()],
                branches: vec![],
                error: Some(e.to_string()),
            },
        }
    }

    /// The wing file with `values` applied, validated.
    pub fn case(&self, values: &[f64]) -> Result<crate::inputs::case::Case> {
        let mut raw = self.base.clone();
        for (key, &x) in self.keys.iter().zip(values) {
            let (q, _) = quantity_mut(&mut raw, key)
                .ok_or_else(|| Error::invalid("uncertain input", key, "not perturbable"))?;
            q.value = x;
        }
        validate_case(&self.file, &raw)
    }

    /// The headline numbers, their verdicts and the branches at `values`.
    #[allow(clippy::type_complexity)]
    pub fn headline(&self, values: &[f64]) -> Result<(Vec<f64>, Vec<bool>, Vec<BranchKind>)> {
        let case = self.case(values)?;
        let resolved = resolve_variant(&case, &self.variant, self.targets)?;
        let aero = case.aero()?;
        let mut wa = wing_aerodynamics(&case, &resolved, self.aero_options)?;
        if let Some(p) = self.phase_points {
            wa.phase_points = p;
        }
        if let Some(s) = self.strips {
            wa.sampling.strips = s;
        }
        let op = &aero.operating;
        let model = &resolved.model;
        let mut out = vec![model.coefficients.frequency_hz()];
        let mut valid = vec![true];
        let mut branches = vec![];
        let mut lifts = vec![];
        let tips = self.tips(&resolved)?;
        for (tip, verdict, branch) in tips {
            out.push(tip * 1e3);
            out.push(model.flapping_angle_rad(tip).to_degrees());
            valid.extend([verdict.ok, verdict.ok]);
            branches.push(branch);
            let a = wa.average(tip, self.outputs.speed_m_s, op.theta_a_rad)?;
            let aero_ok = aero_validity(&a, tip, case.length_m(), &aero.constants).ok;
            lifts.push((
                grams_force(a.mean_lift_n),
                a.mean_thrust_n,
                verdict.ok && aero_ok,
            ));
        }
        for &(lift, _, ok) in &lifts {
            out.push(lift);
            valid.push(ok);
        }
        let &(lift, thrust, ok) = lifts
            .last()
            .ok_or_else(|| Error::invalid("voltages", "", "none"))?;
        out.push(thrust);
        out.push(payload_g(lift, case.pair_weight_g()));
        valid.extend([ok, ok]);
        if let Some((i, x)) = out.iter().enumerate().find(|(_, x)| !x.is_finite()) {
            return Err(Error::NonFinite {
                what: format!("output {} ({x})", self.outputs.keys[i].key()),
            });
        }
        Ok((out, valid, branches))
    }
}

impl Evaluator<'_> {
    /// The tip amplitude (m), its verdict and its branch at each of the outputs' voltages, in
    /// the study's model form: the single mode's by [`amplitude`]; a better form's by
    /// `model_forms::form_answer` (its tips swept over the voltages and judged by its
    /// convergence check), its branch the single mode's multiple-scales state nearest to it.
    fn tips(&self, resolved: &ResolvedVariant) -> Result<Vec<(f64, Validity, BranchKind)>> {
        let voltages = &self.outputs.voltages_v;
        let Some(answer) = form_answer(&resolved.model, self.form, voltages)? else {
            return voltages.iter().map(|&v| amplitude(resolved, v)).collect();
        };
        let model = &resolved.model;
        Ok(answer
            .results
            .into_iter()
            .map(|r| {
                let (_, branches) = model.mms_at(r.voltage_v, model.drive_rad_s);
                let branch = branch_of(&branches, r.tip_amplitude_m);
                (r.tip_amplitude_m, r.validity, branch)
            })
            .collect())
    }
}

/// The steady tip amplitude (m) at `voltage_v`, its verdict and its branch. With the
/// multiple-scales source only Eq. (13) is solved, and the verdict is its ordering, the
/// truncation's checks and the count of stable states (the comparison with time integration
/// is left out: it would cost an integration per sample) and the drive field; otherwise [`steady_result`] with its
/// whole verdict.
fn amplitude(v: &ResolvedVariant, voltage_v: f64) -> Result<(f64, Validity, BranchKind)> {
    let model = &v.model;
    let (tip, validity, branches) = match model.options.amplitude_source {
        AmplitudeSource::Mms => {
            let (eq, branches) = model.mms_at(voltage_v, model.drive_rad_s);
            let best = mms::largest_stable(&branches).ok_or(Error::NoStableBranch {
                voltage_v,
                drive_hz: model.drive_hz(),
            })?;
            let o = mms::ordering(&eq, best.amplitude_m);
            let stable = branches.iter().filter(|b| b.stable).count();
            let checks = vec![
                MMS_DETUNING.check(o.detuning_ratio),
                MMS_NONLINEAR_SHIFT.check(o.nonlinear_shift_ratio),
                COEXISTING.check(stable as f64),
            ];
            let tip_m = best.amplitude_m;
            let point = StructuralPoint::Single { tip_m };
            let verdict = structural_verdict(model, voltage_v, point, checks);
            (tip_m, verdict, branches)
        }
        AmplitudeSource::TimeIntegration | AmplitudeSource::Auto => {
            let r = steady_result(model, voltage_v)?;
            (r.tip_amplitude_m, r.validity, r.mms_branches)
        }
    };
    Ok((tip, validity, branch_of(&branches, tip)))
}

/// The stable state nearest to `tip` among the stable branches.
fn branch_of(branches: &[Branch], tip: f64) -> BranchKind {
    let stable: Vec<f64> = branches
        .iter()
        .filter(|b| b.stable)
        .map(|b| b.amplitude_m)
        .collect();
    if stable.len() < 2 {
        return BranchKind::Single;
    }
    let nearest = stable
        .iter()
        .copied()
        .min_by(|a, b| (a - tip).abs().total_cmp(&(b - tip).abs()))
        .unwrap_or(tip);
    if stable.iter().all(|&s| s <= nearest) {
        BranchKind::Upper
    } else {
        BranchKind::Lower
    }
}
