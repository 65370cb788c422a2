//! The per-job detail files (`detail/<job_id>.json`): the root locus of a linear job and the
//! bifurcation data of a nonlinear one, in km/h, m and Hz.
//!
//! A nonlinear detail holds the adopted branch's points (`bifurcation`), and, from the
//! multi-start search, every branch of stable cycles it followed (`branches`) and every
//! brute-force run (`attractors`); files written before the search lack the last two.

use std::collections::BTreeMap;
use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::ResultsError;

/// The detail file of one job.
#[derive(Debug, Clone, PartialEq)]
pub enum Detail {
    /// Of a linear job.
    Linear(LinearDetail),
    /// Of a nonlinear job.
    Nonlinear(Box<NonlinearDetail>),
}

impl Serialize for Detail {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        match self {
            Detail::Linear(d) => d.serialize(s),
            Detail::Nonlinear(d) => d.serialize(s),
        }
    }
}

/// Eigenvalues at each speed (the root locus) of a linear job.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RootLocus {
    /// Running speeds, km/h.
    pub speeds_kmh: Vec<f64>,
    /// At each speed, every eigenvalue as `[re, im]`, 1/s.
    pub eigenvalues: Vec<Vec<[f64; 2]>>,
}

/// The largest real part of the eigenvalues against speed (seed Fig. 2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MaxRealPart {
    /// Running speeds, km/h.
    pub speeds_kmh: Vec<f64>,
    /// Largest real part at each speed, 1/s.
    pub values: Vec<f64>,
}

/// Detail of a linear job.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearDetail {
    /// The root locus.
    #[serde(default)]
    pub root_locus: Option<RootLocus>,
    /// The largest real part against speed.
    #[serde(default)]
    pub max_real_part: Option<MaxRealPart>,
    /// The tracked hunting eigenvalue `[re, im]` (1/s) at each root-locus speed.
    #[serde(default)]
    pub hunting: Option<Vec<[f64; 2]>>,
}

/// Whether the motion at a bifurcation point settled on a limit cycle or decayed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BranchState {
    /// A limit cycle.
    LimitCycle,
    /// Back to the equilibrium.
    Decayed,
}

/// One point of the bifurcation diagram (seed Fig. 3): one path-following run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BifurcationPoint {
    /// Running speed, km/h.
    pub speed_kmh: f64,
    /// Lateral limit-cycle amplitude of each observed body, m.
    pub amplitudes_m: BTreeMap<String, f64>,
    /// Limit-cycle frequency, Hz.
    #[serde(default)]
    pub frequency_hz: Option<f64>,
    /// Whether a flange touched the rail during the run.
    #[serde(default)]
    pub flange_contact: bool,
    /// Cycle or decayed.
    pub state: BranchState,
    /// The run ended undecided at the time limit and the amplitude trend decided it.
    #[serde(default)]
    pub decided_by_trend: bool,
    /// Simulated time of the run, s.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub simulated_time_s: Option<f64>,
}

/// One periodic orbit of the shooting continuation (in continuation order: the stable branch
/// first, then past the fold the unstable one).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShootingOrbit {
    /// Running speed, km/h.
    pub speed_kmh: f64,
    /// Lateral amplitude of each observed body, m.
    pub amplitudes_m: BTreeMap<String, f64>,
    /// 1 / period, Hz.
    #[serde(default)]
    pub frequency_hz: Option<f64>,
    /// Largest modulus of the nontrivial Floquet multipliers.
    #[serde(default)]
    pub max_multiplier: Option<f64>,
    /// All nontrivial multipliers inside the unit circle.
    pub stable: bool,
}

/// One branch of stable limit cycles found by the multi-start search and followed down in
/// speed by path following until it folded (the cycle decayed) or joined another branch.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CycleBranch {
    /// Index of the branch in `branches` (what `joins` of another branch refers to).
    pub index: usize,
    /// Start pattern of the brute-force run it starts from (e.g. `in_phase+`).
    #[serde(default)]
    pub pattern: String,
    /// Running speed of that run, km/h.
    pub start_kmh: f64,
    /// Start amplitude of that run, mm.
    #[serde(default)]
    pub start_amplitude_mm: Option<f64>,
    /// The lowest speed at which a cycle of this branch survives (its fold), km/h; `None`
    /// when the branch has no fold (it joined another, or held to the end of the range).
    #[serde(default)]
    pub fold_kmh: Option<f64>,
    /// The `index` of the branch this one reached and merged into.
    #[serde(default)]
    pub joins: Option<usize>,
    /// Whether this is the branch whose fold is the nonlinear critical speed (the lowest
    /// fold over all branches).
    #[serde(default)]
    pub adopted: bool,
    /// How the branch was followed (`path_following`).
    #[serde(default)]
    pub method: String,
    /// The runs of the branch, in the order they were made.
    pub points: Vec<BifurcationPoint>,
}

/// How one brute-force run of the multi-start search ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AttractorKind {
    /// A sustained oscillation (a limit cycle, or a beating motion that did not settle).
    Cycle,
    /// The motion returned to the equilibrium.
    Decayed,
    /// The run derailed: where and why.
    Derailed(crate::DerailmentRecord),
    /// The run failed for another reason (the error message).
    Failed(String),
}

/// One brute-force run of the multi-start search: a start at one speed, pattern and
/// amplitude, and where the motion went.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Attractor {
    /// Running speed, km/h.
    pub speed_kmh: f64,
    /// Start pattern name (e.g. `in_phase+`).
    #[serde(default)]
    pub pattern: String,
    /// Start amplitude, mm.
    #[serde(default)]
    pub start_amplitude_mm: Option<f64>,
    /// Where it went.
    pub kind: AttractorKind,
    /// Amplitude of the leading observable over the last window, mm (0 when none).
    #[serde(default)]
    pub amplitude_mm: Option<f64>,
    /// Frequency of the leading observable, Hz.
    #[serde(default)]
    pub frequency_hz: Option<f64>,
    /// Whether a flange touched the rail.
    #[serde(default)]
    pub flange_contact: bool,
    /// The `index` of the branch this run started or joined.
    #[serde(default)]
    pub branch: Option<usize>,
    /// When this start was the mirror image of an earlier run's on a mirror-symmetric car,
    /// that run's position in `attractors`: this one was not run but taken as its mirror
    /// image.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mirror_of: Option<usize>,
}

/// Detail of a nonlinear job.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NonlinearDetail {
    /// The adopted branch's path following (all of it in files without `branches`).
    pub bifurcation: Vec<BifurcationPoint>,
    /// The linear critical speed, km/h, when the runner knew it.
    #[serde(default)]
    pub linear_critical_speed_kmh: Option<f64>,
    /// Every branch of stable cycles the multi-start search followed (empty in older files).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub branches: Vec<CycleBranch>,
    /// Every brute-force run of the multi-start search (empty in older files).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub attractors: Vec<Attractor>,
    /// The branch of periodic orbits by shooting, when the fold was refined by it.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub shooting_branch: Vec<ShootingOrbit>,
    /// The fold by shooting, km/h.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub shooting_fold_kmh: Option<f64>,
    /// The guiding forces of every stable cycle assessed (the record's `cycle_safety` is
    /// their summary), path by path, each by rising speed.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cycle_forces: Vec<CycleForcesRecord>,
    /// The cycles whose assessment failed: path, speed (km/h) and why.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cycle_forces_failed: Vec<(String, f64, String)>,
}

/// The guiding forces of one stable cycle on perfect track, band-passed at the cycle's
/// frequency ± 2 Hz (EN 14363 quantities; `hunting_dynamics::assessment::cycle_forces`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CycleForcesRecord {
    /// The path it lies on (`branch 0`, `descent 1`, …).
    pub path: String,
    /// Speed, km/h.
    pub speed_kmh: f64,
    /// Primary amplitude, mm.
    pub amplitude_mm: f64,
    /// Frequency, Hz.
    pub frequency_hz: f64,
    /// Largest ΣY rms over the wheelsets, kN, its limit and their ratio.
    pub sum_y_rms_kn: f64,
    pub sum_y_limit_kn: f64,
    pub sum_y_ratio: f64,
    /// Largest bogie-frame lateral acceleration rms, m/s², its limit and their ratio.
    pub frame_rms_ms2: f64,
    pub frame_limit_ms2: f64,
    pub frame_ratio: f64,
    /// Largest Y/Q over the wheels.
    pub max_quotient: f64,
    /// Whether a flange touched.
    pub flange_contact: bool,
}

impl NonlinearDetail {
    /// The branches drawn as curves of their own: those that did not merge into another.
    pub fn own_branches(&self) -> impl Iterator<Item = &CycleBranch> {
        self.branches.iter().filter(|b| b.joins.is_none())
    }

    /// The adopted branch (whose fold is the nonlinear critical speed), when marked.
    pub fn adopted_branch(&self) -> Option<&CycleBranch> {
        self.branches.iter().find(|b| b.adopted)
    }

    /// Reads a nonlinear detail file and checks that its branches refer to one another
    /// consistently (`joins` names another branch's `index`; at most one is adopted).
    pub fn read(path: &Path) -> Result<Self, ResultsError> {
        let detail: Self = read_json(path, "a nonlinear detail record (docs/results-format.md)")?;
        detail.validate(path)?;
        Ok(detail)
    }

    fn validate(&self, path: &Path) -> Result<(), ResultsError> {
        let invalid = |field: String, problem: String| ResultsError::Invalid {
            path: path.to_path_buf(),
            field,
            problem,
        };
        let indices: Vec<usize> = self.branches.iter().map(|b| b.index).collect();
        for (i, b) in self.branches.iter().enumerate() {
            if indices[..i].contains(&b.index) {
                return Err(invalid(
                    format!("branches[{i}].index"),
                    format!("index {} is used by an earlier branch", b.index),
                ));
            }
            if let Some(j) = b.joins {
                if j == b.index {
                    return Err(invalid(
                        format!("branches[{i}].joins"),
                        format!("branch {j} cannot join itself"),
                    ));
                }
                if !indices.contains(&j) {
                    return Err(invalid(
                        format!("branches[{i}].joins"),
                        format!(
                            "expected the index of another branch, found {j} (indices {indices:?})"
                        ),
                    ));
                }
            }
        }
        let adopted: Vec<usize> = self
            .branches
            .iter()
            .filter(|b| b.adopted)
            .map(|b| b.index)
            .collect();
        if adopted.len() > 1 {
            return Err(invalid(
                "branches[].adopted".into(),
                format!("expected at most one adopted branch, found {adopted:?}"),
            ));
        }
        Ok(())
    }
}

impl LinearDetail {
    /// Reads a linear detail file.
    pub fn read(path: &Path) -> Result<Self, ResultsError> {
        read_json(path, "a linear detail record (docs/results-format.md)")
    }
}

/// Reads a JSON file as `T`; errors name the file and what was expected.
pub fn read_json<T: serde::de::DeserializeOwned>(
    path: &Path,
    expected: &'static str,
) -> Result<T, ResultsError> {
    let text = std::fs::read_to_string(path).map_err(|source| ResultsError::Read {
        path: path.to_path_buf(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|source| ResultsError::Json {
        path: path.to_path_buf(),
        line: None,
        expected,
        source,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn branch(index: usize, joins: Option<usize>, adopted: bool) -> CycleBranch {
        CycleBranch {
            index,
            pattern: "in_phase+".into(),
            start_kmh: 400.0,
            start_amplitude_mm: Some(8.0),
            fold_kmh: None,
            joins,
            adopted,
            method: "path_following".into(),
            points: Vec::new(),
        }
    }

    fn detail(branches: Vec<CycleBranch>) -> NonlinearDetail {
        NonlinearDetail {
            bifurcation: Vec::new(),
            linear_critical_speed_kmh: None,
            branches,
            attractors: Vec::new(),
            shooting_branch: Vec::new(),
            shooting_fold_kmh: None,
            cycle_forces: Vec::new(),
            cycle_forces_failed: Vec::new(),
        }
    }

    #[test]
    fn branches_must_refer_to_one_another_consistently() {
        let p = Path::new("detail/x.json");
        assert!(
            detail(vec![branch(0, None, true), branch(1, Some(0), false)])
                .validate(p)
                .is_ok()
        );
        for (bad, field) in [
            (
                vec![branch(0, None, false), branch(0, None, false)],
                "branches[1].index",
            ),
            (vec![branch(0, Some(0), false)], "branches[0].joins"),
            (vec![branch(0, Some(5), false)], "branches[0].joins"),
            (
                vec![branch(0, None, true), branch(1, None, true)],
                "branches[].adopted",
            ),
        ] {
            let err = detail(bad).validate(p).unwrap_err().to_string();
            assert!(err.contains(field), "{err}");
            assert!(err.contains("detail/x.json"), "{err}");
        }
    }
}
