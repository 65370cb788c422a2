//! Path following (seed §5, Fig. 3): start on the limit cycle, lower the
//! parameter step by step from the last state on the cycle, and bisect the
//! fold between the lowest parameter that kept the cycle and the highest that lost it.

use std::ops::ControlFlow;
use std::time::Instant;

use super::classify::{Classifier, EXTENSION_FACTOR, MotionState, Trend, Window};
use super::integrator::{RunEnd, integrate};
use super::{
    BranchPoint, NonlinearResult, NonlinearSettings, Outcome, ParametrisedSystem, RunStats,
};
use crate::DynamicsError;

/// A classified run and where it ended.
#[derive(Debug, Clone)]
pub(crate) struct Classified {
    pub point: BranchPoint,
    pub final_state: Vec<f64>,
}

impl Classified {
    fn primary_amplitude(&self) -> f64 {
        self.point.amplitudes.first().copied().unwrap_or(0.0)
    }
}

/// The windows of one classified run and the classifier that judges them.
struct Judging {
    window: Window,
    judged: Window,
    classifier: Classifier,
    verdict: Option<MotionState>,
    /// End of the window being filled, s.
    window_end: f64,
    slack: f64,
    settle_time: f64,
    /// Length of one window, s.
    length: f64,
}

impl Judging {
    /// One sample: added to the window, which is judged when it is full (`flange_contact` is
    /// asked only of the samples a window takes, as before the windows had a type).
    fn observe(
        &mut self,
        t: f64,
        x: &[f64],
        flange_contact: impl Fn(&[f64]) -> bool,
    ) -> ControlFlow<()> {
        if t >= self.settle_time - self.slack {
            self.window.add(t, x, flange_contact(x));
        }
        if t >= self.window_end - self.slack {
            let decision = self.classifier.judge(self.window.primary_amplitude());
            self.judged = self.window.clone();
            self.window.restart();
            self.window.add(t, x, flange_contact(x));
            self.window_end += self.length;
            if let ControlFlow::Break(state) = decision {
                self.verdict = Some(state);
                return ControlFlow::Break(());
            }
        }
        ControlFlow::Continue(())
    }
}

/// Simulates at fixed parameter `mu` from `start` and classifies the motion
/// (criteria in `classify`); `reference` is the amplitude `A_ref` there
/// (`None`: the run's first window).
pub(crate) fn classify_run<S: ParametrisedSystem + ?Sized>(
    system: &S,
    mu: f64,
    start: &[f64],
    reference: Option<f64>,
    settings: &NonlinearSettings,
) -> Result<Classified, DynamicsError> {
    let wall = Instant::now();
    let c = &settings.classify;
    let x0 = system.equilibrium(mu)?;
    if x0.len() != system.dim() {
        return Err(DynamicsError::StateLength {
            expected: system.dim(),
            found: x0.len(),
        });
    }
    let observables = system.observables();
    let mut judging = Judging {
        window: Window::new(observables, &x0),
        judged: Window::new(observables, &x0),
        classifier: Classifier::new(c, reference),
        verdict: None,
        window_end: c.settle_time + c.window,
        // Half a sample of slack so that rounding of the sample grid never skips a window end.
        slack: 0.5 * settings.integrator.sample_interval,
        settle_time: c.settle_time,
        length: c.window,
    };
    let mut end = integrate(
        system,
        &|_| mu,
        0.0,
        start,
        c.max_time,
        &settings.integrator,
        |t, x| judging.observe(t, x, |x| system.flange_contact(x)),
    )?;
    let (state, decided_by_trend) = match judging.verdict {
        Some(state) => (state, false),
        None => match judging.classifier.trend() {
            Trend::Verdict(state) => (state, true),
            // Rule 4 (`classify` docs): no fall yet, so the run goes on from where it
            // stopped, judged window by window as before, for at most
            // `EXTENSION_FACTOR` × the time run.
            Trend::Flat => {
                // No verdict: the run reached `max_time`.
                let t0 = c.max_time;
                let more = integrate(
                    system,
                    &|_| mu,
                    t0,
                    &end.state,
                    t0 + EXTENSION_FACTOR * t0,
                    &settings.integrator,
                    |t, x| judging.observe(t, x, |x| system.flange_contact(x)),
                )?;
                let mut work = end.work;
                work.add(&more.work);
                end = RunEnd {
                    state: more.state,
                    work,
                };
                match judging.verdict {
                    Some(state) => (state, false),
                    None => (judging.classifier.final_verdict(), true),
                }
            }
        },
    };
    let judged = judging.judged;
    let point = BranchPoint {
        parameter: mu,
        state,
        amplitudes: judged.amplitudes(),
        frequency: judged.frequency(),
        flange_contact: judged.flange_contact,
        decided_by_trend,
        stats: RunStats::from_work(&end.work, wall.elapsed().as_secs_f64()),
        final_state: match state {
            MotionState::LimitCycle => end.state.clone(),
            MotionState::Decayed => Vec::new(),
        },
    };
    Ok(Classified {
        point,
        final_state: end.state,
    })
}

/// The nonlinear critical parameter of `system` by path following from `start`
/// (seed §5): the cycle is sought at `start` from the equilibrium disturbed by
/// `settings.disturbance`; the parameter is lowered by `settings.step` until
/// the motion decays, each run starting from the final state of the previous
/// cycle; the fold is then bisected to `settings.resolution`, every bisection
/// run starting from the last state on the cycle (at the upper end of the
/// bracket), until a run needs the end-of-time trend rule (then the bracket is
/// kept as it is and flagged `by_trend`).
pub fn follow_branch<S: ParametrisedSystem + ?Sized>(
    system: &S,
    start: f64,
    settings: &NonlinearSettings,
) -> Result<NonlinearResult, DynamicsError> {
    settings.validate()?;
    if !start.is_finite() {
        return Err(DynamicsError::InvalidSetting {
            field: "start_parameter",
            value: start,
            expected: "a finite parameter value",
        });
    }
    let Some(primary) = system.observables().first().map(|o| o.index) else {
        return Err(DynamicsError::InvalidSetting {
            field: "observables",
            value: 0.0,
            expected: "at least one observable",
        });
    };
    let mut x = system.equilibrium(start)?;
    let x0_primary = x[primary];
    system.disturb(&mut x, settings.disturbance);
    let initial_deviation = (x[primary] - x0_primary).abs();
    if !(initial_deviation.is_finite() && initial_deviation > 0.0) {
        return Err(DynamicsError::InvalidSetting {
            field: "disturbance",
            value: settings.disturbance,
            expected: "a disturbance that moves the primary observable",
        });
    }

    // The first run's reference is its own first window (`classify` docs).
    let first = classify_run(system, start, &x, None, settings)?;
    follow_inner(system, first, settings).map_err(|(_, _, e)| e)
}

/// Path following down from a classified run `first` (its point is the first
/// point of the result): the steps and bisection of [`follow_branch`]. A run
/// that fails (a derailment, a solver error) ends the branch: the result then
/// holds the points so far and `Outcome::Failed`.
pub(crate) fn follow_from<S: ParametrisedSystem + ?Sized>(
    system: &S,
    first: Classified,
    settings: &NonlinearSettings,
) -> NonlinearResult {
    match follow_inner(system, first, settings) {
        Ok(r) => r,
        Err((points, parameter, error)) => {
            let observables = system
                .observables()
                .iter()
                .map(|o| o.name.clone())
                .collect();
            finish(
                Outcome::Failed {
                    parameter,
                    error: error.to_string(),
                },
                observables,
                points,
            )
        }
    }
}

type Partial = (Vec<BranchPoint>, f64, DynamicsError);

fn follow_inner<S: ParametrisedSystem + ?Sized>(
    system: &S,
    first: Classified,
    settings: &NonlinearSettings,
) -> Result<NonlinearResult, Partial> {
    let observables: Vec<String> = system
        .observables()
        .iter()
        .map(|o| o.name.clone())
        .collect();
    let start = first.point.parameter;
    let mut points = Vec::new();
    points.push(first.point.clone());
    if first.point.state == MotionState::Decayed {
        return Ok(finish(
            Outcome::NoLimitCycle {
                start_parameter: start,
            },
            observables,
            points,
        ));
    }

    // Step down along the branch.
    let mut on_cycle = first;
    let lost = loop {
        let hi = on_cycle.point.parameter;
        if hi <= settings.min_parameter {
            return Ok(finish(
                Outcome::CycleBelowRange {
                    lowest_parameter: hi,
                },
                observables,
                points,
            ));
        }
        let mu = (hi - settings.step).max(settings.min_parameter);
        let run = match classify_run(
            system,
            mu,
            &on_cycle.final_state,
            Some(on_cycle.primary_amplitude()),
            settings,
        ) {
            Ok(run) => run,
            Err(e) => return Err((points, mu, e)),
        };
        points.push(run.point.clone());
        match run.point.state {
            MotionState::LimitCycle => on_cycle = run,
            MotionState::Decayed => break mu,
        }
    };

    // Bisection between the highest decayed and the lowest cycle parameter.
    let mut lo = lost;
    let mut lo_by_trend = points.last().is_some_and(|p| p.decided_by_trend);
    while on_cycle.point.parameter - lo > settings.resolution {
        let mid = 0.5 * (lo + on_cycle.point.parameter);
        let run = match classify_run(
            system,
            mid,
            &on_cycle.final_state,
            Some(on_cycle.primary_amplitude()),
            settings,
        ) {
            Ok(run) => run,
            Err(e) => return Err((points, mid, e)),
        };
        points.push(run.point.clone());
        let by_trend = run.point.decided_by_trend;
        match run.point.state {
            MotionState::LimitCycle => on_cycle = run,
            MotionState::Decayed => {
                lo = mid;
                lo_by_trend = by_trend;
            }
        }
        // A run the trend rule decided was undecided at `max_time`: the transients
        // outlast the simulation there, and narrower brackets would rest on the same
        // rule, not on settled verdicts. Bisection stops with the bracket it has
        // (flagged `by_trend`; shooting refines such folds, `refine_by_shooting`).
        // Measured in the L49 study after issue 10: each such run costs the full
        // `max_time` (≈ 0.16e6 rhs evaluations), and 2–4 of them followed the first.
        if by_trend {
            break;
        }
    }
    let hi = on_cycle.point.parameter;
    Ok(finish(
        Outcome::Critical {
            parameter: 0.5 * (lo + hi),
            bracket: [lo, hi],
            amplitude: on_cycle.primary_amplitude(),
            frequency: on_cycle.point.frequency,
            by_trend: lo_by_trend || on_cycle.point.decided_by_trend,
        },
        observables,
        points,
    ))
}

fn finish(
    outcome: Outcome,
    observables: Vec<String>,
    mut points: Vec<BranchPoint>,
) -> NonlinearResult {
    let mut stats = RunStats::default();
    for p in &points {
        stats.add(&p.stats);
    }
    points.sort_by(|a, b| b.parameter.total_cmp(&a.parameter));
    NonlinearResult {
        outcome,
        observables,
        bifurcation: points,
        stats,
    }
}
