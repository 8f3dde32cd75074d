//! One run's inputs, read and resolved once: the parameter files, both wing configurations
//! with their damping settled, the microcantilever, and the flight sweeps of every
//! aerodynamic configuration. Everything after the files is computed on first use and shared
//! by every figure and the report of the run.

use std::collections::BTreeMap;
use std::sync::OnceLock;

use rayon::prelude::*;

use piezowing_model::aero::flight::{
    flight_sweep_points, flight_sweeps_from, FlightSweeps, ThetaSweeps, WingAerodynamics,
};
use piezowing_model::aero::options::AeroOptions;
use piezowing_model::error::{Error, Result};

use piezowing_model::structure::continuation::FrequencyResponse;
use piezowing_model::structure::exact::{ExactFrequencyPoint, ExactResponse, ExactWing};
use piezowing_model::structure::multimode::{
    FrequencyPoint, ModalConvergence, SingleModeTruncation,
};
use piezowing_model::structure::sweep::Sweep;

use crate::beyond;
use crate::inputs::case::{load_case, load_case_with, Case, DampingSpec};
use crate::inputs::figures::FigureSettings;
use crate::inputs::overrides::Overrides;
use crate::inputs::source::{embedded, DataSource, SourceText};
use crate::inputs::targets::PaperTargets;
use crate::resolve::{
    calibration_target, resolve_keeping_damping, resolve_variant, DampingOrigin, ResolvedVariant,
};
use crate::schedule::{Heavy, HeavyCell};

/// The structural configurations every figure and the report use.
pub const CONFIGURATIONS: [&str; 2] = ["paper", "consistent"];

/// The parameter files of a run.
#[derive(Debug, Clone)]
pub struct Inputs {
    pub source: DataSource,
    pub wing: Case,
    pub micro: Case,
    pub targets: PaperTargets,
    pub figures: FigureSettings,
    /// With `--keep-damping`: the paper's own wing file, whose calibration settles the
    /// damping of every calibrated configuration of `wing`.
    pub damping_reference: Option<Case>,
    /// The wing file's name where it is not the paper's (changed, or the user's own): every
    /// figure's title names it.
    pub own_wing: Option<String>,
}

impl Inputs {
    /// Read every file from `source`, with `--set` overrides on the wing.
    pub fn load(source: &DataSource, wing_overrides: &[String]) -> Result<Self> {
        Self::load_wing(
            source,
            &source.read("wing.toml")?,
            &Overrides::sets(wing_overrides),
            false,
        )
    }

    /// Read the wing from `wing` with `overrides`, the other files from `source`; with
    /// `keep_damping` the calibrated configurations keep the damping of the paper's own file.
    pub fn load_wing(
        source: &DataSource,
        wing: &SourceText,
        overrides: &Overrides,
        keep_damping: bool,
    ) -> Result<Self> {
        let papers = embedded("wing.toml")?;
        let own_wing = (wing.text != papers.text || !overrides.is_empty()).then(|| {
            if overrides.is_empty() {
                wing.name.clone()
            } else {
                format!("{} with {}", wing.name, overrides.describe())
            }
        });
        Ok(Self {
            wing: load_case_with(wing, overrides)?,
            micro: load_case(&source.read("microcantilever.toml")?, &[])?,
            targets: PaperTargets::load(&source.read("paper_targets.toml")?)?,
            figures: FigureSettings::load(&source.read("figures.toml")?)?,
            source: source.clone(),
            damping_reference: if keep_damping {
                Some(load_case(&papers, &[])?)
            } else {
                None
            },
            own_wing,
        })
    }
}

type Cell<T> = OnceLock<Result<T>>;

/// The value of a cell, computed on first use. With `PIEZOWING_TIMING` set, each first
/// computation reports its duration on standard error (for `make timings`).
fn get<'a, T>(cell: &'a Cell<T>, what: &str, make: impl FnOnce() -> Result<T>) -> Result<&'a T> {
    cell.get_or_init(|| timed(what, make))
        .as_ref()
        .map_err(Clone::clone)
}

/// Run `f`; with `PIEZOWING_TIMING` set, print its wall time as `timing: WHAT: T s` on stderr
/// (what `make timings` and a curious user read; nothing otherwise).
pub fn timed<T>(what: &str, f: impl FnOnce() -> T) -> T {
    let start = std::time::Instant::now();
    let value = f();
    if std::env::var_os("PIEZOWING_TIMING").is_some() {
        eprintln!("timing: {what}: {:.3} s", start.elapsed().as_secs_f64());
    }
    value
}

/// The model-form comparisons of one configuration, each computed on first use.
#[derive(Default)]
struct BeyondCells {
    continuation: Cell<Vec<FrequencyResponse>>,
    continuation_all_terms: Cell<FrequencyResponse>,
    sweep: Cell<Sweep>,
    cubic_at_drive: Cell<Vec<(Option<f64>, Option<f64>)>>,
    exact_wing: Cell<ExactWing>,
    exact_at_drive: Cell<Vec<ExactResponse>>,
    exact_convergence: Cell<beyond::Convergence>,
    exact_response: Cell<beyond::UpDown<ExactFrequencyPoint>>,
    exact_calibrated: Cell<Option<beyond::ExactCalibrated>>,
    modes_at_drive: Cell<Vec<(usize, Vec<f64>)>>,
    modal_convergence: Cell<Vec<ModalConvergence>>,
    single_mode_truncation: Cell<Vec<SingleModeTruncation>>,
    modes_response: [Cell<beyond::UpDown<FrequencyPoint>>; 2],
}

/// The inputs of a run and everything resolved from them, each computed once.
pub struct Context {
    pub inputs: Inputs,
    variants: BTreeMap<&'static str, Cell<ResolvedVariant>>,
    micro: Cell<ResolvedVariant>,
    flight: BTreeMap<String, Cell<FlightSweeps>>,
    beyond: [BeyondCells; 2],
}

impl Context {
    pub fn new(inputs: Inputs) -> Self {
        let flight = inputs
            .wing
            .aero
            .as_ref()
            .map(|a| {
                a.variants
                    .keys()
                    .map(|k| (k.clone(), Cell::new()))
                    .collect()
            })
            .unwrap_or_default();
        Self {
            variants: CONFIGURATIONS.iter().map(|&n| (n, Cell::new())).collect(),
            micro: Cell::new(),
            flight,
            beyond: Default::default(),
            inputs,
        }
    }

    fn beyond_cells(&self, name: &str) -> Result<(usize, &BeyondCells, &ResolvedVariant)> {
        let i = beyond::config_index(name)?;
        Ok((i, &self.beyond[i], self.variant(name)?))
    }

    /// The highest voltage of the wing file (V).
    pub fn top_voltage(&self) -> f64 {
        self.inputs
            .wing
            .drive
            .voltages_v
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max)
    }

    /// The voltage grid of the comparisons at the drive (V).
    pub fn comparison_voltages(&self) -> Vec<f64> {
        self.inputs
            .figures
            .beyond
            .voltages(&self.inputs.wing.drive.voltages_v)
    }

    /// The finer voltage grid of the cubic single-mode curves at the drive (V).
    pub fn cubic_voltages(&self) -> Vec<f64> {
        self.inputs
            .figures
            .beyond
            .cubic_voltages(&self.inputs.wing.drive.voltages_v)
    }

    /// Continuation of Eq. (11) at each voltage of the file.
    pub fn continuation(&self, name: &str) -> Result<&Vec<FrequencyResponse>> {
        let (_, cells, v) = self.beyond_cells(name)?;
        get(&cells.continuation, &format!("continuation {name}"), || {
            beyond::continuation(
                &v.model,
                &self.inputs.wing.drive.voltages_v,
                &self.inputs.figures.beyond,
            )
        })
    }

    /// Continuation of Eq. (11) at the highest voltage with every term kept (the inertia
    /// nonlinearity k3 too, where the configuration drops it).
    pub fn continuation_all_terms(&self, name: &str) -> Result<&FrequencyResponse> {
        let (_, cells, v) = self.beyond_cells(name)?;
        get(
            &cells.continuation_all_terms,
            &format!("continuation_all_terms {name}"),
            || {
                let model = v.model.with_options(
                    piezowing_model::structure::options::StructuralOptions {
                        inertia_nonlinearity: true,
                        ..v.model.options
                    },
                )?;
                let mut r = beyond::continuation(
                    &model,
                    &[self.top_voltage()],
                    &self.inputs.figures.beyond,
                )?;
                Ok(r.remove(0))
            },
        )
    }

    /// Slow sweeps up and down of Eq. (11) at the highest voltage.
    pub fn slow_sweep(&self, name: &str) -> Result<&Sweep> {
        let (i, cells, v) = self.beyond_cells(name)?;
        get(&cells.sweep, &format!("sweep {name}"), || {
            beyond::slow_sweep(&v.model, self.top_voltage(), i, &self.inputs.figures.beyond)
        })
    }

    /// The cubic single-mode model over the comparison voltages at the drive.
    pub fn cubic_at_drive(&self, name: &str) -> Result<&Vec<(Option<f64>, Option<f64>)>> {
        let (_, cells, v) = self.beyond_cells(name)?;
        get(
            &cells.cubic_at_drive,
            &format!("cubic_at_drive {name}"),
            || Ok(beyond::cubic_at_drive(&v.model, &self.cubic_voltages())),
        )
    }

    /// The exact wing with the settings' links.
    pub fn exact_wing(&self, name: &str) -> Result<&ExactWing> {
        let (_, cells, v) = self.beyond_cells(name)?;
        get(&cells.exact_wing, &format!("exact_wing {name}"), || {
            beyond::exact_wing(&v.model, self.inputs.figures.beyond.links)
        })
    }

    /// The exact wing over the comparison voltages at the drive.
    pub fn exact_at_drive(&self, name: &str) -> Result<&Vec<ExactResponse>> {
        let (_, cells, v) = self.beyond_cells(name)?;
        get(
            &cells.exact_at_drive,
            &format!("exact_at_drive {name}"),
            || {
                beyond::exact_at_drive(
                    self.exact_wing(name)?,
                    v.model.drive_hz(),
                    &self.comparison_voltages(),
                )
            },
        )
    }

    /// The exact wing's convergence in the links at the highest voltage and the drive.
    pub fn exact_convergence(&self, name: &str) -> Result<&beyond::Convergence> {
        let (_, cells, v) = self.beyond_cells(name)?;
        get(
            &cells.exact_convergence,
            &format!("exact_convergence {name}"),
            || {
                beyond::exact_convergence(
                    &v.model,
                    self.inputs.figures.beyond.links,
                    self.top_voltage(),
                    v.model.drive_hz(),
                )
            },
        )
    }

    /// The exact wing's response at the highest voltage over the window, up and down.
    pub fn exact_response(&self, name: &str) -> Result<&beyond::UpDown<ExactFrequencyPoint>> {
        let (i, cells, v) = self.beyond_cells(name)?;
        get(
            &cells.exact_response,
            &format!("exact_response {name}"),
            || {
                let s = &self.inputs.figures.beyond;
                let wing = beyond::exact_wing(&v.model, s.response_links)?;
                beyond::exact_response(&wing, self.top_voltage(), i, s)
            },
        )
    }

    /// The exact wing calibrated the way the configuration's damping is, at the file's
    /// voltages; `None` for a configuration whose damping is not calibrated in this run
    /// (assumed, given, or kept from the unchanged file).
    pub fn exact_calibrated(&self, name: &str) -> Result<Option<&beyond::ExactCalibrated>> {
        let (_, cells, v) = self.beyond_cells(name)?;
        let spec = self.inputs.wing.variant(name)?;
        let calibrated = get(
            &cells.exact_calibrated,
            &format!("exact_calibrated {name}"),
            || match (&v.damping, &spec.damping) {
                (DampingOrigin::Calibrated(_), DampingSpec::Calibrated { target, bracket }) => {
                    let target = calibration_target(*target, &self.inputs.targets)?;
                    beyond::exact_calibrated(
                        &v.model,
                        self.exact_wing(name)?,
                        &target,
                        *bracket,
                        v.model.drive_hz(),
                        &self.inputs.wing.drive.voltages_v,
                    )
                    .map(Some)
                    .map_err(|e| e.context(format!("the exact wing of `{name}`, calibrated")))
                }
                _ => Ok(None),
            },
        )?;
        Ok(calibrated.as_ref())
    }

    /// The N-mode model at the drive and each voltage of the file, N = 1..=max_modes.
    pub fn modes_at_drive(&self, name: &str) -> Result<&Vec<(usize, Vec<f64>)>> {
        let (_, cells, v) = self.beyond_cells(name)?;
        get(
            &cells.modes_at_drive,
            &format!("modes_at_drive {name}"),
            || {
                beyond::modes_at_drive(
                    &v.model,
                    v.model.drive_hz(),
                    &self.inputs.wing.drive.voltages_v,
                    self.inputs.figures.beyond.max_modes,
                )
            },
        )
    }

    /// The N-mode answer at the drive and each voltage of the file, in the order of the file:
    /// the tips of [`Self::modes_at_drive`] and the convergence check of N = max_modes
    /// against max_modes − 1.
    pub fn modal_convergence(&self, name: &str) -> Result<&Vec<ModalConvergence>> {
        let (_, cells, v) = self.beyond_cells(name)?;
        get(
            &cells.modal_convergence,
            &format!("modal_convergence {name}"),
            || {
                beyond::modal_convergence_at_drive(
                    self.modes_at_drive(name)?,
                    v.model.drive_hz(),
                    &self.inputs.wing.drive.voltages_v,
                )
            },
        )
    }

    /// The single-mode truncation check at the drive and each voltage of the file, in the
    /// order of the file: the single mode's tip against [`Self::modal_convergence`].
    pub fn single_mode_truncations(&self, name: &str) -> Result<&Vec<SingleModeTruncation>> {
        let (_, cells, v) = self.beyond_cells(name)?;
        get(
            &cells.single_mode_truncation,
            &format!("single_mode_truncation {name}"),
            || beyond::single_mode_truncations(v, self.modal_convergence(name)?),
        )
    }

    /// The single-mode truncation check at the drive and voltage V (V) of the file.
    pub fn single_mode_truncation(
        &self,
        name: &str,
        voltage_v: f64,
    ) -> Result<&SingleModeTruncation> {
        self.single_mode_truncations(name)?
            .iter()
            .find(|t| t.converged.voltage_v == voltage_v)
            .ok_or_else(|| {
                Error::invalid(
                    "voltage (V)",
                    voltage_v,
                    "must be a voltage of the wing file for the truncation check",
                )
            })
    }

    /// The N-mode response at the highest voltage over the window, up and down: `converged`
    /// false for N = 1, true for the settings' N.
    pub fn modes_response(
        &self,
        name: &str,
        converged: bool,
    ) -> Result<&beyond::UpDown<FrequencyPoint>> {
        let (i, cells, v) = self.beyond_cells(name)?;
        let s = &self.inputs.figures.beyond;
        let n = if converged { s.modes } else { 1 };
        get(
            &cells.modes_response[usize::from(converged)],
            &format!("modes_response {name} N={n}"),
            || beyond::modes_response(&v.model, n, self.top_voltage(), i, s),
        )
    }

    /// Compute one heavy cell. Its result, an error too, stays in the cell for the entries that
    /// read it (they report it with their own context).
    pub fn compute_cell(&self, (heavy, name): HeavyCell) {
        let _ = match heavy {
            Heavy::Continuation => self.continuation(name).map(drop),
            Heavy::ContinuationAllTerms => self.continuation_all_terms(name).map(drop),
            Heavy::SlowSweep => self.slow_sweep(name).map(drop),
            Heavy::ExactAtDrive => self.exact_at_drive(name).map(drop),
            Heavy::ExactConvergence => self.exact_convergence(name).map(drop),
            Heavy::ExactResponse => self.exact_response(name).map(drop),
            Heavy::ExactCalibrated => self.exact_calibrated(name).map(drop),
            Heavy::ModesAtDrive => self.modes_at_drive(name).map(drop),
            Heavy::ModesResponse { converged } => self.modes_response(name, converged).map(drop),
        };
    }

    /// Whether a heavy cell has been computed (a test of the registry's declared reads).
    pub fn is_computed(&self, (heavy, name): HeavyCell) -> bool {
        let Ok(i) = beyond::config_index(name) else {
            return false;
        };
        let c = &self.beyond[i];
        match heavy {
            Heavy::Continuation => c.continuation.get().is_some(),
            Heavy::ContinuationAllTerms => c.continuation_all_terms.get().is_some(),
            Heavy::SlowSweep => c.sweep.get().is_some(),
            Heavy::ExactAtDrive => c.exact_at_drive.get().is_some(),
            Heavy::ExactConvergence => c.exact_convergence.get().is_some(),
            Heavy::ExactResponse => c.exact_response.get().is_some(),
            Heavy::ExactCalibrated => c.exact_calibrated.get().is_some(),
            Heavy::ModesAtDrive => c.modes_at_drive.get().is_some(),
            Heavy::ModesResponse { converged } => {
                c.modes_response[usize::from(converged)].get().is_some()
            }
        }
    }

    /// A wing configuration (`paper` or `consistent`), resolved once.
    pub fn variant(&self, name: &str) -> Result<&ResolvedVariant> {
        let cell = self.variants.get(name).ok_or_else(|| {
            Error::invalid(
                "configuration",
                name,
                format!("must be one of {CONFIGURATIONS:?}"),
            )
        })?;
        get(cell, &format!("variant {name}"), || {
            match &self.inputs.damping_reference {
                Some(reference) => resolve_keeping_damping(
                    &self.inputs.wing,
                    reference,
                    name,
                    &self.inputs.targets,
                ),
                None => resolve_variant(&self.inputs.wing, name, &self.inputs.targets),
            }
        })
    }

    /// The microcantilever of Figs. 6–7 (its `consistent` configuration).
    pub fn micro(&self) -> Result<&ResolvedVariant> {
        get(&self.micro, "microcantilever", || {
            resolve_variant(&self.inputs.micro, "consistent", &self.inputs.targets)
        })
    }

    /// The steady tip amplitude (m) of a configuration at each voltage of the file.
    pub fn tips(&self, variant: &ResolvedVariant) -> Result<Vec<(f64, f64)>> {
        self.inputs
            .wing
            .drive
            .voltages_v
            .iter()
            .map(|&v| {
                variant
                    .amplitude(v)
                    .map(|a| (v, a))
                    .map_err(|e| e.context(format!("configuration `{}` at {v} V", variant.name)))
            })
            .collect()
    }

    /// The sweeps of one aerodynamic configuration (Figs. 11–15 and the headline), once.
    pub fn flight(&self, aero_variant: &str) -> Result<&FlightSweeps> {
        get(
            self.flight_cell(aero_variant)?,
            &format!("flight sweeps {aero_variant}"),
            || self.flight_sweeps_of(aero_variant, false),
        )
    }

    /// Compute the flight sweeps of every aerodynamic configuration on every core, before a
    /// run builds its entries in parallel. This is done here, outside the cells, because a
    /// cell's initialiser must not wait on the thread pool: a waiting worker may run another
    /// entry that asks for the same cell, which then waits on itself. A failure is stored
    /// in the cell and reported by the entries that read it.
    pub fn warm_flight(&self) {
        for name in self.flight.keys() {
            if let Ok(cell) = self.flight_cell(name) {
                if cell.get().is_none() {
                    let sweeps = timed(&format!("flight sweeps {name} (all cores)"), || {
                        self.flight_sweeps_of(name, true)
                    });
                    let _ = cell.set(sweeps);
                }
            }
        }
    }

    fn flight_cell(&self, aero_variant: &str) -> Result<&Cell<FlightSweeps>> {
        self.flight.get(aero_variant).ok_or_else(|| {
            Error::invalid(
                "aerodynamic configuration",
                aero_variant,
                "is not in the file",
            )
        })
    }

    /// The sweeps of one aerodynamic configuration: every cycle average of
    /// [`flight_sweep_points`], on the thread pool if `parallel` (then only from outside a
    /// cell, see [`Self::warm_flight`]), assembled in order; of several failures the first
    /// in that order is reported.
    fn flight_sweeps_of(&self, aero_variant: &str, parallel: bool) -> Result<FlightSweeps> {
        let aero = self.inputs.wing.aero()?;
        let spec = aero.variant(aero_variant, &self.inputs.wing.file)?;
        let structure = self.variant(&spec.structure)?;
        let tips = self.tips(structure)?;
        let wa = self.wing_aerodynamics(structure, spec.options)?;
        let points = flight_sweep_points(&aero.operating, &tips, ThetaSweeps::AllVoltages);
        let average = |&(tip, u, theta): &(f64, f64, f64)| wa.average(tip, u, theta);
        let averages: Vec<Result<_>> = if parallel {
            points.par_iter().map(average).collect()
        } else {
            points.iter().map(average).collect()
        };
        averages
            .into_iter()
            .collect::<Result<Vec<_>>>()
            .and_then(|a| flight_sweeps_from(&aero.operating, &tips, ThetaSweeps::AllVoltages, &a))
            .map_err(|e| e.context(format!("aerodynamic configuration `{aero_variant}`")))
    }

    /// DeLaurier's model bound to a structural configuration with the wing file's constants,
    /// sampling and phase points.
    pub fn wing_aerodynamics<'a>(
        &'a self,
        structure: &'a ResolvedVariant,
        options: AeroOptions,
    ) -> Result<WingAerodynamics<'a>> {
        wing_aerodynamics(&self.inputs.wing, structure, options)
    }
}

/// DeLaurier's model bound to a structural configuration of `case`, with the case's
/// constants, sampling and phase points.
pub fn wing_aerodynamics<'a>(
    case: &'a Case,
    structure: &'a ResolvedVariant,
    options: AeroOptions,
) -> Result<WingAerodynamics<'a>> {
    let aero = case.aero()?;
    Ok(WingAerodynamics {
        constants: &aero.constants,
        options,
        sampling: aero.sampling,
        shape: &structure.model.mode,
        omega_rad_s: structure.model.drive_rad_s,
        chord_m: case.beam.substrate.width_m,
        phase_points: aero.phase_points,
    })
}
