//! Track irregularities: the lateral and vertical positions of the two rails along the
//! track, from a spectrum (`spectrum`, realised by [`realise`]) or from a measured file
//! ([`TrackIrregularity::from_file`]), and what a wheelset at distance s sees of them
//! ([`TrackIrregularity::under`]).
//!
//! Rail-level composition (`stability-assessment.md` §2(a), [READ-2nd]): alignment
//! a = (y_L + y_R)/2, gauge deviation g = y_L − y_R (y toward the left rail, so a wider
//! track is positive), vertical v = (z_L + z_R)/2, cross level c = z_L − z_R. Hence
//! y_L = a + g/2, y_R = a − g/2, z_L = v + c/2, z_R = v − c/2, and the track's roll angle is
//! c / (2 b) with b the half distance of the rolling circles.

pub mod measured;
pub mod realisation;
pub mod spectrum;

pub use realisation::{Band, realise, welch};
pub use spectrum::{Component, Spectrum};

use serde::{Deserialize, Serialize};

/// Length of the raised-cosine fade at each end of a track used in a run, m. The car enters
/// from perfect track and leaves onto it, so the irregularity and its slopes start and end at
/// zero rather than with a step. 20 m: estimate, longer than one wavelength of the car's
/// hunting at the tested speeds (≈ 15 m at 5 Hz and 300 km/h) so the fade excites nothing of
/// its own, and short against the 100 m windows of the assessment.
pub const FADE_LENGTH: f64 = 20.0;

/// Track irregularities sampled every `dx` metres from distance 0.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrackIrregularity {
    /// Sample spacing, m.
    pub dx: f64,
    /// Alignment, vertical, cross level and gauge deviation per sample (the order of
    /// [`Component::ALL`]), m.
    pub values: [Vec<f64>; 4],
    /// Where it came from (a spectrum and its seed, or a file), for output.
    pub source: String,
}

/// The rails under one wheelset: positions and their derivatives in distance (the running
/// speed turns them into rates: d/dt = V d/ds).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RailsUnder {
    /// Alignment a, m, its slope a' (rad) and curvature a'' (1/m).
    pub lateral: [f64; 3],
    /// Gauge deviation g, m (the left rail at a + g/2, the right at a − g/2).
    pub gauge: f64,
    /// Vertical v, m, v' and v'' (1/m).
    pub vertical: [f64; 3],
    /// Cross level c = z_L − z_R, m, c' and c'' (1/m).
    pub cross_level: [f64; 3],
}

impl TrackIrregularity {
    /// Perfect track of `length` m (every value zero).
    pub fn perfect(length: f64, dx: f64) -> TrackIrregularity {
        let n = (length / dx).ceil() as usize + 1;
        TrackIrregularity {
            dx,
            values: std::array::from_fn(|_| vec![0.0; n]),
            source: "perfect track".to_owned(),
        }
    }

    /// Length covered, m.
    pub fn length(&self) -> f64 {
        self.values[0].len().saturating_sub(1) as f64 * self.dx
    }

    /// The values of `component`, m.
    pub fn component(&self, component: Component) -> &[f64] {
        &self.values[component_index(component)]
    }

    /// Every value times `factor` (a spectrum times factor²).
    pub fn scaled(&self, factor: f64) -> TrackIrregularity {
        TrackIrregularity {
            dx: self.dx,
            values: std::array::from_fn(|k| self.values[k].iter().map(|v| v * factor).collect()),
            source: format!("{} × {factor}", self.source),
        }
    }

    /// The mirror image about the track's centre line (y → −y): alignment and cross level
    /// change sign, gauge and vertical do not.
    pub fn mirrored(&self) -> TrackIrregularity {
        let sign = [-1.0, 1.0, -1.0, 1.0];
        TrackIrregularity {
            dx: self.dx,
            values: std::array::from_fn(|k| self.values[k].iter().map(|v| v * sign[k]).collect()),
            source: format!("{} mirrored", self.source),
        }
    }

    /// The irregularity faded in and out over [`FADE_LENGTH`] at each end (raised cosine),
    /// with the slopes and curvatures the car needs, ready for a run.
    pub fn for_run(&self) -> TrackInput {
        let n = self.values[0].len();
        let fade = (FADE_LENGTH / self.dx).round() as usize;
        let weight = |k: usize| {
            let from_end = k.min(n - 1 - k);
            if fade == 0 || from_end >= fade {
                1.0
            } else {
                0.5 - 0.5 * (std::f64::consts::PI * from_end as f64 / fade as f64).cos()
            }
        };
        let faded: [Vec<f64>; 4] =
            std::array::from_fn(|c| (0..n).map(|k| self.values[c][k] * weight(k)).collect());
        let slope = |v: &[f64]| derivative(v, self.dx);
        let d1: [Vec<f64>; 4] = std::array::from_fn(|c| slope(&faded[c]));
        let d2: [Vec<f64>; 4] = std::array::from_fn(|c| slope(&d1[c]));
        TrackInput {
            dx: self.dx,
            values: faded,
            slopes: d1,
            curvatures: d2,
        }
    }
}

/// A track irregularity prepared for a run ([`TrackIrregularity::for_run`]): values, first
/// and second derivatives in distance (central differences, exact to 2 % at the shortest
/// wavelength of 3 m sampled at 0.25 m: 1 − sinc² of (π/6)), linearly interpolated.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackInput {
    dx: f64,
    values: [Vec<f64>; 4],
    slopes: [Vec<f64>; 4],
    curvatures: [Vec<f64>; 4],
}

impl TrackInput {
    /// The rails under a wheelset at distance `s` (m); zero off the ends (perfect track).
    pub fn under(&self, s: f64) -> RailsUnder {
        let n = self.values[0].len();
        let u = s / self.dx;
        if !(u >= 0.0 && u <= (n - 1) as f64) {
            return RailsUnder::default();
        }
        let k = (u.floor() as usize).min(n.saturating_sub(2));
        let w = u - k as f64;
        let lerp = |v: &[f64]| v[k] + w * (v[k + 1] - v[k]);
        let triple = |c: usize| {
            [
                lerp(&self.values[c]),
                lerp(&self.slopes[c]),
                lerp(&self.curvatures[c]),
            ]
        };
        RailsUnder {
            lateral: triple(0),
            vertical: triple(1),
            cross_level: triple(2),
            gauge: lerp(&self.values[3]),
        }
    }

    /// Length covered, m.
    pub fn length(&self) -> f64 {
        self.values[0].len().saturating_sub(1) as f64 * self.dx
    }
}

fn component_index(component: Component) -> usize {
    match component {
        Component::Alignment => 0,
        Component::Vertical => 1,
        Component::CrossLevel => 2,
        Component::Gauge => 3,
    }
}

/// dv/ds by central differences (one-sided at the ends).
fn derivative(v: &[f64], dx: f64) -> Vec<f64> {
    let n = v.len();
    if n < 2 {
        return vec![0.0; n];
    }
    (0..n)
        .map(|k| {
            let (a, b) = (k.saturating_sub(1), (k + 1).min(n - 1));
            (v[b] - v[a]) / ((b - a) as f64 * dx)
        })
        .collect()
}
