//! The on-track assessment as a job (issue 28, item 5): the design's `solver.assessment`
//! object at the edge (km/h, km, m), the track it names realised once per run, and the
//! conversion of the dynamics crate's `Assessment`s into the results contract's
//! `AssessmentRecord` (kN, mm, km/h).
//!
//! ```json
//! "assessment": { "track": "german-low", "band_m": [3, 150], "length_km": 5, "seed": 1,
//!                 "speeds_kmh": [350], "f0_hz": null }
//! ```
//! Every key is optional. The defaults are issue 28's reference run: the German low-
//! interference spectrum over 3–150 m (the band of `track::Band::default`, with its source
//! status there), 5 km, seed 1, at 350 km/h, f0 from each run's own ΣY spectrum. `track` is a
//! spectrum name (`german-low`, `german-high`, `chinese-high-speed`) or a measured file
//! (`hunting_dynamics::track::measured`); `band_m`, `length_km` and `seed` apply to a spectrum
//! only. The job's car runs over the same track at each speed; the crosswind of the job's
//! situation acts on it throughout.

use std::path::PathBuf;
use std::sync::Arc;

use anyhow::{Context, bail};
use hunting_dynamics::assessment::{Assessed, Assessment, AssessmentSettings, TrackRun};
use hunting_dynamics::track::{Band, Spectrum, TrackIrregularity, realise};
use hunting_results::{
    AssessedQuantity, AssessedRun, AssessmentOutcome, AssessmentRecord, JobOutput, JobResult,
};
use serde::{Deserialize, Serialize};
use serde_json::json;

use hunting_dynamics::units::KMH;

/// Sample spacing of a realisation, m: 12 samples per 3 m, the shortest default wavelength.
pub const TRACK_DX: f64 = 0.25;

/// The longest spectrum realisation, km: 2000 km at [`TRACK_DX`] are 8e6 samples per channel,
/// four channels and their FFT buffers (complex, padded to a power of two) about 2 GB, a tenth of
/// a 24 GiB machine (an estimate from the sample count; EN 14363's assessment sections are
/// 100 m windows over a few km, so no assessment needs more).
pub const MAX_LENGTH_KM: f64 = 2000.0;

/// The design's `solver.assessment` object (module docs).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct AssessmentSpec {
    /// A spectrum name or a measured file.
    pub track: String,
    /// Wavelength band of a realisation, m: [shortest, longest].
    pub band_m: [f64; 2],
    /// Length of a realisation, km.
    pub length_km: f64,
    /// Seed of the realisation's random phases.
    pub seed: u64,
    /// Running speeds, km/h.
    pub speeds_kmh: Vec<f64>,
    /// The instability frequency f0 of the band-pass, Hz; `None`: each run's own spectrum.
    pub f0_hz: Option<f64>,
}

impl Default for AssessmentSpec {
    fn default() -> Self {
        let band = Band::default();
        AssessmentSpec {
            track: Spectrum::GermanLow.as_str().to_owned(),
            band_m: [band.lambda_min, band.lambda_max],
            length_km: 5.0,
            seed: 1,
            speeds_kmh: vec![350.0],
            f0_hz: None,
        }
    }
}

impl AssessmentSpec {
    /// The spectrum `track` names, if it names one.
    pub fn spectrum(&self) -> Option<Spectrum> {
        Spectrum::from_name(&self.track)
    }

    /// The irregularity: a realisation of the named spectrum (with the spectrum and band), or
    /// the measured file. Errors name the field.
    pub fn irregularity(&self) -> anyhow::Result<(TrackIrregularity, Option<(Spectrum, Band)>)> {
        if let Some(spectrum) = self.spectrum() {
            if self.length_km.is_finite() && self.length_km > MAX_LENGTH_KM {
                anyhow::bail!(
                    "field `length_km` = {}: at most {MAX_LENGTH_KM} km: a realisation is sampled \
                     every {TRACK_DX} m in four channels, and its FFT needs about 100 MB per \
                     100 km, so {} km would need about {:.0} GB of memory",
                    self.length_km,
                    self.length_km,
                    self.length_km * 1e-3
                );
            }
            if !(self.length_km.is_finite() && self.length_km > 0.0) {
                bail!(
                    "field `length_km` = {}: expected a positive length in km",
                    self.length_km
                );
            }
            let band = Band {
                lambda_min: self.band_m[0],
                lambda_max: self.band_m[1],
            };
            let track = realise(spectrum, band, self.length_km * 1e3, TRACK_DX, self.seed)
                .with_context(|| format!("field `track` = {}", self.track))?;
            return Ok((track, Some((spectrum, band))));
        }
        let path = PathBuf::from(&self.track);
        if !path.exists() {
            bail!(
                "field `track` = {}: neither a spectrum ({}) nor a file",
                self.track,
                Spectrum::ALL.map(|s| s.as_str()).join(", ")
            );
        }
        Ok((TrackIrregularity::from_file(&path)?, None))
    }

    /// The speeds, m/s, each checked positive and finite.
    fn speeds(&self) -> anyhow::Result<Vec<f64>> {
        if self.speeds_kmh.is_empty() {
            bail!("field `speeds_kmh`: expected at least one speed in km/h");
        }
        self.speeds_kmh
            .iter()
            .map(|&v| {
                if v.is_finite() && v > 0.0 {
                    Ok(v * KMH)
                } else {
                    bail!("field `speeds_kmh`: {v} is not a positive speed in km/h")
                }
            })
            .collect()
    }
}

/// An assessment ready to run: the track realised, speeds in m/s, the dynamics settings.
#[derive(Debug, Clone)]
pub struct AssessmentPlan {
    /// What the design said.
    pub spec: AssessmentSpec,
    /// The track every job runs over (realised once per run).
    pub track: Arc<TrackIrregularity>,
    /// Speeds, m/s, rising.
    pub speeds: Vec<f64>,
    /// The run's and assessment's settings (f0 from the spec).
    pub settings: AssessmentSettings,
}

impl AssessmentPlan {
    /// Checks `spec` and realises (or reads) its track.
    pub fn new(spec: &AssessmentSpec) -> anyhow::Result<AssessmentPlan> {
        let mut speeds = spec.speeds()?;
        speeds.sort_by(f64::total_cmp);
        if let Some(f0) = spec.f0_hz
            && !(f0.is_finite() && f0 > 0.0)
        {
            bail!("field `f0_hz` = {f0}: expected a positive frequency in Hz");
        }
        let (track, _) = spec.irregularity()?;
        Ok(AssessmentPlan {
            spec: spec.clone(),
            track: Arc::new(track),
            speeds,
            settings: AssessmentSettings {
                f0: spec.f0_hz,
                ..AssessmentSettings::default()
            },
        })
    }

    /// The resolved settings that the input hash of an assessment job covers (SI). A measured
    /// file is named by its path: editing the file in place does not change the hash.
    pub fn resolved(&self) -> serde_json::Value {
        json!({
            "track": self.spec.track,
            "band_m": self.spec.spectrum().map(|_| self.spec.band_m),
            "length_m": self.track.length(),
            "seed": self.spec.spectrum().map(|_| self.spec.seed),
            "dx_m": self.track.dx,
            "speeds": self.speeds,
            "settings": self.settings,
        })
    }
}

/// One run of an assessment job: the signals and their assessment.
#[derive(Debug, Clone)]
pub struct AssessedTrackRun {
    pub run: TrackRun,
    pub assessment: Assessment,
}

/// One quantity as the record holds it; `scale` takes the dynamics crate's SI unit to the
/// record's (N → kN for ΣY).
fn quantity(q: &Assessed, scale: f64) -> AssessedQuantity {
    AssessedQuantity {
        max: q.max * scale,
        limit: q.limit * scale,
        ratio: q.ratio,
        at: q.at.clone(),
        distance_m: q.distance,
    }
}

/// The largest of `f` over the runs (NaN-free: a ratio is finite or the run failed).
fn largest(runs: &[AssessedRun], f: impl Fn(&AssessedRun) -> f64) -> f64 {
    runs.iter().map(f).fold(0.0, f64::max)
}

/// The assessment job's record: one `AssessedRun` per speed, the verdict over all, and the
/// lowest speed that is not stable.
pub fn assessment_output(plan: &AssessmentPlan, runs: &[AssessedTrackRun]) -> JobOutput {
    let assessed: Vec<AssessedRun> = runs
        .iter()
        .map(|r| {
            let a = &r.assessment;
            AssessedRun {
                speed_kmh: a.speed / KMH,
                f0_hz: a.f0,
                f0_given: a.f0_given,
                sum_y: quantity(&a.sum_y, 1e-3),
                frame_acceleration: quantity(&a.frame_acceleration, 1.0),
                y_over_q: quantity(&a.quotient, 1.0),
                max_lateral_mm: a.max_lateral * 1e3,
                stable: a.stable,
                derailment: a
                    .derailment
                    .as_ref()
                    .map(|d| format!("at {:.2} s: {} ({})", d.time, d.criterion, d.detail)),
            }
        })
        .collect();
    let limit_speed_kmh = assessed
        .iter()
        .filter(|r| !r.stable)
        .map(|r| r.speed_kmh)
        .min_by(f64::total_cmp);
    let record = AssessmentRecord {
        outcome: if limit_speed_kmh.is_some() {
            AssessmentOutcome::NotStable
        } else {
            AssessmentOutcome::Stable
        },
        limit_speed_kmh,
        search_limit_kmh: assessed.iter().map(|r| r.speed_kmh).max_by(f64::total_cmp),
        track: plan.track.source.clone(),
        track_length_m: plan.track.length(),
        seed: plan.spec.spectrum().map(|_| plan.spec.seed),
        max_sum_y_ratio: largest(&assessed, |r| r.sum_y.ratio),
        max_frame_acceleration_ratio: largest(&assessed, |r| r.frame_acceleration.ratio),
        max_y_over_q_ratio: largest(&assessed, |r| r.y_over_q.ratio),
        runs: assessed,
        equivalent_conicity: None,
    };
    let samples: usize = runs.iter().map(|r| r.run.distance.len()).sum();
    JobOutput {
        result: JobResult::Assessment(record),
        detail: None,
        stats: json!({ "runs": runs.len(), "samples": samples }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_is_the_reference_run_and_bad_fields_are_named() {
        let spec: AssessmentSpec = serde_json::from_value(json!({})).unwrap();
        assert_eq!(spec, AssessmentSpec::default());
        assert_eq!(spec.speeds_kmh, vec![350.0]);
        assert_eq!(spec.spectrum(), Some(Spectrum::GermanLow));
        for (value, field) in [
            (json!({ "speeds_kmh": [] }), "speeds_kmh"),
            (json!({ "speeds_kmh": [-3.0] }), "speeds_kmh"),
            (json!({ "f0_hz": 0.0 }), "f0_hz"),
            (json!({ "length_km": 0.0 }), "length_km"),
            (json!({ "track": "no-such-spectrum-or-file" }), "track"),
            (json!({ "band_m": [0.1, 150.0] }), "track"),
        ] {
            let spec: AssessmentSpec = serde_json::from_value(value.clone()).unwrap();
            let err = AssessmentPlan::new(&spec).unwrap_err();
            assert!(
                format!("{err:#}").contains(field),
                "{value}: {err:#} does not name {field}"
            );
        }
        let err = serde_json::from_value::<AssessmentSpec>(json!({ "speed": 3 })).unwrap_err();
        assert!(err.to_string().contains("speed"), "{err}");
    }

    /// The realised track is the one `hunting track` writes for the same spectrum, band,
    /// length and seed, and the speeds are sorted.
    #[test]
    fn the_plan_realises_the_named_spectrum() {
        let spec = AssessmentSpec {
            length_km: 0.5,
            speeds_kmh: vec![350.0, 300.0],
            ..AssessmentSpec::default()
        };
        let plan = AssessmentPlan::new(&spec).unwrap();
        let direct = realise(Spectrum::GermanLow, Band::default(), 500.0, TRACK_DX, 1).unwrap();
        assert_eq!(*plan.track, direct);
        assert_eq!(plan.speeds, vec![300.0 * KMH, 350.0 * KMH]);
    }
}
