//! How the right wing moves: the span's stations (the lattice's vertex columns, at
//! wing-frame y) placed in the body frame at every instant, the chord staying along x (a
//! beam bent in its flapping plane neither twists nor moves its chord). Rigid flapping
//! about the root chord line and a rigid heave (for the comparisons with Ptera Software and
//! Theodorsen/Garrick) and the wing's own bending (issue 30, item 2) are three motions
//! of one interface, [`SpanMotion`]; [`SpanPose`] places any wing-frame point by
//! interpolating its stations linearly, which is exact for the rigid motions and keeps every
//! panel flat.

use serde::Serialize;

use super::kernel::Vec3;
use crate::error::{Error, Result};
use crate::motion::{HarmonicCoordinate, SpanwiseShape};
use crate::numerics::quadrature::gauss_legendre;

/// A spanwise station's place in the body frame's y–z plane (m) and its velocity (m/s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Station {
    pub y_m: f64,
    pub z_m: f64,
    pub y_rate_m_s: f64,
    pub z_rate_m_s: f64,
}

/// A motion of the right wing's span over time.
pub trait SpanMotion: Sync {
    /// The flapping frequency (Hz): the motion repeats every 1/f.
    fn frequency_hz(&self) -> f64;
    /// Whether the pair's shape changes over the cycle (its bound influence matrix then
    /// changes with the phase).
    fn changes_shape(&self) -> bool;
    /// The inputs' rules (a finite positive frequency, finite amplitudes).
    fn validate(&self) -> Result<()>;
    /// The stations at wing-frame `y_m` (ascending, m; the root at the first) at time t (s).
    fn stations(&self, y_m: &[f64], t_s: f64) -> Result<Vec<Station>>;
}

/// How the rigid wing moves.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub enum Kinematics {
    /// β = β₀ sin ωt about the root chord line (rad, Hz).
    Flapping {
        amplitude_rad: f64,
        frequency_hz: f64,
    },
    /// h = h₀ sin ωt normal to the wing (m, Hz), for the Theodorsen/Garrick check.
    Heaving { amplitude_m: f64, frequency_hz: f64 },
}

impl Kinematics {
    /// (β, β̇, h, ḣ) at time t (rad, rad/s, m, m/s).
    pub fn pose(&self, t: f64) -> (f64, f64, f64, f64) {
        let w = 2.0 * std::f64::consts::PI * self.frequency_hz();
        let (s, c) = (libm::sin(w * t), libm::cos(w * t));
        match *self {
            Kinematics::Flapping { amplitude_rad, .. } => {
                (amplitude_rad * s, amplitude_rad * w * c, 0.0, 0.0)
            }
            Kinematics::Heaving { amplitude_m, .. } => {
                (0.0, 0.0, amplitude_m * s, amplitude_m * w * c)
            }
        }
    }
}

fn positive_frequency(f: f64) -> Result<()> {
    if !(f > 0.0 && f.is_finite()) {
        return Err(Error::invalid(
            "flapping frequency (Hz)",
            f.to_string(),
            "must be finite and > 0",
        ));
    }
    Ok(())
}

impl SpanMotion for Kinematics {
    fn frequency_hz(&self) -> f64 {
        match *self {
            Kinematics::Flapping { frequency_hz, .. }
            | Kinematics::Heaving { frequency_hz, .. } => frequency_hz,
        }
    }

    /// Flapping changes the pair's shape (the mirror image moves against the wing); a heave
    /// does not.
    fn changes_shape(&self) -> bool {
        matches!(*self, Kinematics::Flapping { amplitude_rad, .. } if amplitude_rad != 0.0)
    }

    /// A finite positive frequency, a flapping amplitude below 80° (the wing stays clear of
    /// its image) and a finite heave.
    fn validate(&self) -> Result<()> {
        positive_frequency(self.frequency_hz())?;
        match *self {
            Kinematics::Flapping { amplitude_rad, .. }
                if !amplitude_rad.is_finite() || amplitude_rad.abs() >= 80f64.to_radians() =>
            {
                Err(Error::invalid(
                    "flapping amplitude (deg)",
                    amplitude_rad.to_degrees().to_string(),
                    "must be finite and below 80 in magnitude",
                ))
            }
            Kinematics::Heaving { amplitude_m, .. } if !amplitude_m.is_finite() => {
                Err(Error::invalid(
                    "heave amplitude (m)",
                    amplitude_m.to_string(),
                    "must be finite",
                ))
            }
            _ => Ok(()),
        }
    }

    /// A rotation through β about the x axis (the tip rises for β > 0), or a heave.
    fn stations(&self, y_m: &[f64], t_s: f64) -> Result<Vec<Station>> {
        let (beta, beta_rate, h, h_rate) = self.pose(t_s);
        let (s, c) = (libm::sin(beta), libm::cos(beta));
        Ok(y_m
            .iter()
            .map(|&y| Station {
                y_m: c * y,
                z_m: s * y + h,
                y_rate_m_s: -beta_rate * s * y,
                z_rate_m_s: beta_rate * c * y + h_rate,
            })
            .collect())
    }
}

/// The wing's own bending: the deflection v(s, t) = φ(s) q(t) of the structural model
/// (Eqs. 10, 14; q = a cos ωt, Eq. 26), placed inextensibly as that model's beam is
/// (v′ = sin of the section's rotation): the station at arc length s from the root sits at
/// y = y₀ + ∫₀ˢ √(1 − v′²) dσ, z = v(s), and moves at ẏ = −q q̇ ∫₀ˢ φ′²/√(1 − q²φ′²) dσ,
/// ż = φ(s) q̇. The root (y₀, the first station) stays put; the cycle starts at q = a.
pub struct Bending<'a> {
    /// φ(s), with φ·a in metres.
    pub shape: &'a (dyn SpanwiseShape + Sync),
    pub coordinate: HarmonicCoordinate,
}

/// Gauss–Legendre points per interval between stations of [`Bending::stations`].
const BENDING_GAUSS_POINTS: usize = 8;

impl SpanMotion for Bending<'_> {
    fn frequency_hz(&self) -> f64 {
        self.coordinate.omega_rad_s / (2.0 * std::f64::consts::PI)
    }

    fn changes_shape(&self) -> bool {
        self.coordinate.amplitude != 0.0
    }

    fn validate(&self) -> Result<()> {
        positive_frequency(self.frequency_hz())?;
        if !self.coordinate.amplitude.is_finite() {
            return Err(Error::invalid(
                "bending amplitude",
                self.coordinate.amplitude.to_string(),
                "must be finite",
            ));
        }
        Ok(())
    }

    fn stations(&self, y_m: &[f64], t_s: f64) -> Result<Vec<Station>> {
        let (q, q_rate, _) = self.coordinate.at(self.coordinate.omega_rad_s * t_s);
        let shape = self.shape;
        inextensible_stations(y_m, |s| {
            let (phi, slope) = (shape.deflection(s), shape.slope(s));
            [q * phi, q_rate * phi, q * slope, q_rate * slope]
        })
    }
}

/// The stations of a wing whose deflection v(s) and slope v′(s) (with their rates) are
/// `at(s)` = [v, v̇, v′, v̇′] (m, m/s, 1, 1/s), placed inextensibly: y = y₀ + ∫₀ˢ √(1 − v′²),
/// z = v, ẏ = −∫₀ˢ v′ v̇′/√(1 − v′²), ż = v̇, by Gauss–Legendre quadrature of the arc between
/// consecutive stations; an error where the slope reaches 1 (the wing would fold past the
/// vertical).
fn inextensible_stations(y_m: &[f64], at: impl Fn(f64) -> [f64; 4]) -> Result<Vec<Station>> {
    let root = y_m.first().copied().unwrap_or(0.0);
    let (nodes, weights) = gauss_legendre(BENDING_GAUSS_POINTS);
    let (mut y, mut y_rate) = (root, 0.0);
    let mut out = Vec::with_capacity(y_m.len());
    for (k, &yk) in y_m.iter().enumerate() {
        if k > 0 {
            let (a, b) = (y_m[k - 1] - root, yk - root);
            for (x, w) in nodes.iter().zip(&weights) {
                let s = 0.5 * (a + b) + 0.5 * (b - a) * x;
                let [_, _, slope, slope_rate] = at(s);
                if slope.is_nan() || slope.abs() >= 1.0 {
                    return Err(Error::NoSolution {
                        what: format!(
                            "the bent wing's place: its slope |v′| = {:.3} at s = {:.2} mm reaches 1 (the wing would fold)",
                            slope.abs(),
                            s * 1e3
                        ),
                    });
                }
                let root_term = (1.0 - slope * slope).sqrt();
                y += 0.5 * (b - a) * w * root_term;
                y_rate -= 0.5 * (b - a) * w * slope * slope_rate / root_term;
            }
        }
        let [v, v_rate, _, _] = at(yk - root);
        out.push(Station {
            y_m: y,
            z_m: v,
            y_rate_m_s: y_rate,
            z_rate_m_s: v_rate,
        });
    }
    Ok(out)
}

/// Values and rates recorded at uniform steps over one period (no repeated end), between
/// steps each value the cubic Hermite interpolant of its values and rates.
#[derive(Debug, Clone, PartialEq)]
pub struct PeriodicSamples {
    pub period_s: f64,
    pub values: Vec<Vec<f64>>,
    pub rates: Vec<Vec<f64>>,
}

impl PeriodicSamples {
    /// The values and their rates at time t (s).
    pub fn at(&self, t_s: f64) -> (Vec<f64>, Vec<f64>) {
        let n = self.values.len();
        let h = self.period_s / n as f64;
        let u = (t_s / self.period_s).rem_euclid(1.0) * n as f64;
        let i = (u.floor() as usize).min(n - 1);
        let (j, f) = ((i + 1) % n, u - i as f64);
        let (f2, f3) = (f * f, f * f * f);
        let (h00, h10) = (2.0 * f3 - 3.0 * f2 + 1.0, f3 - 2.0 * f2 + f);
        let (h01, h11) = (3.0 * f2 - 2.0 * f3, f3 - f2);
        let (d00, d10) = (6.0 * f2 - 6.0 * f, 3.0 * f2 - 4.0 * f + 1.0);
        let (d01, d11) = (6.0 * f - 6.0 * f2, 3.0 * f2 - 2.0 * f);
        let (a0, a1) = (&self.values[i], &self.values[j]);
        let (r0, r1) = (&self.rates[i], &self.rates[j]);
        let value = (0..a0.len())
            .map(|k| h00 * a0[k] + h10 * h * r0[k] + h01 * a1[k] + h11 * h * r1[k])
            .collect();
        let rate = (0..a0.len())
            .map(|k| (d00 * a0[k] + d01 * a1[k]) / h + d10 * r0[k] + d11 * r1[k])
            .collect();
        (value, rate)
    }

    /// A finite positive period and `width` values and rates at every step, one step at
    /// least.
    fn validate(&self, what: &str, width: usize) -> Result<()> {
        positive_frequency(1.0 / self.period_s)?;
        let consistent = width > 0
            && !self.values.is_empty()
            && self.values.len() == self.rates.len()
            && self
                .values
                .iter()
                .chain(&self.rates)
                .all(|x| x.len() == width);
        if !consistent {
            return Err(Error::invalid(
                what,
                format!("{} steps of {width}", self.values.len()),
                "must hold every value and rate at one step at least",
            ));
        }
        Ok(())
    }
}

/// The N-mode wing's span over one steady period: v(s, t) = Σ qₙ(t) φₙ(s) over its basis
/// (φₙ(l) = 1), the coordinates recorded over the period, placed inextensibly as
/// [`Bending`] is.
pub struct ModalCycle<'a> {
    pub basis: &'a [crate::structure::multimode::basis::BasisFunction],
    /// qₙ (m) and q̇ₙ (m/s) over the period.
    pub samples: PeriodicSamples,
}

impl ModalCycle<'_> {
    /// The coordinates of an N-mode steady `response` ((t, [q, q̇]) over one period and its
    /// end point).
    pub fn samples_of(
        response: &crate::structure::multimode::response::MultiModeResponse,
    ) -> PeriodicSamples {
        let cycle = &response.last_cycle[..response.last_cycle.len().saturating_sub(1)];
        let n = cycle.first().map_or(0, |(_, x)| x.0.len() / 2);
        PeriodicSamples {
            period_s: 1.0 / response.drive_hz,
            values: cycle.iter().map(|(_, x)| x.0[..n].to_vec()).collect(),
            rates: cycle.iter().map(|(_, x)| x.0[n..2 * n].to_vec()).collect(),
        }
    }
}

impl SpanMotion for ModalCycle<'_> {
    fn frequency_hz(&self) -> f64 {
        1.0 / self.samples.period_s
    }

    fn changes_shape(&self) -> bool {
        self.samples.values.iter().flatten().any(|q| *q != 0.0)
    }

    fn validate(&self) -> Result<()> {
        self.samples
            .validate("the N-mode wing's recorded cycle", self.basis.len())
    }

    fn stations(&self, y_m: &[f64], t_s: f64) -> Result<Vec<Station>> {
        let (q, q_rate) = self.samples.at(t_s);
        inextensible_stations(y_m, |s| {
            let mut out = [0.0; 4];
            for ((f, qn), rn) in self.basis.iter().zip(&q).zip(&q_rate) {
                let m = f.at(s);
                out[0] += qn * m.phi;
                out[1] += rn * m.phi;
                out[2] += qn * m.phi_s;
                out[3] += rn * m.phi_s;
            }
            out
        })
    }
}

/// The geometrically exact wing's span over one steady period: a chain of rigid links
/// (`structure::exact`) whose angles θ_k and rates θ̇_k are recorded at uniform steps of the
/// period; between steps each angle is the cubic Hermite interpolant of its values and
/// rates, and a station at arc length s on link k sits at the link's root node plus
/// (s − s_k)(cos θ_k, sin θ_k). The cycle starts where the recording starts.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainCycle {
    /// s₀ = 0 … s_M = l along the undeformed span (m).
    pub nodes_m: Vec<f64>,
    /// The link angles (rad) and rates (rad/s) over the period.
    pub samples: PeriodicSamples,
}

impl ChainCycle {
    /// The exact wing's steady cycle `response` (one period recorded from its orbit's state).
    pub fn of(
        wing: &crate::structure::exact::ExactWing,
        response: &crate::structure::exact::ExactResponse,
    ) -> Result<Self> {
        let forced = wing.forced(
            response.voltage_v,
            2.0 * std::f64::consts::PI * response.drive_hz,
        );
        let states = forced.record_cycle(&response.attractor.orbit.state)?;
        let m = wing.chain.links();
        let samples = &states[..states.len().saturating_sub(1)];
        Ok(Self {
            nodes_m: wing.chain.nodes_m.clone(),
            samples: PeriodicSamples {
                period_s: 1.0 / response.drive_hz,
                values: samples.iter().map(|x| x.0[..m].to_vec()).collect(),
                rates: samples.iter().map(|x| x.0[m..2 * m].to_vec()).collect(),
            },
        })
    }
}

impl SpanMotion for ChainCycle {
    fn frequency_hz(&self) -> f64 {
        1.0 / self.samples.period_s
    }

    fn changes_shape(&self) -> bool {
        self.samples.values.iter().flatten().any(|a| *a != 0.0)
    }

    fn validate(&self) -> Result<()> {
        let links = self.nodes_m.len().saturating_sub(1);
        self.samples
            .validate("the exact wing's recorded cycle", links)
    }

    fn stations(&self, y_m: &[f64], t_s: f64) -> Result<Vec<Station>> {
        let (angle, rate) = self.samples.at(t_s);
        let root = y_m.first().copied().unwrap_or(0.0);
        // The nodes' places and velocities, root outward.
        let mut nodes = vec![(root, 0.0, 0.0, 0.0)];
        for k in 0..angle.len() {
            let (y, z, yr, zr) = nodes[k];
            let hk = self.nodes_m[k + 1] - self.nodes_m[k];
            let (sin, cos) = crate::numerics::math::sin_cos(angle[k]);
            nodes.push((
                y + hk * cos,
                z + hk * sin,
                yr - hk * sin * rate[k],
                zr + hk * cos * rate[k],
            ));
        }
        Ok(y_m
            .iter()
            .map(|&yw| {
                let s = (yw - root).clamp(0.0, *self.nodes_m.last().unwrap_or(&0.0));
                let k = self.nodes_m[1..]
                    .partition_point(|&node| node < s)
                    .min(angle.len() - 1);
                let d = s - self.nodes_m[k];
                let (y, z, yr, zr) = nodes[k];
                let (sin, cos) = crate::numerics::math::sin_cos(angle[k]);
                Station {
                    y_m: y + d * cos,
                    z_m: z + d * sin,
                    y_rate_m_s: yr - d * sin * rate[k],
                    z_rate_m_s: zr + d * cos * rate[k],
                }
            })
            .collect())
    }
}

/// The wing's stations at one instant, and the places and velocities of wing-frame points
/// interpolated linearly between them (wing-frame y from `y0` in steps of `dy`).
#[derive(Debug, Clone, PartialEq)]
pub struct SpanPose {
    y0: f64,
    dy: f64,
    stations: Vec<Station>,
}

impl SpanPose {
    /// `motion` at time `t_s`, on `columns` + 1 stations from wing-frame `y0` in steps `dy`
    /// (m).
    pub fn at(motion: &dyn SpanMotion, y0: f64, dy: f64, columns: usize, t_s: f64) -> Result<Self> {
        let y: Vec<f64> = (0..=columns).map(|j| y0 + dy * j as f64).collect();
        let stations = motion.stations(&y, t_s)?;
        for s in &stations {
            crate::error::finite("a station of the moving wing", s.y_m + s.z_m)?;
            crate::error::finite("a station's velocity", s.y_rate_m_s + s.z_rate_m_s)?;
        }
        Ok(Self { y0, dy, stations })
    }

    /// The interval and the fraction along it of wing-frame y.
    fn locate(&self, y: f64) -> (usize, f64) {
        let last = self.stations.len() - 2;
        let u = (y - self.y0) / self.dy;
        let j = (u.floor().max(0.0) as usize).min(last);
        (j, u - j as f64)
    }

    /// The body-frame place of the wing-frame point `p` (its z is zero: the lattice is flat).
    pub fn place(&self, p: Vec3) -> Vec3 {
        let (j, f) = self.locate(p[1]);
        let (a, b) = (self.stations[j], self.stations[j + 1]);
        [
            p[0],
            a.y_m + f * (b.y_m - a.y_m),
            a.z_m + f * (b.z_m - a.z_m),
        ]
    }

    /// The body-frame velocity of the wing-frame point `p` (m/s).
    pub fn velocity(&self, p: Vec3) -> Vec3 {
        let (j, f) = self.locate(p[1]);
        let (a, b) = (self.stations[j], self.stations[j + 1]);
        [
            0.0,
            a.y_rate_m_s + f * (b.y_rate_m_s - a.y_rate_m_s),
            a.z_rate_m_s + f * (b.z_rate_m_s - a.z_rate_m_s),
        ]
    }

    /// The unit normal of spanwise strip j (between stations j and j + 1), x̂ × the strip's
    /// direction, and the strip's width (m).
    pub fn strip(&self, j: usize) -> (Vec3, f64) {
        let (a, b) = (self.stations[j], self.stations[j + 1]);
        let (ty, tz) = (b.y_m - a.y_m, b.z_m - a.z_m);
        let width = crate::numerics::math::hypot(ty, tz);
        ([0.0, -tz / width, ty / width], width)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// φ(s) = s/l (a rigid rotation written as a shape, q = the tip's rise).
    struct Straight(f64);
    impl SpanwiseShape for Straight {
        fn deflection(&self, s: f64) -> f64 {
            s / self.0
        }
        fn slope(&self, _: f64) -> f64 {
            1.0 / self.0
        }
        fn length_m(&self) -> f64 {
            self.0
        }
    }

    #[test]
    fn a_straight_bending_shape_is_a_rigid_rotation_and_a_fold_is_an_error() {
        let l = 0.04;
        let (a, w) = (0.02, 2.0 * std::f64::consts::PI * 41.0);
        let shape = Straight(l);
        let bend = Bending {
            shape: &shape,
            coordinate: HarmonicCoordinate {
                amplitude: a,
                omega_rad_s: w,
            },
        };
        let y: Vec<f64> = (0..=4).map(|j| 0.01 * j as f64).collect();
        let t = 0.3 / 41.0;
        let st = bend.stations(&y, t).unwrap();
        // sin β = q/l; the tip at (l cos β, l sin β), moving at l β̇ (−sin β, cos β).
        let (q, qd, _) = bend.coordinate.at(w * t);
        let beta = (q / l).asin();
        let beta_rate = qd / (l * beta.cos());
        let tip = st[4];
        assert!((tip.y_m - l * beta.cos()).abs() < 1e-15 && (tip.z_m - q).abs() < 1e-15);
        assert!((tip.y_rate_m_s + l * beta_rate * beta.sin()).abs() < 1e-12);
        assert!((tip.z_rate_m_s - l * beta_rate * beta.cos()).abs() < 1e-12);
        let pose = SpanPose::at(&bend, 0.0, 0.01, 4, t).unwrap();
        let (n, width) = pose.strip(2);
        assert!((n[1] + beta.sin()).abs() < 1e-12 && (width - 0.01).abs() < 1e-15);
        let mid = pose.place([0.003, 0.025, 0.0]);
        assert!((mid[2] - 0.025 * beta.sin()).abs() < 1e-15);
        let folded = Bending {
            shape: &shape,
            coordinate: HarmonicCoordinate {
                amplitude: 0.05,
                omega_rad_s: w,
            },
        };
        assert!(folded.stations(&y, 0.0).is_err());
    }

    #[test]
    fn a_chain_of_links_in_one_rotation_is_rigid_flapping() {
        // Two links turning together through β = β₀ sin ωt, sampled at 64 steps: the
        // Hermite interpolant between steps and the stations follow the rigid rotation.
        let (beta0, f) = (0.4, 41.0);
        let w = 2.0 * std::f64::consts::PI * f;
        let n = 64;
        let at = |k: usize| k as f64 / (n as f64 * f);
        let chain = ChainCycle {
            nodes_m: vec![0.0, 0.015, 0.04],
            samples: PeriodicSamples {
                period_s: 1.0 / f,
                values: (0..n).map(|k| vec![beta0 * (w * at(k)).sin(); 2]).collect(),
                rates: (0..n)
                    .map(|k| vec![beta0 * w * (w * at(k)).cos(); 2])
                    .collect(),
            },
        };
        chain.validate().unwrap();
        let rigid = Kinematics::Flapping {
            amplitude_rad: beta0,
            frequency_hz: f,
        };
        let y = [0.0, 0.01, 0.02, 0.04];
        let t = 0.37 / f;
        for (c, r) in chain
            .stations(&y, t)
            .unwrap()
            .iter()
            .zip(rigid.stations(&y, t).unwrap())
        {
            assert!(
                (c.y_m - r.y_m).abs() < 1e-8 && (c.z_m - r.z_m).abs() < 1e-8,
                "{c:?} {r:?}"
            );
            assert!(
                (c.z_rate_m_s - r.z_rate_m_s).abs() < 1e-4 * w * 0.04,
                "{c:?} {r:?}"
            );
        }
    }
}
