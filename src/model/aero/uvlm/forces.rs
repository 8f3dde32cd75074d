//! The loads: Kutta–Joukowski on every bound segment with the local velocity (the
//! time-stepping solution adds the unsteady-Bernoulli term of each panel itself, Katz &
//! Plotkin 2001, §13.12), and the leading-edge suction parameter of each spanwise strip (Ramesh et al. 2014, JFM 751, 500–538, §2).

use super::kernel::{add, cross, scale, Vec3};
use crate::error::Result;
use crate::numerics::linalg::lu_solve;

/// ρ Γ (V × l) summed over segments (N): `segments` are (a, b, net Γ), `velocities` the
/// air's velocity relative to each segment's midpoint (m/s).
pub fn kutta_joukowski(density: f64, segments: &[(Vec3, Vec3, f64)], velocities: &[Vec3]) -> Vec3 {
    let mut f = [0.0; 3];
    for ((a, b, gamma), v) in segments.iter().zip(velocities) {
        let l = [b[0] - a[0], b[1] - a[1], b[2] - a[2]];
        f = add(f, scale(cross(*v, l), density * gamma));
    }
    f
}

/// The first lumped vortex of a flat plate of unit chord in unit stream at unit angle of
/// attack (rad), discretised as the wing's chord is (`chordwise` lumped vortices at the
/// quarter points, collocation at the three-quarter points: Katz & Plotkin 2001, §11.1.1).
/// Its exact solution has A₀ = α, so Γ₁ of a strip at LESP = A₀ is LESP · U c times this.
pub fn leading_vortex_2d(chordwise: usize) -> Result<f64> {
    let m = chordwise;
    let d = 1.0 / m as f64;
    let mut a = vec![0.0; m * m];
    for k in 0..m {
        for i in 0..m {
            let dx = (k as f64 + 0.75) * d - (i as f64 + 0.25) * d;
            a[k * m + i] = 1.0 / (2.0 * std::f64::consts::PI * dx);
        }
    }
    Ok(lu_solve(&a, m, &vec![1.0; m])?[0])
}

/// The largest |LESP| along the span: each strip's leading ring circulation (m²/s) over that
/// of the two-dimensional plate at A₀ = 1 on the same chordwise mesh, U c Γ₁₂ᴰ (Ramesh et
/// al. 2014 define LESP = A₀, the leading Fourier coefficient of the chordwise vorticity,
/// which alone carries the leading-edge singularity; the leading lumped vortex is
/// proportional to it on a given mesh).
pub fn peak_lesp(leading: &[f64], speed_m_s: f64, chord_m: f64, unit_leading: f64) -> f64 {
    leading
        .iter()
        .map(|g| (g / (speed_m_s * chord_m * unit_leading)).abs())
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_lumped_vortices_of_a_flat_plate_carry_pi_c_u_alpha() {
        for m in [1, 4, 8, 16] {
            let d = 1.0 / m as f64;
            let mut a = vec![0.0; m * m];
            for k in 0..m {
                for i in 0..m {
                    a[k * m + i] = 1.0
                        / (2.0
                            * std::f64::consts::PI
                            * ((k as f64 + 0.75) * d - (i as f64 + 0.25) * d));
                }
            }
            let g = lu_solve(&a, m, &vec![1.0; m]).unwrap();
            let total: f64 = g.iter().sum();
            assert!((total - std::f64::consts::PI).abs() < 1e-10, "{m}: {total}");
            assert_eq!(g[0], leading_vortex_2d(m).unwrap());
        }
        // The leading vortex falls as sqrt(Δc/c), as the leading-edge singularity it carries
        // (its limit is about 2 sqrt(π Δc/c)).
        let (g64, g256) = (
            leading_vortex_2d(64).unwrap(),
            leading_vortex_2d(256).unwrap(),
        );
        assert!((g64 / g256 / 2.0 - 1.0).abs() < 0.005, "{g64} {g256}");
    }
}
