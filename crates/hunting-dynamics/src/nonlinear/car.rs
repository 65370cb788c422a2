//! The car as a `ParametrisedSystem` (the parameter is the running speed, m/s)
//! and its nonlinear critical speed.

use super::{
    BranchEnd, MotionState, NonlinearResult, NonlinearSettings, Observable, ParametrisedSystem,
    ShootingResult, ShootingSettings, ShootingStart, fold_by_shooting, fold_from_hopf,
    follow_branch,
};
use crate::DynamicsError;
use crate::car::{Car, state};

/// The car seen by path following: speed (m/s) is the parameter; the
/// observables are the lateral displacements (m) of the four wheelsets
/// (leading first, the primary observable), the two bogie frames and the car body.
#[derive(Debug, Clone)]
pub struct CarSystem<'a> {
    car: &'a Car,
    observables: Vec<Observable>,
}

impl<'a> CarSystem<'a> {
    pub fn new(car: &'a Car) -> Self {
        let mut observables: Vec<Observable> = (0..4)
            .map(|i| Observable::new(format!("wheelset{}.y", i + 1), state::wheelset_lateral(i)))
            .collect();
        observables.extend((0..2).map(|b| {
            Observable::new(
                format!("bogie{}.y", b + 1),
                state::bogie(b) + state::LATERAL,
            )
        }));
        observables.push(Observable::new("body.y", state::CAR_BODY + state::LATERAL));
        Self { car, observables }
    }

    pub fn car(&self) -> &Car {
        self.car
    }
}

impl ParametrisedSystem for CarSystem<'_> {
    fn dim(&self) -> usize {
        Car::STATES
    }

    fn rhs(&self, speed: f64, x: &[f64], dx: &mut [f64]) -> Result<(), DynamicsError> {
        self.car.rhs(speed, x, dx)
    }

    fn equilibrium(&self, speed: f64) -> Result<Vec<f64>, DynamicsError> {
        self.car.equilibrium(speed)
    }

    fn observables(&self) -> &[Observable] {
        &self.observables
    }

    fn flange_contact(&self, x: &[f64]) -> bool {
        self.car.flange_contact(x)
    }

    /// Moves every wheelset laterally by `size` m (toward the left rail for
    /// `size > 0`), everything else at the equilibrium: with `size` beyond the
    /// flange clearance all four flanges are hit at the start.
    fn disturb(&self, x: &mut [f64], size: f64) {
        for i in 0..4 {
            x[state::wheelset_lateral(i)] += size;
        }
    }
}

/// The nonlinear critical speed of `car`, m/s, by path following (seed §5).
///
/// Start: `settings.start_parameter` if set, else `(1 + start_margin)` ×
/// `linear_critical` (above the linear critical speed the equilibrium is
/// unstable, so the motion cannot stay there; with the default 8 mm
/// disturbance it reaches flange contact at once), else `max_parameter`.
pub fn nonlinear_critical_speed(
    car: &Car,
    linear_critical: Option<f64>,
    settings: &NonlinearSettings,
) -> Result<NonlinearResult, DynamicsError> {
    let start = settings.start_parameter.unwrap_or_else(|| {
        linear_critical
            .map(|v| v * (1.0 + settings.start_margin))
            .unwrap_or(settings.max_parameter)
    });
    follow_branch(&CarSystem::new(car), start, settings)
}

/// Time from a path-following state to the first upward crossing used by
/// the shooting start, s: the state is already on the cycle, so only a few
/// periods (≈ 0.7 s each) are needed to shed the transient of the last
/// speed step. Estimate; the start only has to lie in Newton's basin.
const SHOOTING_SETTLE_TIME: f64 = 3.0;
/// Margin above the linear critical speed within which a shooting fold is
/// still taken as the hunting fold, m/s (0.5 km/h: 5× the linear search's
/// default tolerance of 0.1 km/h, covering the fold's own discretisation
/// error, measured < 0.1 km/h between rtol 1e-8 and 1e-9).
const FOLD_ABOVE_HOPF_MARGIN: f64 = 0.5 / 3.6;
/// Time allowed to see two crossings after the settling time, s (> 2 periods).
const SHOOTING_SEARCH_TIME: f64 = 5.0;

/// Primary amplitude of the first orbit of the Hopf start, m: a tenth of the
/// fold amplitudes measured in crosswind (1.4 mm for the default car in C),
/// so that the linear mode shape is a good guess (the branch departs from it
/// by O(ε²)) while the period column of Newton's matrix (∝ ε) stays well
/// conditioned. Estimate.
const HOPF_AMPLITUDE: f64 = 1e-4;

/// The fold of the car's hunting cycles by shooting and continuation.
///
/// Starts, in order, until one gives a fold: (1) the Hopf point at
/// `linear_critical` ([`fold_from_hopf`]): the branch of cycles the linear
/// instability belongs to; (2) the state path following kept at the lowest
/// speed whose cycle was settled by the amplitude criterion (not by the
/// trend rule), so that the continuation to the fold is short; (3) the
/// highest speed on the cycle (the start of path following, above the linear
/// critical speed, where the cycle is the only attractor). When the Hopf
/// branch is supercritical and no other start gives a fold, that result is
/// returned (`BranchEnd::Supercritical`, no fold). Errors: the last failure
/// when every start fails, or `NoCycleCrossing` when path following kept no
/// cycle state and there was no Hopf start.
///
/// A fold above `linear_critical` (+ `FOLD_ABOVE_HOPF_MARGIN`) is refused
/// (`FoldAboveHopf`): the hunting cycle is born at the Hopf point, so its fold
/// lies at or below it (seed §5); a fold above is another branch's.
pub fn refine_by_shooting(
    car: &Car,
    path: &NonlinearResult,
    linear_critical: Option<f64>,
    settings: &ShootingSettings,
) -> Result<ShootingResult, DynamicsError> {
    let system = CarSystem::new(car);
    let cycles: Vec<_> = path
        .bifurcation
        .iter()
        .filter(|p| p.state == MotionState::LimitCycle && p.final_state.len() == Car::STATES)
        .collect();
    let lowest_settled = cycles
        .iter()
        .filter(|p| !p.decided_by_trend)
        .min_by(|a, b| a.parameter.total_cmp(&b.parameter));
    let highest = cycles
        .iter()
        .max_by(|a, b| a.parameter.total_cmp(&b.parameter));
    let mut starts: Vec<_> = lowest_settled.into_iter().chain(highest).collect();
    starts.dedup_by(|a, b| a.parameter == b.parameter);
    let mut last_error = None;
    let mut supercritical = None;
    if let Some(vc) = linear_critical {
        match fold_from_hopf(&system, vc, HOPF_AMPLITUDE, settings) {
            Ok(result)
                if let Some(fold) = result.fold
                    && fold.parameter > vc + FOLD_ABOVE_HOPF_MARGIN =>
            {
                last_error = Some(DynamicsError::FoldAboveHopf {
                    fold: fold.parameter,
                    linear: vc,
                    margin: FOLD_ABOVE_HOPF_MARGIN,
                });
            }
            Ok(result) if result.fold.is_some() => return Ok(result),
            Ok(result) if result.end == BranchEnd::Supercritical => supercritical = Some(result),
            Ok(result) => {
                last_error = Some(DynamicsError::NoFold {
                    start_parameter: vc,
                    end: format!("{:?}", result.end),
                    lowest_parameter: result
                        .branch
                        .iter()
                        .map(|o| o.parameter)
                        .fold(f64::INFINITY, f64::min),
                })
            }
            Err(e) => last_error = Some(e),
        }
    }
    for point in starts {
        let attempt = ShootingStart::by_simulation(
            &system,
            point.parameter,
            &point.final_state,
            SHOOTING_SETTLE_TIME,
            SHOOTING_SEARCH_TIME,
            &settings.integrator,
        )
        .and_then(|start| fold_by_shooting(&system, &start, settings));
        match attempt {
            Ok(result)
                if let (Some(fold), Some(vc)) = (result.fold, linear_critical)
                    && fold.parameter > vc + FOLD_ABOVE_HOPF_MARGIN =>
            {
                last_error = Some(DynamicsError::FoldAboveHopf {
                    fold: fold.parameter,
                    linear: vc,
                    margin: FOLD_ABOVE_HOPF_MARGIN,
                });
            }
            Ok(result) if result.fold.is_some() => return Ok(result),
            Ok(result) => {
                last_error = Some(DynamicsError::NoFold {
                    start_parameter: point.parameter,
                    end: format!("{:?}", result.end),
                    lowest_parameter: result
                        .branch
                        .iter()
                        .map(|o| o.parameter)
                        .fold(f64::INFINITY, f64::min),
                })
            }
            Err(e) => last_error = Some(e),
        }
    }
    if let Some(result) = supercritical {
        return Ok(result);
    }
    Err(last_error.unwrap_or(DynamicsError::NoCycleCrossing {
        parameter: path.bifurcation.first().map_or(f64::NAN, |p| p.parameter),
        crossings: 0,
        settle_time: 0.0,
        end_time: 0.0,
    }))
}
