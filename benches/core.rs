//! Benchmarks of the core computations (criterion, no plots):
//!
//! | name | what |
//! |---|---|
//! | `eq11_rhs` | one right-hand-side evaluation of Eq. (11) |
//! | `dopri_step` | one Dormand–Prince 5(4) step of Eq. (11) (6 right-hand sides) |
//! | `steady_state_41hz_90v` | time integration from rest to the periodic steady state, `paper` configuration, 41 Hz, 90 V |
//! | `mms_response_90v` | Eq. (13): response-equation coefficients and all branches, 90 V |
//! | `delaurier_cycle_average_n256` | one DeLaurier cycle average of lift and thrust, 256 phase points |
//! | `delaurier_theta_a_sweep_151` | the same average at 151 values θa = 0, 0.1, …, 15° |
//! | `continuation_20_80hz_120v` | periodic-orbit continuation of Eq. (11) over 20–80 Hz, `paper`, 120 V |
//! | `map_row_200_cells_120v` | one voltage row of a response map (`piezowing map`): 200 frequencies over 30–60 Hz swept up and down, each cell's angles, DeLaurier lift, thrust, payload and checks, and the continuation's folds; `paper`, 120 V, the embedded `wing.toml` |
//! | `modes4_steady_41hz_120v` | the 4-mode Galerkin model's steady state from rest (warm-up and Newton–Picard shooting), `consistent`, 41 Hz, 120 V |
//! | `modes4_response_58_74hz_120v` | the 4-mode model's frequency response swept up over 58–74 Hz in 1.5 Hz steps (11 orbits continued), `consistent`, 120 V (the figure's window) |
//! | `uvlm_pair_24x8_120_steps_2_cycles_31deg` | the vortex-lattice pair (issue 30) flapping rigidly ±31° at 41 Hz, U = 6.2 m/s, θa = 7°: 24 × 8 panels a wing, 120 steps a cycle, two cycles from an impulsive start with a two-cycle wake, loads averaged over the last (Ptera Software's case in `bench/ptera_uvlm.py`) |
//! | `exact_steady_64_links_120v` | the exact wing's steady state from rest (warm-up and Newton–Picard shooting), 64 links, `paper` at its ζ, 41 Hz, 120 V |
//!
//! Run with `cargo bench --bench core` (or `make bench`); summarise the results with
//! `python3 bench/summarize.py`. The models are the model crate's fixtures (the values of
//! `data/params/wing.toml`; a test keeps the two equal), and the map row reads the copy of
//! that file embedded in the binary, so nothing here reads a file. The
//! benchmark writes nothing but criterion's own files under `target/criterion/`; it prints one
//! line to stderr with the step counts of the steady-state solve (for the SciPy comparison).

use criterion::{criterion_group, criterion_main, Criterion};
use piezowing_model::aero::delaurier::AeroConstants;
use piezowing_model::aero::options::{
    AeroOptions, AspectRatio, DihedralModel, PlungeModel, SpanIntegral, SpanModel, SpanSampling,
    StripRule,
};
use piezowing_model::aero::uvlm::{rigid_pair, Kinematics, PairCase, UvlmSettings};
use piezowing_model::aero::wing::{wing_cycle_average_fixed, WingCase};
use piezowing_model::numerics::dopri5::{dopri_step, ModalState};
use piezowing_model::structure::continuation::frequency_response;
use piezowing_model::structure::exact::{ExactSettings, ExactWing};
use piezowing_model::structure::fixtures;
use piezowing_model::structure::mms;
use piezowing_model::structure::modes::uniform_mode;
use piezowing_model::structure::multimode::MultiModeModel;
use std::f64::consts::PI;
use std::hint::black_box;
use std::time::Duration;

/// Voltage amplitude of the structural benchmarks (V): the paper's calibration point.
const VOLTAGE_V: f64 = 90.0;
/// Phase points of the DeLaurier cycle average.
const PHASE_POINTS: usize = 256;
/// Points of the θa sweep: 0 to 15° in steps of 0.1°.
const SWEEP_POINTS: usize = 151;

/// The operating point of the aerodynamic benchmarks: 24 mm tip amplitude at 41 Hz,
/// U = 6.2 m/s, chord 10 mm, aspect ratio 8.
fn wing_case(theta_a_deg: f64) -> WingCase {
    WingCase {
        free_stream_m_s: 6.2,
        omega_rad_s: 2.0 * PI * 41.0,
        amplitude: 0.024,
        theta_a_rad: theta_a_deg.to_radians(),
        chord_m: 0.01,
        aspect_ratio: 8.0,
    }
}

fn structural(c: &mut Criterion) {
    let model = fixtures::paper_model();
    let reduced = model.reduced(VOLTAGE_V);
    let period_s = 2.0 * PI / model.drive_rad_s;
    // A state on the steady orbit's scale (q ≈ 24 mm, q̇ ≈ Ω q) at a generic time.
    let y = ModalState {
        q: 0.02,
        q_dot: 3.0,
    };
    let t = 0.3 * period_s;
    c.bench_function("eq11_rhs", |b| {
        b.iter(|| black_box(&reduced).rhs(black_box(t), black_box(y)))
    });
    // The integrator's initial step: a fiftieth of the forcing period.
    let h = period_s / 50.0;
    c.bench_function("dopri_step", |b| {
        b.iter(|| {
            dopri_step(
                black_box(&reduced),
                black_box(t),
                black_box(&y),
                black_box(h),
            )
        })
    });
    let once = model
        .integrate_from(VOLTAGE_V, ModalState::default())
        .expect("the steady state at 41 Hz, 90 V is reached");
    eprintln!(
        "steady_state_41hz_90v: {} cycles to the steady state (+1 recorded), {} accepted and {} \
         rejected steps, {} right-hand sides, first harmonic {:.6e} m",
        once.cycles,
        once.stats.accepted_steps,
        once.stats.rejected_steps,
        once.stats.rhs_evaluations,
        once.first_harmonic_m
    );
    c.bench_function("steady_state_41hz_90v", |b| {
        b.iter(|| {
            black_box(&model)
                .integrate_from(black_box(VOLTAGE_V), ModalState::default())
                .expect("steady state")
        })
    });
    let mu_per_s = model.mu_per_s();
    let form = model.options.mms_equation;
    c.bench_function("mms_response_90v", |b| {
        b.iter(|| {
            let eq = mms::response_equation(
                black_box(&model.coefficients),
                black_box(mu_per_s),
                black_box(VOLTAGE_V),
                black_box(model.drive_rad_s),
                form,
            );
            mms::branches(&eq)
        })
    });
    let settings = Default::default();
    frequency_response(&model, 120.0, &settings).expect("the continuation over 20-80 Hz succeeds");
    c.bench_function("continuation_20_80hz_120v", |b| {
        b.iter(|| frequency_response(black_box(&model), 120.0, &settings).expect("continuation"))
    });
}

/// Companion functions of the N-mode benchmarks: the figures' N (data/params/figures.toml).
const MODES: usize = 4;

fn multimode(c: &mut Criterion) {
    let model = fixtures::consistent_model();
    let mm = MultiModeModel::from_structural(&model, MODES).expect("the 4-mode model builds");
    let voltage_v = 120.0;
    let once = mm
        .steady_state(voltage_v, 41.0)
        .expect("the 4-mode steady state at 41 Hz, 120 V is reached");
    eprintln!(
        "modes4_steady_41hz_120v: {} plain periods and {} of Newton-Picard shooting, first \
         harmonic {:.6e} m",
        once.attractor.cycles, once.attractor.orbit.report.evaluations, once.tip_first_harmonic_m
    );
    c.bench_function("modes4_steady_41hz_120v", |b| {
        b.iter(|| {
            black_box(&mm)
                .steady_state(black_box(voltage_v), 41.0)
                .expect("steady state")
        })
    });
    // The `consistent` window of the model-forms figure: 58 to 74 Hz by 1.5 Hz.
    let drives_hz: Vec<f64> = (0..11).map(|i| 58.0 + 1.5 * i as f64).collect();
    c.bench_function("modes4_response_58_74hz_120v", |b| {
        b.iter(|| {
            black_box(&mm)
                .frequency_response(black_box(voltage_v), &drives_hz)
                .expect("frequency response")
        })
    });
}

/// Links of the exact-wing benchmark: the finest rung of the ladder 16/32/64 on which the
/// calibrated wing meets the `exact_discretisation` limit.
const EXACT_LINKS: usize = 64;
/// Voltage of the exact-wing benchmark (V): the largest of the paper, where it bends most.
const EXACT_VOLTAGE_V: f64 = 120.0;

/// Frequencies of the map-row benchmark: one row of the 200 × 200 map of issue 17.
const MAP_ROW_FREQUENCIES: usize = 200;

fn map_row(c: &mut Criterion) {
    use piezowing_core::inputs::targets::PaperTargets;
    use piezowing_core::inputs::{case::load_case, source::DataSource};
    use piezowing_core::map::{response_map, MapRequest};
    let source = DataSource::embedded();
    let case = load_case(&source.read("wing.toml").expect("embedded"), &[]).expect("wing.toml");
    let targets = PaperTargets::load(&source.read("paper_targets.toml").expect("embedded"))
        .expect("paper_targets.toml");
    let variant = piezowing_core::resolve::resolve_variant(&case, "paper", &targets)
        .expect("the paper configuration resolves");
    let request = MapRequest::new((30.0, 60.0, MAP_ROW_FREQUENCIES), (120.0, 120.0, 1));
    let row = response_map(&case, &variant, &request, &|_| {}).expect("the map row");
    assert_ne!(
        row.rows[0].folds.source,
        piezowing_core::map::FoldSource::None
    );
    c.bench_function("map_row_200_cells_120v", |b| {
        b.iter(|| response_map(&case, &variant, black_box(&request), &|_| {}).expect("map row"))
    });
}

fn exact(c: &mut Criterion) {
    let model = fixtures::paper_model();
    let wing = ExactWing::from_structural(
        &model,
        ExactSettings {
            links: EXACT_LINKS,
            ..ExactSettings::default()
        },
    )
    .expect("the exact wing builds");
    let drive_hz = model.drive_rad_s / (2.0 * PI);
    let once = wing
        .steady_state(EXACT_VOLTAGE_V, drive_hz)
        .expect("the exact wing's steady state at 120 V is reached");
    eprintln!(
        "exact_steady_64_links_120v: {} plain periods and {} of Newton-Picard shooting ({} \
         iterations), first harmonic {:.6e} m",
        once.attractor.cycles,
        once.attractor.orbit.report.evaluations,
        once.attractor.orbit.report.iterations,
        once.tip_first_harmonic_m
    );
    c.bench_function("exact_steady_64_links_120v", |b| {
        b.iter(|| {
            black_box(&wing)
                .steady_state(black_box(EXACT_VOLTAGE_V), drive_hz)
                .expect("steady state")
        })
    });
}

fn aerodynamic(c: &mut Criterion) {
    let constants = AeroConstants::default();
    let options = AeroOptions {
        span_model: SpanModel::RepresentativeSection,
        plunge_model: PlungeModel::Modal,
        dihedral_model: DihedralModel::LocalSlope,
        span_integral: SpanIntegral::OneWing,
        separated_flow: true,
        aspect_ratio: AspectRatio::Pair,
    };
    let sampling = SpanSampling {
        section_fraction: 0.75,
        strips: 1,
        strip_rule: StripRule::Midpoint,
    };
    let shape = uniform_mode(0.04, 1.0);
    let average = |theta_a_deg: f64| {
        wing_cycle_average_fixed(
            &constants,
            &options,
            &sampling,
            &shape,
            &wing_case(theta_a_deg),
            PHASE_POINTS,
        )
        .expect("cycle average")
    };
    average(7.0);
    c.bench_function("delaurier_cycle_average_n256", |b| {
        b.iter(|| average(black_box(7.0)))
    });
    let sweep = || -> f64 {
        (0..SWEEP_POINTS)
            .map(|i| average(15.0 * i as f64 / (SWEEP_POINTS - 1) as f64).mean_lift_n)
            .sum()
    };
    assert!(sweep().is_finite());
    c.bench_function("delaurier_theta_a_sweep_151", |b| b.iter(sweep));
}

/// The vortex-lattice pair of the paper's wing, 40 × 10 mm plates root to root at 6.2 m/s and
/// θa = 7°, flapping ±31° at 41 Hz at the mesh ([`UvlmSettings::default`]).
fn uvlm(c: &mut Criterion) {
    let case = PairCase {
        chord_m: 0.010,
        length_m: 0.040,
        root_gap_m: 0.0,
        speed_m_s: 6.2,
        theta_a_rad: 7f64.to_radians(),
        density_kg_m3: 1.225,
    };
    let kinematics = Kinematics::Flapping {
        amplitude_rad: 31f64.to_radians(),
        frequency_hz: 41.0,
    };
    let settings = UvlmSettings::default();
    let run = || rigid_pair(&case, black_box(&kinematics), &settings).expect("UVLM");
    assert!(run().thrust_n > 0.0);
    c.bench_function("uvlm_pair_24x8_120_steps_2_cycles_31deg", |b| b.iter(run));
}

/// The slow benchmarks (about a second an iteration): criterion's fewest samples.
fn slow_config() -> Criterion {
    Criterion::default()
        .without_plots()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(12))
        .sample_size(10)
}

fn config() -> Criterion {
    Criterion::default()
        .without_plots()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2))
        .sample_size(20)
}

criterion_group! {
    name = benches;
    config = config();
    targets = structural, map_row, multimode, exact, aerodynamic
}
criterion_group! {
    name = slow;
    config = slow_config();
    targets = uvlm
}
criterion_main!(benches, slow);
