//! The stable periodic orbit a trajectory approaches: plain periods first, so that Newton
//! starts near the attractor the motion heads for, then the one Newton shooting of
//! [`super::newton_shooting`], accepted only from nearby and only if stable.

use super::{newton_shooting, weighted_norm, PeriodMap, PeriodicOrbit, ShootingSettings};
use crate::error::{Error, Result};

/// How a steady state is sought from a start.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SteadyStateSettings {
    /// Plain periods integrated before the first Newton attempt. Default 10 (about one
    /// transient decay time at ζ ≈ 0.02–0.04: the state is then near the attractor it heads
    /// for, so Newton finds that one and not another orbit).
    pub warmup_cycles: usize,
    /// Plain periods integrated after a failed attempt before the next. Default 20.
    pub retry_cycles: usize,
    /// Budget of plain periods. Default 2000.
    pub max_cycles: usize,
    pub shooting: ShootingSettings,
}

impl Default for SteadyStateSettings {
    fn default() -> Self {
        Self {
            warmup_cycles: 10,
            retry_cycles: 20,
            max_cycles: 2000,
            shooting: ShootingSettings::default(),
        }
    }
}

/// The stable periodic orbit the trajectory from a start approaches.
#[derive(Debug, Clone, PartialEq)]
pub struct Attractor {
    pub orbit: PeriodicOrbit,
    /// Plain periods integrated before Newton succeeded.
    pub cycles: usize,
    /// Newton attempts (1 = the first succeeded).
    pub attempts: usize,
}

impl Attractor {
    /// Every period map evaluated: plain periods plus Newton's.
    pub fn total_periods(&self) -> usize {
        self.cycles + self.orbit.report.evaluations
    }
}

// ANCHOR: attractor
/// The stable periodic orbit that the trajectory from `start` approaches: integrate
/// `warmup_cycles` periods, then try Newton shooting; accept it only if it converges from
/// nearby to a stable orbit, otherwise integrate `retry_cycles` more periods and try again.
pub fn attractor(
    map: &impl PeriodMap,
    start: &[f64],
    settings: &SteadyStateSettings,
) -> Result<Attractor> {
    let w = map.weights();
    let mut y = start.to_vec();
    let mut cycles = 0;
    let mut drift = f64::INFINITY;
    let advance = |y: &mut Vec<f64>, count: usize, cycles: &mut usize| -> Result<f64> {
        let mut last = f64::INFINITY;
        for _ in 0..count {
            let next = map.period_map(y)?;
            let diff: Vec<f64> = next.iter().zip(y.iter()).map(|(a, b)| a - b).collect();
            last = weighted_norm(&w, &diff)
                / weighted_norm(&w, &next).max(settings.shooting.size_floor);
            *y = next;
            *cycles += 1;
        }
        Ok(last)
    };
    drift = drift.min(advance(&mut y, settings.warmup_cycles, &mut cycles)?);
    let mut attempts = 0;
    loop {
        attempts += 1;
        if let Ok(orbit) = newton_shooting(map, &y, &settings.shooting) {
            if orbit.is_stable() {
                return Ok(Attractor {
                    orbit,
                    cycles,
                    attempts,
                });
            }
        }
        if cycles + settings.retry_cycles > settings.max_cycles {
            return Err(Error::SteadyStateNotReached { cycles, drift });
        }
        drift = advance(&mut y, settings.retry_cycles, &mut cycles)?;
    }
}
// ANCHOR_END: attractor
