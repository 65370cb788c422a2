//! The per-job detail files (`detail/<job_id>.json`): root locus and bifurcation data.

use std::collections::BTreeMap;
use std::path::Path;

use serde::Deserialize;

use crate::ReportError;
use crate::results::read_json;

/// Eigenvalues at each speed (the root locus) of a linear job.
#[derive(Debug, Clone, Deserialize)]
pub struct RootLocus {
    /// Running speeds in km/h.
    pub speeds_kmh: Vec<f64>,
    /// At each speed, every eigenvalue as `[re, im]` in 1/s.
    pub eigenvalues: Vec<Vec<[f64; 2]>>,
}

/// The largest real part of the eigenvalues against speed (seed Fig. 2).
#[derive(Debug, Clone, Deserialize)]
pub struct MaxRealPart {
    /// Running speeds in km/h.
    pub speeds_kmh: Vec<f64>,
    /// Largest real part in 1/s at each speed.
    pub values: Vec<f64>,
}

/// Detail of a linear job.
#[derive(Debug, Clone, Deserialize)]
pub struct LinearDetail {
    #[serde(default)]
    pub root_locus: Option<RootLocus>,
    #[serde(default)]
    pub max_real_part: Option<MaxRealPart>,
    /// The tracked hunting eigenvalue `[re, im]` (1/s) at each root-locus speed.
    #[serde(default)]
    pub hunting: Option<Vec<[f64; 2]>>,
}

/// Whether the motion at a bifurcation point settled on a limit cycle or decayed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BranchState {
    LimitCycle,
    Decayed,
}

/// One point of the bifurcation diagram (seed Fig. 3).
#[derive(Debug, Clone, Deserialize)]
pub struct BifurcationPoint {
    /// Running speed in km/h.
    pub speed_kmh: f64,
    /// Lateral limit-cycle amplitude of each body in m.
    pub amplitudes_m: BTreeMap<String, f64>,
    /// Limit-cycle frequency in Hz.
    #[serde(default)]
    pub frequency_hz: Option<f64>,
    #[serde(default)]
    pub flange_contact: bool,
    pub state: BranchState,
    /// The run ended undecided at the time limit and the amplitude trend decided it.
    #[serde(default)]
    pub decided_by_trend: bool,
}

/// One periodic orbit of the shooting continuation (in continuation order: the
/// stable branch first, then past the fold the unstable one).
#[derive(Debug, Clone, Deserialize)]
pub struct ShootingOrbit {
    /// Running speed in km/h.
    pub speed_kmh: f64,
    /// Lateral amplitude of each body in m.
    pub amplitudes_m: BTreeMap<String, f64>,
    #[serde(default)]
    pub frequency_hz: Option<f64>,
    /// Largest modulus of the nontrivial Floquet multipliers.
    #[serde(default)]
    pub max_multiplier: Option<f64>,
    pub stable: bool,
}

/// Detail of a nonlinear job.
#[derive(Debug, Clone, Deserialize)]
pub struct NonlinearDetail {
    pub bifurcation: Vec<BifurcationPoint>,
    /// The branch of periodic orbits by shooting, when the fold was refined by it.
    #[serde(default)]
    pub shooting_branch: Vec<ShootingOrbit>,
    /// The fold by shooting in km/h.
    #[serde(default)]
    pub shooting_fold_kmh: Option<f64>,
    /// The linear critical speed in km/h, when the runner knows it.
    #[serde(default)]
    pub linear_critical_speed_kmh: Option<f64>,
}

/// Reads a linear detail file.
pub fn read_linear(path: &Path) -> Result<LinearDetail, ReportError> {
    read_json(path, "a linear detail record (docs/results-format.md)")
}

/// Reads a nonlinear detail file.
pub fn read_nonlinear(path: &Path) -> Result<NonlinearDetail, ReportError> {
    read_json(path, "a nonlinear detail record (docs/results-format.md)")
}
