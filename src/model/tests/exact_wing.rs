//! Verification of the geometrically exact wing (the link chain of `structure::exact`):
//! convergence to the stepped Euler–Bernoulli beam, the linear limit (the cubic single-mode
//! backbone: `exact_backbone.rs`), the energy balance of a steady cycle, the time integration against an explicit
//! method, and its responses at the paper's operating points. Each test prints its table.

use std::f64::consts::PI;
use std::time::Instant;

use piezowing_model::numerics::dopri5::{Integrator, PhaseVector, System, Tolerances};
use piezowing_model::numerics::linalg::lu_solve;
use piezowing_model::numerics::periodic_orbit::first_harmonic;
use piezowing_model::numerics::sdirk::{MechanicalSystem, Sdirk4, SdirkSettings};
use piezowing_model::structure::exact::{ExactSettings, ExactWing, ForcedChain};
use piezowing_model::structure::fixtures::{consistent_model, paper_model};
use piezowing_model::structure::galerkin::galerkin_coefficients;
use piezowing_model::structure::mms;
use piezowing_model::structure::model::StructuralModel;
use piezowing_model::structure::modes::stepped_exact_modes;
use piezowing_model::structure::multimode::multimode_coefficients;
use piezowing_model::structure::options::MmsEquation;
use piezowing_model::structure::section::SectionModel;
use piezowing_model::{Error, ErrorKind};

fn configurations() -> [(&'static str, StructuralModel); 2] {
    [("paper", paper_model()), ("consistent", consistent_model())]
}

fn wing(model: &StructuralModel, links: usize, steps: usize) -> ExactWing {
    ExactWing::from_structural(
        model,
        ExactSettings {
            links,
            steps_per_period: steps,
            ..Default::default()
        },
    )
    .expect("the exact wing builds")
}

/// The chain's first four linear frequencies converge to the roots of the stepped-beam
/// characteristic equation (mode 1: `stepped_exact_mode`; 2–4: `stepped_exact_modes`) as
/// M⁻², and are within 0.5 % from M = 64 on (mode 1 within 0.1 % at the recommended M = 32).
#[test]
fn chain_frequencies_converge_to_the_stepped_beam() {
    for (name, model) in configurations() {
        let beam = stepped_exact_modes(&model.sections, 4).unwrap();
        let exact: Vec<f64> = beam.iter().map(|m| m.characteristic_omega_rad_s).collect();
        assert_eq!(
            exact[0].to_bits(),
            model.mode.characteristic_omega_rad_s.to_bits()
        );
        println!(
            "{name}: stepped Euler–Bernoulli f = {:.4} / {:.4} / {:.4} / {:.4} Hz",
            exact[0] / (2.0 * PI),
            exact[1] / (2.0 * PI),
            exact[2] / (2.0 * PI),
            exact[3] / (2.0 * PI)
        );
        println!("     M | f1 (Hz)    err1     | err2     | err3     | err4");
        let mut previous: Option<Vec<f64>> = None;
        for links in [8, 16, 32, 64, 128] {
            let w = ExactWing::new(
                &model.sections,
                model.damping_ratio,
                ExactSettings {
                    links,
                    ..Default::default()
                },
            )
            .unwrap();
            let err: Vec<f64> = (0..4)
                .map(|n| w.natural_frequencies_rad_s()[n] / exact[n] - 1.0)
                .collect();
            println!(
                "   {links:3} | {:.5} {:+.4}% | {:+.4}% | {:+.4}% | {:+.4}%",
                w.natural_frequencies_rad_s()[0] / (2.0 * PI),
                100.0 * err[0],
                100.0 * err[1],
                100.0 * err[2],
                100.0 * err[3]
            );
            if links >= 64 {
                assert!(
                    err.iter().all(|e| e.abs() < 5e-3),
                    "{name} M = {links}: {err:?}"
                );
            }
            if links == 32 {
                assert!(err[0].abs() < 1e-3, "{name}: mode 1 at M = 32: {}", err[0]);
            }
            if let (Some(p), true) = (&previous, links >= 32) {
                for n in 0..4 {
                    let order = (p[n] / err[n]).log2();
                    assert!(
                        (order - 2.0).abs() < 0.3,
                        "{name} mode {}: order {order}",
                        n + 1
                    );
                }
            }
            previous = Some(err);
        }
    }
}

/// At 1 mV the steady periodic response by time integration and Newton–Picard shooting
/// equals the chain's own linear forced response in closed form, amplitude and phase, to
/// 1e-6 relative (the nonlinear terms are ~1e-12 there).
#[test]
fn small_amplitude_steady_state_equals_the_linear_closed_form() {
    for (name, model) in configurations() {
        let w = wing(&model, 16, 128);
        for drive_hz in [41.0, 120.0] {
            let drive = 2.0 * PI * drive_hz;
            let r = w.steady_state(1e-3, drive_hz).unwrap();
            let y: Vec<f64> = r.tip.iter().map(|s| s.y_m).collect();
            let h = first_harmonic(&y);
            let lin = w.linear_tip_response(1e-3, drive).unwrap();
            // y(t) = Re(Y e^{iΩt}) = Re Y cos Ωt − Im Y sin Ωt.
            let diff = (h.re - lin.re_m).hypot(h.im + lin.im_m) / lin.amplitude_m();
            println!(
                "{name} {drive_hz} Hz: integrated ({:+.9e}, {:+.9e}) m, closed form ({:+.9e}, {:+.9e}) m, rel. diff {diff:.1e}",
                h.re, h.im, lin.re_m, -lin.im_m
            );
            assert!(diff < 1e-6, "{name} {drive_hz} Hz: {diff}");
        }
    }
}

/// Static tip deflection per volt of the stepped beam under the piezo moment: κ = Γ/EI on
/// [l1, l2], v(l) = Γ ∫_{l1}^{l2} (l − s)/EI(s) ds (m/V).
fn static_tip_per_volt(sections: &SectionModel) -> f64 {
    let (l, l1, l2) = (
        sections.length_m,
        sections.patch_start_m,
        sections.patch_end_m,
    );
    sections
        .segments
        .iter()
        .map(|g| {
            let (a, b) = (g.start_m.max(l1), g.end_m.min(l2));
            if b > a {
                ((l - a).powi(2) - (l - b).powi(2)) / (2.0 * g.properties.bending_stiffness_n_m2)
            } else {
                0.0
            }
        })
        .sum::<f64>()
        * sections.piezo_moment_per_volt
}

/// The chain's linear forced response converges to that of the stepped Euler–Bernoulli
/// beam from its modal data: the exact static deflection under the piezo moment plus the
/// dynamic part of 8 exact modes (mode acceleration), with each mode's damping
/// ζₙ = ζωₙ/ω₁ of the chain's stiffness-proportional damping. Richardson-extrapolated
/// chain (M = 64, 128) within 0.1 % at 20, 41 (the paper's drive) and 120 Hz.
#[test]
fn linear_response_converges_to_the_beam_modal_closed_form() {
    for (name, model) in configurations() {
        let modes = stepped_exact_modes(&model.sections, 8).unwrap();
        let c = multimode_coefficients(
            &model.sections,
            &modes,
            false,
            model.options.piezo_quadratic,
        );
        let n = modes.len();
        let w1 = c.omega_rad_s(0);
        let static_tip = static_tip_per_volt(&model.sections);
        let coarse = wing(&model, 64, 128);
        let fine = wing(&model, 128, 128);
        for drive_hz in [20.0, 41.0, 120.0] {
            let om = 2.0 * PI * drive_hz;
            let (mut re, mut im) = (static_tip, 0.0);
            for k in 0..n {
                let (m, wk) = (c.mass_kg[k * n + k], c.omega_rad_s(k));
                let zeta = model.damping_ratio * wk / w1;
                let (dr, di) = (wk * wk - om * om, 2.0 * zeta * wk * om);
                let d = dr * dr + di * di;
                let p = c.piezo_force_n_v[k] / m;
                re += p * (dr / d - 1.0 / (wk * wk));
                im += -p * di / d;
            }
            let beam = re.hypot(im);
            let a64 = coarse.linear_tip_response(1.0, om).unwrap().amplitude_m();
            let a128 = fine.linear_tip_response(1.0, om).unwrap().amplitude_m();
            let extrapolated = a128 + (a128 - a64) / 3.0;
            let diff = extrapolated / beam - 1.0;
            println!(
                "{name} {drive_hz:5.1} Hz: beam modal {beam:.6e} m/V, chain M=64 {a64:.6e}, M=128 {a128:.6e}, M→∞ {extrapolated:.6e} ({:+.3}%)",
                100.0 * diff
            );
            assert!(diff.abs() < 1e-3, "{name} {drive_hz} Hz: {diff}");
        }
    }
}

/// Over one steady period the work of the piezo couple equals the energy dissipated by
/// the stiffness-proportional damping to 1e-6 relative (kinetic and elastic energy return
/// to their values). `paper` at 120 V and 41 Hz (tip ~27 mm) with the default 128 steps;
/// `consistent` at 120 V with 512 steps, because its overdamped chain modes creep with
/// α = 2ζ/ω₁ = 1e-4 s, shorter than a default step.
#[test]
fn steady_cycle_energy_balance_closes() {
    for (name, model, links, steps) in [
        ("paper", paper_model(), 32, 128),
        ("consistent", consistent_model(), 16, 512),
    ] {
        let w = wing(&model, links, steps);
        let r = w.steady_state(120.0, 41.0).unwrap();
        let e = r.energy;
        println!(
            "{name}: input {:.10e} J (rates {:.10e}), dissipated {:.10e} J, stored change {:.1e} J, imbalance {:.2e}",
            e.input_work_j,
            e.input_work_rate_form_j,
            e.dissipated_j,
            e.stored_change_j,
            e.relative_imbalance()
        );
        assert!(
            e.relative_imbalance().abs() < 1e-6,
            "{name}: {}",
            e.relative_imbalance()
        );
        assert!(e.stored_change_j.abs() < 1e-9 * e.input_work_j);
        // The rate form converges more slowly (see `EnergyBalance::input_work_rate_form_j`).
        assert!((e.input_work_rate_form_j / e.input_work_j - 1.0).abs() < 1e-3);
    }
}

/// The chain's equations with M(θ)⁻¹ as an explicit ODE, for DOPRI5.
struct Explicit<'a>(ForcedChain<'a>);

impl System<PhaseVector> for Explicit<'_> {
    fn rhs_into(&self, t: f64, y: &PhaseVector, dy: &mut PhaseVector) {
        let m = y.dof();
        dy.0.resize(2 * m, 0.0);
        let (q, v) = y.0.split_at(m);
        let mut mass = vec![0.0; m * m];
        self.0.iteration_matrix(q, v, 0.0, &mut mass);
        let mut g = vec![0.0; m];
        self.0.force(t, q, v, &mut g);
        let a = lu_solve(&mass, m, &g).expect("the mass matrix is positive definite");
        dy.0[..m].copy_from_slice(v);
        dy.0[m..].copy_from_slice(&a);
    }
}

/// On a coarse chain (4 links, not stiff), SDIRK4 agrees with DOPRI5 at tight tolerance
/// over three periods from rest at 120 V (link angles up to 0.5 rad), with the error
/// falling as h⁴ (the explicit method is the independent reference).
#[test]
fn sdirk_agrees_with_dopri_on_a_coarse_chain_at_large_amplitude() {
    let model = paper_model();
    let w = wing(&model, 4, 128);
    let forced = w.forced(120.0, 2.0 * PI * 41.0);
    let t_end = 3.0 * forced.period_s();
    let mut reference = PhaseVector::zeros(4);
    let tol = Tolerances {
        relative: 1e-13,
        absolute: 1e-15,
        divergence_bound: 1e3,
    };
    let mut dopri = Integrator::new(tol, 1e-6, forced.drive_rad_s, &reference);
    dopri
        .advance(&Explicit(forced.clone()), 0.0, &mut reference, t_end)
        .unwrap();
    let error = |steps: usize| {
        let mut y = PhaseVector::zeros(4);
        let mut s = Sdirk4::new(4, SdirkSettings::default());
        s.advance(&forced, 0.0, &mut y, t_end / (3 * steps) as f64, 3 * steps)
            .unwrap();
        (0..8)
            .map(|i| (y.0[i] - reference.0[i]).abs() / if i < 4 { 1.0 } else { forced.drive_rad_s })
            .fold(0.0, f64::max)
    };
    let (e256, e512) = (error(256), error(512));
    println!(
        "link angles {:?} rad; max error (angles, rates/Ω) 256 steps {e256:.2e}, 512 steps {e512:.2e}, order {:.2}",
        &reference.0[..4],
        (e256 / e512).log2()
    );
    assert!(reference.0[..4].iter().any(|t| t.abs() > 0.3));
    assert!(
        e512 < 1e-8 && ((e256 / e512).log2() - 4.0).abs() < 0.4,
        "{e256} {e512}"
    );
}

/// Undamped and unforced, the chain conserves T + V (DOPRI5 at tight tolerance, 3 linear
/// periods from a large mode-1 deflection): the velocity-squared terms are consistent with
/// the configuration-dependent mass matrix (Lagrange's equations).
#[test]
fn undamped_free_chain_conserves_energy() {
    let model = paper_model();
    let w = ExactWing::new(
        &model.sections,
        0.0,
        ExactSettings {
            links: 8,
            ..Default::default()
        },
    )
    .unwrap();
    let forced = w.forced(0.0, w.natural_frequencies_rad_s()[0]);
    let shape = w.modes.shape(0);
    let scale = 0.8 / shape.iter().fold(0.0f64, |a, b| a.max(b.abs()));
    let mut y = PhaseVector(
        shape
            .iter()
            .map(|x| scale * x)
            .chain(vec![0.0; w.chain.links()])
            .collect(),
    );
    let energy = |y: &PhaseVector| {
        w.chain.kinetic_energy(y.coordinates(), y.rates()) + w.chain.elastic_energy(y.coordinates())
    };
    let e0 = energy(&y);
    let tol = Tolerances {
        relative: 1e-12,
        absolute: 1e-14,
        divergence_bound: 1e3,
    };
    let mut dopri = Integrator::new(tol, 1e-6, forced.drive_rad_s, &y);
    let mut worst = 0.0f64;
    for k in 1..=30 {
        dopri
            .advance(
                &Explicit(forced.clone()),
                (k - 1) as f64 * forced.period_s() / 10.0,
                &mut y,
                k as f64 * forced.period_s() / 10.0,
            )
            .unwrap();
        worst = worst.max((energy(&y) / e0 - 1.0).abs());
    }
    println!("max relative energy drift {worst:.2e} over 3 periods from 0.8 rad");
    assert!(worst < 1e-9, "{worst}");
}

/// The paper's operating points (41 Hz; 60, 90, 120 V) from rest for both configurations at
/// the recommended M = 32, with M = 16 and 64 for the convergence in links (M = 32 within
/// 1 % of M = 64 and the error falling as M⁻²), both flapping-angle readings and the
/// run time per operating point.
#[test]
fn operating_points_converge_in_the_number_of_links() {
    for (name, model) in configurations() {
        let l = model.length_m;
        println!("{name}: V | M | tip a1 (mm) | atan(a1/l) | tan b = y/l: half range | chord: max, min (deg) | x_tip min (mm) | periods | ms");
        for v in [60.0, 90.0, 120.0] {
            let mut amplitudes = Vec::new();
            for links in [16, 32, 64] {
                let w = wing(&model, links, 128);
                let t = Instant::now();
                let r = w.steady_state(v, 41.0).unwrap();
                let ms = 1e3 * t.elapsed().as_secs_f64();
                println!(
                    "  {v:5.1} | {links:3} | {:9.5} | {:6.2} | {:6.2} | {:6.2}, {:6.2} | {:7.3} | {:3} | {ms:.0}",
                    r.tip_first_harmonic_m * 1e3,
                    (r.tip_first_harmonic_m / l).atan().to_degrees(),
                    r.tip_over_length_angle_rad.half_range().to_degrees(),
                    r.chord_angle_rad.max.to_degrees(),
                    r.chord_angle_rad.min.to_degrees(),
                    r.tip_x_m.min * 1e3,
                    r.attractor.total_periods()
                );
                assert!(r.attractor.orbit.is_stable() && r.neglected_multiplier_bound < 1e-3);
                assert!(r.tip_y_m.max_abs() < l && r.tip_x_m.max <= l * (1.0 + 1e-12));
                // The chord leans further than tan β = y/l says: the tip moves in (x < l).
                assert!(r.chord_angle_rad.max >= r.tip_over_length_angle_rad.max);
                amplitudes.push(r.tip_first_harmonic_m);
            }
            let (a16, a32, a64) = (amplitudes[0], amplitudes[1], amplitudes[2]);
            assert!((a32 / a64 - 1.0).abs() < 0.01, "{name} {v} V");
            let order = ((a16 - a32) / (a32 - a64)).abs().log2();
            assert!((order - 2.0).abs() < 0.5, "{name} {v} V: order {order}");
        }
    }
}

/// The exact wing's frequency response at 90 V near resonance by continuation of periodic
/// orbits, swept up and down (`paper`, M = 16, 0.5 Hz steps): the sweeps coincide (no
/// hysteresis at the configuration's ζ = 0.041), no point jumps, and the peak lies just
/// above the chain's ω₁, where the cubic single-mode model of the configuration (k3 dropped)
/// has three branches further up. Printed beside both cubic models' branches.
#[test]
fn exact_frequency_response_has_no_hysteresis_at_the_paper_damping() {
    let model = paper_model();
    let k3_kept = galerkin_coefficients(
        &model.sections,
        &model.mode,
        true,
        model.options.piezo_quadratic,
    );
    let w = wing(&model, 16, 128);
    let drives: Vec<f64> = (0..23).map(|i| 35.0 + 0.5 * i as f64).collect();
    let down_drives: Vec<f64> = drives.iter().rev().copied().collect();
    let t = Instant::now();
    let up = w.frequency_response(90.0, &drives).unwrap();
    let down = w.frequency_response(90.0, &down_drives).unwrap();
    println!(
        "two sweeps of {} points: {:.1} s",
        drives.len(),
        t.elapsed().as_secs_f64()
    );
    let mut peak = (0.0, 0.0);
    for (i, f) in drives.iter().enumerate() {
        let (u, d) = (&up[i], &down[drives.len() - 1 - i]);
        let (_, config) = model.mms_at(90.0, 2.0 * PI * f);
        let eq = mms::response_equation(
            &k3_kept,
            model.mu_per_s(),
            90.0,
            2.0 * PI * f,
            MmsEquation::Derived,
        );
        let kept = mms::branches(&eq);
        let show = |b: &[mms::Branch]| {
            b.iter()
                .map(|b| {
                    format!(
                        "{:.2}{}",
                        b.amplitude_m * 1e3,
                        if b.stable { "" } else { "u" }
                    )
                })
                .collect::<Vec<_>>()
                .join(" ")
        };
        println!(
            "  {f:5.2} Hz: exact up {:7.3} down {:7.3} mm (|μ| {:.3}) | cubic, k3 dropped: {} | k3 kept: {}",
            u.tip_first_harmonic_m * 1e3,
            d.tip_first_harmonic_m * 1e3,
            u.spectral_radius,
            show(&config),
            show(&kept)
        );
        assert!((u.tip_first_harmonic_m / d.tip_first_harmonic_m - 1.0).abs() < 1e-6);
        assert!(!u.jumped() && !d.jumped());
        if u.tip_first_harmonic_m > peak.1 {
            peak = (*f, u.tip_first_harmonic_m);
        }
    }
    let f1 = w.natural_frequencies_rad_s()[0] / (2.0 * PI);
    println!(
        "peak {:.3} mm at {:.2} Hz (chain f1 {f1:.3} Hz)",
        peak.1 * 1e3,
        peak.0
    );
    assert!(peak.0 > f1 && peak.0 < 1.05 * f1);
    assert!(peak.1 < model.length_m);
    // The configured cubic model (k3 dropped) has three branches at 45 Hz.
    assert_eq!(model.mms_at(90.0, 2.0 * PI * 45.0).1.len(), 3);
}

/// At the figures' coarse steps (1.5 Hz at 120 V, M = 12, through each configuration's
/// resonance) both sweeps give the one branch of the exact wing (up = down). Near the peak
/// the orbit moves by more than Newton's reach between points; the predictor of the change
/// of the linear orbit ([`ForcedChain::linear_orbit`]) carries each point of the nearly
/// linear `consistent` to the next, so none needs plain periods (without it, the points
/// nearest the peak did). The hardening `paper` still loses the reach once, just past its peak
/// going up, and settles back on the branch after plain periods.
#[test]
fn coarse_sweeps_through_resonance_follow_the_branch() {
    for ((name, model), from) in configurations().into_iter().zip([32.0, 58.0]) {
        let w = wing(&model, 12, 128);
        let drives: Vec<f64> = (0..11).map(|i| from + 1.5 * i as f64).collect();
        let down_drives: Vec<f64> = drives.iter().rev().copied().collect();
        let up = w.frequency_response(120.0, &drives).unwrap();
        let down = w.frequency_response(120.0, &down_drives).unwrap();
        for (i, u) in up.iter().enumerate() {
            let d = &down[drives.len() - 1 - i];
            println!(
                "{name} {:5.1} Hz: up {:7.3} down {:7.3} mm, attempts {} / {}",
                u.drive_hz,
                u.tip_first_harmonic_m * 1e3,
                d.tip_first_harmonic_m * 1e3,
                u.attempts,
                d.attempts
            );
            if name == "consistent" {
                assert!(!u.jumped() && !d.jumped(), "{name} at {} Hz", u.drive_hz);
            }
            assert!((u.tip_first_harmonic_m / d.tip_first_harmonic_m - 1.0).abs() < 1e-6);
        }
    }
}

/// Bad settings and unreachable requests are errors with their kinds.
#[test]
fn invalid_settings_are_errors() {
    let model = paper_model();
    let try_settings = |s: ExactSettings| {
        ExactWing::from_structural(&model, s)
            .err()
            .map(|e| e.kind())
    };
    for bad in [
        ExactSettings {
            links: 1,
            ..Default::default()
        },
        ExactSettings {
            steps_per_period: 8,
            ..Default::default()
        },
        ExactSettings {
            newton_modes: 0,
            ..Default::default()
        },
    ] {
        assert_eq!(try_settings(bad), Some(ErrorKind::Input), "{bad:?}");
    }
    assert_eq!(
        ExactWing::new(&model.sections, -0.1, ExactSettings::default())
            .err()
            .map(|e| e.kind()),
        Some(ErrorKind::Input)
    );
    let w = wing(&model, 8, 32);
    assert_eq!(
        w.steady_state(90.0, -1.0).unwrap_err().kind(),
        ErrorKind::Input
    );
    let undamped = ExactWing::new(
        &model.sections,
        0.0,
        ExactSettings {
            links: 8,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(matches!(
        undamped.steady_state(90.0, 41.0),
        Err(Error::NoStableOrbit { .. })
    ));
}

/// The command line's limits of the cubic single mode (`validity::TIP_OVER_LENGTH_LIMIT`,
/// `TIP_SLOPE_LIMIT`) are where the cubic model meets the exact wing: at the paper's wing and
/// drive, every operating point inside both limits has the cubic single mode with every term
/// (k3 kept) within half the model-form tolerance of the exact wing, and the next point of
/// the grid beyond them is not; further out the full tolerance is crossed. Only the paper's
/// wing is checked; another wing's limits would need the same comparison (the book says so).
#[test]
fn the_cubic_validity_limits_are_where_the_cubic_model_meets_the_exact_wing() {
    use piezowing_model::numerics::dopri5::ModalState;
    use piezowing_model::structure::options::StructuralOptions;
    use piezowing_model::validity::{MODEL_FORM_TOLERANCE, TIP_OVER_LENGTH_LIMIT, TIP_SLOPE_LIMIT};
    let paper = paper_model();
    let all_terms = paper
        .with_options(StructuralOptions {
            inertia_nonlinearity: true,
            ..paper.options
        })
        .unwrap();
    let w = wing(&paper, 32, 128);
    let l = paper.length_m;
    let mut verdicts = vec![];
    for v in [60.0, 90.0, 120.0, 125.0, 135.0] {
        let exact = w
            .steady_state(v, paper.drive_hz())
            .unwrap()
            .tip_first_harmonic_m;
        let cubic = all_terms
            .integrate_from(v, ModalState::default())
            .unwrap()
            .first_harmonic_m;
        let difference = ((cubic - exact) / exact).abs();
        let inside = exact / l <= TIP_OVER_LENGTH_LIMIT
            && exact * paper.max_abs_slope_per_m <= TIP_SLOPE_LIMIT;
        println!(
            "{v:5.0} V: exact {:.3} mm, tip/l {:.3}, slope {:.3}, cubic {:.3} mm ({:.2} %), inside {inside}",
            exact * 1e3,
            exact / l,
            exact * paper.max_abs_slope_per_m,
            cubic * 1e3,
            100.0 * difference
        );
        verdicts.push((v, inside, difference));
    }
    let half = MODEL_FORM_TOLERANCE / 2.0;
    for &(v, inside, difference) in &verdicts {
        if inside {
            assert!(difference <= half, "{v} V inside the limits: {difference}");
        }
    }
    let first_outside = verdicts.iter().find(|(_, inside, _)| !inside).unwrap();
    assert!(first_outside.2 > half, "{first_outside:?}");
    assert_eq!(verdicts.iter().filter(|(_, inside, _)| *inside).count(), 3);
    assert!(verdicts.iter().any(|&(_, _, d)| d > MODEL_FORM_TOLERANCE));
}
