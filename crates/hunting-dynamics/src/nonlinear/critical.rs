//! The study-level nonlinear critical speed: which fold is adopted and when shooting refines
//! path following. [`critical_speed`] runs the multi-start search ([`search_critical`]: the
//! lowest fold over every stable branch found from large and small starts above the linear
//! critical speed), shooting on the adopted branch when [`Refine`] asks for it
//! ([`refine_by_shooting`]), and the cross-check at V_n ± the offset ([`cross_check`]).
//! A shooting or cross-check failure does not fail the analysis: path following's fold stands
//! and the error is recorded beside it.
//!
//! **The answer respects every observation** (issue 33). The adopted speed must not lie above
//! a speed at which a run of the analysis kept a cycle. When the cross-check run below V_n
//! keeps its amplitude (it oscillates where it must decay), the analysis goes lower: a
//! [`Descent`] classifies a run from that run's last state at its speed (the classifier's
//! full time, with the extension of a flat amplitude, `classify` rule 4) and, if the cycle
//! holds, follows it down by path following at half the step to its fold, refines that fold
//! by shooting when path following's bracket was decided by trend ([`Refine`]), and checks
//! again at the new fold. If the cycle does not hold when classified in full, the 30 s
//! cross-check saw a slow transient: the check is repeated at the same V_n for
//! `1 + EXTENSION_FACTOR` times its time. At most [`MAX_DESCENTS`] descents; a disagreement
//! left after them makes the analysis [`Resolution::Unresolved`], with both speeds, and the
//! adopted speed is then the lower of V_n and the lowest speed that kept a cycle
//! ([`NonlinearAnalysis::critical`]), the safe side.

use serde::{Deserialize, Serialize};

use super::BranchEnd;
use super::HuntingModel;
use super::classify::EXTENSION_FACTOR;
use super::path_following::{classify_run, follow_from};
use super::{
    CarShooting, CrossCheck, MotionState, NonlinearResult, NonlinearSettings, Outcome,
    ParametrisedSystem, SearchResult, ShootingSettings, cross_check, refine_by_shooting,
    search_critical,
};
use crate::error::DynamicsError;

/// Most descents below a disagreeing cross-check before the analysis is unresolved. Three:
/// estimate; each descent follows the cycle to a fold of its own, and a branch that keeps
/// giving a lower fold after three is not converging on one.
pub const MAX_DESCENTS: usize = 3;

/// When the path-following fold is refined by shooting.
///
/// Default `by_trend`: where both ends of the bracket settled by the amplitude criterion,
/// path following is converged to its resolution (situation A of the default car: 250.3 km/h
/// against 251.0 by shooting, and the step, tolerance and disturbance tests move it by
/// < 1 km/h); where the trend rule decided, transients outlast the time limit and path
/// following is low by up to 6 km/h (situation C: 304.5 against 310.3 km/h), which shooting
/// does not depend on.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Refine {
    /// When a run at path following's bracket was decided by the trend rule.
    #[default]
    ByTrend,
    /// Always.
    Always,
    /// Never.
    Never,
}

/// Which method gave the adopted nonlinear critical speed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CriticalMethod {
    /// Path following's fold (bisected between a decayed run and a kept cycle).
    PathFollowing,
    /// The fold of the periodic-orbit branch by shooting and continuation.
    Shooting,
    /// An unresolved analysis (`Resolution::Unresolved`): the lowest speed at which a
    /// cross-check run kept its cycle, below every fold found.
    CrossCheck,
    /// A supercritical Hopf bifurcation (`Resolution::Supercritical`): the stable cycles
    /// begin at the linear critical speed, which is the answer.
    Hopf,
}

impl CriticalMethod {
    /// `path_following` or `shooting`, as the results record names it.
    pub fn as_str(self) -> &'static str {
        match self {
            CriticalMethod::PathFollowing => "path_following",
            CriticalMethod::Shooting => "shooting",
            CriticalMethod::CrossCheck => "cross_check",
            CriticalMethod::Hopf => "hopf",
        }
    }
}

/// Everything [`critical_speed`] is set by.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
pub struct CriticalSpeedSettings {
    /// Path following, the search and the cross-check.
    pub nonlinear: NonlinearSettings,
    /// When shooting refines the fold.
    pub refine: Refine,
    /// Shooting and continuation.
    pub shooting: ShootingSettings,
}

/// The multi-start search, shooting on its adopted branch, and the cross-check.
#[derive(Debug, Clone)]
pub struct NonlinearAnalysis {
    /// The adopted branch's path following (the branch with the lowest fold), or the branch or
    /// search outcome that explains why there is none.
    pub path: NonlinearResult,
    /// `None`: not asked for; `Some(Err)`: shooting failed (the message), and path
    /// following's fold stands.
    pub shooting: Option<Result<CarShooting, String>>,
    /// Every brute-force run and every branch (`None` in hand-built analyses).
    pub search: Option<SearchResult>,
    /// Runs at V_n ± the offset from the adopted branch's lowest cycle.
    pub cross_check: Option<Result<CrossCheck, String>>,
    /// The descents below a cross-check that oscillated where it had to decay (module
    /// docs), in order; empty when the first cross-check agreed or did not run.
    pub descents: Vec<Descent>,
}

/// One descent below a disagreeing cross-check (module docs).
#[derive(Debug, Clone)]
pub struct Descent {
    /// Speed of the cross-check run below V_n that kept its cycle, m/s: where it starts.
    pub from_parameter: f64,
    /// The V_n it went below, m/s.
    pub above_critical: f64,
    /// Path following from that run's last state at `from_parameter`, with half the step.
    /// `NoLimitCycle` when the first run, classified in full, decayed: the cross-check saw
    /// a slow transient.
    pub path: NonlinearResult,
    /// Shooting on `path`, when its fold was decided by trend (as [`Refine`] asks).
    pub shooting: Option<Result<CarShooting, String>>,
    /// The cross-check at this descent's fold (or, after a slow transient, the longer
    /// check at the same V_n).
    pub cross_check: Option<Result<CrossCheck, String>>,
}

impl Descent {
    /// This descent's fold, m/s, and the method: shooting's when it ran and found one,
    /// else path following's; `None` when the cycle did not hold (`NoLimitCycle`) or the
    /// path ended otherwise.
    pub fn critical(&self) -> Option<(f64, CriticalMethod)> {
        fold_of(&self.path, &self.shooting)
    }
}

/// Shooting's fold when shooting ran and found one, else path following's.
fn fold_of(
    path: &NonlinearResult,
    shooting: &Option<Result<CarShooting, String>>,
) -> Option<(f64, CriticalMethod)> {
    if let Some(Ok(r)) = shooting
        && let Some(fold) = r.result.fold
    {
        return Some((fold.parameter, CriticalMethod::Shooting));
    }
    path.critical().map(|v| (v, CriticalMethod::PathFollowing))
}

/// Which kind of run bounds the adopted fold.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum BoundingRun {
    /// A path-following run (a step or a bisection).
    PathFollowing,
    /// A stable orbit of the shooting continuation.
    Shooting,
    /// A cross-check run.
    CrossCheck,
}

impl BoundingRun {
    /// The word the results record uses.
    pub fn as_str(self) -> &'static str {
        match self {
            BoundingRun::PathFollowing => "path_following",
            BoundingRun::Shooting => "shooting",
            BoundingRun::CrossCheck => "cross_check",
        }
    }
}

/// The runs next to the adopted fold ([`NonlinearAnalysis::bounds`]), speeds in m/s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FoldBounds {
    /// The highest speed at or below the fold at which a run decayed, and its kind.
    pub decayed: Option<(f64, BoundingRun)>,
    /// The lowest speed at or above the fold at which a run kept a settled cycle.
    pub cycle: Option<(f64, BoundingRun)>,
}

/// Whether every run of the analysis agrees with the adopted speed.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Resolution {
    /// The last cross-check agrees (or none ran).
    Agreed,
    /// After [`MAX_DESCENTS`] descents the cross-check still disagrees.
    Unresolved {
        /// The adopted fold of the last descent (or of the search), m/s.
        fold: f64,
        /// The lowest speed at which a cross-check run kept a cycle, m/s; `None` when none
        /// did (the disagreement is a run above the fold that decayed).
        lowest_cycle: Option<f64>,
    },
    /// The cross-check disagrees only by a decay above the fold, and the Hopf bifurcation
    /// is supercritical: shooting from the Hopf point found no fold (its branch rose with
    /// the amplitude), no start gave one, and no run settled on a cycle below the Hopf
    /// point. A supercritical branch has its stable cycles only above the Hopf point
    /// (Kuznetsov, *Elements of Applied Bifurcation Theory*, 3rd ed., §3.5: the cycle is born
    /// at the bifurcation with amplitude ∝ √(μ − μ₀) on the side where the equilibrium is
    /// unstable), so the fold path following reported below it was a slow decay the trend
    /// rule took for a cycle, and the run above it rightly decayed; the Hopf point is the
    /// answer.
    /// Measured: the default car on S1002, 60E1 1:30, gauge 1434 mm (path following
    /// 543.6 km/h by trend, the cross-check at 545.6 km/h decayed, the Hopf point 553.4 km/h,
    /// the lowest stable orbit 555.3 km/h).
    Supercritical {
        /// The Hopf point (the linear critical speed), m/s.
        hopf: f64,
        /// Path following's fold that it replaces, m/s.
        fold: f64,
    },
}

impl NonlinearAnalysis {
    /// The adopted nonlinear critical speed, m/s, and the method that gave it: the last
    /// descent's fold when a descent found one, else shooting's fold when shooting ran and
    /// found one, else path following's. When [`Self::resolution`] is unresolved, the lower
    /// of that fold and the lowest speed at which a cross-check run kept its cycle (method
    /// `CrossCheck` then).
    pub fn critical(&self) -> Option<(f64, CriticalMethod)> {
        let fold = self.fold();
        match (self.resolution(), fold) {
            (Resolution::Supercritical { hopf, .. }, _) => Some((hopf, CriticalMethod::Hopf)),
            (
                Resolution::Unresolved {
                    lowest_cycle: Some(lowest_cycle),
                    ..
                },
                Some((v, _)),
            ) if lowest_cycle < v => Some((lowest_cycle, CriticalMethod::CrossCheck)),
            _ => fold,
        }
    }

    /// The last cross-check that ran: the last descent's, else the first.
    pub fn last_cross_check(&self) -> Option<&Result<CrossCheck, String>> {
        self.descents
            .iter()
            .rev()
            .find_map(|d| d.cross_check.as_ref())
            .or(self.cross_check.as_ref())
    }

    /// Agreed, or unresolved with both speeds: the last cross-check oscillated below the
    /// adopted fold, or decayed above it.
    pub fn resolution(&self) -> Resolution {
        let Some((fold, _)) = self.fold() else {
            return Resolution::Agreed;
        };
        match self.last_cross_check() {
            Some(Ok(c)) if !c.agrees => {
                let lowest_cycle = self
                    .cross_checks()
                    .flat_map(|c| [&c.above, &c.below])
                    .filter(|r| r.oscillating)
                    .map(|r| r.parameter)
                    .min_by(f64::total_cmp);
                match (lowest_cycle, self.supercritical_hopf()) {
                    (None, Some(hopf)) if hopf > fold => Resolution::Supercritical { hopf, fold },
                    _ => Resolution::Unresolved { fold, lowest_cycle },
                }
            }
            _ => Resolution::Agreed,
        }
    }

    /// The runs that bound the adopted fold (its justification): the highest speed below
    /// it at which a run decayed, and the lowest speed at or above it at which a run kept a
    /// settled cycle (path following settled by the amplitude criterion, a stable shooting
    /// orbit, a cross-check run that kept its amplitude). `None` without a fold.
    pub fn bounds(&self) -> Option<FoldBounds> {
        let (vn, _) = self.critical()?;
        let mut below: Option<(f64, BoundingRun)> = None;
        let mut above: Option<(f64, BoundingRun)> = None;
        let mut consider_below = |v: f64, run: BoundingRun| {
            if v <= vn && below.is_none_or(|(b, _)| v > b) {
                below = Some((v, run));
            }
        };
        let mut consider_above = |v: f64, run: BoundingRun| {
            if v >= vn && above.is_none_or(|(a, _)| v < a) {
                above = Some((v, run));
            }
        };
        let adopting = self.adopting();
        for p in &adopting.0.bifurcation {
            match p.state {
                MotionState::Decayed => consider_below(p.parameter, BoundingRun::PathFollowing),
                MotionState::LimitCycle if !p.decided_by_trend => {
                    consider_above(p.parameter, BoundingRun::PathFollowing)
                }
                MotionState::LimitCycle => {}
            }
        }
        if let Some(Ok(r)) = adopting.1 {
            for o in r.result.branch.iter().filter(|o| o.stable) {
                consider_above(o.parameter, BoundingRun::Shooting);
            }
        }
        for c in self.cross_checks() {
            for r in [&c.above, &c.below] {
                if r.oscillating {
                    consider_above(r.parameter, BoundingRun::CrossCheck);
                } else {
                    consider_below(r.parameter, BoundingRun::CrossCheck);
                }
            }
        }
        Some(FoldBounds {
            decayed: below,
            cycle: above,
        })
    }

    /// The path following and shooting the adopted fold comes from: the last descent that
    /// found a fold, else the search's adopted branch.
    pub fn adopting(&self) -> (&NonlinearResult, &Option<Result<CarShooting, String>>) {
        self.descents
            .iter()
            .rev()
            .find(|d| d.critical().is_some())
            .map_or((&self.path, &self.shooting), |d| (&d.path, &d.shooting))
    }

    /// The Hopf point, m/s, when the adopted shooting shows the bifurcation supercritical
    /// (see [`Resolution::Supercritical`]): its result has no fold and ended
    /// `Supercritical`, no start gave a fold, and path following settled no cycle (by the
    /// amplitude criterion, not by trend) below it. That no cross-check run kept a cycle is
    /// the caller's condition ([`Self::resolution`]: no `lowest_cycle`).
    fn supercritical_hopf(&self) -> Option<f64> {
        let (path, shooting) = self.adopting();
        let Some(Ok(refined)) = shooting else {
            return None;
        };
        if refined.result.fold.is_some()
            || refined.result.end != BranchEnd::Supercritical
            || refined.candidates.iter().any(|c| c.fold.is_some())
        {
            return None;
        }
        let hopf = refined
            .candidates
            .iter()
            .find(|c| c.start == "hopf")?
            .start_parameter;
        let settled_below = path.bifurcation.iter().any(|p| {
            p.state == MotionState::LimitCycle && !p.decided_by_trend && p.parameter < hopf
        });
        (!settled_below).then_some(hopf)
    }

    /// Every cross-check that ran: the first, then the descents'.
    fn cross_checks(&self) -> impl Iterator<Item = &CrossCheck> {
        std::iter::once(&self.cross_check)
            .chain(self.descents.iter().map(|d| &d.cross_check))
            .filter_map(|c| match c {
                Some(Ok(c)) => Some(c),
                _ => None,
            })
    }

    /// The adopted fold before the resolution is considered (see [`Self::critical`]).
    fn fold(&self) -> Option<(f64, CriticalMethod)> {
        if let Some(found) = self.descents.iter().rev().find_map(Descent::critical) {
            return Some(found);
        }
        fold_of(&self.path, &self.shooting)
    }
}

/// The nonlinear critical speed of `model` (see the module docs): `linear_critical` (m/s) is
/// the linear critical speed when known, where the search starts above.
pub fn critical_speed(
    model: &dyn HuntingModel,
    linear_critical: Option<f64>,
    settings: &CriticalSpeedSettings,
) -> Result<NonlinearAnalysis, DynamicsError> {
    let system = model.system();
    let system = &*system;
    let search = search_critical(system, linear_critical, &settings.nonlinear)?;
    let path = match search.adopted_path() {
        Some(p) => p.clone(),
        None => match search.branches.iter().find(|b| b.joins.is_none()) {
            Some(b) => b.path.clone(),
            None => NonlinearResult {
                outcome: Outcome::NoLimitCycle {
                    start_parameter: search.start_parameters.first().copied().unwrap_or(f64::NAN),
                },
                observables: observable_names(system),
                bifurcation: Vec::new(),
                stats: search.stats,
            },
        },
    };
    let shooting = wants_shooting(&path, settings.refine).then(|| {
        refine_by_shooting(model, &path, linear_critical, &settings.shooting)
            .map_err(|e| e.to_string())
    });
    let mut analysis = NonlinearAnalysis {
        path,
        shooting,
        search: Some(search),
        cross_check: None,
        descents: Vec::new(),
    };
    if let Some((vn, method)) = analysis.critical()
        && let Some(start) = cross_check_start(&analysis.path, &analysis.shooting, method)
    {
        analysis.cross_check =
            Some(cross_check(system, vn, &start, &settings.nonlinear).map_err(|e| e.to_string()));
    }
    descend(model, linear_critical, settings, &mut analysis);
    Ok(analysis)
}

/// The descents of the module docs, appended to `analysis.descents`.
fn descend(
    model: &dyn HuntingModel,
    linear_critical: Option<f64>,
    settings: &CriticalSpeedSettings,
    analysis: &mut NonlinearAnalysis,
) {
    let system = model.system();
    let system: &dyn ParametrisedSystem = &*system;
    let mut fine = settings.nonlinear.clone();
    fine.step = (0.5 * fine.step).max(fine.resolution);
    while analysis.descents.len() < MAX_DESCENTS {
        let Some(Ok(check)) = analysis.last_cross_check() else {
            return;
        };
        // Only a cycle below V_n is a reason to go lower; a decay above it is reported.
        if check.agrees || !check.below.oscillating || check.below.final_state.is_empty() {
            return;
        }
        let Some((vn, method)) = analysis.fold() else {
            return;
        };
        let below = check.below.clone();
        let first = match classify_run(
            system,
            below.parameter,
            &below.final_state,
            Some(below.last_amplitude),
            &fine,
        ) {
            Ok(run) => run,
            Err(e) => {
                analysis.descents.push(Descent {
                    from_parameter: below.parameter,
                    above_critical: vn,
                    path: failed_path(system, below.parameter, e.to_string()),
                    shooting: None,
                    cross_check: None,
                });
                return;
            }
        };
        let path = follow_from(system, first, &fine);
        let mut descent = Descent {
            from_parameter: below.parameter,
            above_critical: vn,
            path,
            shooting: None,
            cross_check: None,
        };
        match &descent.path.outcome {
            Outcome::Critical { .. } => {
                descent.shooting = wants_shooting(&descent.path, settings.refine).then(|| {
                    refine_by_shooting(model, &descent.path, linear_critical, &settings.shooting)
                        .map_err(|e| e.to_string())
                });
                if let Some((v, method)) = descent.critical()
                    && let Some(start) = cross_check_start(&descent.path, &descent.shooting, method)
                {
                    descent.cross_check = Some(
                        cross_check(system, v, &start, &settings.nonlinear)
                            .map_err(|e| e.to_string()),
                    );
                }
            }
            // Classified in full, the cycle the cross-check kept decays: a slow transient.
            // The check at the same V_n is repeated for longer.
            Outcome::NoLimitCycle { .. } => {
                let mut longer = settings.nonlinear.clone();
                longer.search.cross_check_time *= 1.0 + EXTENSION_FACTOR;
                let (path, shooting) = analysis.adopting();
                if let Some(start) = cross_check_start(path, shooting, method) {
                    descent.cross_check =
                        Some(cross_check(system, vn, &start, &longer).map_err(|e| e.to_string()));
                }
                let repeated_agrees = matches!(&descent.cross_check, Some(Ok(c)) if c.agrees);
                analysis.descents.push(descent);
                if !repeated_agrees {
                    return;
                }
                continue;
            }
            // The cycle held to the lowest speed, or a run failed: nothing lower to check.
            _ => {
                analysis.descents.push(descent);
                return;
            }
        }
        analysis.descents.push(descent);
    }
}

/// Whether shooting refines `path`'s fold under `refine` (a fold it found, decided by the
/// trend rule for `ByTrend`).
fn wants_shooting(path: &NonlinearResult, refine: Refine) -> bool {
    match (&path.outcome, refine) {
        (Outcome::Critical { by_trend, .. }, Refine::ByTrend) => *by_trend,
        (Outcome::Critical { .. }, Refine::Always) => true,
        _ => false,
    }
}

/// The names of `system`'s observables, as a result lists them.
fn observable_names(system: &dyn ParametrisedSystem) -> Vec<String> {
    system
        .observables()
        .iter()
        .map(|o| o.name.clone())
        .collect()
}

/// A path that failed at its first run.
fn failed_path(system: &dyn ParametrisedSystem, parameter: f64, error: String) -> NonlinearResult {
    NonlinearResult {
        outcome: Outcome::Failed { parameter, error },
        observables: observable_names(system),
        bifurcation: Vec::new(),
        stats: Default::default(),
    }
}

/// A state on the adopted cycle near the fold for the cross-check: the stable orbit nearest
/// the shooting fold, or else path following's lowest cycle that settled by the amplitude
/// criterion (one decided by the trend rule may be a slow transient below the fold), or else
/// its lowest cycle.
fn cross_check_start(
    path: &NonlinearResult,
    shooting: &Option<Result<CarShooting, String>>,
    method: CriticalMethod,
) -> Option<Vec<f64>> {
    if method == CriticalMethod::Shooting
        && let Some(Ok(refined)) = shooting
        && let Some(orbit) = refined
            .result
            .branch
            .iter()
            .filter(|o| o.stable && !o.state.is_empty())
            .min_by(|a, b| a.parameter.total_cmp(&b.parameter))
    {
        return Some(orbit.state.clone());
    }
    let settled = path
        .bifurcation
        .iter()
        .filter(|p| {
            p.state == MotionState::LimitCycle && !p.final_state.is_empty() && !p.decided_by_trend
        })
        .min_by(|a, b| a.parameter.total_cmp(&b.parameter));
    settled
        .or_else(|| path.lowest_cycle())
        .map(|p| p.final_state.clone())
}
