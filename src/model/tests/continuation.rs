//! Verification of the periodic-orbit continuation of Eq. (11) (issue 12): against multiple
//! scales in its limit, against long time integration, and the variational monodromy against
//! finite differences (its folds against stepped sweeps: `folds_and_jumps.rs`; the sweeps' warm
//! starts: `warm_start.rs`).

use std::f64::consts::PI;

use piezowing_model::numerics::dopri5::{Integrator, ModalState};
use piezowing_model::numerics::newton::Termination;
use piezowing_model::numerics::periodic::tolerances;
use piezowing_model::numerics::roots::brent;
use piezowing_model::numerics::shooting::{
    floquet_multipliers, period_map, shoot, Derivatives, DriveFamily, Matrix2, PeriodicOrbit,
};
use piezowing_model::structure::continuation::{
    frequency_response, scaling, ContinuationSettings, FrequencyResponse,
};
use piezowing_model::structure::fixtures::{consistent_model, paper_model, VOLTAGES_V};
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::options::MmsEquation;
use piezowing_model::structure::reduced::ReducedModel;
use piezowing_model::structure::sweep::{frequency_sweep, SweepSettings};
use piezowing_model::ErrorKind;

fn hz(rad_s: f64) -> f64 {
    rad_s / (2.0 * PI)
}

/// The multiple-scales folds of the derived Eq. (13) for hardening (κ > 0): on the branch
/// c2(x) = c3 x + √(c4²/x − c1²), x = a², where dc2/dx = 0. Returns (σ (rad/s), a (m)).
fn mms_folds(model: &StructuralModel, voltage_v: f64) -> Vec<(f64, f64)> {
    assert_eq!(model.options.mms_equation, MmsEquation::Derived);
    let (eq, _) = model.mms_at(voltage_v, model.coefficients.omega_rad_s);
    let (c1, c3, c4) = (eq.c1, eq.c3, eq.c4);
    assert!(c3 > 0.0, "hardening expected");
    let x_max = (c4 / c1).powi(2);
    let slope = |x: f64| c3 - c4 * c4 / (2.0 * x * x * (c4 * c4 / x - c1 * c1).sqrt());
    // An odd count keeps the grid off x_max/2, where the lower fold lies exactly at this
    // forcing (a root on a grid point has no sign change on either side).
    let n = 4001;
    let xs: Vec<f64> = (1..n).map(|i| x_max * i as f64 / n as f64).collect();
    let mut out = Vec::new();
    for w in xs.windows(2) {
        if slope(w[0]) * slope(w[1]) < 0.0 {
            let x = brent("MMS fold", slope, w[0], w[1], 1e-16 * x_max, 200).unwrap();
            let c2 = c3 * x + (c4 * c4 / x - c1 * c1).sqrt();
            out.push((c2 / eq.omega_rad_s, x.sqrt()));
        }
    }
    out
}

/// A configuration in the ordering of the multiple-scales expansion: damping ratio ζ, and the
/// voltage at which the backbone shift at the linear resonance amplitude, κa²/ω, is two
/// half-bandwidths μ/2 (a jump region, yet κa²/ω² = 2ζ); tight integration tolerances,
/// because the shooting residual's error is amplified by 1/(1 − λ) ≈ 1/(2πζ) near resonance.
fn weakly_nonlinear(model: &StructuralModel, damping_ratio: f64) -> (StructuralModel, f64) {
    let mut m = model.with_damping(damping_ratio);
    m.integration.relative_tolerance = 1e-12;
    m.integration.absolute_tolerance = 1e-15;
    let c = m.coefficients;
    let (w, mu) = (c.omega_rad_s, m.mu_per_s());
    let kappa = 0.375 * c.k2 - 0.25 * c.k3 * w * w;
    let voltage = (mu * w / c.k4.abs()) * (2.0 * mu * w / (2.0 * kappa)).sqrt();
    (m, voltage)
}

/// The largest differences from multiple scales of one weakly nonlinear response.
struct MmsComparison {
    /// Relative first-harmonic amplitude difference at the same frequency, to the nearest
    /// MMS branch, over the points farther than 1e-3 half-bandwidths from a fold.
    amplitude: f64,
    /// Fold amplitudes, relative.
    fold_amplitude: f64,
    /// Fold frequencies, in half-bandwidths μ/2.
    fold_detuning: f64,
    /// Points whose stability differs from that of the nearest MMS branch.
    stability_mismatches: usize,
}

fn compare_with_mms(model: &StructuralModel, voltage_v: f64) -> MmsComparison {
    let w = model.coefficients.omega_rad_s;
    let half_bandwidth = 0.5 * model.mu_per_s();
    let window = |n: f64| hz(w + n * half_bandwidth);
    let settings = ContinuationSettings {
        start_hz: window(-20.0),
        end_hz: window(24.0),
        ..ContinuationSettings::default()
    };
    let response = frequency_response(model, voltage_v, &settings).unwrap();
    let folds = mms_folds(model, voltage_v);
    assert_eq!(response.folds.len(), 2, "two folds expected");
    assert_eq!(folds.len(), 2, "two MMS folds expected");
    let mut out = MmsComparison {
        amplitude: 0.0,
        fold_amplitude: 0.0,
        fold_detuning: 0.0,
        stability_mismatches: 0,
    };
    for p in &response.points {
        let near_fold = response
            .folds
            .iter()
            .any(|f| 2.0 * PI * (f.orbit.drive_hz - p.drive_hz).abs() < 1e-3 * half_bandwidth);
        if near_fold {
            continue;
        }
        let (_, branches) = model.mms_at(voltage_v, 2.0 * PI * p.drive_hz);
        let nearest = branches
            .iter()
            .min_by(|a, b| {
                let da = (a.amplitude_m - p.first_harmonic_m).abs();
                let db = (b.amplitude_m - p.first_harmonic_m).abs();
                da.total_cmp(&db)
            })
            .unwrap();
        let d = (nearest.amplitude_m - p.first_harmonic_m).abs() / nearest.amplitude_m;
        out.amplitude = out.amplitude.max(d);
        if nearest.stable != p.stable {
            out.stability_mismatches += 1;
        }
    }
    // Continuation meets the upper fold first (the resonant branch arrives from below).
    let mut mms_sorted = folds.clone();
    mms_sorted.sort_by(|a, b| b.0.total_cmp(&a.0));
    for (f, (sigma, a)) in response.folds.iter().zip(&mms_sorted) {
        let detuning = 2.0 * PI * f.orbit.drive_hz - w;
        out.fold_detuning = out
            .fold_detuning
            .max((detuning - sigma).abs() / half_bandwidth);
        out.fold_amplitude = out
            .fold_amplitude
            .max((f.orbit.first_harmonic_m - a).abs() / a);
    }
    out
}

/// Continuation reproduces the multiple-scales branches (derived Eq. 13) in the limit where
/// the expansion holds: damping, detuning and nonlinear shift all of order ζ = 1e-6, with a
/// three-branch jump region. Tolerance 1e-3 relative (the brief of issue 12); measured about
/// 1e-5, and ten times ζ gives ten times the difference, as a first-order expansion should.
/// Within 1e-3 half-bandwidths of a fold the amplitude at a fixed frequency is ill-conditioned
/// (infinite slope); there the folds themselves are compared.
#[test]
fn continuation_reproduces_multiple_scales_in_the_weak_limit() {
    for (name, base) in [("paper", paper_model()), ("consistent", consistent_model())] {
        let (fine, v_fine) = weakly_nonlinear(&base, 1e-6);
        let (coarse, v_coarse) = weakly_nonlinear(&base, 1e-5);
        let a = compare_with_mms(&fine, v_fine);
        let b = compare_with_mms(&coarse, v_coarse);
        println!(
            "{name}: zeta 1e-6 ({v_fine:.3e} V): amplitude {:.2e}, fold amplitude {:.2e}, fold \
             detuning {:.2e} half-bandwidths; zeta 1e-5: amplitude {:.2e}",
            a.amplitude, a.fold_amplitude, a.fold_detuning, b.amplitude
        );
        assert!(a.amplitude < 1e-3, "{name}: {}", a.amplitude);
        assert!(a.fold_amplitude < 1e-3, "{name}: {}", a.fold_amplitude);
        assert!(a.fold_detuning < 1e-3, "{name}: {}", a.fold_detuning);
        assert_eq!(a.stability_mismatches, 0, "{name}");
        let ratio = b.amplitude / a.amplitude;
        assert!((5.0..20.0).contains(&ratio), "{name}: first order? {ratio}");
    }
}

/// The three orbits of the paper configuration at 120 V, 47 Hz (inside its jump region),
/// shot from the continuation's points nearest that frequency on each branch.
fn three_orbits_at(model: &StructuralModel, voltage_v: f64, drive_hz: f64) -> Vec<PeriodicOrbit> {
    let response = frequency_response(model, voltage_v, &ContinuationSettings::default()).unwrap();
    let reduced = model.reduced(voltage_v).at_drive_rad_s(2.0 * PI * drive_hz);
    let tol = tolerances(&model.integration, model.length_m);
    let scale = scaling(model, voltage_v);
    let mut orbits: Vec<PeriodicOrbit> = Vec::new();
    for w in response.points.windows(2) {
        if (w[0].drive_hz - drive_hz) * (w[1].drive_hz - drive_hz) <= 0.0 {
            let guess = ModalState {
                q: w[0].start_q_m,
                q_dot: w[0].start_q_dot_m_s,
            };
            let orbit = shoot(&reduced, guess, &scale, &Termination::default(), tol).unwrap();
            orbits.push(orbit);
        }
    }
    assert_eq!(orbits.len(), 3, "three crossings of {drive_hz} Hz");
    orbits
}

fn distance(a: ModalState, b: ModalState, drive_rad_s: f64) -> f64 {
    (a.q - b.q).hypot((a.q_dot - b.q_dot) / drive_rad_s)
}

/// Floquet verdicts against time integration, paper configuration at 120 V, 47 Hz:
/// - a small perturbation δ, iterated with a plain integrator, is M³δ three periods later
///   (to 1e-3), so the multipliers (eigenvalues of M) are those of the linearised flow;
/// - from 1 % off a stable orbit along that eigenvector, the existing steady-state
///   integration returns to it;
/// - from 1 % off the unstable orbit along its unstable eigenvector, on either side, it ends
///   on the two different stable orbits (the saddle's stable manifold separates their
///   basins).
#[test]
fn floquet_verdicts_agree_with_long_integration() {
    let model = paper_model();
    let (voltage, drive_hz) = (120.0, 47.0);
    let orbits = three_orbits_at(&model, voltage, drive_hz);
    let drive = 2.0 * PI * drive_hz;
    let period = 2.0 * PI / drive;
    let reduced = model.reduced(voltage).at_drive_rad_s(drive);
    let tol = tolerances(&model.integration, model.length_m);
    let at_drive = model.with_drive_hz(drive_hz);
    let verdicts: Vec<bool> = orbits
        .iter()
        .map(|o| {
            piezowing_model::numerics::shooting::is_stable(&floquet_multipliers(&o.map.monodromy))
        })
        .collect();
    assert_eq!(verdicts.iter().filter(|s| !**s).count(), 1, "{verdicts:?}");
    for (o, &stable) in orbits.iter().zip(&verdicts) {
        let m = o.map.monodromy;
        let size = o.start.q.abs().max(o.start.q_dot.abs() / drive);
        // Linearisation: a perturbation δ of 1e-5 of the orbit's size is M³δ three periods
        // later, to 1e-3 of its size (whether the multipliers are real or complex).
        let cycles = 3;
        let delta = [1e-5 * size, 1e-5 * size * drive];
        let mut y = ModalState {
            q: o.start.q + delta[0],
            q_dot: o.start.q_dot + delta[1],
        };
        let mut integ = Integrator::new(tol, period / 50.0, drive, &y);
        integ
            .advance(&reduced, 0.0, &mut y, cycles as f64 * period)
            .unwrap();
        let mut predicted = delta;
        for _ in 0..cycles {
            predicted = [
                m[0][0] * predicted[0] + m[0][1] * predicted[1],
                m[1][0] * predicted[0] + m[1][1] * predicted[1],
            ];
        }
        let error = (y.q - o.start.q - predicted[0])
            .hypot((y.q_dot - o.start.q_dot - predicted[1]) / drive);
        let size_after = predicted[0].hypot(predicted[1] / drive);
        assert!(
            error < 1e-3 * size_after,
            "M^3 delta off by {:.1e}",
            error / size_after
        );
        // The perturbations for the long runs: along the leading eigenvector for a real
        // pair (the unstable one for the saddle), along δ for a complex pair.
        let lambda = floquet_multipliers(&m);
        let e = if lambda[0].im != 0.0 {
            delta
        } else if m[0][1] != 0.0 {
            [m[0][1], lambda[0].re - m[0][0]]
        } else {
            [lambda[0].re - m[1][1], m[1][0]]
        };
        let n = e[0].hypot(e[1] / drive);
        let perturbed = |sign: f64| ModalState {
            q: o.start.q + sign * 0.01 * size * e[0] / n,
            q_dot: o.start.q_dot + sign * 0.01 * size * e[1] / n,
        };
        if stable {
            let steady = at_drive.integrate_from(voltage, perturbed(1.0)).unwrap();
            let back = distance(steady.last_cycle[0].1, o.start, drive) / size;
            assert!(back < 1e-5, "stable orbit not regained: {back}");
        } else {
            let ends: Vec<ModalState> = [1.0, -1.0]
                .iter()
                .map(|&s| {
                    at_drive
                        .integrate_from(voltage, perturbed(s))
                        .unwrap()
                        .last_cycle[0]
                        .1
                })
                .collect();
            for end in &ends {
                assert!(
                    distance(*end, o.start, drive) / size > 0.1,
                    "stayed near the saddle"
                );
                let on_stable = orbits
                    .iter()
                    .zip(&verdicts)
                    .any(|(s, &st)| st && distance(*end, s.start, drive) / size < 1e-5);
                assert!(on_stable, "left the saddle for no stable orbit");
            }
            assert!(
                distance(ends[0], ends[1], drive) / size > 0.1,
                "both sides went to the same orbit"
            );
        }
    }
}

/// Central differences of the one-period map (plain integration, tight tolerances) against
/// the variational monodromy M, dφ_T/dΩ and (second order) dM/d(q0, q̇0, Ω), on the unstable
/// middle branch of the paper configuration at 120 V and on the consistent configuration at
/// its resonance. Tolerance 1e-5 relative to each matrix's largest entry: a wrong sign or a
/// missing term in the variational equations is of order one.
#[test]
fn variational_monodromy_matches_finite_differences() {
    let tight = |m: &StructuralModel| {
        let mut m = m.clone();
        m.integration.relative_tolerance = 1e-12;
        m.integration.absolute_tolerance = 1e-15;
        m
    };
    let paper = tight(&paper_model());
    let middle = three_orbits_at(&paper, 120.0, 47.0)[1].start;
    let consistent = tight(&consistent_model());
    let cases = [
        (
            paper.reduced(120.0).at_drive_rad_s(2.0 * PI * 47.0),
            middle,
            &paper,
        ),
        (
            consistent.reduced(120.0).at_drive_rad_s(2.0 * PI * 66.5),
            ModalState {
                q: 1e-3,
                q_dot: 10.0,
            },
            &consistent,
        ),
    ];
    for (reduced, y0, model) in cases {
        let tol = tolerances(&model.integration, model.length_m);
        let map = period_map(&reduced, y0, Derivatives::Second, 1, tol).unwrap();
        let w = reduced.drive_rad_s;
        let end =
            |m: &ReducedModel, y: ModalState| period_map(m, y, Derivatives::First, 1, tol).unwrap();
        let (hq, hv, hw) = (1e-5 * y0.q.abs(), 1e-5 * y0.q_dot.abs(), 1e-6 * w);
        let shifted = [
            (
                ModalState { q: y0.q + hq, ..y0 },
                ModalState { q: y0.q - hq, ..y0 },
                reduced,
                reduced,
                hq,
            ),
            (
                ModalState {
                    q_dot: y0.q_dot + hv,
                    ..y0
                },
                ModalState {
                    q_dot: y0.q_dot - hv,
                    ..y0
                },
                reduced,
                reduced,
                hv,
            ),
            (
                y0,
                y0,
                reduced.at_drive_rad_s(w + hw),
                reduced.at_drive_rad_s(w - hw),
                hw,
            ),
        ];
        let mut fd_m: Matrix2 = [[0.0; 2]; 2];
        let mut fd_dm = [[[0.0; 2]; 2]; 3];
        let mut fd_drive = [0.0; 2];
        for (k, (yp, ym, mp, mm, h)) in shifted.iter().enumerate() {
            let (p, m) = (end(mp, *yp), end(mm, *ym));
            let dend = [
                (p.end.q - m.end.q) / (2.0 * h),
                (p.end.q_dot - m.end.q_dot) / (2.0 * h),
            ];
            if k < 2 {
                fd_m[0][k] = dend[0];
                fd_m[1][k] = dend[1];
            } else {
                fd_drive = dend;
            }
            fd_dm[k] = std::array::from_fn(|i| {
                std::array::from_fn(|j| (p.monodromy[i][j] - m.monodromy[i][j]) / (2.0 * h))
            });
        }
        let close = |a: &Matrix2, b: &Matrix2, what: &str| {
            let scale = a.iter().flatten().fold(0.0f64, |s, v| s.max(v.abs()));
            for i in 0..2 {
                for j in 0..2 {
                    let e = (a[i][j] - b[i][j]).abs() / scale;
                    assert!(
                        e < 1e-5,
                        "{what}[{i}][{j}]: {} vs {} ({e:.1e})",
                        a[i][j],
                        b[i][j]
                    );
                }
            }
        };
        close(&map.monodromy, &fd_m, "M");
        let scale = map.end_drive_derivative[0]
            .abs()
            .max(map.end_drive_derivative[1].abs() / w);
        for (i, (got, fd)) in map.end_drive_derivative.iter().zip(fd_drive).enumerate() {
            let unit = if i == 0 { 1.0 } else { 1.0 / w };
            let e = (got - fd).abs() * unit / scale;
            assert!(e < 1e-5, "dphi/dOmega[{i}]: {e:.1e}");
        }
        let dm = map.monodromy_derivatives.unwrap();
        for k in 0..3 {
            close(&dm[k], &fd_dm[k], &format!("dM/dx{k}"));
        }
    }
}

/// Liouville's formula: det M = exp ∫₀ᵀ tr f_y dt = exp(−μ ∫₀ᵀ dt/(1 + k3 q²)), since the k3
/// part of the trace, −2k3 q q̇/(1 + k3 q²), is the derivative of −ln(1 + k3 q²) and
/// integrates to zero over a period. For the paper configuration (k3 = 0) that is e^{−μT}.
/// Tolerance 1e-8 relative (the integral by the periodic trapezoid rule on 128 samples).
#[test]
fn monodromy_determinant_obeys_liouville() {
    for (model, hz) in [(paper_model(), 47.0), (consistent_model(), 66.5)] {
        let v = 120.0;
        let response = frequency_response(&model, v, &ContinuationSettings::default()).unwrap();
        let k3 = model.coefficients.k3;
        let tol = tolerances(&model.integration, model.length_m);
        let p = response
            .points
            .iter()
            .min_by(|a, b| (a.drive_hz - hz).abs().total_cmp(&(b.drive_hz - hz).abs()))
            .unwrap();
        let reduced = model.reduced(v).at_drive_rad_s(2.0 * PI * p.drive_hz);
        let y0 = ModalState {
            q: p.start_q_m,
            q_dot: p.start_q_dot_m_s,
        };
        let map = period_map(&reduced, y0, Derivatives::First, 128, tol).unwrap();
        let m = map.monodromy;
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let period = 2.0 * PI / reduced.drive_rad_s;
        let n = map.samples.len() - 1;
        let integral: f64 = map.samples[..n]
            .iter()
            .map(|(_, y)| 1.0 / (1.0 + k3 * y.q * y.q))
            .sum::<f64>()
            * period
            / n as f64;
        let want = (-model.mu_per_s() * integral).exp();
        assert!((det - want).abs() < 1e-8 * want, "det M {det} vs {want}");
        let product =
            p.multipliers[0].re * p.multipliers[1].re - p.multipliers[0].im * p.multipliers[1].im;
        assert!((product - det).abs() < 1e-6 * det);
    }
}

/// Two runs give the same numbers, bit for bit.
#[test]
fn continuation_is_deterministic() {
    let model = paper_model();
    let a = frequency_response(&model, 90.0, &ContinuationSettings::default()).unwrap();
    let b = frequency_response(&model, 90.0, &ContinuationSettings::default()).unwrap();
    assert_eq!(a, b);
}

/// Bad input is an input error, not a panic or a NaN.
#[test]
fn bad_input_is_an_error() {
    let model = paper_model();
    let s = ContinuationSettings::default();
    let kind = |r: piezowing_model::Result<FrequencyResponse>| r.unwrap_err().kind();
    assert_eq!(kind(frequency_response(&model, 0.0, &s)), ErrorKind::Input);
    assert_eq!(
        kind(frequency_response(&model, f64::NAN, &s)),
        ErrorKind::Input
    );
    assert_eq!(
        kind(frequency_response(&model.with_damping(0.0), 90.0, &s)),
        ErrorKind::Input
    );
    let reversed = ContinuationSettings {
        start_hz: 80.0,
        end_hz: 20.0,
        ..s
    };
    assert_eq!(
        kind(frequency_response(&model, 90.0, &reversed)),
        ErrorKind::Input
    );
    let bad_sweep = SweepSettings {
        max_step_hz: 0.0,
        ..SweepSettings::default()
    };
    assert_eq!(
        frequency_sweep(&model, 90.0, &bad_sweep)
            .unwrap_err()
            .kind(),
        ErrorKind::Input
    );
}

/// Timings and the folds of both configurations at the three voltages over 20–80 Hz (printed
/// with `--nocapture`; timing is not asserted).
#[test]
fn continuation_timings_and_folds() {
    for (name, model) in [("paper", paper_model()), ("consistent", consistent_model())] {
        for v in VOLTAGES_V {
            let t = std::time::Instant::now();
            let r = frequency_response(&model, v, &ContinuationSettings::default()).unwrap();
            let elapsed = t.elapsed();
            let peak = r
                .points
                .iter()
                .max_by(|a, b| a.first_harmonic_m.total_cmp(&b.first_harmonic_m))
                .unwrap();
            println!(
                "{name} {v} V: {:.1} ms, {} points, {} period integrations, {} rejected; peak \
                 {:.3} mm at {:.3} Hz",
                elapsed.as_secs_f64() * 1e3,
                r.points.len(),
                r.period_integrations,
                r.rejected_steps,
                peak.first_harmonic_m * 1e3,
                peak.drive_hz
            );
            for f in &r.folds {
                println!(
                    "    fold {:.4} Hz, {:.3} mm (half p-p {:.3} mm), {:?}, stable before {}, \
                     after {}",
                    f.orbit.drive_hz,
                    f.orbit.first_harmonic_m * 1e3,
                    f.orbit.half_peak_to_peak_m * 1e3,
                    f.turn,
                    f.stable_before,
                    f.stable_after
                );
            }
        }
    }
}
