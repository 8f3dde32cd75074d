//! An unsteady ring-vortex-lattice model (UVLM) of the flat-plate wing pair (issue 30), a
//! better aerodynamic model form beside DeLaurier's strip theory: Katz & Plotkin, *Low-Speed
//! Aerodynamics*, 2nd ed. (2001), §13.12 (unsteady lifting surface by vortex rings) with the
//! steady lattice of §12.3. The right wing is a lattice of ring vortices; the left wing is its
//! mirror image in the root plane (the pair flaps symmetrically); the Kutta condition is met by
//! shedding the trailing-edge ring row into a wake that the free stream convects (a prescribed
//! wake); the loads are those of Kutta–Joukowski on every bound segment with the local
//! velocity (which carries the leading-edge suction, the thrust of a flapping plate) plus the
//! unsteady-Bernoulli term ρ ∂Γ/∂t A n of each panel (Katz & Plotkin 2001, §13.12; Simpson,
//! Palacios & Murua 2013, AIAA J. 51(7), on the segment form). Inviscid: no skin friction.
//!
//! | file | content |
//! |---|---|
//! | [`kernel`] | Biot–Savart of straight segments in contiguous arrays, the mirror image |
//! | [`geometry`] | the ring lattice of one wing in its own frame |
//! | [`motion`] | how the span moves: rigid flapping, a heave, the wing's own bending (single mode or the exact wing's chain) |
//! | [`solver`] | the steady and the time-stepping solutions |
//! | [`forces`] | Kutta–Joukowski loads, the unsteady term, the leading-edge suction parameter |
//! | [`wake`] | the wake's segments; the far wake merged and interpolated on the wing |

pub mod forces;
pub mod geometry;
pub mod kernel;
pub mod motion;
pub mod solver;
pub mod wake;

use serde::Serialize;

use crate::error::{Error, Result};
use crate::validity::{Validity, UVLM_CYCLE_CHANGE, UVLM_LEADING_EDGE_SUCTION};

pub use motion::{
    Bending, ChainCycle, Kinematics, ModalCycle, PeriodicSamples, SpanMotion, Station,
};
pub use solver::{moving_pair, rigid_pair, steady_pair};

/// The discretisation of a UVLM solution.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct UvlmSettings {
    /// Panels along the chord of each wing.
    pub chordwise: usize,
    /// Panels along the span of each wing.
    pub spanwise: usize,
    /// Time steps per flapping cycle.
    pub steps_per_cycle: usize,
    /// Cycles simulated from an impulsive start; the loads are averaged over the last.
    pub cycles: usize,
    /// Wake kept, in cycles of shed rows (older rows are dropped); the two cycles.
    pub wake_cycles: f64,
    /// The steady solution's wake length, in chords (its trailing legs end there).
    pub steady_wake_chords: f64,
    /// Wake rows that act exactly on every point; older ones are merged and interpolated
    /// ([`wake`]); more rows than the wake has make the whole sum exact.
    pub near_wake_rows: usize,
}

impl Default for UvlmSettings {
    /// The mesh: 24 × 8 panels per wing, 120 steps per cycle, two cycles, a two-cycle
    /// wake.
    fn default() -> Self {
        Self {
            chordwise: 8,
            spanwise: 24,
            steps_per_cycle: 120,
            cycles: 2,
            wake_cycles: 2.0,
            steady_wake_chords: 1000.0,
            near_wake_rows: 8,
        }
    }
}

impl UvlmSettings {
    pub fn validate(&self) -> Result<()> {
        let positive = |key: &str, v: usize, max: usize| {
            if v == 0 || v > max {
                return Err(Error::invalid(
                    key,
                    v.to_string(),
                    format!("must be 1..={max}"),
                ));
            }
            Ok(())
        };
        positive("uvlm.chordwise", self.chordwise, 64)?;
        positive("uvlm.spanwise", self.spanwise, 256)?;
        positive("uvlm.steps_per_cycle", self.steps_per_cycle, 4096)?;
        positive("uvlm.cycles", self.cycles, 64)?;
        positive("uvlm.near_wake_rows", self.near_wake_rows, usize::MAX)?;
        if !(self.wake_cycles > 0.0 && self.wake_cycles <= 64.0) {
            return Err(Error::invalid(
                "uvlm.wake_cycles",
                self.wake_cycles.to_string(),
                "must be in (0, 64]",
            ));
        }
        if !(self.steady_wake_chords >= 1.0 && self.steady_wake_chords.is_finite()) {
            return Err(Error::invalid(
                "uvlm.steady_wake_chords",
                self.steady_wake_chords.to_string(),
                "must be at least 1",
            ));
        }
        Ok(())
    }
}

/// The wing pair in its flight: two flat rectangular wings root to root.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PairCase {
    pub chord_m: f64,
    /// One wing's length (m).
    pub length_m: f64,
    /// The gap between the two roots (m), zero for one continuous plate.
    pub root_gap_m: f64,
    pub speed_m_s: f64,
    /// The chord's angle to the flight path θa (rad).
    pub theta_a_rad: f64,
    pub density_kg_m3: f64,
}

impl PairCase {
    pub fn validate(&self) -> Result<()> {
        for (key, v) in [
            ("chord_m", self.chord_m),
            ("length_m", self.length_m),
            ("speed_m_s", self.speed_m_s),
            ("density_kg_m3", self.density_kg_m3),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(Error::invalid(key, v.to_string(), "must be positive"));
            }
        }
        if !(self.root_gap_m >= 0.0 && self.theta_a_rad.abs() < 1.5) {
            return Err(Error::invalid(
                "theta_a_rad / root_gap_m",
                format!("{} / {}", self.theta_a_rad, self.root_gap_m),
                "|theta_a| below 1.5 rad and a gap of at least zero",
            ));
        }
        Ok(())
    }

    /// The free stream in the body frame, U (cos θa, 0, sin θa) (m/s).
    pub fn free_stream(&self) -> kernel::Vec3 {
        let (s, c) = (libm::sin(self.theta_a_rad), libm::cos(self.theta_a_rad));
        [self.speed_m_s * c, 0.0, self.speed_m_s * s]
    }
}

/// The loads of the pair at one instant (N), in wind axes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PairLoad {
    pub time_s: f64,
    pub lift_n: f64,
    pub thrust_n: f64,
    /// The largest |LESP| along the span at this instant.
    pub peak_lesp: f64,
    /// The power one wing puts into the air (W): −Σ F · v over its segments' forces and
    /// their points' velocities, zero for a wing at rest.
    pub wing_power_w: f64,
}

/// A UVLM answer for the pair: the loads averaged over the last cycle (or steady), their
/// history over it, and the verdict of the attached-flow check.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UvlmResult {
    pub lift_n: f64,
    pub thrust_n: f64,
    /// The largest |LESP| over the averaged cycle and the span.
    pub peak_lesp: f64,
    /// max(|ΔL̄|, |ΔT̄|)/|(L̄, T̄)| between the means of the last two cycles (None for the
    /// steady lattice or a single cycle).
    pub cycle_change: Option<f64>,
    /// The cycle-mean power one wing puts into the air (W): the work per cycle the air
    /// takes from the wing's motion, over the period (zero for the steady lattice).
    pub wing_mean_power_w: f64,
    pub history: Vec<PairLoad>,
    pub settings: UvlmSettings,
    pub validity: Validity,
}

impl UvlmResult {
    /// The answer with its verdict: the attached-flow check on the peak LESP, and for a
    /// time-stepping solution of two cycles or more the periodicity check on `cycle_change`,
    /// max(|ΔL̄|, |ΔT̄|)/|(L̄, T̄)| between the last two cycles' means.
    fn new(
        lift_n: f64,
        thrust_n: f64,
        history: Vec<PairLoad>,
        settings: UvlmSettings,
        cycle_change: Option<f64>,
    ) -> Self {
        let peak_lesp = history.iter().map(|h| h.peak_lesp).fold(0.0, f64::max);
        let wing_mean_power_w =
            history.iter().map(|h| h.wing_power_w).sum::<f64>() / history.len().max(1) as f64;
        let mut checks = vec![UVLM_LEADING_EDGE_SUCTION.check(peak_lesp)];
        checks.extend(cycle_change.map(|c| UVLM_CYCLE_CHANGE.check(c)));
        Self {
            lift_n,
            thrust_n,
            peak_lesp,
            cycle_change,
            wing_mean_power_w,
            history,
            settings,
            validity: Validity::new(checks),
        }
    }
}
