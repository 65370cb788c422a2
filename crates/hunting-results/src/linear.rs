//! The `result` of a linear job: the linear critical speed (the speed where the largest real
//! part of the eigenvalues at the equilibrium crosses zero), in km/h.

use serde::{Deserialize, Serialize};

/// Klingel's check of a crossing mode (Wickens, *Fundamentals of Rail Vehicle Dynamics*,
/// §2.2): the rigid bogie's kinematic frequency against the mode's. Fields in alphabetical
/// order, as the record held them when this was free JSON.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KinematicCheck {
    /// Linearised conicity ½ dΔr/dy at the equilibrium, -.
    pub equivalent_conicity: f64,
    /// Kinematic (Klingel) frequency of the rigid bogie at the critical speed, Hz.
    pub kinematic_frequency_hz: f64,
    /// The mode's frequency over the kinematic one, -.
    pub ratio: f64,
}

/// Whether the linear search found a crossing.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LinearOutcome {
    /// A crossing at `critical_speed_kmh`.
    Critical,
    /// No crossing up to `search_limit_kmh`.
    StableToLimit,
    /// The crosswind lifts a wheel at `wheel_lift_kmh`, below any crossing: no equilibrium in
    /// contact, so no critical speed (and not a solver failure).
    WheelLift,
}

impl LinearOutcome {
    /// `critical` or `stable_to_limit`.
    pub fn as_str(self) -> &'static str {
        match self {
            LinearOutcome::Critical => "critical",
            LinearOutcome::StableToLimit => "stable_to_limit",
            LinearOutcome::WheelLift => "wheel_lift",
        }
    }
}

/// The `result` object of an ok linear job (docs/results-format.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearRecord {
    /// The linear critical speed, km/h; `None` when stable to the limit.
    pub critical_speed_kmh: Option<f64>,
    /// Crossing found or not.
    pub outcome: LinearOutcome,
    /// Upper end of the speed scan, km/h.
    #[serde(default)]
    pub search_limit_kmh: Option<f64>,
    /// `[stable, unstable]` speeds around the crossing, km/h.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bracket_kmh: Option<[f64; 2]>,
    /// Frequency of the crossing mode, Hz.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency_hz: Option<f64>,
    /// Damping ratio of the crossing mode at the critical speed, - (≈ 0).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub damping_ratio: Option<f64>,
    /// The crossing mode's kind (e.g. `bogie_hunting`), as the dynamics crate names it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mode: Option<String>,
    /// The bodies' shares of the crossing mode's kinetic energy, largest first.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub participation: Vec<BodyShare>,
    /// Klingel's kinematic-frequency check of the crossing mode (diagnostic).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub kinematic: Option<KinematicCheck>,
    /// Largest real part of the eigenvalues at the limit when stable to it, 1/s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub max_real_part_at_limit: Option<f64>,
    /// EN 15302 equivalent conicity of the case's wheel/rail pair at 3 mm amplitude, - (the
    /// stability chart's abscissa; absent for a car without profile contact geometry).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub equivalent_conicity: Option<f64>,
    /// Speed at which the crosswind lifts a wheel, km/h (outcome `wheel_lift`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub wheel_lift_kmh: Option<f64>,
    /// The equilibrium where the analysis linearised: at the critical speed, at the search
    /// limit, or at the last speed before a wheel lift (absent for a car without it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub equilibrium: Option<crate::EquilibriumRecord>,
}

impl LinearRecord {
    /// A crossing at `speed_kmh` with nothing else known (tests, examples).
    pub fn critical(speed_kmh: f64, search_limit_kmh: f64) -> Self {
        Self {
            critical_speed_kmh: Some(speed_kmh),
            outcome: LinearOutcome::Critical,
            search_limit_kmh: Some(search_limit_kmh),
            bracket_kmh: None,
            frequency_hz: None,
            damping_ratio: None,
            mode: None,
            participation: Vec::new(),
            kinematic: None,
            max_real_part_at_limit: None,
            equivalent_conicity: None,
            wheel_lift_kmh: None,
            equilibrium: None,
        }
    }

    /// Stable up to `search_limit_kmh`.
    pub fn stable_to_limit(search_limit_kmh: f64) -> Self {
        Self {
            critical_speed_kmh: None,
            outcome: LinearOutcome::StableToLimit,
            ..Self::critical(0.0, search_limit_kmh)
        }
    }
}

/// One body's share of a mode's kinetic energy.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BodyShare {
    /// The body, e.g. `bogie1`.
    pub body: String,
    /// Its share, 0–1.
    pub share: f64,
}
