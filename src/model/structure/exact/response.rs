//! The geometrically exact wing of one configuration and its responses: linear frequencies,
//! the steady periodic response from rest (Newton–Picard shooting on the period), the tip
//! path and both flapping-angle readings, the energy balance of a steady cycle, frequency
//! responses by continuation of periodic orbits, the linear forced response in closed form
//! and a point of the backbone by phase resonance.

use std::f64::consts::PI;

use crate::error::{Error, Result};
use crate::numerics::math;
use crate::numerics::periodic_orbit::{
    attractor, first_harmonic, sweep, Attractor, ShootingSettings, SteadyStateSettings,
};
use crate::numerics::sdirk::SdirkSettings;
use crate::structure::exact::chain::{ChainModes, LinkChain};
use crate::structure::exact::dynamics::{ForcedChain, StageSolver};
use crate::structure::model::StructuralModel;
use crate::structure::section::SectionModel;

/// The exact wing's [`ShootingSettings::reuse_monodromy_below`]: the chain's Newton–Picard
/// iteration converges linearly (at ~1e-3…1e-2 per iteration at 120 V, the coupling of the
/// Picard complement into the slow modes), so a monodromy evaluated within 1 % of the orbit
/// loses nothing and saves 2r = 4 period maps per iteration.
pub const EXACT_REUSE_MONODROMY_BELOW: f64 = 1e-2;

/// Numerical settings of the exact wing (not physics; the tests vary them).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExactSettings {
    /// Links of the chain (about; see [`LinkChain::build`]). Default 32: the tip amplitude
    /// at the paper's operating points (41 Hz, 60–120 V) is then within 0.7 % of its
    /// Richardson limit M → ∞ for `paper` and 0.1 % for `consistent` (the test
    /// `operating_points_converge_in_the_number_of_links` prints the table); the error falls
    /// as M⁻². At the lighter damping calibrated to 24 mm at 90 V the wing bends more: at
    /// 120 V 32 links are 1.1 % from the limit and 64 links 0.3 % (the tests of
    /// `tests/exact_convergence.rs`; [`link_convergence`](super::convergence::link_convergence)
    /// measures any ladder).
    pub links: usize,
    /// Equal SDIRK4 steps per forcing period. Default 128: the amplitude is then within
    /// 1e-6 of the 512-step result and a steady cycle's energy balance closes to ~1e-8 at
    /// the paper's amplitudes (~1e-5 in the nearly linear `consistent` regime, where the
    /// creep time α of the overdamped chain modes is shorter than a step).
    pub steps_per_period: usize,
    /// Linear modes in the Newton subspace. Default 2: every higher chain mode has a Floquet
    /// multiplier below 1e-4 per period at the configurations' damping (stiffness-
    /// proportional: exp(−ζ ωₙ² T/ω₁)), so Picard iteration handles it.
    pub newton_modes: usize,
    /// How the steady state is sought. Default: [`SteadyStateSettings::default`] with the
    /// monodromy kept near the orbit ([`EXACT_REUSE_MONODROMY_BELOW`]).
    pub steady: SteadyStateSettings,
    pub sdirk: SdirkSettings,
    /// The solve of the stage equations. Default [`StageSolver::Recursive`] (O(M)).
    pub stage_solver: StageSolver,
}

impl Default for ExactSettings {
    fn default() -> Self {
        Self {
            links: 32,
            steps_per_period: 128,
            newton_modes: 2,
            steady: SteadyStateSettings {
                shooting: ShootingSettings {
                    reuse_monodromy_below: EXACT_REUSE_MONODROMY_BELOW,
                    ..ShootingSettings::default()
                },
                ..SteadyStateSettings::default()
            },
            sdirk: SdirkSettings::default(),
            stage_solver: StageSolver::default(),
        }
    }
}

/// The link-chain wing of one configuration with its damping.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactWing {
    pub chain: LinkChain,
    pub modes: ChainModes,
    /// ζ of the configuration (of mode 1).
    pub damping_ratio: f64,
    /// α = 2ζ/ω₁ (s).
    pub stiffness_damping_s: f64,
    pub settings: ExactSettings,
    newton_shapes: Vec<Vec<f64>>,
}

/// One sample of the tip over a steady cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TipSample {
    /// Time from the cycle start (s), V(t) = V cos Ωt.
    pub t_s: f64,
    pub x_m: f64,
    pub y_m: f64,
}

/// The smallest and largest value over a cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Range {
    pub min: f64,
    pub max: f64,
}

impl Range {
    fn of(values: impl Iterator<Item = f64>) -> Self {
        let (min, max) = values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
            (a.min(v), b.max(v))
        });
        Self { min, max }
    }

    /// Half the peak-to-peak excursion.
    pub fn half_range(&self) -> f64 {
        0.5 * (self.max - self.min)
    }

    /// The largest modulus.
    pub fn max_abs(&self) -> f64 {
        self.min.abs().max(self.max.abs())
    }
}

/// The energy balance of one steady cycle (J).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyBalance {
    /// The work of the piezo couple ∮ Γ V(t) Σ (w_k − w_{k+1}) θ̇_k dt, integrated by parts
    /// as −∮ Γ V̇ Σ (w_k − w_{k+1}) θ_k dt (see
    /// [`ForcedChain::input_power_by_parts_w`]).
    pub input_work_j: f64,
    /// The same from the rates, ∮ V τᵀθ̇ dt: it converges only as the steps resolve the
    /// creep time α of the overdamped chain modes (−2.5e-2 … −4e-5 relative for 64 … 1024
    /// steps per period), while the form by parts is at 1e-5 with 128.
    pub input_work_rate_form_j: f64,
    /// ∮ α θ̇ᵀ K θ̇ dt.
    pub dissipated_j: f64,
    /// Kinetic plus elastic energy at the end of the cycle minus at its start.
    pub stored_change_j: f64,
}

impl EnergyBalance {
    /// (input − dissipated − stored change)/input.
    pub fn relative_imbalance(&self) -> f64 {
        (self.input_work_j - self.dissipated_j - self.stored_change_j) / self.input_work_j
    }
}

/// The steady periodic response of the exact wing at one voltage and drive.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactResponse {
    pub voltage_v: f64,
    pub drive_hz: f64,
    pub attractor: Attractor,
    /// The tip over one cycle at every step (steps_per_period samples, no repeated end).
    pub tip: Vec<TipSample>,
    /// First-harmonic amplitude of the transverse tip displacement y_tip(t) (m).
    pub tip_first_harmonic_m: f64,
    pub tip_y_m: Range,
    pub tip_x_m: Range,
    /// The paper's reading (Fig. 9): tan β = y_tip/l, over the cycle (rad).
    pub tip_over_length_angle_rad: Range,
    /// The true chord angle atan2(y_tip, x_tip) over the cycle (rad).
    pub chord_angle_rad: Range,
    /// The largest link rotation |θ| over the cycle (rad).
    pub max_link_angle_rad: f64,
    pub energy: EnergyBalance,
    /// An upper bound of the Floquet multipliers left to Picard iteration: the linear
    /// multiplier of the first mode outside the Newton subspace, exp(−ζₙωₙT).
    pub neglected_multiplier_bound: f64,
}

/// One point of a frequency response.
#[derive(Debug, Clone, PartialEq)]
pub struct ExactFrequencyPoint {
    pub drive_hz: f64,
    pub tip_first_harmonic_m: f64,
    pub chord_angle_rad: Range,
    pub spectral_radius: f64,
    /// Relative distance of the orbit from the previous point's.
    pub change_from_previous: f64,
    /// Newton attempts (> 1: the branch of the previous point was lost).
    pub attempts: usize,
}

impl ExactFrequencyPoint {
    /// The branch of the previous point was lost: Newton shooting from its orbit failed or
    /// found an unstable orbit, and the trajectory had to settle on another branch (a jump
    /// of the sweep). Hysteresis shows as a difference between a sweep up and a sweep down.
    pub fn jumped(&self) -> bool {
        self.attempts > 1
    }
}

impl ExactWing {
    /// The exact wing of a section model with damping ratio ζ of mode 1.
    pub fn new(
        sections: &SectionModel,
        damping_ratio: f64,
        settings: ExactSettings,
    ) -> Result<Self> {
        if !(damping_ratio.is_finite() && damping_ratio >= 0.0) {
            return Err(Error::invalid(
                "damping_ratio",
                damping_ratio,
                "must be finite and >= 0",
            ));
        }
        if settings.steps_per_period < 16 {
            return Err(Error::invalid(
                "steps_per_period",
                settings.steps_per_period,
                "must be >= 16",
            ));
        }
        let chain = LinkChain::build(sections, settings.links)?;
        if settings.newton_modes == 0 || settings.newton_modes > chain.links() {
            return Err(Error::invalid(
                "newton_modes",
                settings.newton_modes,
                format!("must be in 1..={}", chain.links()),
            ));
        }
        let modes = chain.linear_modes()?;
        let newton_shapes = (0..settings.newton_modes).map(|n| modes.shape(n)).collect();
        let stiffness_damping_s = 2.0 * damping_ratio / modes.omega_rad_s[0];
        Ok(Self {
            chain,
            modes,
            damping_ratio,
            stiffness_damping_s,
            settings,
            newton_shapes,
        })
    }

    /// The same wing with damping ratio ζ of mode 1 (the chain, its modes and the settings
    /// are kept; only α = 2ζ/ω₁ changes).
    pub fn with_damping(&self, damping_ratio: f64) -> Result<Self> {
        if !(damping_ratio.is_finite() && damping_ratio >= 0.0) {
            return Err(Error::invalid(
                "damping_ratio",
                damping_ratio,
                "must be finite and >= 0",
            ));
        }
        Ok(Self {
            damping_ratio,
            stiffness_damping_s: 2.0 * damping_ratio / self.modes.omega_rad_s[0],
            ..self.clone()
        })
    }

    /// The exact wing of a configuration: its sections (stiffness reading, moment arm) and
    /// damping ratio.
    pub fn from_structural(model: &StructuralModel, settings: ExactSettings) -> Result<Self> {
        Self::new(&model.sections, model.damping_ratio, settings)
    }

    /// The chain's linear natural frequencies (rad/s), ascending.
    pub fn natural_frequencies_rad_s(&self) -> &[f64] {
        &self.modes.omega_rad_s
    }

    /// The largest linear Floquet multiplier of the modes outside the Newton subspace over
    /// a period T (s): max over n > p of exp(−σₙT), σₙ the slower decay rate of mode n with
    /// ζₙ = αωₙ/2 (ζₙωₙ if underdamped, ωₙ(ζₙ − √(ζₙ² − 1)) if overdamped).
    pub fn neglected_multiplier_bound(&self, period_s: f64) -> f64 {
        self.modes.omega_rad_s[self.settings.newton_modes..]
            .iter()
            .map(|&w| {
                let zeta = 0.5 * self.stiffness_damping_s * w;
                let decay = if zeta < 1.0 {
                    zeta * w
                } else {
                    w * (zeta - (zeta * zeta - 1.0).sqrt())
                };
                math::exp(-decay * period_s)
            })
            .fold(0.0, f64::max)
    }

    /// The forced chain at voltage V and drive Ω (rad/s).
    pub fn forced(&self, voltage_v: f64, drive_rad_s: f64) -> ForcedChain<'_> {
        ForcedChain {
            chain: &self.chain,
            stiffness_damping_s: self.stiffness_damping_s,
            voltage_v,
            drive_rad_s,
            steps_per_period: self.settings.steps_per_period,
            sdirk: self.settings.sdirk,
            stage_solver: self.settings.stage_solver,
            newton_shapes: &self.newton_shapes,
            scratch: Default::default(),
            last_period: Default::default(),
        }
    }

    fn check_drive(&self, drive_hz: f64) -> Result<()> {
        if !(drive_hz.is_finite() && drive_hz > 0.0) {
            return Err(Error::invalid(
                "drive_hz",
                drive_hz,
                "must be finite and > 0",
            ));
        }
        if self.damping_ratio <= 0.0 {
            return Err(Error::NoStableOrbit {
                reason: format!(
                    "damping ratio {} leaves no asymptotically stable orbit to shoot for",
                    self.damping_ratio
                ),
            });
        }
        Ok(())
    }

    /// The steady periodic response at voltage V and drive (Hz) reached from rest: the
    /// attractor of the trajectory from the straight wing at rest (warm-up, then Newton–
    /// Picard shooting), with its measures.
    pub fn steady_state(&self, voltage_v: f64, drive_hz: f64) -> Result<ExactResponse> {
        self.check_drive(drive_hz)?;
        let forced = self.forced(voltage_v, 2.0 * PI * drive_hz);
        let rest = vec![0.0; 2 * self.chain.links()];
        let found = attractor(&forced, &rest, &self.settings.steady)?;
        self.response(&forced, found)
    }

    /// The steady periodic response at voltage V and drive (Hz) reached from `start`, a
    /// cycle-boundary state (θ (rad), θ̇ (rad/s)) of 2M values such as a neighbouring orbit's
    /// `attractor.orbit.state`: Newton–Picard shooting from it at once (no warm-up), and
    /// plain periods before each further attempt if it fails or finds an unstable orbit
    /// (then `attractor.attempts > 1`: the start's branch was lost).
    pub fn steady_state_from(
        &self,
        voltage_v: f64,
        drive_hz: f64,
        start: &[f64],
    ) -> Result<ExactResponse> {
        self.check_drive(drive_hz)?;
        let n = 2 * self.chain.links();
        if start.len() != n {
            return Err(Error::invalid(
                "steady-state start",
                start.len(),
                format!("must have 2M = {n} values"),
            ));
        }
        let forced = self.forced(voltage_v, 2.0 * PI * drive_hz);
        let continuing = SteadyStateSettings {
            warmup_cycles: 0,
            ..self.settings.steady
        };
        let found = attractor(&forced, start, &continuing)?;
        self.response(&forced, found)
    }

    /// The measures of a steady cycle.
    pub fn response(&self, forced: &ForcedChain<'_>, found: Attractor) -> Result<ExactResponse> {
        let states = forced.record_cycle(&found.orbit.state)?;
        let h = forced.step_s();
        let samples = &states[..states.len() - 1];
        let tip: Vec<TipSample> = samples
            .iter()
            .enumerate()
            .map(|(i, y)| {
                let (x, yy) = self.chain.tip_position(y.coordinates());
                TipSample {
                    t_s: i as f64 * h,
                    x_m: x,
                    y_m: yy,
                }
            })
            .collect();
        let l = self.chain.length_m;
        let y_values: Vec<f64> = tip.iter().map(|s| s.y_m).collect();
        // Periodic trapezoid rule over the steps: exact for the cycle's harmonics below N/2.
        let (mut input, mut input_rates, mut dissipated) = (0.0, 0.0, 0.0);
        for (i, y) in samples.iter().enumerate() {
            input += h * forced.input_power_by_parts_w(i as f64 * h, y.coordinates());
            input_rates += h * forced.input_power_w(i as f64 * h, y.rates());
            dissipated += h * forced.dissipated_power_w(y.rates());
        }
        let stored = |y: &crate::numerics::dopri5::PhaseVector| {
            self.chain.kinetic_energy(y.coordinates(), y.rates())
                + self.chain.elastic_energy(y.coordinates())
        };
        let stored_change = stored(&states[states.len() - 1]) - stored(&states[0]);
        let max_link = samples
            .iter()
            .flat_map(|y| y.coordinates().iter().map(|t| t.abs()))
            .fold(0.0, f64::max);
        let neglected = self.neglected_multiplier_bound(forced.period_s());
        Ok(ExactResponse {
            voltage_v: forced.voltage_v,
            drive_hz: forced.drive_rad_s / (2.0 * PI),
            attractor: found,
            tip_first_harmonic_m: first_harmonic(&y_values).norm(),
            tip_y_m: Range::of(tip.iter().map(|s| s.y_m)),
            tip_x_m: Range::of(tip.iter().map(|s| s.x_m)),
            tip_over_length_angle_rad: Range::of(tip.iter().map(|s| math::atan(s.y_m / l))),
            chord_angle_rad: Range::of(tip.iter().map(|s| math::atan2(s.y_m, s.x_m))),
            max_link_angle_rad: max_link,
            energy: EnergyBalance {
                input_work_j: input,
                input_work_rate_form_j: input_rates,
                dissipated_j: dissipated,
                stored_change_j: stored_change,
            },
            neglected_multiplier_bound: neglected,
            tip,
        })
    }

    /// The frequency response at voltage V over `drives_hz` in the order given (ascending:
    /// sweep up; descending: sweep down) by continuation of the periodic orbits in
    /// frequency: the first from rest, each next one from the previous orbit (see
    /// [`sweep`](crate::numerics::periodic_orbit::sweep)); a lost branch shows as
    /// [`ExactFrequencyPoint::jumped`].
    pub fn frequency_response(
        &self,
        voltage_v: f64,
        drives_hz: &[f64],
    ) -> Result<Vec<ExactFrequencyPoint>> {
        for &f in drives_hz {
            self.check_drive(f)?;
        }
        let drives: Vec<f64> = drives_hz.iter().map(|f| 2.0 * PI * f).collect();
        let rest = vec![0.0; 2 * self.chain.links()];
        let steps = sweep(
            |w| self.forced(voltage_v, w),
            &drives,
            &rest,
            &self.settings.steady,
        )?;
        steps
            .into_iter()
            .map(|step| {
                let forced = self.forced(voltage_v, step.drive_rad_s);
                let spectral_radius = step.attractor.orbit.spectral_radius();
                let attempts = step.attractor.attempts;
                let r = self.response(&forced, step.attractor)?;
                Ok(ExactFrequencyPoint {
                    drive_hz: r.drive_hz,
                    tip_first_harmonic_m: r.tip_first_harmonic_m,
                    chord_angle_rad: r.chord_angle_rad,
                    spectral_radius,
                    change_from_previous: step.change_from_previous,
                    attempts,
                })
            })
            .collect()
    }
}
