//! The car as a `ParametrisedSystem` (the parameter is the running speed, m/s) and as a
//! `HuntingModel`, and the nonlinear critical speed of any `HuntingModel`.

use serde::{Deserialize, Serialize};

use super::{
    BranchEnd, BranchPoint, HuntingModel, MotionState, NonlinearResult, Observable,
    ParametrisedSystem, ShootingResult, ShootingSettings, ShootingStart, fold_by_shooting,
    fold_from_hopf,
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

    /// The car is mirror symmetric when its aerodynamic loads are (no crosswind,
    /// or none at all): both wheels and rails carry one profile, mirrored
    /// (`contact::geometry` docs), and every suspension element has one value
    /// for both sides (`VehicleParams`). Checked by `tests/it/car_invariants.rs`.
    fn mirror(&self, x: &[f64]) -> Option<Vec<f64>> {
        let aero = self.car.aerodynamics();
        (*aero == aero.mirrored()).then(|| state::mirror(x))
    }

    /// Moves every wheelset laterally by `size` m (toward the left rail for
    /// `size > 0`), everything else at the equilibrium: with `size` beyond the
    /// flange clearance all four flanges are hit at the start.
    fn disturb(&self, x: &mut [f64], size: f64) {
        for i in 0..4 {
            x[state::wheelset_lateral(i)] += size;
        }
    }

    /// The starts of the multi-start search (True 1999; Polach & Kaiser 2012 start
    /// brute-force runs from several shapes): the six wheelset shapes of
    /// [`super::StartPattern::four_wheelset_shapes`].
    fn start_patterns(&self) -> Vec<super::StartPattern> {
        super::StartPattern::four_wheelset_shapes(
            Car::STATES,
            std::array::from_fn(state::wheelset_lateral),
        )
    }
}

impl HuntingModel for Car {
    fn system(&self) -> Box<dyn ParametrisedSystem + '_> {
        Box::new(CarSystem::new(self))
    }
    fn model_name(&self) -> &'static str {
        "crh2"
    }
}

/// Time from a path-following state to the first upward crossing used by
/// the shooting start, s: the state is already on the cycle, so only a few
/// periods (≈ 0.7 s each) are needed to shed the transient of the last
/// speed step. Estimate; the start only has to lie in Newton's basin.
const SHOOTING_SETTLE_TIME: f64 = 3.0;
/// Margin above the linear critical speed within which a shooting fold is
/// still taken as the hunting fold, m/s (0.5 km/h: 5× the linear search's
/// default tolerance of 0.1 km/h, covering the fold's own discretisation
/// error: the default car's C fold is 310.298 km/h at rtol 1e-8 and 1e-9 and
/// at fd_step 1e-7 and 1e-6, test `the_shooting_fold_is_converged_…`).
const FOLD_ABOVE_HOPF_MARGIN: f64 = 0.5 / 3.6;
/// How far below a shooting fold path following may have settled a cycle
/// before the fold is taken to belong to the wrong branch, m/s: path
/// following's default resolution, 1 km/h (its settled verdict near the fold
/// is only that good).
const CONSISTENCY_MARGIN: f64 = 1.0 / 3.6;
/// Settled cycles tried as starts, from the lowest up. Estimate: each failed
/// start costs up to `max_newton_iterations` Jacobians.
const CYCLE_STARTS: usize = 3;

/// Time allowed to see two crossings after the settling time, s (> 2 periods).
const SHOOTING_SEARCH_TIME: f64 = 5.0;

/// Primary amplitude of the first orbit of the Hopf start, m: a tenth of the
/// fold amplitudes measured in crosswind (1.4 mm for the default car in C),
/// so that the linear mode shape is a good guess (the branch departs from it
/// by O(ε²)) while the period column of Newton's matrix (∝ ε) stays well
/// conditioned. Estimate.
const HOPF_AMPLITUDE: f64 = 1e-4;

/// One start tried by [`refine_by_shooting`] and what it gave.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ShootingCandidate {
    /// `hopf`, `lowest_settled_cycle` or `highest_cycle`.
    pub start: String,
    /// Parameter of the start (speed, m/s).
    pub start_parameter: f64,
    /// The fold found from it, m/s; `None` when none (see `error` or `end`).
    pub fold: Option<f64>,
    /// Where its continuation ended.
    pub end: Option<BranchEnd>,
    /// Why it failed or was refused.
    pub error: Option<String>,
}

/// The refinement: the branch with the lowest valid fold, and every start tried.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CarShooting {
    pub result: ShootingResult,
    pub candidates: Vec<ShootingCandidate>,
}

/// The fold of the car's hunting cycles by shooting and continuation: the
/// lowest speed at which a cycle survives, over the branches reached from
/// these starts (every one is tried):
/// 1. the Hopf point at `linear_critical` ([`fold_from_hopf`]): the branch
///    the linear instability belongs to;
/// 2. the states path following kept on cycles settled by the amplitude
///    criterion (not by the trend rule), from the lowest speed up, at most
///    `CYCLE_STARTS`, until one gives a fold, and only those more than
///    `CONSISTENCY_MARGIN` below the Hopf branch's fold: the branch of the
///    cycle path following followed;
/// 3. only if neither gives a fold: the highest speed on the cycle (the start
///    of path following, above the linear critical speed).
///
/// If path following settled a cycle more than `CONSISTENCY_MARGIN` below
/// the lowest fold found, a branch was missed: `ShootingMissedBranch`.
///
/// Why more than one: the branches need not be one. Measured on the default
/// car in situation A, the branch from the Hopf point at 320.8 km/h folds at
/// once, at 320.66 km/h and 2.15 mm, while the large cycle path following
/// follows folds at 251.0 km/h; and in 8 of the 94 crosswind L49 jobs refined
/// from the Hopf point alone, path following had settled a cycle below that
/// fold (by up to 8 km/h). Folds above `linear_critical` +
/// `FOLD_ABOVE_HOPF_MARGIN` are refused (`FoldAboveHopf`: the fold of the
/// hunting cycle lies at or below the Hopf point, seed §5). When no start
/// gives a fold and the Hopf branch is supercritical, that result is
/// returned (`BranchEnd::Supercritical`, no fold). Errors: the last failure
/// when every start fails, or `NoCycleCrossing` when there was nothing to
/// start from.
pub fn refine_by_shooting<M: HuntingModel + ?Sized>(
    car: &M,
    path: &NonlinearResult,
    linear_critical: Option<f64>,
    settings: &ShootingSettings,
) -> Result<CarShooting, DynamicsError> {
    let system = car.system();
    let system = &*system;
    let cycles: Vec<_> = path
        .bifurcation
        .iter()
        .filter(|p| p.state == MotionState::LimitCycle && p.final_state.len() == system.dim())
        .collect();
    let mut settled: Vec<_> = cycles.iter().filter(|p| !p.decided_by_trend).collect();
    settled.sort_by(|a, b| a.parameter.total_cmp(&b.parameter));
    let lowest_settled = settled.first().copied();
    let highest = cycles
        .iter()
        .max_by(|a, b| a.parameter.total_cmp(&b.parameter));
    let mut candidates = Vec::new();
    let mut best: Option<ShootingResult> = None;
    let mut supercritical = None;
    let mut last_error = None;
    // Keeps a result with a valid fold if it is the lowest so far; records the
    // candidate; true when this start gave a valid fold.
    let mut consider = |start: &str,
                        start_parameter: f64,
                        attempt: Result<ShootingResult, DynamicsError>,
                        best: &mut Option<ShootingResult>,
                        supercritical: &mut Option<ShootingResult>|
     -> bool {
        let mut candidate = ShootingCandidate {
            start: start.to_owned(),
            start_parameter,
            fold: None,
            end: None,
            error: None,
        };
        match attempt {
            Ok(result) => {
                candidate.end = Some(result.end);
                candidate.fold = result.fold.map(|f| f.parameter);
                let refused = match (result.fold, linear_critical) {
                    (Some(fold), Some(vc)) if fold.parameter > vc + FOLD_ABOVE_HOPF_MARGIN => {
                        Some(DynamicsError::FoldAboveHopf {
                            fold: fold.parameter,
                            linear: vc,
                            margin: FOLD_ABOVE_HOPF_MARGIN,
                        })
                    }
                    _ => None,
                };
                if let Some(e) = refused {
                    candidate.error = Some(e.to_string());
                    last_error = Some(e);
                } else if let Some(fold) = result.fold {
                    let lower = best
                        .as_ref()
                        .and_then(|b| b.fold)
                        .is_none_or(|b| fold.parameter < b.parameter);
                    if lower {
                        *best = Some(result);
                    }
                } else if result.end == BranchEnd::Supercritical {
                    *supercritical = Some(result);
                } else {
                    let e = DynamicsError::NoFold {
                        start_parameter,
                        end: format!("{:?}", result.end),
                        lowest_parameter: result
                            .branch
                            .iter()
                            .map(|o| o.parameter)
                            .fold(f64::INFINITY, f64::min),
                    };
                    candidate.error = Some(e.to_string());
                    last_error = Some(e);
                }
            }
            Err(e) => {
                candidate.error = Some(e.to_string());
                last_error = Some(e);
            }
        }
        let valid = candidate.fold.is_some() && candidate.error.is_none();
        candidates.push(candidate);
        valid
    };
    let from_cycle = |point: &BranchPoint| {
        ShootingStart::by_simulation(
            system,
            point.parameter,
            &point.final_state,
            SHOOTING_SETTLE_TIME,
            SHOOTING_SEARCH_TIME,
            &settings.integrator,
        )
        .and_then(|start| fold_by_shooting(system, &start, settings))
    };
    if let Some(vc) = linear_critical {
        let attempt = fold_from_hopf(system, vc, HOPF_AMPLITUDE, settings);
        consider("hopf", vc, attempt, &mut best, &mut supercritical);
    }
    // The settled cycles from the lowest up, until one gives a fold: the lowest may
    // lie just below the fold (a slow transient that looked steady), where Newton
    // finds no cycle. At most `CYCLE_STARTS` of them.
    let hopf_fold = best.as_ref().and_then(|b| b.fold).map(|f| f.parameter);
    for point in settled.iter().take(CYCLE_STARTS) {
        // Settled cycles not below the Hopf branch's fold by more than path following's
        // resolution agree with it: path following saw nothing lower to look for (they
        // are in ascending order). Measured in the L49 study after issue 10: every cycle
        // start within that margin of a Hopf fold failed (Newton diverged, or no fold:
        // the "settled" run was a slow transient at the fold) after 1–9e6 rhs evaluations.
        if hopf_fold.is_some_and(|f| point.parameter >= f - CONSISTENCY_MARGIN) {
            break;
        }
        let attempt = from_cycle(point);
        if consider(
            "settled_cycle",
            point.parameter,
            attempt,
            &mut best,
            &mut supercritical,
        ) {
            break;
        }
    }
    // The highest cycle, unless it was already tried as a settled cycle (measured in the
    // L49 study: c15-C tried the cycle at 359.4 km/h twice).
    let tried = |p: f64| settled.iter().take(CYCLE_STARTS).any(|s| s.parameter == p);
    if best.is_none()
        && let Some(point) = highest
        && !tried(point.parameter)
    {
        let attempt = from_cycle(point);
        consider(
            "highest_cycle",
            point.parameter,
            attempt,
            &mut best,
            &mut supercritical,
        );
    }
    // A cycle path following settled below the adopted fold means a branch was missed.
    if let (Some(result), Some(low)) = (&best, lowest_settled)
        && let Some(fold) = result.fold
        && low.parameter < fold.parameter - CONSISTENCY_MARGIN
    {
        return Err(DynamicsError::ShootingMissedBranch {
            fold: fold.parameter,
            settled: low.parameter,
            candidates: candidates
                .iter()
                .map(|c| {
                    format!(
                        "{} at {:.2}: {}",
                        c.start,
                        c.start_parameter,
                        c.error
                            .clone()
                            .unwrap_or_else(|| format!("fold {:?}", c.fold))
                    )
                })
                .collect::<Vec<_>>()
                .join("; "),
        });
    }
    match best.or(supercritical) {
        Some(result) => Ok(CarShooting { result, candidates }),
        None => Err(last_error.unwrap_or(DynamicsError::NoCycleCrossing {
            parameter: path.bifurcation.first().map_or(f64::NAN, |p| p.parameter),
            crossings: 0,
            settle_time: 0.0,
            end_time: 0.0,
        })),
    }
}
