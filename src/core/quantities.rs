//! The numbers the replication reports, as typed keys: each headline quantity has one
//! spelling (the `quantity` column of `data/headline.csv`, the keys of `paper_targets.toml`)
//! and one unit, made and parsed here only.

use std::fmt;

/// A voltage in a key, in whole volts (`90V`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Volts(pub i64);

impl Volts {
    /// The key voltage of an amplitude in V (rounded to whole volts, as the keys are).
    pub fn of(voltage_v: f64) -> Self {
        Volts(voltage_v.round() as i64)
    }
    pub fn value(self) -> f64 {
        self.0 as f64
    }
}

/// A decimal number in a key with one decimal at most (`6.2`, `7.8`, `12`), held in tenths.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Tenths(pub i64);

impl Tenths {
    pub fn of(x: f64) -> Self {
        Tenths((x * 10.0).round() as i64)
    }
    pub fn value(self) -> f64 {
        self.0 as f64 / 10.0
    }
}

impl fmt::Display for Tenths {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0 % 10 == 0 {
            write!(f, "{}", self.0 / 10)
        } else {
            write!(f, "{}.{}", self.0 / 10, (self.0 % 10).abs())
        }
    }
}

/// Every headline quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Quantity {
    /// First natural frequency of the single-mode model (Hz).
    FirstNaturalFrequency,
    /// Steady tip amplitude at 41 Hz (mm).
    TipAmplitude(Volts),
    /// Flapping angle of the configured reading (deg).
    FlapAngle(Volts),
    /// Mean lift at the flight speed and selected θ_a, as the paper reports it (g).
    Lift(Volts, Tenths),
    /// Mean thrust at the flight speed and selected θ_a (N).
    Thrust(Volts, Tenths),
    /// Payload of a pair (g).
    Payload(Volts, Tenths),
    /// θ_a of the lift maximum (deg).
    ThetaAtMaxLift(Volts),
    /// Thrust at the paper's check angle (N).
    ThrustAtAngle(Tenths, Volts),
    /// Flight speed of the lift maximum (m/s).
    SpeedAtMaxLift(Volts),
    /// Upper fold (saddle-node) frequency of Eq. (11), by continuation (Hz).
    UpperFoldFrequency(Volts),
    /// Lower fold frequency of Eq. (11), by continuation (Hz).
    LowerFoldFrequency(Volts),
    /// Jump frequency of an upward slow sweep of Eq. (11) (Hz).
    JumpUpFrequency(Volts),
    /// Jump frequency of a downward slow sweep of Eq. (11) (Hz).
    JumpDownFrequency(Volts),
    /// Tip amplitude of the geometrically exact wing (mm).
    TipAmplitudeExact(Volts),
    /// The paper's flapping-angle reading applied to the exact wing (deg).
    FlapAngleExact(Volts),
    /// Largest true chord angle of the exact wing over the cycle (deg).
    ChordAngleExact(Volts),
    /// Tip amplitude of the converged N-mode Galerkin model (mm).
    TipAmplitudeModes(Volts),
    /// The exact wing's damping ratio fitted to the configuration's calibration target (1).
    DampingExactCalibrated,
    /// Tip amplitude of the exact wing at that damping (mm).
    TipAmplitudeExactCalibrated(Volts),
    /// The paper's flapping-angle reading of the exact wing at that damping (deg).
    FlapAngleExactCalibrated(Volts),
    /// Largest true chord angle of the exact wing at that damping (deg).
    ChordAngleExactCalibrated(Volts),
    /// A number of the design search (issue 17).
    Design(DesignQuantity),
    /// Mean lift of one designed wing at a flight speed (g).
    DesignLift(Tenths),
    /// Payload of a pair of designed wings at a flight speed (g).
    DesignPayload(Tenths),
    /// A number of the vortex-lattice wing pair (issue 30).
    Uvlm(UvlmQuantity),
    /// The air's equivalent damping ratio at the single mode's tip (DeLaurier's input power
    /// over M ω_n ω² a², issue 30) (1).
    AirDamping(Volts),
    /// Tip amplitude of the single mode with the air's damping added to the structural
    /// one, at their fixed point (mm).
    TipAmplitudeCoupled(Volts),
    /// The structural damping ratio that, with the air's, gives the configuration's own
    /// tip (its ζ less the air's; none where the air alone damps more) (1).
    StructuralDampingWithAir(Volts),
    /// The vortex-lattice pair's mean lift with each wing bending in its single mode at the
    /// configuration's tip (g).
    UvlmFlexibleLift(Volts),
    /// Its mean thrust, inviscid (N).
    UvlmFlexibleThrust(Volts),
    /// The air's equivalent damping ratio of the single mode from the lattice's work on the
    /// bending wing (1).
    UvlmAirDamping(Volts),
    /// The single mode's tip with the lattice's air damping added to the structural one, at
    /// their fixed point (mm).
    UvlmTipCoupled(Volts),
    /// The vortex-lattice pair's mean lift with each wing moving as the geometrically exact
    /// wing's chain does over its steady cycle (g).
    UvlmExactLift(Volts),
    /// Its mean thrust, inviscid (N).
    UvlmExactThrust(Volts),
    /// The vortex-lattice pair's mean lift with each wing moving as the converged N-mode
    /// model's steady cycle (g).
    UvlmModesLift(Volts),
    /// Its mean thrust, inviscid (N).
    UvlmModesThrust(Volts),
}

piezowing_model::choice! {
    /// The numbers of the vortex-lattice pair (`uvlm_*` rows of `data/beyond.csv`), the unit
    /// in the key: the pair at 6.2 m/s and θa = 7°, inviscid, cycle-averaged.
    pub enum UvlmQuantity {
        SteadyLift = "uvlm_steady_lift_7deg_g" => "the pair's lift without flapping",
        Rigid31Lift = "uvlm_rigid_31deg_lift_g" => "the pair's mean lift, rigid flapping of 31 deg amplitude at the drive frequency",
        Rigid31Thrust = "uvlm_rigid_31deg_thrust_n" => "the pair's mean thrust, rigid flapping of 31 deg amplitude at the drive frequency",
        Rigid34Lift = "uvlm_rigid_34deg_lift_g" => "the pair's mean lift, rigid flapping of 34 deg amplitude at the drive frequency",
        Rigid34Thrust = "uvlm_rigid_34deg_thrust_n" => "the pair's mean thrust, rigid flapping of 34 deg amplitude at the drive frequency",
    }
}

impl UvlmQuantity {
    /// The unit of its value.
    pub fn unit(self) -> &'static str {
        match self {
            UvlmQuantity::Rigid31Thrust | UvlmQuantity::Rigid34Thrust => "N",
            _ => "g",
        }
    }
}

piezowing_model::choice! {
    /// The numbers of the design search (`design_*` rows of `data/beyond.csv`), the unit in
    /// the key.
    pub enum DesignQuantity {
        FlapAngle = "design_flap_angle_deg" => "the design's flapping angle in its configuration's reading",
        PatchLength = "design_patch_length_mm" => "the design's PZT patch length",
        PiezoThickness = "design_piezo_thickness_um" => "the design's PZT thickness",
        SubstrateThickness = "design_substrate_thickness_um" => "the design's substrate (wing) thickness",
        WingLength = "design_wing_length_mm" => "the design's wing length",
        Width = "design_width_mm" => "the design's wing and patch width",
        Voltage = "design_voltage_v" => "the design's drive voltage amplitude",
        DriveField = "design_drive_field_v_per_um" => "the design's drive field V/t_p",
        FieldLimit = "design_field_limit_v_per_um" => "the field limit of the design file",
        CaseDriveField = "design_case_drive_field_v_per_um" => "the case file's own drive field, its highest voltage over its PZT thickness",
        FirstNatural = "design_f1_hz" => "the design's first natural frequency",
        DriveFrequency = "design_drive_frequency_hz" => "the drive frequency the design is made for",
        ResponsePeak = "design_response_peak_hz" => "the peak of the design's frequency response at its voltage",
        Mass = "design_mass_g" => "the designed wing with its actuator",
        MassBudget = "design_mass_budget_g" => "the mass budget of the design file",
        FlapAngleExact = "design_flap_angle_exact_deg" => "the exact wing's flapping angle at the design",
        FlapAngleHalfDamping = "design_flap_angle_half_damping_deg" => "the design's flapping angle at half the damping ratio",
        FlapAngleDoubleDamping = "design_flap_angle_double_damping_deg" => "the design's flapping angle at twice the damping ratio",
        StartsAgreeing = "design_starts_agreeing" => "local searches whose answer agrees with the best",
        NoDesign = "design_none" => "no design exists within the bounds (failed_checks names what binds)",
        BestFlapAngle = "design_best_flap_angle_deg" => "the largest flapping angle reachable within the bounds",
    }
}

impl DesignQuantity {
    /// The unit of its value.
    pub fn unit(self) -> &'static str {
        use DesignQuantity::*;
        match self {
            FlapAngle
            | FlapAngleExact
            | FlapAngleHalfDamping
            | FlapAngleDoubleDamping
            | BestFlapAngle => "deg",
            Voltage => "V",
            PatchLength | WingLength | Width => "mm",
            PiezoThickness | SubstrateThickness => "um",
            DriveField | FieldLimit | CaseDriveField => "V/um",
            FirstNatural | DriveFrequency | ResponsePeak => "Hz",
            Mass | MassBudget => "g",
            StartsAgreeing | NoDesign => "1",
        }
    }
}

/// A quantity made from a voltage.
type OneVoltage = fn(Volts) -> Quantity;
/// A quantity made from a voltage and a speed.
type AtSpeed = fn(Volts, Tenths) -> Quantity;

impl Quantity {
    /// The key (`tip_amplitude_90V`, `lift_120V_6.2mps`, `thrust_at_7.8deg_60V`).
    pub fn key(&self) -> String {
        use Quantity::*;
        match *self {
            FirstNaturalFrequency => "f1".into(),
            TipAmplitude(v) => format!("tip_amplitude_{}V", v.0),
            FlapAngle(v) => format!("flap_angle_{}V", v.0),
            Lift(v, u) => format!("lift_{}V_{u}mps", v.0),
            Thrust(v, u) => format!("thrust_{}V_{u}mps", v.0),
            Payload(v, u) => format!("payload_{}V_{u}mps", v.0),
            ThetaAtMaxLift(v) => format!("theta_a_at_max_lift_{}V", v.0),
            ThrustAtAngle(a, v) => format!("thrust_at_{a}deg_{}V", v.0),
            SpeedAtMaxLift(v) => format!("speed_at_max_lift_{}V", v.0),
            UpperFoldFrequency(v) => format!("upper_fold_frequency_{}V", v.0),
            LowerFoldFrequency(v) => format!("lower_fold_frequency_{}V", v.0),
            JumpUpFrequency(v) => format!("jump_up_frequency_{}V", v.0),
            JumpDownFrequency(v) => format!("jump_down_frequency_{}V", v.0),
            TipAmplitudeExact(v) => format!("tip_amplitude_{}V_exact", v.0),
            FlapAngleExact(v) => format!("flap_angle_{}V_exact", v.0),
            ChordAngleExact(v) => format!("chord_angle_{}V_exact", v.0),
            TipAmplitudeModes(v) => format!("tip_amplitude_{}V_modes", v.0),
            DampingExactCalibrated => "damping_ratio_exact_calibrated".into(),
            TipAmplitudeExactCalibrated(v) => format!("tip_amplitude_{}V_exact_calibrated", v.0),
            FlapAngleExactCalibrated(v) => format!("flap_angle_{}V_exact_calibrated", v.0),
            ChordAngleExactCalibrated(v) => format!("chord_angle_{}V_exact_calibrated", v.0),
            Design(d) => piezowing_model::choice::Choice::spelling(d).into(),
            Uvlm(d) => piezowing_model::choice::Choice::spelling(d).into(),
            DesignLift(u) => format!("design_lift_{u}mps_g"),
            AirDamping(v) => format!("air_damping_ratio_{}V", v.0),
            TipAmplitudeCoupled(v) => format!("tip_amplitude_{}V_coupled", v.0),
            StructuralDampingWithAir(v) => format!("structural_damping_ratio_with_air_{}V", v.0),
            UvlmFlexibleLift(v) => format!("uvlm_flexible_{}V_lift_g", v.0),
            UvlmFlexibleThrust(v) => format!("uvlm_flexible_{}V_thrust_n", v.0),
            UvlmAirDamping(v) => format!("uvlm_air_damping_ratio_{}V", v.0),
            UvlmTipCoupled(v) => format!("uvlm_tip_amplitude_{}V_coupled", v.0),
            UvlmExactLift(v) => format!("uvlm_exact_{}V_lift_g", v.0),
            UvlmExactThrust(v) => format!("uvlm_exact_{}V_thrust_n", v.0),
            UvlmModesLift(v) => format!("uvlm_modes_{}V_lift_g", v.0),
            UvlmModesThrust(v) => format!("uvlm_modes_{}V_thrust_n", v.0),
            DesignPayload(u) => format!("design_payload_{u}mps_g"),
        }
    }

    /// The quantity in words, for prose ("tip amplitude at 120 V"); the key where no words
    /// are given.
    pub fn describe(&self) -> String {
        use Quantity::*;
        match *self {
            TipAmplitude(v) => format!("tip amplitude at {} V", v.0),
            FlapAngle(v) => format!("flapping angle at {} V", v.0),
            Lift(v, u) => format!("lift at {} V and {u} m/s", v.0),
            Thrust(v, u) => format!("thrust at {} V and {u} m/s", v.0),
            Payload(v, u) => format!("payload at {} V and {u} m/s", v.0),
            ThetaAtMaxLift(v) => format!("pitch of maximum lift at {} V", v.0),
            ThrustAtAngle(a, v) => format!("thrust at {a}° and {} V", v.0),
            SpeedAtMaxLift(v) => format!("speed of maximum lift at {} V", v.0),
            q => q.key(),
        }
    }

    /// The claim of the paper a quantity belongs to, for counting each claim once: the signs
    /// of the thrust at the check angle at every voltage are one sentence of the paper
    /// (`thrust_at_7.8deg`); every other quantity is its own claim (its key).
    pub fn claim(&self) -> String {
        match *self {
            Quantity::ThrustAtAngle(a, _) => format!("thrust_at_{a}deg"),
            q => q.key(),
        }
    }

    /// The unit of its value.
    pub fn unit(&self) -> &'static str {
        use Quantity::*;
        match self {
            FirstNaturalFrequency
            | UpperFoldFrequency(_)
            | LowerFoldFrequency(_)
            | JumpUpFrequency(_)
            | JumpDownFrequency(_) => "Hz",
            TipAmplitude(_)
            | TipAmplitudeExact(_)
            | TipAmplitudeModes(_)
            | TipAmplitudeExactCalibrated(_)
            | TipAmplitudeCoupled(_)
            | UvlmTipCoupled(_) => "mm",
            FlapAngle(_)
            | ThetaAtMaxLift(_)
            | FlapAngleExact(_)
            | ChordAngleExact(_)
            | FlapAngleExactCalibrated(_)
            | ChordAngleExactCalibrated(_) => "deg",
            DampingExactCalibrated
            | AirDamping(_)
            | StructuralDampingWithAir(_)
            | UvlmAirDamping(_) => "1",
            Lift(..) | Payload(..) | UvlmFlexibleLift(_) | UvlmExactLift(_) | UvlmModesLift(_) => {
                "g"
            }
            Thrust(..)
            | ThrustAtAngle(..)
            | UvlmFlexibleThrust(_)
            | UvlmExactThrust(_)
            | UvlmModesThrust(_) => "N",
            SpeedAtMaxLift(_) => "m/s",
            Design(d) => d.unit(),
            Uvlm(d) => d.unit(),
            DesignLift(_) | DesignPayload(_) => "g",
        }
    }

    /// Whether the quantity is the location of a maximum over a sweep (which may lie at the
    /// sweep's end, and then is no maximum).
    pub fn is_location_of_maximum(&self) -> bool {
        matches!(
            self,
            Quantity::ThetaAtMaxLift(_) | Quantity::SpeedAtMaxLift(_)
        )
    }

    /// Parse a key; `None` if it is not one of the forms above.
    pub fn parse(key: &str) -> Option<Self> {
        use Quantity::*;
        if key == "f1" {
            return Some(FirstNaturalFrequency);
        }
        if key == "damping_ratio_exact_calibrated" {
            return Some(DampingExactCalibrated);
        }
        if let Some(d) = <UvlmQuantity as piezowing_model::choice::Choice>::from_spelling(key) {
            return Some(Uvlm(d));
        }
        if let Some(d) = <DesignQuantity as piezowing_model::choice::Choice>::from_spelling(key) {
            return Some(Design(d));
        }
        let volts = |s: &str| -> Option<Volts> { s.strip_suffix('V')?.parse().ok().map(Volts) };
        let tenths = |s: &str| -> Option<Tenths> {
            let x: f64 = s.parse().ok()?;
            let t = Tenths::of(x);
            (t.to_string() == s).then_some(t)
        };
        let speed = |s: &str| tenths(s.strip_suffix("mps")?);
        let suffixed = [
            (
                "_exact",
                TipAmplitudeExact as fn(Volts) -> Quantity,
                "tip_amplitude_",
            ),
            ("_exact", FlapAngleExact, "flap_angle_"),
            ("_exact", ChordAngleExact, "chord_angle_"),
            (
                "_exact_calibrated",
                TipAmplitudeExactCalibrated,
                "tip_amplitude_",
            ),
            ("_exact_calibrated", FlapAngleExactCalibrated, "flap_angle_"),
            (
                "_exact_calibrated",
                ChordAngleExactCalibrated,
                "chord_angle_",
            ),
            ("_modes", TipAmplitudeModes, "tip_amplitude_"),
            ("_coupled", TipAmplitudeCoupled, "tip_amplitude_"),
            ("_lift_g", UvlmFlexibleLift, "uvlm_flexible_"),
            ("_thrust_n", UvlmFlexibleThrust, "uvlm_flexible_"),
            ("_coupled", UvlmTipCoupled, "uvlm_tip_amplitude_"),
            ("_lift_g", UvlmExactLift, "uvlm_exact_"),
            ("_thrust_n", UvlmExactThrust, "uvlm_exact_"),
            ("_lift_g", UvlmModesLift, "uvlm_modes_"),
            ("_thrust_n", UvlmModesThrust, "uvlm_modes_"),
        ];
        for (suffix, make, prefix) in suffixed {
            if let Some(v) = key
                .strip_prefix(prefix)
                .and_then(|r| r.strip_suffix(suffix))
                .and_then(volts)
            {
                return Some(make(v));
            }
        }
        let one_voltage: [(&str, OneVoltage); 11] = [
            ("air_damping_ratio_", AirDamping),
            ("uvlm_air_damping_ratio_", UvlmAirDamping),
            (
                "structural_damping_ratio_with_air_",
                StructuralDampingWithAir,
            ),
            ("tip_amplitude_", TipAmplitude),
            ("flap_angle_", FlapAngle),
            ("theta_a_at_max_lift_", ThetaAtMaxLift),
            ("speed_at_max_lift_", SpeedAtMaxLift),
            ("upper_fold_frequency_", UpperFoldFrequency),
            ("lower_fold_frequency_", LowerFoldFrequency),
            ("jump_up_frequency_", JumpUpFrequency),
            ("jump_down_frequency_", JumpDownFrequency),
        ];
        for (prefix, make) in one_voltage {
            if let Some(v) = key.strip_prefix(prefix).and_then(volts) {
                return Some(make(v));
            }
        }
        let at_speed: [(&str, AtSpeed); 3] =
            [("lift_", Lift), ("thrust_", Thrust), ("payload_", Payload)];
        for (prefix, make) in at_speed {
            if let Some((v, u)) = key.strip_prefix(prefix).and_then(|r| r.split_once('_')) {
                if let (Some(v), Some(u)) = (volts(v), speed(u)) {
                    return Some(make(v, u));
                }
            }
        }
        for (prefix, make) in [
            ("design_lift_", DesignLift as fn(Tenths) -> Quantity),
            ("design_payload_", DesignPayload),
        ] {
            if let Some(u) = key
                .strip_prefix(prefix)
                .and_then(|r| r.strip_suffix("_g"))
                .and_then(speed)
            {
                return Some(make(u));
            }
        }
        if let Some((a, v)) = key
            .strip_prefix("thrust_at_")
            .and_then(|r| r.split_once("deg_"))
        {
            if let (Some(a), Some(v)) = (tenths(a), volts(v)) {
                return Some(ThrustAtAngle(a, v));
            }
        }
        None
    }
}

impl serde::Serialize for Quantity {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(&self.key())
    }
}

impl fmt::Display for Quantity {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.key())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_key_round_trips() {
        let v = Volts(120);
        let u = Tenths::of(6.2);
        let all = [
            Quantity::FirstNaturalFrequency,
            Quantity::TipAmplitude(v),
            Quantity::FlapAngle(v),
            Quantity::Lift(v, u),
            Quantity::Thrust(v, u),
            Quantity::Payload(v, u),
            Quantity::ThetaAtMaxLift(v),
            Quantity::ThrustAtAngle(Tenths::of(7.8), Volts(60)),
            Quantity::SpeedAtMaxLift(v),
            Quantity::UpperFoldFrequency(v),
            Quantity::LowerFoldFrequency(v),
            Quantity::JumpUpFrequency(v),
            Quantity::JumpDownFrequency(v),
            Quantity::TipAmplitudeExact(v),
            Quantity::FlapAngleExact(v),
            Quantity::ChordAngleExact(v),
            Quantity::TipAmplitudeModes(Volts(90)),
            Quantity::DampingExactCalibrated,
            Quantity::TipAmplitudeExactCalibrated(v),
            Quantity::FlapAngleExactCalibrated(v),
            Quantity::ChordAngleExactCalibrated(v),
            Quantity::DesignLift(u),
            Quantity::DesignPayload(u),
            Quantity::AirDamping(v),
            Quantity::TipAmplitudeCoupled(v),
            Quantity::StructuralDampingWithAir(v),
            Quantity::UvlmFlexibleLift(Volts(90)),
            Quantity::UvlmFlexibleThrust(v),
            Quantity::UvlmAirDamping(v),
            Quantity::UvlmTipCoupled(Volts(90)),
            Quantity::UvlmExactLift(Volts(90)),
            Quantity::UvlmExactThrust(v),
            Quantity::UvlmModesLift(v),
            Quantity::UvlmModesThrust(Volts(90)),
        ];
        let design = <DesignQuantity as piezowing_model::choice::Choice>::ALL
            .iter()
            .map(|d| Quantity::Design(*d));
        let uvlm = <UvlmQuantity as piezowing_model::choice::Choice>::ALL
            .iter()
            .map(|d| Quantity::Uvlm(*d));
        let all: Vec<Quantity> = all.into_iter().chain(design).chain(uvlm).collect();
        for q in all {
            assert_eq!(Quantity::parse(&q.key()), Some(q), "{}", q.key());
        }
        assert_eq!(Quantity::Lift(v, u).key(), "lift_120V_6.2mps");
        assert_eq!(
            Quantity::ThrustAtAngle(Tenths::of(7.8), Volts(60)).key(),
            "thrust_at_7.8deg_60V"
        );
        assert_eq!(Quantity::Lift(v, Tenths::of(12.0)).key(), "lift_120V_12mps");
        assert_eq!(Quantity::DesignLift(u).key(), "design_lift_6.2mps_g");
        for bad in [
            "tip_amplitude_90",
            "lift_90V_6.25mps",
            "nonsense",
            "thrust_at_7.8deg_V",
        ] {
            assert_eq!(Quantity::parse(bad), None, "{bad}");
        }
    }
}
