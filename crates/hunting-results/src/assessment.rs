//! The `result` of an assessment job: the EN 14363-type on-track assessment of the case's car
//! on irregular track at one or more speeds (ΣY, bogie-frame acceleration and Y/Q against their
//! limits), in km/h, kN and mm at this edge.

use serde::{Deserialize, Serialize};

/// The verdict of an assessment job.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AssessmentOutcome {
    /// At every speed assessed, ΣY and the frame acceleration stayed within their limits and
    /// the car did not derail.
    Stable,
    /// At `limit_speed_kmh` (the lowest speed assessed where it happened) a limit was
    /// exceeded or the car derailed.
    NotStable,
}

impl AssessmentOutcome {
    /// `stable` or `not_stable`.
    pub fn as_str(self) -> &'static str {
        match self {
            AssessmentOutcome::Stable => "stable",
            AssessmentOutcome::NotStable => "not_stable",
        }
    }
}

/// One quantity of one run against its limit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AssessedQuantity {
    /// The largest value over every wheelset (or wheel) and window, in the quantity's unit
    /// (ΣY: kN; frame acceleration: m/s²; Y/Q: -).
    pub max: f64,
    /// The limit, same unit.
    pub limit: f64,
    /// `max / limit`.
    pub ratio: f64,
    /// Which wheelset (1–4) or wheel (e.g. `2 left`) it is on.
    pub at: String,
    /// Track distance of the start of its window, m.
    pub distance_m: f64,
}

/// The assessment of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AssessedRun {
    /// Running speed, km/h.
    pub speed_kmh: f64,
    /// The instability frequency of the band-pass, Hz, and whether the settings gave it (else
    /// it is the peak of the run's own ΣY spectrum).
    pub f0_hz: f64,
    pub f0_given: bool,
    /// Sliding rms of the band-passed sum of guiding forces ΣY per wheelset, kN.
    pub sum_y: AssessedQuantity,
    /// Sliding rms of the band-passed bogie-frame lateral acceleration above each wheelset, m/s².
    pub frame_acceleration: AssessedQuantity,
    /// Sliding 2 m mean of Y/Q per wheel, -.
    pub y_over_q: AssessedQuantity,
    /// Largest lateral displacement of a wheelset relative to the track, mm.
    pub max_lateral_mm: f64,
    /// ΣY and frame acceleration within their limits and no derailment.
    pub stable: bool,
    /// The derailment criterion that fired, with its numbers, when the run derailed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub derailment: Option<String>,
}

/// The `result` object of an ok assessment job (docs/results-format.md).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct AssessmentRecord {
    /// The verdict over every speed assessed.
    pub outcome: AssessmentOutcome,
    /// The lowest speed assessed at which the verdict is not stable, km/h; `None` when stable at
    /// every speed (the job's `critical_speed_kmh` in the results table).
    pub limit_speed_kmh: Option<f64>,
    /// The highest speed assessed, km/h (the "search limit" of a stable outcome).
    pub search_limit_kmh: Option<f64>,
    /// The track: the spectrum's name or the measured file, its length, m, and the seed of
    /// the realisation (`None` for a measured file).
    pub track: String,
    pub track_length_m: f64,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub seed: Option<u64>,
    /// Largest ratio to its limit over every run, of ΣY, the frame acceleration and Y/Q.
    pub max_sum_y_ratio: f64,
    pub max_frame_acceleration_ratio: f64,
    pub max_y_over_q_ratio: f64,
    /// Each run, by rising speed.
    pub runs: Vec<AssessedRun>,
    /// EN 15302 equivalent conicity of the case's wheel/rail pair at 3 mm amplitude, -.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub equivalent_conicity: Option<f64>,
}
