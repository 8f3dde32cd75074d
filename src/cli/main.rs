//! `piezowing`: the model on the command line, for trying your own wing, and the one driver
//! of every output of the replication. Each subcommand takes only the options it honours.

mod commands;

use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Args, Parser, Subcommand};

use piezowing_core::api::document::{to_json, ErrorDocument};
use piezowing_replication::model::structure::options::AmplitudeSource;

#[derive(Parser, Debug)]
#[command(
    name = "piezowing",
    version = piezowing::VERSION,
    about = "Piezo-actuated flapping wing model (replication of Mukherjee & Ganguli)",
    after_help = piezowing::EXIT_CODES,
    allow_negative_numbers = true
)]
pub struct Cli {
    /// Print one JSON document (schema: schema/piezowing-output.schema.json) instead of text;
    /// an error is a document too.
    #[arg(long, global = true)]
    pub json: bool,
    #[command(subcommand)]
    pub command: Command,
}

/// Where the inputs come from.
#[derive(Args, Debug, Clone, Default)]
pub struct InputArgs {
    /// Parameter file (default: wing.toml of PIEZOWING_DATA, else of the nearest data/params/
    /// above the working directory, else the paper's file embedded in the binary). The other
    /// files (paper_targets.toml, ...) are read from the same folder when present there.
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Override a value: dotted.key=value (repeatable), e.g. structure.piezo.length=0.012;
    /// `piezowing params --keys` lists the keys with their units and rules.
    #[arg(long = "set", value_name = "KEY=VALUE", allow_hyphen_values = true)]
    pub set: Vec<String>,
}

/// The vortex lattice's case and mesh (`piezowing uvlm`).
#[derive(Args, Debug, Clone)]
pub struct UvlmArgs {
    /// Rigid flapping amplitude β0 (deg), β = β0 sin ωt; 0: the pair at rest (steady lattice).
    #[arg(long, default_value_t = 0.0)]
    pub flap_amplitude_deg: f64,
    /// Each wing bends in the configuration's single mode (--variant) at its tip at each
    /// voltage (--voltage, or the file's), at the drive: the structure's own motion.
    #[arg(long, conflicts_with_all = ["flap_amplitude_deg", "frequency_hz"])]
    pub bending: bool,
    /// Voltage amplitude (V) of the bending wing: sets drive.voltages.
    #[arg(long, requires = "bending")]
    pub voltage: Option<f64>,
    /// Flapping frequency (Hz); default: the file's drive frequency.
    #[arg(long)]
    pub frequency_hz: Option<f64>,
    /// Flight speed U (m/s): sets aero.operating.flight_speed.
    #[arg(long)]
    pub speed: Option<f64>,
    /// Chord angle to the flight path θa (deg): sets aero.operating.theta_a (in rad).
    #[arg(long)]
    pub theta_a_deg: Option<f64>,
    /// Panels along the chord of each wing.
    #[arg(long, default_value_t = 8)]
    pub chordwise: usize,
    /// Panels along the span of each wing.
    #[arg(long, default_value_t = 24)]
    pub spanwise: usize,
    /// Time steps per flapping cycle.
    #[arg(long, default_value_t = 120)]
    pub steps_per_cycle: usize,
    /// Cycles from an impulsive start (the loads average the last, the periodicity check
    /// compares it with the one before: three or more keep the start's transient out of it);
    /// the wake keeps them all.
    #[arg(long, default_value_t = 3)]
    pub cycles: usize,
}

/// Which configuration answers and how its damping is settled.
#[derive(Args, Debug, Clone, Default)]
pub struct ConfigArgs {
    /// Configuration: a [variants.NAME] of the file (default: paper).
    #[arg(long)]
    pub variant: Option<String>,
    /// Keep the damping ratio the paper's own wing file settles for the configuration (its
    /// calibration), so the numbers show the effect of your change instead of re-fitting the
    /// damping to the paper's 24 mm.
    #[arg(long)]
    pub keep_damping: bool,
    /// Use this damping ratio instead of the configuration's (stated or calibrated).
    #[arg(long, conflicts_with = "keep_damping")]
    pub damping_ratio: Option<f64>,
    /// A result whose validity checks fail is an error (exit 1) instead of a warning.
    #[arg(long)]
    pub strict: bool,
}

/// Where the steady amplitude comes from.
#[derive(Args, Debug, Clone, Default)]
pub struct AmplitudeArgs {
    /// mms, time_integration, or auto (multiple scales where its checks pass, else time
    /// integration from rest), for every configuration.
    #[arg(long, value_name = "SOURCE")]
    pub amplitude_source: Option<AmplitudeSource>,
}

/// A better model form beside the single mode.
#[derive(Args, Debug, Clone)]
pub struct ModelFormArgs {
    /// Also answer in a better model form, with its convergence verdict: modes:N (N Galerkin
    /// functions, 2 to 8) or exact[:LINKS] (the geometrically exact wing, 8 to 512 links: its convergence compares LINKS/4, LINKS/2 and LINKS, at least 4 each);
    /// single (the default) is the single mode only.
    #[arg(long, value_name = "FORM", default_value = "single")]
    pub model: String,
}

#[derive(Subcommand, Debug)]
pub enum Command {
    /// Natural frequency, Galerkin coefficients, damping, and the steady tip amplitude and
    /// flapping angle at each voltage, with their validity.
    #[command(allow_negative_numbers = true)]
    Structure {
        #[command(flatten)]
        inputs: InputArgs,
        #[command(flatten)]
        config: ConfigArgs,
        #[command(flatten)]
        amplitude: AmplitudeArgs,
        /// Voltage amplitude (V): sets drive.voltages; default: each voltage of the file.
        #[arg(long)]
        voltage: Option<f64>,
        #[command(flatten)]
        form: ModelFormArgs,
    },
    /// Multiple-scales frequency response (every branch, with stability) over a range.
    #[command(allow_negative_numbers = true)]
    FrequencyResponse {
        #[command(flatten)]
        inputs: InputArgs,
        #[command(flatten)]
        config: ConfigArgs,
        /// Start frequency (Hz), checked by the rule of drive.frequency.
        #[arg(long, default_value_t = 30.0)]
        from: f64,
        /// End frequency (Hz), checked by the rule of drive.frequency.
        #[arg(long, default_value_t = 55.0)]
        to: f64,
        /// Number of frequencies (2 to 20001).
        #[arg(long, default_value_t = 26)]
        points: usize,
        /// Voltage amplitude (V): sets drive.voltages; default: each voltage of the file.
        #[arg(long)]
        voltage: Option<f64>,
        #[command(flatten)]
        form: ModelFormArgs,
    },
    /// Cycle-averaged lift and thrust at one operating point (DeLaurier's model).
    #[command(allow_negative_numbers = true)]
    Aero {
        #[command(flatten)]
        inputs: InputArgs,
        #[command(flatten)]
        config: ConfigArgs,
        #[command(flatten)]
        amplitude: AmplitudeArgs,
        /// Flight speed U (m/s): sets aero.operating.flight_speed.
        #[arg(long)]
        speed: Option<f64>,
        /// Flapping-axis pitch θa (deg): sets aero.operating.theta_a (in rad).
        #[arg(long)]
        theta_a_deg: Option<f64>,
        /// Voltage amplitude (V) of the structural solution: sets drive.voltages.
        #[arg(long, conflicts_with = "tip_amplitude")]
        voltage: Option<f64>,
        /// Aerodynamic configuration ([aero.variants.NAME]); default: the one named like
        /// --variant. Its `structure` key names the structural configuration it flies on.
        #[arg(long)]
        aero_variant: Option<String>,
        /// Explicit kinematics instead of the structural solution: the tip amplitude (m, ≥ 0)
        /// of the mode-shape motion q = a cos ωt (with --frequency-hz).
        #[arg(long, requires = "frequency_hz")]
        tip_amplitude: Option<f64>,
        /// Explicit flapping frequency (Hz), with --tip-amplitude: sets drive.frequency.
        #[arg(long, requires = "tip_amplitude")]
        frequency_hz: Option<f64>,
        #[command(flatten)]
        form: ModelFormArgs,
    },
    /// Beyond the paper: the unsteady vortex lattice of the wing pair (issue 30), at rest, in
    /// rigid flapping about the root chord or bending in its single mode, inviscid, with the
    /// attached-flow verdict.
    #[command(allow_negative_numbers = true)]
    Uvlm {
        #[command(flatten)]
        inputs: InputArgs,
        #[command(flatten)]
        config: ConfigArgs,
        #[command(flatten)]
        uvlm: UvlmArgs,
    },
    /// Regenerate outputs of the registry (every figure, data file and book fragment), for the
    /// paper's files or for your own wing file (--config, --set).
    Figures {
        #[command(flatten)]
        inputs: InputArgs,
        /// Keep the damping ratios the paper's own wing file settles (its calibration), for a
        /// wing whose calibration to the paper's 24 mm cannot or should not be redone.
        #[arg(long)]
        keep_damping: bool,
        /// Only this output (repeatable); `piezowing figures --list` names them.
        #[arg(long)]
        only: Vec<String>,
        /// Output folder (default: the project root found above the working directory); files
        /// of the same names there are replaced (the run says how many), all together once
        /// every output is built.
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// List the registry and exit.
        #[arg(long)]
        list: bool,
    },
    /// A response map over drive frequency × voltage, swept up and down (hysteresis), with
    /// lift, thrust and payload and the verdict of every cell: CSV and a heat map.
    #[command(allow_negative_numbers = true)]
    Map(MapArgs),
    /// Redesign the unimorph and wing for a target flapping angle under the `consistent`
    /// physics within the bounds of a design file, confirmed by the exact wing.
    Design {
        #[command(flatten)]
        inputs: InputArgs,
        /// The design file: bounds, target, field limit, mass budget (default: design.toml
        /// beside the wing file, else the embedded one).
        #[arg(long, value_name = "FILE")]
        bounds: Option<PathBuf>,
        /// Write the design's parameter file here (when a design is found); a file there is
        /// replaced (the run says so), a device, FIFO or folder refused.
        #[arg(long, value_name = "FILE")]
        write: Option<PathBuf>,
        /// Record the search's rows of data/beyond.csv, with this command and the digest of
        /// its inputs, in DIR/design_consistent.toml (`make figures` reads it from data/).
        #[arg(long, value_name = "DIR")]
        record: Option<PathBuf>,
        /// A design whose checks (or its aerodynamics') fail is an error (exit 1), after it
        /// is printed.
        #[arg(long)]
        strict: bool,
    },
    /// How sure is each number: first-order and total Sobol indices (Saltelli 2010, Jansen)
    /// with bootstrap intervals, and the distribution of every headline number over the
    /// uncertain inputs of uncertainty.toml; whole, one shard, or the merge of the shards.
    Sensitivity {
        #[command(flatten)]
        inputs: InputArgs,
        /// The uncertainty file (default: uncertainty.toml beside the wing file, else the
        /// embedded one).
        #[arg(long, value_name = "FILE")]
        uncertainty: Option<PathBuf>,
        /// Configuration: `paper` (its calibration redone per sample) or `consistent`.
        #[arg(long, default_value = "consistent")]
        variant: String,
        /// Base samples N (a power of two); the study evaluates N (D + 2) rows.
        #[arg(long, default_value_t = 512)]
        base_samples: usize,
        /// Seed of the scrambled Sobol sequence and the bootstrap.
        #[arg(long, default_value_t = 0)]
        seed: u32,
        /// Phase points of the cycle averages (default: the file's).
        #[arg(long)]
        phase_points: Option<usize>,
        /// Strips of the span integral (default: the file's).
        #[arg(long)]
        strips: Option<usize>,
        /// The model form of the tip amplitudes: single (the default: the configuration's
        /// single mode), modes:N (2 to 8) or exact[:LINKS] (8 to 512), each judged by its
        /// convergence check per sample; the files are named after it (sensitivity_consistent_exact64.csv).
        #[arg(long, value_name = "FORM", default_value = "single")]
        model: String,
        /// Evaluate only shard K/N of the rows, into --shard-out.
        #[arg(
            long,
            value_name = "K/N",
            requires = "shard_out",
            conflicts_with = "merge"
        )]
        shard: Option<String>,
        /// The shard's file (JSON lines), with --shard; a file there is replaced.
        #[arg(
            long,
            value_name = "FILE",
            requires = "shard",
            conflicts_with = "merge"
        )]
        shard_out: Option<PathBuf>,
        /// Merge these shard files into the study (byte-identical to a whole run).
        #[arg(long, value_name = "FILE", num_args = 1..)]
        merge: Vec<PathBuf>,
        /// Folder of the study's files (default: data/ of the project root); the study's files
        /// there are replaced, together (the run says so).
        #[arg(long, value_name = "DIR")]
        out: Option<PathBuf>,
        /// Rows without an answer or outputs failing their checks in some samples are an
        /// error (exit 1), after the study is written.
        #[arg(long)]
        strict: bool,
    },
    /// Write the parameter files (the paper's, embedded in the binary; or your --config with
    /// your --set changes) into a folder, as the starting point of your own; or list the keys.
    Params {
        #[command(flatten)]
        inputs: InputArgs,
        /// Folder to write into (created if absent; existing files are not overwritten).
        #[arg(long, value_name = "DIR", default_value = ".", conflicts_with = "keys")]
        out: PathBuf,
        /// List every key a --set may change, with its value, unit and rule, and exit.
        #[arg(long)]
        keys: bool,
    },
}

/// The arguments of `piezowing map`.
#[derive(Args, Debug)]
pub struct MapArgs {
    #[command(flatten)]
    pub inputs: InputArgs,
    #[command(flatten)]
    pub config: ConfigArgs,
    /// Lowest drive frequency (Hz).
    #[arg(long, default_value_t = 30.0)]
    pub from: f64,
    /// Highest drive frequency (Hz).
    #[arg(long, default_value_t = 60.0)]
    pub to: f64,
    /// Frequencies of the grid.
    #[arg(long, default_value_t = 61)]
    pub frequencies: usize,
    /// Lowest voltage amplitude (V).
    #[arg(long, default_value_t = 30.0)]
    pub from_voltage: f64,
    /// Highest voltage amplitude (V).
    #[arg(long, default_value_t = 150.0)]
    pub to_voltage: f64,
    /// Voltages of the grid.
    #[arg(long, default_value_t = 5)]
    pub voltages: usize,
    /// Flight speed U (m/s) of the aerodynamics; default: the file's.
    #[arg(long)]
    pub speed: Option<f64>,
    /// Flapping-axis pitch θa (deg); default: the file's.
    #[arg(long)]
    pub theta_a_deg: Option<f64>,
    /// Aerodynamic configuration ([aero.variants.NAME]); default: the one named like
    /// --variant.
    #[arg(long)]
    pub aero_variant: Option<String>,
    /// Model form: single (or cubic: the cubic single mode, Eq. 11), exact or exact:LINKS
    /// (beside it the geometrically exact wing; cells where the two differ by more than 3%
    /// are marked).
    #[arg(long, default_value = "single")]
    pub model: String,
    /// Output folder (default: the project root found above the working directory); the
    /// four files of --stem there are replaced, together (the run says so).
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Name of the files written into the output folder: STEM.csv (the cells), STEM_jumps.csv
    /// (the folds and jumps per voltage), STEM.svg and STEM.png (the heat map).
    #[arg(long, default_value = "map")]
    pub stem: String,
}

impl Command {
    /// The subcommand's name, as typed.
    pub fn name(&self) -> &'static str {
        match self {
            Command::Structure { .. } => "structure",
            Command::FrequencyResponse { .. } => "frequency-response",
            Command::Aero { .. } => "aero",
            Command::Uvlm { .. } => "uvlm",
            Command::Figures { .. } => "figures",
            Command::Params { .. } => "params",
            Command::Map(_) => "map",
            Command::Design { .. } => "design",
            Command::Sensitivity { .. } => "sensitivity",
        }
    }
}

/// The subcommand named in the raw arguments, for the document of a parse error.
fn named_command(args: &[String]) -> Option<&'static str> {
    const NAMES: [&str; 9] = [
        "uvlm",
        "sensitivity",
        "map",
        "design",
        "structure",
        "frequency-response",
        "aero",
        "figures",
        "params",
    ];
    args.iter()
        .skip(1)
        .find_map(|a| NAMES.iter().copied().find(|n| n == a))
}

fn main() -> ExitCode {
    piezowing::name_program();
    piezowing::install_interrupt_cleanup();
    let args: Vec<String> = std::env::args().collect();
    let json = args.iter().any(|a| a == "--json");
    let cli = match Cli::try_parse_from(&args) {
        Ok(c) => c,
        Err(e) => {
            if !e.use_stderr() {
                let _ = e.print();
                return ExitCode::SUCCESS;
            }
            if json {
                let doc = ErrorDocument::usage(named_command(&args), &e.to_string());
                if let Ok(text) = to_json(&doc) {
                    let _ = piezowing::emit(&text);
                }
            }
            let _ = e.print();
            return ExitCode::from(2);
        }
    };
    let command = cli.command.name();
    match commands::execute(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            if json && !piezowing::document_emitted() {
                if let Ok(text) = to_json(&ErrorDocument::new(Some(command), &e)) {
                    let _ = piezowing::emit(&text);
                }
            }
            piezowing::report_error("piezowing", &e)
        }
    }
}
