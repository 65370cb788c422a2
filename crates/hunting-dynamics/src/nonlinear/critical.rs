//! The study-level nonlinear critical speed: which fold is adopted and when shooting refines
//! path following. [`critical_speed`] runs the multi-start search ([`search_critical`]: the
//! lowest fold over every stable branch found from large and small starts above the linear
//! critical speed), shooting on the adopted branch when [`Refine`] asks for it
//! ([`refine_by_shooting`]), and the cross-check at V_n ± the offset ([`cross_check`]).
//! A shooting or cross-check failure does not fail the analysis: path following's fold stands
//! and the error is recorded beside it.

use serde::{Deserialize, Serialize};

use super::HuntingModel;
use super::{
    CarShooting, CrossCheck, MotionState, NonlinearResult, NonlinearSettings, Outcome,
    SearchResult, ShootingSettings, cross_check, refine_by_shooting, search_critical,
};
use crate::error::DynamicsError;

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
}

impl CriticalMethod {
    /// `path_following` or `shooting`, as the results record names it.
    pub fn as_str(self) -> &'static str {
        match self {
            CriticalMethod::PathFollowing => "path_following",
            CriticalMethod::Shooting => "shooting",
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
}

impl NonlinearAnalysis {
    /// The adopted nonlinear critical speed, m/s, and the method that gave it: shooting's
    /// fold when shooting ran and found one, else path following's.
    pub fn critical(&self) -> Option<(f64, CriticalMethod)> {
        if let Some(Ok(r)) = &self.shooting
            && let Some(fold) = r.result.fold
        {
            return Some((fold.parameter, CriticalMethod::Shooting));
        }
        self.path
            .critical()
            .map(|v| (v, CriticalMethod::PathFollowing))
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
                observables: system
                    .observables()
                    .iter()
                    .map(|o| o.name.clone())
                    .collect(),
                bifurcation: Vec::new(),
                stats: search.stats,
            },
        },
    };
    let wanted = match (&path.outcome, settings.refine) {
        (Outcome::Critical { by_trend, .. }, Refine::ByTrend) => *by_trend,
        (Outcome::Critical { .. }, Refine::Always) => true,
        _ => false,
    };
    let shooting = wanted.then(|| {
        refine_by_shooting(model, &path, linear_critical, &settings.shooting)
            .map_err(|e| e.to_string())
    });
    let mut analysis = NonlinearAnalysis {
        path,
        shooting,
        search: Some(search),
        cross_check: None,
    };
    if let Some((vn, method)) = analysis.critical()
        && let Some(start) = cross_check_start(&analysis, method)
    {
        analysis.cross_check =
            Some(cross_check(system, vn, &start, &settings.nonlinear).map_err(|e| e.to_string()));
    }
    Ok(analysis)
}

/// A state on the adopted cycle near the fold for the cross-check: the stable orbit nearest
/// the shooting fold, or else path following's lowest cycle that settled by the amplitude
/// criterion (one decided by the trend rule may be a slow transient below the fold), or else
/// its lowest cycle.
fn cross_check_start(analysis: &NonlinearAnalysis, method: CriticalMethod) -> Option<Vec<f64>> {
    if method == CriticalMethod::Shooting
        && let Some(Ok(refined)) = &analysis.shooting
        && let Some(orbit) = refined
            .result
            .branch
            .iter()
            .filter(|o| o.stable && !o.state.is_empty())
            .min_by(|a, b| a.parameter.total_cmp(&b.parameter))
    {
        return Some(orbit.state.clone());
    }
    let settled = analysis
        .path
        .bifurcation
        .iter()
        .filter(|p| {
            p.state == MotionState::LimitCycle && !p.final_state.is_empty() && !p.decided_by_trend
        })
        .min_by(|a, b| a.parameter.total_cmp(&b.parameter));
    settled
        .or_else(|| analysis.path.lowest_cycle())
        .map(|p| p.final_state.clone())
}
