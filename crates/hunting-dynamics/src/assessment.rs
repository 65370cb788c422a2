//! Running stability as a vehicle is approved (EN 14363, by simulation; issue 28): the car
//! runs at constant speed over irregular track ([`run_on_track`]), and the run is assessed
//! ([`assess`]) by
//! - ΣY per wheelset (both wheels' lateral forces on the rails in the track plane),
//!   band-passed at f0 ± 2 Hz and its sliding rms over 100 m in 10 m steps, against
//!   (ΣY)rms,lim = (10 + 2Q0/3)/2 kN, 2Q0 the static axle load;
//! - the bogie-frame lateral acceleration above each wheelset (ÿ + x ψ̈ of the frame at its
//!   centre of gravity height, x = ± the half wheelbase), processed the same way, against
//!   (ÿ+)rms,lim = (12 − m+/5)/2 m/s², m+ the bogie frame's mass in t;
//! - Y/Q on every wheel, Y and Q low-passed at 20 Hz, as its 2 m sliding mean, against 0.8,
//!   for completeness.
//!
//! The track is rigid: every wheelset follows its rails' vertical geometry exactly, so the
//! short wavelengths of the vertical profile load the wheels through the wheelset's own
//! inertia (at 350 km/h the German low spectrum's 3 m waves give ≈ 7 m/s² rms of rail
//! acceleration, ≈ 15 kN rms on a 2.2 t wheelset) without the rail pad and ballast that
//! would soften them: Q varies more, and Y/Q peaks higher, than on real track. ΣY and the
//! frame acceleration, the stability criteria, are filtered at f0 ± 2 Hz, far below that.
//!
//! f0, the instability frequency, is the dominant peak of the leading wheelset's ΣY spectrum
//! between 0.5 and 20 Hz, or given. The verdict: the largest ratio of each quantity to its
//! limit, where it occurs (wheelset, distance), and stable when the ΣY and frame ratios are
//! at most 1. The limits and windows and how sure each is: `limits`.
//!
//! Distances: a wheelset's position along the track is s_car + x_i, with s_car = V t − x_1
//! (the leading wheelset enters the irregular track at t = 0). The windows run over the
//! part of the track each wheelset has covered.

pub mod filter;
pub mod limits;

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use crate::DynamicsError;
use crate::car::{Car, state};
use crate::nonlinear::{
    DerailmentEvent, InitialState, IntegratorSettings, Observable, ParametrisedSystem, simulate,
};
use crate::track::{RailsUnder, TrackInput, TrackIrregularity};

/// Settings of a run on irregular track and of its assessment.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct AssessmentSettings {
    /// The integrator. Default rtol 1e-5, atol 1e-8: estimate, ten times tighter than the
    /// classification runs (`IntegratorSettings::classification`), because here the forces
    /// themselves are the answer; halving rtol changes the ratios by < 1 % (measured on the
    /// default car at 350 km/h over German low track, `tests/it/assessment.rs`).
    pub integrator: IntegratorSettings,
    /// Interval of the samples the assessment uses, s. Default 2 ms: 25 samples per period at
    /// the 20 Hz top of the f0 search, and 5 per 2 m Y/Q window at 350 km/h.
    pub sample_interval: f64,
    /// The instability frequency, Hz; `None`: from the run's own spectrum.
    pub f0: Option<f64>,
}

impl Default for AssessmentSettings {
    fn default() -> Self {
        Self {
            integrator: IntegratorSettings {
                rtol: 1e-5,
                atol: 1e-8,
                ..IntegratorSettings::default()
            },
            sample_interval: 2e-3,
            f0: None,
        }
    }
}

/// Lowest and highest frequency of the f0 search, Hz: below the 1.6 Hz car-body mode of the
/// default car and above the ≈ 9 Hz bogie hunting of stiff, high-conicity bogies.
const F0_RANGE: (f64, f64) = (0.5, 20.0);

/// A run on irregular track: the signals the assessment needs, sampled uniformly in time.
#[derive(Debug, Clone)]
pub struct TrackRun {
    /// Running speed, m/s.
    pub speed: f64,
    /// Sample interval, s.
    pub dt: f64,
    /// Position of the car's centre along the track at each sample, m.
    pub distance: Vec<f64>,
    /// Positions of the wheelsets relative to the car's centre, m (leading first).
    pub wheelset_positions: [f64; 4],
    /// ΣY, frame acceleration, Y and Q at each sample.
    pub signals: WheelSignals,
    /// Lateral displacement of each wheelset relative to the track, m.
    pub lateral: [Vec<f64>; 4],
    /// Set when the run derailed (it then ends there).
    pub derailment: Option<DerailmentEvent>,
    /// Length of irregular track, m.
    pub track_length: f64,
}

/// The forces and accelerations the criteria read, sampled uniformly in time.
#[derive(Debug, Clone, Default)]
pub struct WheelSignals {
    /// ΣY of each wheelset at each sample, N ([wheelset][sample]).
    pub sum_y: [Vec<f64>; 4],
    /// Bogie-frame lateral acceleration above each wheelset, m/s².
    pub frame_acceleration: [Vec<f64>; 4],
    /// Y of each wheel (lateral force on its rail, toward the field side), N
    /// ([2 wheelset + side][sample]; left first).
    pub wheel_lateral: [Vec<f64>; 8],
    /// Q of each wheel (vertical force on its rail), N.
    pub wheel_vertical: [Vec<f64>; 8],
}

impl WheelSignals {
    /// One sample: the rail forces `forces` and the state derivative `dx` of `car`.
    fn push(&mut self, car: &Car, forces: &[crate::wheelset::WheelsetForces; 4], dx: &[f64]) {
        let half_wheelbase = car.params().geometry.half_wheelbase;
        for i in 0..4 {
            let r = &forces[i].rail_forces;
            // On the rails in +y: the left rail's outward is +y, the right rail's −y.
            self.sum_y[i].push(r[0].lateral_outward - r[1].lateral_outward);
            for w in 0..2 {
                self.wheel_lateral[2 * i + w].push(r[w].lateral_outward);
                self.wheel_vertical[2 * i + w].push(r[w].vertical);
            }
            // Above the wheelset: the frame's lateral acceleration plus its yaw acceleration
            // times the wheelset's distance from the frame centre.
            let b = state::bogie(i / 2);
            let along = if i % 2 == 0 {
                half_wheelbase
            } else {
                -half_wheelbase
            };
            self.frame_acceleration[i].push(
                dx[state::velocity(b + state::LATERAL)]
                    + along * dx[state::velocity(b + state::YAW)],
            );
        }
    }

    /// Y/Q of each wheel from its Y and Q low-passed at 20 Hz, per sample: [wheel][sample].
    fn quotients(&self, dt: f64) -> Vec<Vec<f64>> {
        (0..8)
            .map(|w| {
                let y = filter::low_pass(&self.wheel_lateral[w], dt, limits::QUOTIENT_LOW_PASS);
                let q = filter::low_pass(&self.wheel_vertical[w], dt, limits::QUOTIENT_LOW_PASS);
                y.iter()
                    .zip(&q)
                    .map(|(y, q)| if *q > 0.0 { y / q } else { 0.0 })
                    .collect()
            })
            .collect()
    }
}

/// The instability frequency used when a signal has no spectral peak in `F0_RANGE` (perfect
/// track: every force is zero, so any centre frequency filters it to zero), Hz. Arbitrary
/// inside the range; recorded as the f0 used.
const F0_WITHOUT_PEAK: f64 = 1.0;

/// The car on irregular track as a parametrised system: the car's 52 states and the car's
/// position along the track s (ds/dt = V), so that every wheelset finds its rails.
struct CarOnTrack<'a> {
    car: &'a Car,
    track: TrackInput,
    positions: [f64; 4],
    observables: Vec<Observable>,
}

impl CarOnTrack<'_> {
    fn rails(&self, s: f64) -> [RailsUnder; 4] {
        std::array::from_fn(|i| self.track.under(s + self.positions[i]))
    }
}

impl ParametrisedSystem for CarOnTrack<'_> {
    fn dim(&self) -> usize {
        Car::STATES + 1
    }

    fn rhs(&self, speed: f64, x: &[f64], dx: &mut [f64]) -> Result<(), DynamicsError> {
        let n = Car::STATES;
        if x.len() != n + 1 || dx.len() != n + 1 {
            return Err(DynamicsError::StateLength {
                expected: n + 1,
                found: x.len().min(dx.len()),
            });
        }
        let rails = self.rails(x[n]);
        self.car
            .rhs_on_track(speed, &x[..n], &mut dx[..n], &rails)?;
        dx[n] = speed;
        Ok(())
    }

    fn equilibrium(&self, speed: f64) -> Result<Vec<f64>, DynamicsError> {
        let mut x = self.car.equilibrium(speed)?;
        x.push(-self.positions[0]);
        Ok(x)
    }

    fn observables(&self) -> &[Observable] {
        &self.observables
    }
}

/// Runs `car` at `speed` (m/s) over `track` from its equilibrium on perfect track (the
/// leading wheelset at the track's start) until the last wheelset has left the track.
pub fn run_on_track(
    car: &Car,
    speed: f64,
    track: &TrackIrregularity,
    settings: &AssessmentSettings,
) -> Result<TrackRun, DynamicsError> {
    if !(speed.is_finite() && speed > 0.0) {
        return Err(DynamicsError::InvalidSpeed { speed });
    }
    let positions = car.wheelset_positions();
    let system = CarOnTrack {
        car,
        track: track.for_run(),
        positions,
        observables: vec![Observable::new("wheelset1.y", state::wheelset_lateral(0))],
    };
    let length = track.length();
    let duration = (length + positions[0] - positions[3]) / speed;
    let x0 = system.equilibrium(speed)?;
    let history = simulate(
        &system,
        speed,
        &InitialState::State(x0),
        duration,
        settings.sample_interval,
        &settings.integrator,
    )?;
    let n = Car::STATES;
    let samples = history.states.len();
    let mut run = TrackRun {
        speed,
        dt: settings.sample_interval,
        distance: Vec::with_capacity(samples),
        wheelset_positions: positions,
        signals: WheelSignals::default(),
        lateral: Default::default(),
        derailment: history.derailment.clone(),
        track_length: length,
    };
    let mut dx = vec![0.0; n];
    for x in &history.states {
        let s = x[n];
        let rails = system.rails(s);
        let forces = car.rhs_and_forces_on_track(speed, &x[..n], &mut dx, &rails)?;
        run.distance.push(s);
        run.signals.push(car, &forces, &dx);
        for i in 0..4 {
            run.lateral[i].push(x[state::wheelset_lateral(i)] - rails[i].lateral[0]);
        }
    }
    Ok(run)
}

/// One assessed quantity: the largest ratio of its sliding rms (or mean) to the limit.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Assessed {
    /// The limit, in the quantity's unit (N, m/s², -).
    pub limit: f64,
    /// The largest value over every wheelset (or wheel) and window.
    pub max: f64,
    /// `max / limit`.
    pub ratio: f64,
    /// Which wheelset (1–4) or wheel (e.g. `2 left`) it is on.
    pub at: String,
    /// Track distance of the start of its window, m.
    pub distance: f64,
    /// Every window's value: [wheelset or wheel][(distance of the window's start, value)].
    pub series: Vec<Vec<(f64, f64)>>,
}

/// The EN 14363-type assessment of one run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Assessment {
    /// Running speed, m/s.
    pub speed: f64,
    /// The instability frequency used, Hz, and whether it was given.
    pub f0: f64,
    pub f0_given: bool,
    /// Static axle load 2Q0, N, and bogie-frame mass m+, kg, of the limits.
    pub axle_load: f64,
    pub bogie_mass: f64,
    /// Sliding rms of the band-passed ΣY, N.
    pub sum_y: Assessed,
    /// Sliding rms of the band-passed frame acceleration, m/s².
    pub frame_acceleration: Assessed,
    /// Sliding 2 m mean of Y/Q, -.
    pub quotient: Assessed,
    /// Largest lateral displacement of a wheelset relative to the track, m.
    pub max_lateral: f64,
    /// ΣY and frame acceleration within their limits, and no derailment.
    pub stable: bool,
    /// Set when the run derailed.
    pub derailment: Option<DerailmentEvent>,
}

/// The static axle load 2Q0 of `car`, N: the car's whole weight over its four axles.
pub fn static_axle_load(car: &Car) -> f64 {
    let p = car.params();
    (p.car_body.mass + 2.0 * p.bogie.mass + 4.0 * p.wheelset.mass) * p.gravity / 4.0
}

/// Assesses `run` of `car` (module docs).
pub fn assess(car: &Car, run: &TrackRun, settings: &AssessmentSettings) -> Assessment {
    let dt = run.dt;
    let (f0, f0_given) = match settings.f0 {
        Some(f) => (f, true),
        None => (
            filter::dominant_frequency(&run.signals.sum_y[0], dt, F0_RANGE.0, F0_RANGE.1)
                .unwrap_or(F0_WITHOUT_PEAK),
            false,
        ),
    };
    let axle_load = static_axle_load(car);
    let bogie_mass = car.params().bogie.mass;
    let step_m = run.speed * dt;
    let window = ((limits::RMS_WINDOW / step_m).round() as usize).max(1);
    let step = ((limits::RMS_STEP / step_m).round() as usize).max(1);
    let q_window = ((limits::QUOTIENT_WINDOW / step_m).round() as usize).max(1);
    // Windows over the samples while wheelset i is on the irregular track [0, L].
    let on_track = |i: usize| -> std::ops::Range<usize> {
        let x = run.wheelset_positions[i];
        let first = run.distance.iter().position(|s| s + x >= 0.0).unwrap_or(0);
        let last = run
            .distance
            .iter()
            .rposition(|s| s + x <= run.track_length)
            .map_or(first, |k| k + 1);
        first..last.max(first)
    };
    let windows = |signal: &[f64], i: usize, w: usize, s: usize, mean: bool| -> Vec<(f64, f64)> {
        let range = on_track(i);
        let part = &signal[range.clone()];
        let values = if mean {
            filter::sliding_mean(part, w, s)
        } else {
            filter::sliding_rms(part, w, s)
        };
        values
            .into_iter()
            .map(|(k, v)| (run.distance[range.start + k] + run.wheelset_positions[i], v))
            .collect()
    };
    let rms_of = |signals: &[Vec<f64>; 4], limit: f64| {
        let series: Vec<Vec<(f64, f64)>> = (0..4)
            .map(|i| {
                let filtered = filter::band_pass(&signals[i], dt, f0, limits::BAND_HALF_WIDTH);
                windows(&filtered, i, window, step, false)
            })
            .collect();
        largest(series, limit, |i| format!("wheelset {}", i + 1))
    };
    let sum_y = rms_of(&run.signals.sum_y, limits::sum_y_limit(axle_load));
    let frame_acceleration = rms_of(
        &run.signals.frame_acceleration,
        limits::frame_acceleration_limit(bogie_mass),
    );
    let quotient_series: Vec<Vec<(f64, f64)>> = run
        .signals
        .quotients(dt)
        .iter()
        .enumerate()
        .map(|(w, quotient)| windows(quotient, w / 2, q_window, 1, true))
        .collect();
    let quotient = largest(quotient_series, limits::DERAILMENT_QUOTIENT_LIMIT, |w| {
        format!(
            "wheelset {} {}",
            w / 2 + 1,
            if w % 2 == 0 { "left" } else { "right" }
        )
    });
    let max_lateral = run
        .lateral
        .iter()
        .flat_map(|v| v.iter())
        .fold(0.0f64, |m, y| m.max(y.abs()));
    let stable = run.derailment.is_none() && sum_y.ratio <= 1.0 && frame_acceleration.ratio <= 1.0;
    Assessment {
        speed: run.speed,
        f0,
        f0_given,
        axle_load,
        bogie_mass,
        sum_y,
        frame_acceleration,
        quotient,
        max_lateral,
        stable,
        derailment: run.derailment.clone(),
    }
}

fn largest(series: Vec<Vec<(f64, f64)>>, limit: f64, name: impl Fn(usize) -> String) -> Assessed {
    let mut best = (0.0f64, 0usize, 0.0f64);
    for (i, s) in series.iter().enumerate() {
        for &(d, v) in s {
            if v > best.0 {
                best = (v, i, d);
            }
        }
    }
    Assessed {
        limit,
        max: best.0,
        ratio: best.0 / limit,
        at: name(best.1),
        distance: best.2,
        series,
    }
}

/// Time simulated on a cycle for its forces, s: at least six periods of the slowest hunting
/// (the default car's 1.6 Hz body mode), of which whole periods are kept.
const CYCLE_TIME: f64 = 4.0;

/// The guiding forces on a stable hunting cycle (issue 28: the safety of every branch): ΣY
/// and the bogie-frame acceleration band-passed at the cycle's own frequency ± 2 Hz, as rms
/// over whole periods on perfect track (the sliding rms of a steady cycle is its rms), the
/// largest Y/Q (20 Hz low-pass, as on track) and whether a flange touches.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CycleForces {
    /// Speed of the cycle, m/s.
    pub speed: f64,
    /// Its frequency, Hz (from the ΣY of the leading wheelset).
    pub frequency: f64,
    /// The largest ΣY rms over the wheelsets, N, its limit and their ratio.
    pub sum_y_rms: f64,
    pub sum_y_limit: f64,
    pub sum_y_ratio: f64,
    /// The largest frame-acceleration rms above a wheelset, m/s², its limit and their ratio.
    pub frame_rms: f64,
    pub frame_limit: f64,
    pub frame_ratio: f64,
    /// The largest Y/Q of a wheel over the cycle, -.
    pub max_quotient: f64,
    /// Whether a flange touched during the cycle.
    pub flange_contact: bool,
}

/// The forces of the cycle through `state` at `speed` on perfect track (see [`CycleForces`]).
pub fn cycle_forces(
    car: &Car,
    speed: f64,
    state_on_cycle: &[f64],
    settings: &AssessmentSettings,
) -> Result<CycleForces, DynamicsError> {
    let system = crate::nonlinear::CarSystem::new(car);
    let history = simulate(
        &system,
        speed,
        &InitialState::State(state_on_cycle.to_vec()),
        CYCLE_TIME,
        settings.sample_interval,
        &settings.integrator,
    )?;
    let dt = settings.sample_interval;
    let mut signals = WheelSignals::default();
    let mut flange_contact = false;
    let mut dx = vec![0.0; Car::STATES];
    for (x, flange) in history.states.iter().zip(&history.flange_contact) {
        flange_contact |= *flange;
        let forces = car.rhs_and_forces(speed, x, &mut dx)?;
        signals.push(car, &forces, &dx);
    }
    let frequency = settings
        .f0
        .or_else(|| filter::dominant_frequency(&signals.sum_y[0], dt, F0_RANGE.0, F0_RANGE.1))
        .unwrap_or(F0_WITHOUT_PEAK);
    // Whole periods from the end (the start may still carry a little transient).
    let samples = signals.sum_y[0].len();
    let per_period = 1.0 / (frequency * dt);
    let periods = ((samples as f64 - 1.0) / per_period).floor().max(1.0);
    let keep = ((periods * per_period).round() as usize).clamp(1, samples);
    let rms_of = |signals: &[Vec<f64>; 4]| {
        signals
            .iter()
            .map(|s| {
                let f = filter::band_pass(s, dt, frequency, limits::BAND_HALF_WIDTH);
                let tail = &f[samples - keep..];
                (tail.iter().map(|v| v * v).sum::<f64>() / keep as f64).sqrt()
            })
            .fold(0.0f64, f64::max)
    };
    let sum_y_rms = rms_of(&signals.sum_y);
    let frame_rms = rms_of(&signals.frame_acceleration);
    let max_quotient = signals
        .quotients(dt)
        .iter()
        .flatten()
        .fold(0.0f64, |m, q| m.max(*q));
    let sum_y_limit = limits::sum_y_limit(static_axle_load(car));
    let frame_limit = limits::frame_acceleration_limit(car.params().bogie.mass);
    Ok(CycleForces {
        speed,
        frequency,
        sum_y_rms,
        sum_y_limit,
        sum_y_ratio: sum_y_rms / sum_y_limit,
        frame_rms,
        frame_limit,
        frame_ratio: frame_rms / frame_limit,
        max_quotient,
        flange_contact,
    })
}

/// One stable cycle of a nonlinear analysis with its forces.
#[derive(Debug, Clone, PartialEq)]
pub struct AssessedCycle {
    /// Which path it lies on: `branch k` of the multi-start search, `path` (single start) or
    /// `descent k` (below a disagreeing cross-check).
    pub path: String,
    /// Its amplitude, m (the first observable's, the leading wheelset's lateral motion).
    pub amplitude: f64,
    pub forces: CycleForces,
}

/// The safety of every stable cycle a nonlinear analysis kept (issue 28: "whether that cycle
/// matters is decided by its guiding forces against EN 14363, not by its amplitude alone").
#[derive(Debug, Clone, PartialEq, Default)]
pub struct BranchSafety {
    /// The car's (ΣY)rms limit, N (EN 14363, from its static axle load): known with no cycle.
    pub sum_y_limit: f64,
    /// Every stable cycle assessed, path by path, each path's by rising speed.
    pub cycles: Vec<AssessedCycle>,
    /// Cycles whose forces could not be computed: (path, speed m/s, the error).
    pub failed: Vec<(String, f64, String)>,
}

impl BranchSafety {
    /// The lowest speed at which a stable cycle's ΣY rms exceeds its limit, m/s, with the
    /// cycle (`None`: no cycle assessed exceeds it).
    pub fn first_sum_y_exceeded(&self) -> Option<&AssessedCycle> {
        self.cycles
            .iter()
            .filter(|c| c.forces.sum_y_ratio > 1.0)
            .min_by(|a, b| a.forces.speed.total_cmp(&b.forces.speed))
    }

    /// The lowest speed at which a stable cycle's frame acceleration exceeds its limit.
    pub fn first_frame_exceeded(&self) -> Option<&AssessedCycle> {
        self.cycles
            .iter()
            .filter(|c| c.forces.frame_ratio > 1.0)
            .min_by(|a, b| a.forces.speed.total_cmp(&b.forces.speed))
    }

    /// The cycle with the largest ΣY ratio.
    pub fn largest_sum_y(&self) -> Option<&AssessedCycle> {
        self.cycles
            .iter()
            .max_by(|a, b| a.forces.sum_y_ratio.total_cmp(&b.forces.sum_y_ratio))
    }
}

/// The forces of every stable cycle on every path of `analysis` (its search's branches, or its
/// single path, and its descents), each by [`cycle_forces`] on perfect track.
pub fn branch_safety(
    car: &Car,
    analysis: &crate::nonlinear::NonlinearAnalysis,
    settings: &AssessmentSettings,
) -> BranchSafety {
    use crate::nonlinear::{MotionState, NonlinearResult};
    let mut paths: Vec<(String, &NonlinearResult)> = Vec::new();
    match &analysis.search {
        Some(search) => {
            for (k, b) in search.branches.iter().enumerate() {
                paths.push((format!("branch {k}"), &b.path));
            }
        }
        None => paths.push(("path".to_string(), &analysis.path)),
    }
    for (k, d) in analysis.descents.iter().enumerate() {
        paths.push((format!("descent {}", k + 1), &d.path));
    }
    let mut out = BranchSafety {
        sum_y_limit: limits::sum_y_limit(static_axle_load(car)),
        ..BranchSafety::default()
    };
    // Every cycle's forces are independent of the others': computed in parallel (issue 40),
    // kept in the order of the paths and of rising speed, as one at a time would.
    let mut cycles: Vec<(&str, &crate::nonlinear::BranchPoint)> = Vec::new();
    for (name, path) in &paths {
        let mut points: Vec<_> = path
            .bifurcation
            .iter()
            .filter(|p| p.state == MotionState::LimitCycle && p.final_state.len() == Car::STATES)
            .collect();
        points.sort_by(|a, b| a.parameter.total_cmp(&b.parameter));
        cycles.extend(points.into_iter().map(|p| (name.as_str(), p)));
    }
    let forces: Vec<_> = cycles
        .par_iter()
        .map(|(_, p)| cycle_forces(car, p.parameter, &p.final_state, settings))
        .collect();
    for ((name, p), f) in cycles.into_iter().zip(forces) {
        match f {
            Ok(forces) => out.cycles.push(AssessedCycle {
                path: name.to_owned(),
                amplitude: p.amplitudes.first().copied().unwrap_or(0.0),
                forces,
            }),
            Err(e) => out
                .failed
                .push((name.to_owned(), p.parameter, e.to_string())),
        }
    }
    out
}
