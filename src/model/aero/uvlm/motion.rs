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

    /// The stations by Gauss–Legendre quadrature of the arc between consecutive ones; an
    /// error where the slope reaches 1 (the wing would fold past the vertical).
    fn stations(&self, y_m: &[f64], t_s: f64) -> Result<Vec<Station>> {
        let (q, q_rate, _) = self.coordinate.at(self.coordinate.omega_rad_s * t_s);
        let root = y_m.first().copied().unwrap_or(0.0);
        let (nodes, weights) = gauss_legendre(BENDING_GAUSS_POINTS);
        let (mut y, mut y_rate) = (root, 0.0);
        let mut out = Vec::with_capacity(y_m.len());
        for (k, &yk) in y_m.iter().enumerate() {
            if k > 0 {
                let (a, b) = (y_m[k - 1] - root, yk - root);
                for (x, w) in nodes.iter().zip(&weights) {
                    let s = 0.5 * (a + b) + 0.5 * (b - a) * x;
                    let slope = self.shape.slope(s);
                    let v_slope = q * slope;
                    if v_slope.is_nan() || v_slope.abs() >= 1.0 {
                        return Err(Error::NoSolution {
                            what: format!(
                                "the bent wing's place: its slope |v′| = {:.3} at s = {:.2} mm reaches 1 (the wing would fold)",
                                v_slope.abs(),
                                s * 1e3
                            ),
                        });
                    }
                    let root_term = (1.0 - v_slope * v_slope).sqrt();
                    y += 0.5 * (b - a) * w * root_term;
                    y_rate -= 0.5 * (b - a) * w * q * q_rate * slope * slope / root_term;
                }
            }
            let s = yk - root;
            out.push(Station {
                y_m: y,
                z_m: self.shape.deflection(s) * q,
                y_rate_m_s: y_rate,
                z_rate_m_s: self.shape.deflection(s) * q_rate,
            });
        }
        Ok(out)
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
}
