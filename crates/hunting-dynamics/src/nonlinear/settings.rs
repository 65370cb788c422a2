//! Settings of the time integrator, path following and shooting, with their defaults and reasons.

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

/// Default parameter scale of the arclength, as a fraction of |μ_start| (for the car
/// ≈ 30 m/s at 100 m/s). Measured on the default car after issue 10 (`hunting
/// nonlinear`, A/B/C, fold in km/h and rhs evaluations of the continuation from
/// the Hopf point): at 0.1 377.37 / 368.42 / 351.41 with 2.4e6 / 1.5e6 / 4.2e6; at
/// 0.3 377.33 / 368.42 / 351.39 with 1.9e6 / 1.4e6 / 2.1e6; at 0.6 B and C as at
/// 0.3. The larger scale takes longer steps along the nearly flat stable branch
/// and turns the sharp crosswind fold without stalling; the folds move by at most
/// 0.04 km/h, below the 0.1 km/h of the linear search.
pub const DEFAULT_PARAMETER_SCALE: f64 = 0.3;

/// Settings of shooting and of the continuation in the parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct ShootingSettings {
    /// Integrator that adapts the mesh of the period map (`flow_map`) and
    /// samples the amplitudes. Default DOPRI5 at rtol 1e-7, atol 1e-10 (the
    /// car's displacements are ~1e-3 m, so atol is ~1e-7 of them): the map's
    /// global error, hence the error of the fold, is of the order of rtol.
    /// Measured on the default car after issue 10 (`hunting nonlinear`, A/B/C):
    /// the folds at rtol 1e-7 and 1e-8 agree to 0.01 km/h (377.37/377.37,
    /// 368.42/368.42, 351.41/351.42 km/h), and 1e-7 needs 35–50 % fewer rhs
    /// evaluations (2.4e6 against 3.8e6 in A), so the mesh is accuracy-limited
    /// at 1e-8. The sample interval sets the resolution of the amplitudes.
    pub integrator: IntegratorSettings,
    /// Relative finite-difference step for the monodromy matrix: component j
    /// is perturbed by `fd_step` × (s_x + |x_j|), s_x the size of the start
    /// orbit. Default 1e-7: the period map is smooth, so the forward
    /// difference balances truncation O(h) against rounding O(ε/h) near
    /// h ≈ sqrt(ε) ≈ 1.5e-8 (Seydel §7.5.1); ×7 for the rounding of the
    /// right-hand side, which sums many terms. Measured: the trivial
    /// multiplier of the normal form within 2e-8 of 1.
    pub fd_step: f64,
    /// Newton converges when the scaled max-norm residual is below this.
    /// Scaled: the state by s_x, the period by the start period. Default 1e-7:
    /// the order of the map's own error against the exact flow (the mesh's
    /// global error at `integrator.rtol` 1e-7), so that solving Φ(x) = x more
    /// closely buys nothing; far above the rounding of Φ. Measured on the L49
    /// study (issue 12), against 1e-8 (with `floquet_residual` 1e-4 against
    /// 1e-6): shooting's rhs evaluations 86.4 → 80.3 million; every critical
    /// speed within 0.21 km/h (shooting's sensitivity to its continuation
    /// path, `refine_by_shooting` docs), the same methods and branches.
    pub newton_tolerance: f64,
    /// Most Newton iterations per point. Default 12.
    pub max_newton_iterations: usize,
    /// The Jacobian is reused (with Broyden's update, `correct` docs) while
    /// the residual shrinks by at least this factor per iteration and the
    /// iterations that rate predicts to reach `newton_tolerance` fit in
    /// `max_newton_iterations`; else it is rebuilt. Default 0.7: a rebuild
    /// costs n + 2 integrations, a chord iteration one, so a slow chord that
    /// converges within the budget is far cheaper (measured on the default
    /// car, situation A, continuation from the Hopf point: 0.3 needed 19
    /// rebuilds, most of them to take a residual of 1e-7 below 1e-8).
    pub chord_contraction: f64,
    /// The monodromy matrix for the Floquet multipliers is rebuilt at the
    /// converged orbit unless the chord Jacobian was built where the scaled
    /// residual was below this (its error in M, hence in the multipliers, is
    /// of the order of that residual). Default 1e-4: 100× below the distance
    /// from 1 of the multipliers beside a fold on the car (0.974–0.997 on the
    /// stable side, L49 cases 10, C and 25, B) and far below
    /// `stable_start_margin`. The
    /// chord method's last build before convergence lies near a residual of
    /// 1e-5 (L49 case 25, B), which 1e-6 sent to a fresh build for the
    /// multipliers (measurement at `newton_tolerance`).
    pub floquet_residual: f64,
    /// Newton's matrix is rebuilt on the dominant subspace of the monodromy
    /// matrix when its multipliers above this modulus, with `subspace_guard`
    /// more, span at most half the state (module docs, "Subspace builds").
    /// Default 1e-2. 0 builds every matrix column by column (n + 2
    /// integrations), the method before the subspace builds.
    pub subspace_threshold: f64,
    /// Directions kept beyond those whose multipliers exceed
    /// `subspace_threshold` (subspace iteration's guard vectors: they catch a
    /// multiplier that grows from below the threshold). Default 4.
    pub subspace_guard: usize,
    /// Subspace builds on one subspace before the next matrix is built
    /// column by column again, which finds the dominant multipliers afresh
    /// (a multiplier below the guard's cannot grow past 1 unseen for longer
    /// than this). Default 10.
    pub subspace_reuse: usize,
    /// A subspace build serves for the Floquet multipliers only when its
    /// basis is invariant to this: ‖MV − V(VᵀMV)‖_F / ‖MV‖_F (the Ritz
    /// values' error is of this order, Saad, *Numerical Methods for Large
    /// Eigenvalue Problems*, 2nd ed., §4.3); else the matrix is built column
    /// by column. Default 3e-2: measured against the column-by-column matrix at
    /// the same orbits, the subspace build's multipliers lie within 4e-4 of its
    /// ones up to a residual of 2.5e-2 (module docs, "Subspace builds"), far
    /// below the trivial multiplier's distance from 1 on cycles over the
    /// contact table's kinks (0.04, `TRIVIAL_WINDOW`). (This said 1e-3 before
    /// issue 12's last stop; the value has been 3e-2 since the subspace builds.)
    pub subspace_residual: f64,
    /// Along a continuation the Floquet multipliers are computed at every
    /// `floquet_every`-th point, at the first and last points and at the three
    /// points around the fold; the stability of the points between is
    /// inferred from them, and a change of stability between two computed
    /// points away from the fold is resolved by computing the points between
    /// (bisection). Default 4. Measured on the default car (`hunting
    /// nonlinear`, continuation from the Hopf point, A/B/C): 0.90/0.82/1.32
    /// million rhs evaluations against 1.46/1.35/1.72 at 1 (multipliers at
    /// every point) and 0.83/0.73/1.23 at 8; the folds agree to 0.06 km/h
    /// (377.36/368.42/351.38 against 377.36/368.42/351.44 km/h at 1). 1
    /// computes them at every point. The points are counted at the coarse
    /// cap: one at the fine cap near a fold counts as `fold_step / max_step`
    /// of one (continuation docs, "Floquet multipliers").
    pub floquet_every: usize,
    /// Scale of the parameter in the arclength, in its unit (m/s for the car).
    /// Default `None`: `DEFAULT_PARAMETER_SCALE` × max(|μ_start|, 1).
    pub parameter_scale: Option<f64>,
    /// First continuation step, scaled arclength. Default 0.05.
    pub initial_step: f64,
    /// Smallest step before continuation stops, scaled. Default 1e-4.
    pub min_step: f64,
    /// Largest step, scaled. Default 0.1 (the fold is located by a quadratic
    /// through the three points around it, so its error shrinks with this).
    pub max_step: f64,
    /// Largest step around the fold, scaled (continuation docs). Default 0.01.
    pub fold_step: f64,
    /// Step growth after a point that converged in at most 3 iterations. Default 1.4.
    pub step_growth: f64,
    /// Most points on the branch. Default 200.
    pub max_points: usize,
    /// Points past the fold that must rise, each above the one before, before the
    /// continuation stops (continuation docs, "Wiggles"). Default 3.
    pub points_after_fold: usize,
    /// Continuation stops below this parameter (m/s for the car). Default −∞.
    pub min_parameter: f64,
    /// The first orbit must be stable: its largest nontrivial multiplier below
    /// 1 + this margin, else the start is refused (`UnstableStart`). The
    /// branch followed is then the attractor the start came from. Default
    /// 0.05: above the multiplier error measured on the car (the trivial
    /// multiplier within 0.04 of 1 when the cycle runs over the contact
    /// table's kinks, within 3e-4 otherwise).
    pub stable_start_margin: f64,
    /// Right-hand-side evaluations allowed for one continuation (Jacobians
    /// included); beyond, it stops with `ShootingBudget`. Default 1e7 (≈ 25 s
    /// on one core for the car at 2.4 µs per evaluation; measured: the
    /// default car's crosswind fold takes 2.6e6).
    pub max_rhs_evaluations: u64,
    /// Continuation stops when the primary amplitude falls below this
    /// fraction of the start's (the unstable branch shrinking to the Hopf
    /// point, where the orbit degenerates). Default 0.05.
    pub min_amplitude_fraction: f64,
}

impl Default for ShootingSettings {
    fn default() -> Self {
        Self {
            integrator: IntegratorSettings {
                rtol: 1e-7,
                atol: 1e-10,
                ..IntegratorSettings::default()
            },
            fd_step: 1e-7,
            newton_tolerance: 1e-7,
            max_newton_iterations: 12,
            chord_contraction: 0.7,
            floquet_residual: 1e-4,
            subspace_threshold: 1e-2,
            subspace_guard: 4,
            subspace_reuse: 10,
            subspace_residual: 3e-2,
            floquet_every: 4,
            parameter_scale: None,
            initial_step: 0.05,
            min_step: 1e-4,
            max_step: 0.1,
            step_growth: 1.4,
            fold_step: 0.01,
            max_points: 200,
            points_after_fold: 3,
            min_parameter: f64::NEG_INFINITY,
            min_amplitude_fraction: 0.05,
            stable_start_margin: 0.05,
            max_rhs_evaluations: 10_000_000,
        }
    }
}

impl ShootingSettings {
    /// Checks the ranges of every field.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        self.integrator.validate()?;
        positive("shooting.fd_step", self.fd_step)?;
        positive("shooting.newton_tolerance", self.newton_tolerance)?;
        positive("shooting.floquet_residual", self.floquet_residual)?;
        if !(self.subspace_threshold.is_finite() && (0.0..1.0).contains(&self.subspace_threshold)) {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.subspace_threshold",
                value: self.subspace_threshold,
                expected: "a modulus in [0, 1) (0: every column)",
            });
        }
        positive("shooting.subspace_residual", self.subspace_residual)?;
        if self.max_newton_iterations == 0 {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.max_newton_iterations",
                value: 0.0,
                expected: "at least one iteration",
            });
        }
        if !(self.chord_contraction > 0.0 && self.chord_contraction < 1.0) {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.chord_contraction",
                value: self.chord_contraction,
                expected: "a factor in (0, 1)",
            });
        }
        if self.floquet_every == 0 {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.floquet_every",
                value: 0.0,
                expected: "at least 1 (every point)",
            });
        }
        if let Some(scale) = self.parameter_scale {
            positive("shooting.parameter_scale", scale)?;
        }
        positive("shooting.initial_step", self.initial_step)?;
        positive("shooting.min_step", self.min_step)?;
        positive("shooting.max_step", self.max_step)?;
        positive("shooting.fold_step", self.fold_step)?;
        if self.min_step > self.initial_step || self.initial_step > self.max_step {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.initial_step",
                value: self.initial_step,
                expected: "min_step <= initial_step <= max_step",
            });
        }
        if !(self.step_growth.is_finite() && self.step_growth >= 1.0) {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.step_growth",
                value: self.step_growth,
                expected: "a factor of at least 1",
            });
        }
        if self.max_points < 3 {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.max_points",
                value: self.max_points as f64,
                expected: "at least 3 points",
            });
        }
        if self.min_parameter.is_nan() {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.min_parameter",
                value: self.min_parameter,
                expected: "a number (or -infinity)",
            });
        }
        if !(self.stable_start_margin.is_finite() && self.stable_start_margin >= 0.0) {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.stable_start_margin",
                value: self.stable_start_margin,
                expected: "a non-negative margin",
            });
        }
        if self.max_rhs_evaluations == 0 {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.max_rhs_evaluations",
                value: 0.0,
                expected: "a positive budget",
            });
        }
        if !(0.0..1.0).contains(&self.min_amplitude_fraction) {
            return Err(DynamicsError::InvalidSetting {
                field: "shooting.min_amplitude_fraction",
                value: self.min_amplitude_fraction,
                expected: "a fraction in [0, 1)",
            });
        }
        Ok(())
    }
}
