//! Settings of the time integrator and of path following, with their defaults and reasons.

use serde::{Deserialize, Serialize};

use crate::DynamicsError;

use crate::units::KMH;

/// Which integration method to use: DOPRI5 is ours (`nonlinear::dopri5`: the crate's
/// has no PI step-size control, module docs there), DOP853 that of the
/// `differential-equations` crate.
///
/// Radau5 is not offered: in `differential-equations` 0.7.0 it panics with
/// `Vec<f64>` states (its error-scale vector is never sized; assertion
/// "State length mismatch", `traits.rs:384`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// Dormand–Prince 5(4) with 4th-order dense output (Dormand & Prince
    /// 1980; Hairer, Nørsett & Wanner, *Solving ODEs I*, 2nd ed., §II.5, §II.6)
    /// and Hairer's PI step-size control (ibid. §IV.2, β = 0.04).
    Dopri5,
    /// Dormand–Prince 8(5,3) (Hairer et al. §II.10). Its steps are accurate,
    /// but the crate's dense output (0.7.0) swaps s and 1 − s in the terms of
    /// order ≥ 4 compared with Hairer's CONTD8, so values *between* steps are
    /// less accurate than the tolerance (measured: 5e-7 at rtol 1e-10 on a
    /// damped oscillator, see `tests/it/nonlinear/simulate.rs`).
    Dop853,
}

/// Settings of the adaptive time integrator.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct IntegratorSettings {
    /// Integration method. Default DOPRI5: its dense output is right (unlike
    /// DOP853's, see `Method`). On the car its step is limited mostly by
    /// accuracy, not stability (measured with the crate's DOPRI5, L49 case 1,
    /// situation A, the whole search: 108, 149 and 211 accepted steps per
    /// simulated second at rtol 1e-3, 1e-4 and 1e-5, against the factor
    /// 10^(1/5) = 1.58 per decade of a purely accuracy-limited fifth-order
    /// step; the largest eigenvalue modulus of the Jacobian is ≈ 245 s⁻¹, whose
    /// stability limit, h ≈ 3.3 / 245 s = 13 ms, lies above the mean step of 7 ms).
    pub method: Method,
    /// Relative tolerance, dimensionless. Default 1e-6: the amplitude then has
    /// ~6 significant digits, far finer than the 1 km/h resolution requires
    /// (checked by the convergence test that tightens it tenfold).
    pub rtol: f64,
    /// Absolute tolerance, in the units of each state component (m, rad, m/s,
    /// rad/s for the car). Default 1e-8: 10 nm against hunting amplitudes of mm.
    pub atol: f64,
    /// Largest step, s. Default: unlimited (the error control decides).
    pub max_step: f64,
    /// Most integrator steps for one run at one parameter value; beyond it the
    /// run fails with `TooManySteps`. Default 5 000 000: far above the ~1e5
    /// steps a 60 s car run takes, so it only stops runaway step-size collapse.
    pub max_steps: usize,
    /// Interval at which the dense output is sampled for amplitudes, crossings
    /// and time histories, s. Default 1 ms: a hunting cycle of ≤ 5 Hz then has
    /// ≥ 200 samples, so a sampled peak misses the true one by < 1 − cos(π/200)
    /// ≈ 1.2e-4 relative.
    pub sample_interval: f64,
}

impl Default for IntegratorSettings {
    fn default() -> Self {
        Self {
            method: Method::Dopri5,
            rtol: 1e-6,
            atol: 1e-8,
            max_step: f64::INFINITY,
            max_steps: 5_000_000,
            sample_interval: 1e-3,
        }
    }
}

impl IntegratorSettings {
    /// The integrator of the runs that path following and the search classify: the
    /// defaults with rtol 1e-4 and atol 1e-7.
    ///
    /// Why looser than the default: a run is only classified (a steady amplitude to
    /// `steady_tolerance` = 2e-3, a decay to `decay_fraction` = 5 %, two runs on one
    /// attractor to `same_attractor_tolerance` = 15 %) and hands its last state to the
    /// next run or to shooting, which converges it to its own Newton tolerance. rtol
    /// 1e-4 keeps the amplitude 20× finer than the tightest of those criteria.
    ///
    /// atol 1e-7 is rtol × the motion's scale (1 mm, 1 mrad: Hairer, Nørsett & Wanner I
    /// §II.4 take atol as the accuracy wanted for components near zero). With 1e-8 every
    /// zero crossing of a component tightened its error weight tenfold for a few steps.
    /// Measured (L8 of four L49 factors at levels 1 and 7, A/B/C, 48 jobs, `farm-bench`,
    /// 3 runs each, paired): the search's rhs evaluations −8.5 %, the run's CPU time
    /// −6.6 %; every critical speed within 2e-4 km/h and every path-following fold the
    /// same to 0.01 km/h, with the same branches and searches. The steps follow the tolerance only
    /// weakly (default car, B: 120.6 k accepted steps at 1e-6, 82.9 k at 1e-4; what limits
    /// them is not settled, `nonlinear` module docs), so the gain is a third, not the
    /// 100^(1/5) = 2.5× of a smooth accuracy-limited problem.
    /// Measured (issue 12, `hunting run designs/l49.json`, 294 jobs and 20 confirmation
    /// jobs, against rtol 1e-6): the search's rhs evaluations fall by a third (default
    /// car B: 1.00e6 → 0.69e6); every adopted critical speed within 0.07 km/h, by the
    /// same method on the same branch (pattern and flange contact); every search found
    /// the same runs, cycles, decays, derailments and branches, except in one
    /// confirmation job, where two upper-start cycles that both join the adopted branch
    /// fell together. Path following's own bracket moved in one job (case 36 A, decided
    /// by the trend rule both times; the adopted shooting fold is unchanged).
    pub fn classification() -> Self {
        Self {
            rtol: 1e-4,
            atol: 1e-7,
            ..Self::default()
        }
    }

    /// Checks the ranges of every field.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        positive("integrator.rtol", self.rtol)?;
        positive("integrator.atol", self.atol)?;
        if self.max_step.is_nan() || self.max_step <= 0.0 {
            return Err(DynamicsError::InvalidSetting {
                field: "integrator.max_step",
                value: self.max_step,
                expected: "a positive step in s (or infinity)",
            });
        }
        positive("integrator.sample_interval", self.sample_interval)?;
        if self.max_steps == 0 {
            return Err(DynamicsError::InvalidSetting {
                field: "integrator.max_steps",
                value: 0.0,
                expected: "at least one step",
            });
        }
        Ok(())
    }
}

/// How a run at one parameter value is classified (criteria in the docs of
/// `nonlinear::classify`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ClassifySettings {
    /// Time simulated before the first window is judged, s. Default 3 s:
    /// estimate, ≈ 5 hunting periods at 1.5 Hz, enough for the fast
    /// (suspension) transients after a speed change to die out.
    pub settle_time: f64,
    /// Length of one observation window, s. Default 2 s: estimate, ≥ 3 periods
    /// of a hunting cycle at ≥ 1.5 Hz, so (max − min)/2 over it is the amplitude.
    pub window: f64,
    /// Most time simulated at one parameter value, s. Default 100 s, measured
    /// on the default car: near the fold the transient is slow (time ∝
    /// 1/sqrt(distance), `classify` docs). In situation A, 40 s and 100 s give
    /// the same speed within 0.6 km/h. In crosswind (B, C) the fold lies within
    /// a few km/h of the Hopf point, where the damping is weak on both sides,
    /// and the speed still moves by 3–11 km/h between 40, 100 and 250 s
    /// (`Outcome::Critical::by_trend` flags those cases).
    pub max_time: f64,
    /// A cycle is steady when the primary amplitude changes by less than this
    /// fraction between successive windows, twice in a row. Default 2e-3.
    pub steady_tolerance: f64,
    /// The motion has decayed when the primary amplitude in a window falls
    /// below this fraction of the reference cycle amplitude. Default 0.05.
    pub decay_fraction: f64,
}

impl Default for ClassifySettings {
    fn default() -> Self {
        Self {
            settle_time: 3.0,
            window: 2.0,
            max_time: 100.0,
            steady_tolerance: 2e-3,
            decay_fraction: 0.05,
        }
    }
}

impl ClassifySettings {
    /// Checks the ranges of every field.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        if !(self.settle_time.is_finite() && self.settle_time >= 0.0) {
            return Err(DynamicsError::InvalidSetting {
                field: "classify.settle_time",
                value: self.settle_time,
                expected: "a non-negative time in s",
            });
        }
        positive("classify.window", self.window)?;
        if !(self.max_time.is_finite() && self.max_time >= self.settle_time + 3.0 * self.window) {
            return Err(DynamicsError::InvalidSetting {
                field: "classify.max_time",
                value: self.max_time,
                expected: "a finite time of at least settle_time + 3 windows",
            });
        }
        positive("classify.steady_tolerance", self.steady_tolerance)?;
        if !(self.decay_fraction > 0.0 && self.decay_fraction < 1.0) {
            return Err(DynamicsError::InvalidSetting {
                field: "classify.decay_fraction",
                value: self.decay_fraction,
                expected: "a fraction strictly between 0 and 1",
            });
        }
        Ok(())
    }
}

/// Settings of the nonlinear critical speed by path following. Parameters are
/// in the system's own unit; for the car that is the running speed in m/s, and
/// the defaults below are written for the car.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct NonlinearSettings {
    /// Integrator of every classified run (brute force, path following, cross-check).
    /// Default [`IntegratorSettings::classification`]: rtol 1e-4, atol 1e-8.
    pub integrator: IntegratorSettings,
    pub classify: ClassifySettings,
    /// Parameter at which the limit cycle is first sought. `None`: for the car,
    /// `(1 + start_margin)` × the linear critical speed, or `max_parameter`
    /// when there is none.
    pub start_parameter: Option<f64>,
    /// Relative margin above the linear critical speed for the start, -.
    /// Default 0.05: estimate; above the Hopf point the equilibrium is
    /// unstable, so the motion must go to the cycle, and 5 % keeps the start
    /// close to the fold region of interest.
    pub start_margin: f64,
    /// Size of the initial disturbance passed to `ParametrisedSystem::disturb`
    /// (for the car: lateral displacement of every wheelset, m). Default 8 mm:
    /// beyond the ≈ 7 mm flange clearance of the reference profiles, so the
    /// start reaches flange contact and lands on the large cycle.
    pub disturbance: f64,
    /// Step by which the parameter is lowered along the branch. Default
    /// 10 km/h: estimate; coarse steps then bisection cost fewer runs than
    /// fine steps.
    pub step: f64,
    /// Width of the final bracket around the fold. Default 1 km/h (issue 5).
    pub resolution: f64,
    /// Lowest parameter tried. Default 50 km/h: below it no high-speed car hunts.
    pub min_parameter: f64,
    /// The multi-start search for the lowest fold over all cycle branches
    /// (`nonlinear::search_critical`).
    pub search: super::SearchSettings,
    /// Parameter used as start when there is no linear critical speed and no
    /// `start_parameter`. Default 1500 km/h: above every linear critical speed
    /// in the seed's Table 2 (at most 1292 km/h).
    pub max_parameter: f64,
}

impl Default for NonlinearSettings {
    fn default() -> Self {
        Self {
            integrator: IntegratorSettings::classification(),
            classify: ClassifySettings::default(),
            start_parameter: None,
            start_margin: 0.05,
            disturbance: 8e-3,
            step: 10.0 * KMH,
            resolution: 1.0 * KMH,
            min_parameter: 50.0 * KMH,
            search: super::SearchSettings::default(),
            max_parameter: 1500.0 * KMH,
        }
    }
}

impl NonlinearSettings {
    /// Checks the ranges of every field.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        self.integrator.validate()?;
        self.classify.validate()?;
        self.search.validate()?;
        if let Some(start) = self.start_parameter
            && !start.is_finite()
        {
            return Err(DynamicsError::InvalidSetting {
                field: "start_parameter",
                value: start,
                expected: "a finite parameter value",
            });
        }
        if !(self.start_margin.is_finite() && self.start_margin >= 0.0) {
            return Err(DynamicsError::InvalidSetting {
                field: "start_margin",
                value: self.start_margin,
                expected: "a non-negative fraction",
            });
        }
        if !self.disturbance.is_finite() {
            return Err(DynamicsError::InvalidSetting {
                field: "disturbance",
                value: self.disturbance,
                expected: "a finite disturbance",
            });
        }
        positive("step", self.step)?;
        positive("resolution", self.resolution)?;
        if self.resolution > self.step {
            return Err(DynamicsError::InvalidSetting {
                field: "resolution",
                value: self.resolution,
                expected: "a resolution no larger than the step",
            });
        }
        if !self.min_parameter.is_finite() {
            return Err(DynamicsError::InvalidSetting {
                field: "min_parameter",
                value: self.min_parameter,
                expected: "a finite parameter value",
            });
        }
        if !(self.max_parameter.is_finite() && self.max_parameter > self.min_parameter) {
            return Err(DynamicsError::InvalidSetting {
                field: "max_parameter",
                value: self.max_parameter,
                expected: "a finite value above min_parameter",
            });
        }
        Ok(())
    }
}

/// Settings of a ramp simulation: the parameter falls linearly with time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RampSettings {
    pub integrator: IntegratorSettings,
    /// Parameter at which the ramp starts (on the cycle). For the car, m/s.
    pub start_parameter: f64,
    /// Parameter at which the ramp ends if the cycle has not collapsed.
    pub end_parameter: f64,
    /// Rate of decrease, parameter units per second (> 0). Default
    /// 0.5 km/h per s: estimate, slow against the transient near the fold
    /// so that the collapse lags the fold by ~ a km/h.
    pub rate: f64,
    /// Time on the cycle at the start parameter before the ramp begins, s.
    pub settle_time: f64,
    /// Length of the envelope windows, s (see `ClassifySettings::window`).
    pub window: f64,
    /// Collapse: the primary amplitude in a window falls below this fraction of
    /// the first window's amplitude.
    pub decay_fraction: f64,
    /// Size of the disturbance that puts the start on the cycle (see `NonlinearSettings::disturbance`).
    pub disturbance: f64,
}

impl Default for RampSettings {
    fn default() -> Self {
        Self {
            integrator: IntegratorSettings::default(),
            start_parameter: 400.0 * KMH,
            end_parameter: 50.0 * KMH,
            rate: 0.5 * KMH,
            settle_time: 5.0,
            window: 1.0,
            decay_fraction: 0.05,
            disturbance: 8e-3,
        }
    }
}

impl RampSettings {
    /// Checks the ranges of every field.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        self.integrator.validate()?;
        positive("ramp.rate", self.rate)?;
        positive("ramp.window", self.window)?;
        if !(self.start_parameter.is_finite()
            && self.end_parameter.is_finite()
            && self.start_parameter > self.end_parameter)
        {
            return Err(DynamicsError::InvalidSetting {
                field: "ramp.start_parameter",
                value: self.start_parameter,
                expected: "a finite value above a finite end_parameter",
            });
        }
        if !(self.settle_time.is_finite() && self.settle_time >= 0.0) {
            return Err(DynamicsError::InvalidSetting {
                field: "ramp.settle_time",
                value: self.settle_time,
                expected: "a non-negative time in s",
            });
        }
        if !(self.decay_fraction > 0.0 && self.decay_fraction < 1.0) {
            return Err(DynamicsError::InvalidSetting {
                field: "ramp.decay_fraction",
                value: self.decay_fraction,
                expected: "a fraction strictly between 0 and 1",
            });
        }
        Ok(())
    }
}

fn positive(field: &'static str, value: f64) -> Result<(), DynamicsError> {
    if value > 0.0 && value.is_finite() {
        Ok(())
    } else {
        Err(DynamicsError::InvalidSetting {
            field,
            value,
            expected: "a positive finite value",
        })
    }
}
