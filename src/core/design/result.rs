//! The typed result of a design: its parameters and every number the report, the JSON and
//! `data/beyond.csv` show, with its validity.

use serde::Serialize;

use piezowing_model::validity::Validity;

use super::candidate::DesignParams;
use super::search::SearchSummary;

/// The geometrically exact wing at the design's drive and voltage.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExactConfirmation {
    pub links: usize,
    /// First-harmonic amplitude of the tip's transverse motion (m).
    pub tip_first_harmonic_m: f64,
    /// The largest chord angle atan2(y_tip, x_tip) over the cycle (deg).
    pub chord_angle_deg: f64,
    /// The paper's reading tan β = y_tip/l at the largest tip excursion (deg).
    pub tip_over_length_angle_deg: f64,
    /// The exact wing's angle in the configuration's reading (deg).
    pub flap_angle_deg: f64,
    /// |exact / single-mode − 1| of the angle in the configuration's reading (1).
    pub relative_difference: f64,
    /// Within the model-form tolerance.
    pub confirmed: bool,
}

/// The design's angle at another damping ratio (the damping of the configuration is an
/// assumption).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct AtDamping {
    pub damping_ratio: f64,
    /// The configuration's reading (deg), absent where the model has no steady answer.
    pub flap_angle_deg: Option<f64>,
    pub tip_amplitude_m: Option<f64>,
    /// The verdict of the single-mode model there.
    pub model_holds: Option<bool>,
    /// Why there is no answer, if there is none.
    pub error: Option<String>,
}

/// The aerodynamics of the design at the flight speed of the headline numbers.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignAero {
    /// The `[aero.variants]` entry flown on the design's configuration.
    pub aero_configuration: String,
    pub flight_speed_m_s: f64,
    pub theta_a_deg: f64,
    /// Mean lift of one wing, as the paper reports it (g).
    pub lift_g: f64,
    pub thrust_n: f64,
    /// The weight of a pair of the design's wings with their PZT (g).
    pub pair_weight_g: f64,
    /// Payload of a pair (g): twice the lift minus the pair's weight.
    pub payload_g: f64,
    pub validity: Validity,
}

/// A design evaluated: its parameters, response, limits, confirmation and verdict.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct DesignResult {
    /// The case file the design changes, and the design file that bounds it.
    pub case_file: String,
    pub bounds_file: String,
    pub configuration: String,
    pub params: DesignParams,
    pub damping_ratio: f64,
    pub drive_hz: f64,
    /// The first natural frequency of the design's single-mode model (Hz).
    pub f1_hz: f64,
    /// The peak of the design's frequency response at its voltage, by continuation of the
    /// periodic orbits of Eq. (11) (Hz).
    pub response_peak_hz: f64,
    /// The same peak by multiple scales, Eq. (13) (Hz): what the search used.
    pub response_peak_mms_hz: f64,
    /// The steady tip amplitude at the drive, by the configuration's method (m).
    pub tip_amplitude_m: f64,
    pub flap_angle_tip_over_length_deg: f64,
    pub flap_angle_chord_deg: f64,
    /// The configuration's reading (deg): the one the target is met in.
    pub flap_angle_deg: f64,
    pub target_flap_angle_deg: f64,
    /// V / t_p of the design (V/m).
    pub drive_field_v_m: f64,
    /// fraction × coercive field (V/m).
    pub field_limit_v_m: f64,
    /// The case's own field, its highest voltage over its PZT thickness (V/m).
    pub case_field_v_m: f64,
    /// Wing plus actuator (kg).
    pub mass_kg: f64,
    pub mass_budget_kg: f64,
    pub aero: DesignAero,
    pub exact: Option<ExactConfirmation>,
    /// At half and at twice the configuration's damping ratio.
    pub at_half_damping: AtDamping,
    pub at_double_damping: AtDamping,
    /// Every check: the design's constraints and the single-mode model's validity (and the
    /// exact wing's confirmation, where evaluated).
    pub validity: Validity,
    /// The search that found it (absent for a design evaluated as given).
    pub search: Option<SearchSummary>,
    /// Wall time of the search and evaluation (s), absent for a design evaluated as given.
    pub elapsed_s: Option<f64>,
}
