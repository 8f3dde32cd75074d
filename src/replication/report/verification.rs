//! Verification numbers for the book: literature limits, method against method, convergence.
//! The tests in `tests/verification.rs` assert the same comparisons.

use std::fmt::Write as _;

use piezowing_model::aero::flight::grams_force;
use piezowing_model::choice::Choice;
use piezowing_model::error::Result;
use piezowing_model::numerics::dopri5::ModalState;
use piezowing_model::structure::beam::{Actuation, Beam, Layer, Piezo};
use piezowing_model::structure::galerkin::galerkin_coefficients;
use piezowing_model::structure::mms;
use piezowing_model::structure::modes::{
    finite_element_first_frequency, stepped_exact_mode, uniform_first_eigenvalue, uniform_mode,
};
use piezowing_model::structure::options::{MomentArm, PiezoQuadratic, Stiffness};
use piezowing_model::structure::section::section_model;
use piezowing_model::validity::{MMS_DETUNING_LIMIT, MMS_NONLINEAR_SHIFT_LIMIT};

use super::format::fmt_sig;
use piezowing_core::context::{Context, CONFIGURATIONS};
use piezowing_core::inputs::case::load_case;
use piezowing_core::resolve::resolve_variant;

/// Literature value of the first-mode cubic curvature coefficient of a uniform cantilever,
/// mass-normalised (∫φ² = 1, l = EI = m = 1): α1 = 2∫φ'²φ''² ≈ 40.44.
/// # References
/// A. H. Nayfeh, P. F. Pai, Linear and Nonlinear Structural Mechanics, Wiley 2004, Ch. 5;
/// P. Malatkar, PhD thesis, Virginia Tech 2003.
pub const LITERATURE_ALPHA1: f64 = 40.44;
/// The matching inertia coefficient α2 = ∫(∫₀ˣφ'²)² ≈ 4.597 (same references).
pub const LITERATURE_ALPHA2: f64 = 4.597;

/// A uniform beam with EI = m = l = 1 and a vanishing patch.
pub fn unit_beam() -> Beam {
    let layer = Layer {
        youngs_modulus_pa: 12.0,
        length_m: 1.0,
        width_m: 1.0,
        thickness_m: 1.0,
        density_kg_m3: 1.0,
    };
    Beam {
        substrate: layer,
        piezo: Piezo {
            layer: Layer {
                youngs_modulus_pa: 1e-30,
                length_m: 0.25,
                width_m: 1.0,
                thickness_m: 1e-30,
                density_kg_m3: 1e-30,
            },
            start_m: 0.0,
            actuation: Actuation::D31 { d31_m_v: 1.0 },
            coercive_field_v_m: None,
        },
    }
}

/// (α1, α2) computed by the Galerkin quadrature for the uniform unit cantilever.
pub fn uniform_alphas() -> (f64, f64) {
    let beam = unit_beam();
    let sections = section_model(
        &beam,
        Stiffness::SubstrateOnly,
        MomentArm::SubstrateMidplane,
    );
    let c = galerkin_coefficients(
        &sections,
        &uniform_mode(1.0, 1.0),
        true,
        PiezoQuadratic::Derived,
    );
    (c.k2 / c.modal_mass_kg, c.k3 / c.modal_mass_kg)
}

/// The verification chapter's tables.
pub fn verification_markdown(ctx: &Context) -> Result<String> {
    let mut s = String::new();
    uniform_cantilever_section(&mut s);
    first_natural_frequency_section(ctx, &mut s)?;
    multiple_scales_vs_integration_section(ctx, &mut s)?;
    integrator_tolerance_section(ctx, &mut s)?;
    phase_points_section(ctx, &mut s)?;
    Ok(s)
}

/// The uniform cantilever's first mode: α1 and α2 against the literature, and the effective
/// cubic coefficient κ̂ = ⅜α1 − ¼α2ω̂².
fn uniform_cantilever_section(s: &mut String) {
    let (a1, a2) = uniform_alphas();
    let _ = writeln!(s, "**Uniform cantilever, first mode (mass-normalised)**\n");
    let _ = writeln!(s, "| coefficient | this code | literature |\n|---|---|---|");
    let _ = writeln!(
        s,
        "| α1 (curvature) | {} | {} |",
        fmt_sig(a1),
        LITERATURE_ALPHA1
    );
    let _ = writeln!(
        s,
        "| α2 (inertia) | {} | {} |",
        fmt_sig(a2),
        LITERATURE_ALPHA2
    );
    let _ = writeln!(
        s,
        "\nEffective cubic coefficient κ̂ = ⅜α1 − ¼α2ω̂² = {} (ω̂² = (λ₁l)⁴ = {}, λ₁ the first wavenumber of the uniform cantilever): the first \
         mode of a uniform cantilever is weakly hardening once k3 is kept.\n",
        fmt_sig(0.375 * a1 - 0.25 * a2 * uniform_first_eigenvalue().powi(4)),
        fmt_sig(uniform_first_eigenvalue().powi(4))
    );
}

/// The wing's first natural frequency: the exact stepped beam's characteristic equation
/// against finite elements and the uniform mode's Rayleigh quotient.
fn first_natural_frequency_section(ctx: &Context, s: &mut String) -> Result<()> {
    let case = &ctx.inputs.wing;
    let _ = writeln!(s, "**First natural frequency of the wing (Hz): exact stepped beam vs finite elements vs the uniform mode's Rayleigh quotient**\n");
    let _ = writeln!(
        s,
        "| stiffness | characteristic equation | FE 10 | FE 20 | FE 40 | FE 80 | uniform-mode Rayleigh quotient |\n|---|---|---|---|---|---|---|"
    );
    for stiffness in [Stiffness::SubstrateOnly, Stiffness::Composite] {
        let sec = section_model(&case.beam, stiffness, MomentArm::CompositeNeutralAxis);
        let exact = stepped_exact_mode(&sec)?.characteristic_omega_rad_s;
        // Eight significant digits, so that the mesh convergence shows.
        let hz = |w: f64| format!("{:.8e}", w / (2.0 * std::f64::consts::PI));
        let mut row = format!("| `{}` | {} |", stiffness.spelling(), hz(exact));
        for n in [10, 20, 40, 80] {
            let _ = write!(row, " {} |", hz(finite_element_first_frequency(&sec, n)?));
        }
        let uni = galerkin_coefficients(
            &sec,
            &uniform_mode(sec.length_m, 1.0),
            false,
            PiezoQuadratic::Off,
        );
        let _ = writeln!(s, "{row} {} |", hz(uni.omega_rad_s));
    }
    Ok(())
}

/// Multiple scales, Eq. (13), against time integration of Eq. (11): the steady tip at the
/// drive, with the expansion's ordering.
fn multiple_scales_vs_integration_section(ctx: &Context, s: &mut String) -> Result<()> {
    let case = &ctx.inputs.wing;
    let _ = writeln!(
        s,
        "\n**Multiple scales vs time integration (steady tip amplitude at the drive)**\n"
    );
    let _ = writeln!(
        s,
        "| configuration | voltage (V) | MMS (mm) | integration, 1st harmonic (mm) | difference | σ/ω | κa²/ω² | expansion valid |\n|---|---|---|---|---|---|---|---|"
    );
    for name in CONFIGURATIONS {
        let v = ctx.variant(name)?;
        for &volt in &case.drive.voltages_v {
            let r = v.model.steady_response(volt);
            let (Some(b), Ok(ti)) = (r.mms, r.integration.as_ref()) else {
                continue;
            };
            let val = mms::ordering(&r.equation, b.amplitude_m);
            let _ = writeln!(
                s,
                "| `{}` | {} | {} | {} | {:+.2}% | {:+.3} | {:.3} | {} |",
                v.name,
                volt,
                fmt_sig(b.amplitude_m * 1e3),
                fmt_sig(ti.first_harmonic_m * 1e3),
                100.0 * (b.amplitude_m - ti.first_harmonic_m) / ti.first_harmonic_m,
                r.equation.sigma_rad_s / r.equation.omega_rad_s,
                val.nonlinear_shift_ratio,
                if val.detuning_ratio <= MMS_DETUNING_LIMIT
                    && val.nonlinear_shift_ratio <= MMS_NONLINEAR_SHIFT_LIMIT
                {
                    "yes"
                } else {
                    "no"
                }
            );
        }
    }
    Ok(())
}

/// The integrator's tolerance: the `paper` configuration's steady first harmonic at 90 V
/// at relative tolerances 1e-6 … 1e-10.
fn integrator_tolerance_section(ctx: &Context, s: &mut String) -> Result<()> {
    let _ = writeln!(
        s,
        "\n**Integrator tolerance (`paper`, 90 V): steady first-harmonic amplitude**\n"
    );
    let _ = writeln!(s, "| relative tolerance | amplitude (mm) | cycles to steady state | accepted steps |\n|---|---|---|---|");
    let wing = ctx.inputs.source.read("wing.toml")?;
    for rtol in [1e-6, 1e-7, 1e-8, 1e-9, 1e-10] {
        let c = load_case(&wing, &[format!("integration.relative_tolerance={rtol:e}")])?;
        let v = resolve_variant(&c, "paper", &ctx.inputs.targets)?;
        let st = v.model.integrate_from(90.0, ModalState::default())?;
        let _ = writeln!(
            s,
            "| {rtol:e} | {:.9} | {} | {} |",
            st.first_harmonic_m * 1e3,
            st.cycles,
            st.stats.accepted_steps
        );
    }
    Ok(())
}

/// The cycle average's convergence in the number of phase points, with where each
/// configuration stalls.
fn phase_points_section(ctx: &Context, s: &mut String) -> Result<()> {
    let case = &ctx.inputs.wing;
    let aero = case.aero()?;
    let op = &aero.operating;
    let top = case
        .drive
        .voltages_v
        .iter()
        .copied()
        .fold(f64::NEG_INFINITY, f64::max);
    let _ = writeln!(
        s,
        "\n**Cycle average: convergence in the number of phase points ({top:.0} V, {} m/s, θa = {}°)**\n",
        op.flight_speed_m_s,
        fmt_sig(op.theta_a_rad.to_degrees())
    );
    let _ = writeln!(s, "| phase points | `paper` lift (g) | `paper` thrust (N) | `consistent` lift (g) | `consistent` thrust (N) |\n|---|---|---|---|---|");
    let mut rows = vec![];
    let mut stalled = vec![];
    for name in CONFIGURATIONS {
        let v = ctx.variant(name)?;
        let spec = aero.variant(name, &case.file)?;
        let tip = v.amplitude(top)?;
        let mut vals = vec![];
        for n in [32usize, 128, 512, 2048, 8192] {
            let wa = piezowing_model::aero::flight::WingAerodynamics {
                phase_points: n,
                ..ctx.wing_aerodynamics(v, spec.options)?
            };
            let a = wa.average(tip, op.flight_speed_m_s, op.theta_a_rad)?;
            vals.push((n, grams_force(a.mean_lift_n), a.mean_thrust_n));
            if n == 512 {
                stalled.push((
                    name,
                    spec.options.separated_flow,
                    a.stalled_fraction,
                    a.peak_stall_criterion_rad,
                ));
            }
        }
        rows.push(vals);
    }
    for (p, c) in rows[0].iter().zip(&rows[1]) {
        let _ = writeln!(
            s,
            "| {} | {:.8} | {:.8e} | {:.8} | {:.8e} |",
            p.0, p.1, p.2, c.1, c.2
        );
    }
    s.push('\n');
    for (name, separated, fraction, peak) in stalled {
        let _ = writeln!(
            s,
            "- `{name}`: the stall criterion is exceeded over {}% of the cycle (largest criterion \
             angle {}°, stall angle ±{}°); {}.",
            fmt_sig(100.0 * fraction),
            fmt_sig(peak.to_degrees()),
            fmt_sig(aero.constants.stall_angle_max_rad.to_degrees()),
            match (fraction > 0.0, separated) {
                (false, _) => "no section stalls, the integrand is smooth in the phase and the uniform rule converges spectrally",
                (true, false) => "the configuration keeps the attached-flow formulas beyond the stall angle (post-stall regime off), so the integrand stays smooth and the rule converges spectrally, but the numbers lie outside attached flow",
                (true, true) => "the post-stall switch makes the integrand jump, and the rule converges only as 1/N",
            }
        );
    }
    Ok(())
}
