//! The `result` of a nonlinear job: the nonlinear critical speed (the lowest speed at which a
//! stable hunting limit cycle survives, over every branch the multi-start search found), in
//! km/h and mm, with the method that gave it and the evidence: the search, the adopted
//! branch, shooting and the cross-check.

use serde::{Deserialize, Serialize};

/// Whether the nonlinear analysis found a fold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NonlinearOutcome {
    /// The lowest fold is at `critical_speed_kmh`.
    Critical,
    /// No limit cycle at the start speed while the linear analysis was stable to its limit.
    StableToLimit,
    /// The cross-check still disagrees after the descents below it (issue 33):
    /// `critical_speed_kmh` is the lower of the fold and the lowest speed at which a
    /// cross-check run kept its cycle, and `unresolved_kmh` gives both.
    Unresolved,
}

impl NonlinearOutcome {
    /// `critical`, `stable_to_limit` or `unresolved`.
    pub fn as_str(self) -> &'static str {
        match self {
            NonlinearOutcome::Critical => "critical",
            NonlinearOutcome::StableToLimit => "stable_to_limit",
            NonlinearOutcome::Unresolved => "unresolved",
        }
    }
}

/// Which method gave the nonlinear critical speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum NonlinearMethod {
    /// Path following: simulations stepped down in speed, bisected at the fold.
    PathFollowing,
    /// Shooting and pseudo-arclength continuation of the periodic orbit to its fold.
    Shooting,
    /// An unresolved job: the lowest speed at which a cross-check run kept its cycle.
    CrossCheck,
    /// A supercritical Hopf bifurcation: the stable cycles begin at the linear critical
    /// speed, the answer (shooting from the Hopf point found no fold and no run kept a cycle
    /// below it; docs/results-format.md).
    Hopf,
}

impl NonlinearMethod {
    /// `path_following`, `shooting`, `cross_check` or `hopf`.
    pub fn as_str(self) -> &'static str {
        match self {
            NonlinearMethod::PathFollowing => "path_following",
            NonlinearMethod::Shooting => "shooting",
            NonlinearMethod::CrossCheck => "cross_check",
            NonlinearMethod::Hopf => "hopf",
        }
    }
}

/// The `result` object of an ok nonlinear job (docs/results-format.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NonlinearRecord {
    /// The nonlinear critical speed, km/h; `None` when stable to the limit.
    pub critical_speed_kmh: Option<f64>,
    /// Fold found or not.
    pub outcome: NonlinearOutcome,
    /// Which method gave `critical_speed_kmh`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method: Option<NonlinearMethod>,
    /// The start speed when stable to the limit, km/h.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub search_limit_kmh: Option<f64>,
    /// Why the outcome is stable to the limit.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub note: Option<String>,
    /// Path following's fold, km/h (also when shooting refined it).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub path_following_kmh: Option<f64>,
    /// True when a run at path following's bracket ended undecided at the time limit and the
    /// amplitude trend decided it: the fold is then less certain than the bracket says.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub decided_by_trend: Option<bool>,
    /// Path following's `[decayed, kept the cycle]` speeds, km/h.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bracket_kmh: Option<[f64; 2]>,
    /// Primary lateral amplitude of the cycle at the fold, mm.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub amplitude_at_fold_mm: Option<f64>,
    /// Frequency of the cycle at the fold, Hz.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub frequency_hz: Option<f64>,
    /// The linear critical speed this analysis started from, km/h.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub linear_critical_speed_kmh: Option<f64>,
    /// The multi-start search in brief.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub search: Option<SearchSummary>,
    /// The adopted branch: the one with the lowest fold.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub branch: Option<AdoptedBranch>,
    /// Shooting on the adopted branch, when it ran and succeeded.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shooting: Option<ShootingSummary>,
    /// Why shooting failed, when it was tried and path following's fold stands.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shooting_error: Option<String>,
    /// The runs at V_n ± the offset from the adopted cycle.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cross_check: Option<CrossCheckRecord>,
    /// Why the cross-check could not run.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cross_check_error: Option<String>,
    /// The descents below a cross-check that kept its cycle where it had to decay, in order
    /// (issue 33); absent when the first cross-check agreed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub descents: Vec<DescentRecord>,
    /// The runs next to the adopted speed: why it is where it is.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub bounds: Option<FoldBoundsRecord>,
    /// When unresolved: `[lowest speed at which a cross-check kept its cycle, fold]`, km/h.
    /// The first is `null` when no cross-check run kept its cycle (the run above the fold
    /// decayed); the second, the fold, is always a number.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unresolved_kmh: Option<[Option<f64>; 2]>,
    /// EN 15302 equivalent conicity of the case's wheel/rail pair at 3 mm amplitude, - (the
    /// stability chart's abscissa; absent for a car without profile contact geometry).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub equivalent_conicity: Option<f64>,
    /// The equilibrium at the nonlinear critical speed (or at the search's start speed when
    /// there is none), absent for a car without it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub equilibrium: Option<crate::EquilibriumRecord>,
    /// The guiding forces of every stable cycle found, against EN 14363's limits (absent for a
    /// car whose wheel forces are not modelled, the Cooperrider car).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cycle_safety: Option<CycleSafety>,
}

/// The safety of the stable cycles of one nonlinear job: ΣY and bogie-frame acceleration rms
/// on each cycle (band-passed at its frequency ± 2 Hz, on perfect track) against the EN 14363
/// limits, summarised as the lowest speed at which a cycle exceeds them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CycleSafety {
    /// Stable cycles assessed (every branch, every descent).
    pub cycles: usize,
    /// Cycles whose forces could not be computed.
    #[serde(default)]
    pub failed: usize,
    /// The (ΣY)rms limit of the car, kN.
    pub sum_y_limit_kn: f64,
    /// Lowest speed at which a stable cycle's ΣY rms exceeds the limit, km/h; `null`: no
    /// cycle found does.
    pub sum_y_exceeded_kmh: Option<f64>,
    /// The largest ΣY ratio over the cycles and the speed of its cycle, km/h.
    pub max_sum_y_ratio: Option<f64>,
    pub max_sum_y_ratio_kmh: Option<f64>,
    /// Lowest speed at which a stable cycle's frame acceleration exceeds its limit, km/h.
    pub frame_exceeded_kmh: Option<f64>,
    /// The largest frame-acceleration ratio over the cycles.
    pub max_frame_ratio: Option<f64>,
}

/// One descent below a disagreeing cross-check.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DescentRecord {
    /// Speed of the cross-check run that kept its cycle, where the descent started, km/h.
    pub from_kmh: f64,
    /// The nonlinear critical speed it went below, km/h.
    pub below_kmh: f64,
    /// The descent's fold, km/h (`None`: the cycle decayed when classified in full, or
    /// held to the lowest speed, or a run failed: `outcome` says which).
    pub fold_kmh: Option<f64>,
    /// Which method gave `fold_kmh`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub method: Option<NonlinearMethod>,
    /// How its path following ended (`critical`, `no_limit_cycle`, `cycle_below_range`,
    /// `failed`).
    pub outcome: String,
    /// Why shooting on it failed, when it was tried.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shooting_error: Option<String>,
    /// The cross-check at its fold.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub cross_check: Option<CrossCheckRecord>,
}

/// The runs next to the adopted speed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct FoldBoundsRecord {
    /// The highest speed at or below it at which a run decayed, km/h.
    pub decayed_kmh: Option<f64>,
    /// That run's kind (`path_following`, `cross_check`).
    pub decayed_by: Option<String>,
    /// The lowest speed at or above it at which a run kept a settled cycle, km/h.
    pub cycle_kmh: Option<f64>,
    /// That run's kind (`path_following`, `shooting`, `cross_check`).
    pub cycle_by: Option<String>,
}

impl NonlinearRecord {
    /// A fold at `speed_kmh` found by `method`, nothing else known (tests, examples).
    pub fn critical(speed_kmh: f64, method: NonlinearMethod) -> Self {
        Self {
            critical_speed_kmh: Some(speed_kmh),
            outcome: NonlinearOutcome::Critical,
            method: Some(method),
            search_limit_kmh: None,
            note: None,
            path_following_kmh: None,
            decided_by_trend: None,
            bracket_kmh: None,
            amplitude_at_fold_mm: None,
            frequency_hz: None,
            linear_critical_speed_kmh: None,
            search: None,
            branch: None,
            shooting: None,
            shooting_error: None,
            cross_check: None,
            cross_check_error: None,
            descents: Vec::new(),
            bounds: None,
            unresolved_kmh: None,
            equivalent_conicity: None,
            equilibrium: None,
            cycle_safety: None,
        }
    }
}

/// The multi-start search: its start speeds, its runs by how they ended, its branches.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchSummary {
    /// Start speeds of the brute-force runs, km/h.
    pub start_speeds_kmh: Vec<f64>,
    /// Brute-force runs made.
    pub runs: usize,
    /// Runs that ended on a sustained oscillation.
    pub cycles: usize,
    /// Runs that decayed to the equilibrium.
    pub decayed: usize,
    /// Runs that derailed.
    pub derailed: usize,
    /// Runs that failed otherwise.
    pub failed: usize,
    /// Every branch followed down in speed.
    pub branches: Vec<SearchBranch>,
    /// Index of the adopted branch in `branches`.
    pub adopted: Option<usize>,
}

/// How path following along one branch ended, in SI units (m/s, m, Hz), as the dynamics
/// crate's `nonlinear::Outcome` reports it; tagged by `kind`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum BranchOutcome {
    /// The cycle folds inside the range.
    Critical {
        /// Primary amplitude of the cycle at the lowest speed that kept it, m.
        amplitude: f64,
        /// [highest speed that decayed, lowest that kept the cycle], m/s.
        bracket: [f64; 2],
        /// Whether an end of the bracket was decided by the end-of-time trend rule.
        by_trend: bool,
        /// Frequency of that cycle, Hz.
        frequency: Option<f64>,
        /// The fold, m/s (the bracket's middle).
        parameter: f64,
    },
    /// No limit cycle at the start speed.
    NoLimitCycle {
        /// The start speed, m/s.
        start_parameter: f64,
    },
    /// The cycle held to the lowest speed of the range.
    CycleBelowRange {
        /// The lowest speed tried, m/s.
        lowest_parameter: f64,
    },
    /// A run failed (a derailment or a solver error).
    Failed {
        /// The error, with its numbers.
        error: String,
        /// Speed of the failed run, m/s.
        parameter: f64,
    },
}

/// Where and why a run derailed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct DerailmentRecord {
    /// The criterion that fired.
    pub criterion: String,
    /// The model's message with its numbers.
    pub detail: String,
    /// Speed of the run, m/s.
    pub parameter: f64,
    /// Time of the derailment in the run, s.
    pub time: f64,
}

/// One branch of the search, in brief.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchBranch {
    /// Start pattern of its brute-force run (e.g. `in_phase+`).
    pub pattern: String,
    /// Speed of that run, km/h.
    pub start_kmh: f64,
    /// Start amplitude of that run, mm.
    pub start_amplitude_mm: f64,
    /// Amplitude of the cycle that run settled on, mm.
    pub cycle_amplitude_mm: f64,
    /// The branch's fold, km/h (`None`: it joined another or held to the end of the range).
    pub fold_kmh: Option<f64>,
    /// The branch it merged into.
    pub joins: Option<usize>,
    /// How its path following ended (SI units, as the dynamics crate reports it).
    pub outcome: BranchOutcome,
    /// Primary amplitude of its lowest cycle, mm.
    pub amplitude_at_fold_mm: Option<f64>,
    /// Whether its lowest cycle touched a flange.
    pub flange_contact: Option<bool>,
}

/// The adopted branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AdoptedBranch {
    /// Index in the search's branches.
    pub index: usize,
    /// Start pattern.
    pub pattern: String,
    /// Start speed, km/h.
    pub start_kmh: f64,
    /// Start amplitude, mm.
    pub start_amplitude_mm: f64,
    /// Primary amplitude of its lowest cycle, mm.
    pub amplitude_at_fold_mm: Option<f64>,
    /// Whether its lowest cycle touched a flange.
    pub flange_contact: Option<bool>,
}

/// Shooting on the adopted branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShootingSummary {
    /// The fold by shooting, km/h.
    pub fold_kmh: Option<f64>,
    /// Primary amplitude at the fold, mm.
    pub amplitude_at_fold_mm: Option<f64>,
    /// Orbits computed.
    pub points: usize,
    /// How the continuation ended (e.g. `past_fold`).
    pub end: String,
    /// Every start tried; the lowest valid fold over them is adopted.
    pub candidates: Vec<ShootingCandidateRecord>,
}

/// One start of shooting.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShootingCandidateRecord {
    /// `hopf`, `settled_cycle` or `highest_cycle`.
    pub start: String,
    /// Speed of the start, km/h.
    pub start_kmh: f64,
    /// Its fold, km/h.
    pub fold_kmh: Option<f64>,
    /// How its continuation ended.
    pub end: Option<String>,
    /// Why it failed.
    pub error: Option<String>,
}

/// The cross-check: runs just above and below V_n from the adopted cycle.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CrossCheckRecord {
    /// The run above V_n (expected to keep oscillating).
    pub above: CheckRun,
    /// The run below V_n (expected to decay).
    pub below: CheckRun,
    /// Both went as expected.
    pub agrees: bool,
}

/// One cross-check run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckRun {
    /// Its speed, km/h.
    pub speed_kmh: f64,
    /// Amplitude over its first window, mm.
    pub first_amplitude_mm: f64,
    /// Amplitude over its last window, mm.
    pub last_amplitude_mm: f64,
    /// Whether it kept oscillating.
    pub oscillating: bool,
    /// Its derailment event, if it derailed.
    pub derailment: Option<DerailmentRecord>,
}
