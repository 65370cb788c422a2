//! The time-integration driver: steps a `ParametrisedSystem` with an adaptive
//! method (DOPRI5 with PI step-size control, `dopri5`, or DOP853 of
//! `differential-equations`), samples its dense output on a uniform grid, and
//! turns every failure into a `DynamicsError` with time, parameter and state.

use std::cell::{Cell, RefCell};
use std::ops::ControlFlow;

use differential_equations::error::Error as SolverError;
use differential_equations::interpolate::Interpolation;
use differential_equations::methods::{DormandPrince, Ordinary};

use super::dopri5::{Dopri5, StepFailure};
use differential_equations::ode::{ODE, OrdinaryNumericalMethod};
use differential_equations::prelude::ExplicitRungeKutta;

type Dop853 = ExplicitRungeKutta<Ordinary, DormandPrince, f64, Vec<f64>, 8, 12, 16>;

use super::{IntegratorSettings, Method, ParametrisedSystem};
use crate::DynamicsError;

/// Work done by the integrator, summed over runs.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub(crate) struct Work {
    /// Right-hand-side evaluations, including those of finite-difference Jacobians.
    pub rhs_evaluations: u64,
    pub steps_accepted: u64,
    pub steps_rejected: u64,
    /// Simulated time, s.
    pub simulated_time: f64,
}

impl Work {
    pub(crate) fn add(&mut self, other: &Work) {
        self.rhs_evaluations += other.rhs_evaluations;
        self.steps_accepted += other.steps_accepted;
        self.steps_rejected += other.steps_rejected;
        self.simulated_time += other.simulated_time;
    }
}

/// Where a run ended: the state of the last sample delivered.
#[derive(Debug, Clone)]
pub(crate) struct RunEnd {
    pub state: Vec<f64>,
    pub work: Work,
}

/// An error the system raised: time, the error and the largest component (index, value)
/// of the state it was raised at.
type SystemError = (f64, DynamicsError, (usize, f64));

/// The `ODE` seen by the solver: the system at parameter `mu(t)`. The solver's
/// `diff` cannot fail, so the first error is kept here (and the derivative set
/// to zero) and the driver checks it after every step.
struct Adapter<'a, S: ?Sized, P> {
    system: &'a S,
    mu: &'a P,
    error: RefCell<Option<SystemError>>,
    evaluations: Cell<u64>,
}

impl<S, P> Adapter<'_, S, P>
where
    S: ParametrisedSystem + ?Sized,
    P: Fn(f64) -> f64,
{
    fn eval(&self, t: f64, y: &[f64], dydt: &mut [f64]) {
        self.evaluations.set(self.evaluations.get() + 1);
        if self.error.borrow().is_some() {
            dydt.fill(0.0);
            return;
        }
        let mu = (self.mu)(t);
        let failure = match self.system.rhs(mu, y, dydt) {
            Err(e) => Some(e),
            Ok(()) => {
                dydt.iter()
                    .position(|v| !v.is_finite())
                    .map(|index| DynamicsError::NonFinite {
                        what: "derivative",
                        time: t,
                        parameter: mu,
                        index,
                    })
            }
        };
        if let Some(e) = failure {
            *self.error.borrow_mut() = Some((t, e, largest_component(y)));
            dydt.fill(0.0);
        }
    }
}

impl<S, P> ODE<f64, Vec<f64>> for Adapter<'_, S, P>
where
    S: ParametrisedSystem + ?Sized,
    P: Fn(f64) -> f64,
{
    fn diff(&self, t: f64, y: &Vec<f64>, dydt: &mut Vec<f64>) {
        self.eval(t, y, dydt);
    }
}

/// Index and value of the largest-magnitude component (the "state summary" of errors).
pub(crate) fn largest_component(x: &[f64]) -> (usize, f64) {
    x.iter()
        .copied()
        .enumerate()
        .fold((0, 0.0), |best, (i, v)| {
            if v.abs() > best.1.abs() || v.is_nan() {
                (i, v)
            } else {
                best
            }
        })
}

/// Integrates `dx/dt = f(mu(t), x)` from `(t0, x0)` until `t_end` or until
/// `observe` breaks. `observe` receives the state at `t0` and then at
/// `t0 + k·sample_interval` (dense output); the run ends at the last sample
/// delivered, whose state is returned.
pub(crate) fn integrate<S, P, O>(
    system: &S,
    mu: &P,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    settings: &IntegratorSettings,
    observe: O,
) -> Result<RunEnd, DynamicsError>
where
    S: ParametrisedSystem + ?Sized,
    P: Fn(f64) -> f64,
    O: FnMut(f64, &[f64]) -> ControlFlow<()>,
{
    integrate_recording_steps(system, mu, t0, x0, t_end, settings, observe, |_| {})
}

/// As [`integrate`], and `on_step` receives the time at the end of every
/// accepted step (the step sequence of the adaptive method, which the
/// fixed-mesh flow map of `flow_map` replays).
#[allow(clippy::too_many_arguments)]
pub(crate) fn integrate_recording_steps<S, P, O, R>(
    system: &S,
    mu: &P,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    settings: &IntegratorSettings,
    observe: O,
    on_step: R,
) -> Result<RunEnd, DynamicsError>
where
    S: ParametrisedSystem + ?Sized,
    P: Fn(f64) -> f64,
    O: FnMut(f64, &[f64]) -> ControlFlow<()>,
    R: FnMut(f64),
{
    settings.validate()?;
    if x0.len() != system.dim() {
        return Err(DynamicsError::StateLength {
            expected: system.dim(),
            found: x0.len(),
        });
    }
    if let Some(index) = x0.iter().position(|v| !v.is_finite()) {
        return Err(DynamicsError::NonFinite {
            what: "initial state",
            time: t0,
            parameter: mu(t0),
            index,
        });
    }
    let (rtol, atol) = (settings.rtol, settings.atol);
    match settings.method {
        Method::Dop853 => {
            // The crate stops at `max_steps` attempted steps; one spare per rejection.
            let mut m = Dop853::dop853()
                .rtol(rtol)
                .atol(atol)
                .max_steps(settings.max_steps.saturating_mul(2));
            if settings.max_step.is_finite() {
                m = m.h_max(settings.max_step);
            }
            let method = CrateMethod {
                method: m,
                max_steps: settings.max_steps,
            };
            drive(
                method, system, mu, t0, x0, t_end, settings, observe, on_step,
            )
        }
        Method::Dopri5 => {
            let method = OwnDopri5 {
                method: None,
                rtol,
                atol,
                max_step: settings.max_step,
            };
            drive(
                method, system, mu, t0, x0, t_end, settings, observe, on_step,
            )
        }
    }
}

/// An adaptive method as the driver steps it; failures come back as `DynamicsError`s
/// with the time and the parameter.
trait Stepper {
    /// Prepares the run at (t0, x0); t_end is only a hint (the driver stops by itself).
    fn start<S, P>(
        &mut self,
        ode: &Adapter<'_, S, P>,
        t0: f64,
        t_end: f64,
        x0: &[f64],
    ) -> Result<(), DynamicsError>
    where
        S: ParametrisedSystem + ?Sized,
        P: Fn(f64) -> f64;
    /// One attempted step: true when it was accepted.
    fn step<S, P>(&mut self, ode: &Adapter<'_, S, P>) -> Result<bool, DynamicsError>
    where
        S: ParametrisedSystem + ?Sized,
        P: Fn(f64) -> f64;
    fn t(&self) -> f64;
    fn y(&self) -> &[f64];
    /// The dense output of the last accepted step at t, into `out`.
    fn interpolate<P: Fn(f64) -> f64>(
        &mut self,
        t: f64,
        mu: &P,
        out: &mut [f64],
    ) -> Result<(), DynamicsError>;
}

/// DOPRI5 with PI step-size control (`dopri5`), the default method.
struct OwnDopri5 {
    method: Option<Dopri5>,
    rtol: f64,
    atol: f64,
    max_step: f64,
}

impl Stepper for OwnDopri5 {
    fn start<S, P>(
        &mut self,
        ode: &Adapter<'_, S, P>,
        t0: f64,
        _t_end: f64,
        x0: &[f64],
    ) -> Result<(), DynamicsError>
    where
        S: ParametrisedSystem + ?Sized,
        P: Fn(f64) -> f64,
    {
        let mut f = |t: f64, y: &[f64], dy: &mut [f64]| ode.eval(t, y, dy);
        self.method = Some(Dopri5::new(
            &mut f,
            t0,
            x0,
            self.rtol,
            self.atol,
            self.max_step,
        ));
        Ok(())
    }

    fn step<S, P>(&mut self, ode: &Adapter<'_, S, P>) -> Result<bool, DynamicsError>
    where
        S: ParametrisedSystem + ?Sized,
        P: Fn(f64) -> f64,
    {
        let m = self.method.as_mut().expect("started");
        let mut f = |t: f64, y: &[f64], dy: &mut [f64]| ode.eval(t, y, dy);
        match m.step(&mut f) {
            Ok(accepted) => Ok(accepted),
            Err(StepFailure::StepSize { time }) => {
                let (largest_index, largest_value) = largest_component(m.y());
                Err(DynamicsError::StepSizeTooSmall {
                    time,
                    parameter: (ode.mu)(time),
                    largest_index,
                    largest_value,
                })
            }
        }
    }

    fn t(&self) -> f64 {
        self.method.as_ref().map_or(f64::NAN, Dopri5::t)
    }

    fn y(&self) -> &[f64] {
        self.method.as_ref().map_or(&[], Dopri5::y)
    }

    fn interpolate<P: Fn(f64) -> f64>(
        &mut self,
        t: f64,
        _mu: &P,
        out: &mut [f64],
    ) -> Result<(), DynamicsError> {
        self.method.as_ref().expect("started").interpolate(t, out);
        Ok(())
    }
}

/// A method of `differential-equations` (DOP853).
struct CrateMethod<M> {
    method: M,
    max_steps: usize,
}

impl<M> Stepper for CrateMethod<M>
where
    M: OrdinaryNumericalMethod<f64, Vec<f64>> + Interpolation<f64, Vec<f64>>,
{
    fn start<S, P>(
        &mut self,
        ode: &Adapter<'_, S, P>,
        t0: f64,
        t_end: f64,
        x0: &[f64],
    ) -> Result<(), DynamicsError>
    where
        S: ParametrisedSystem + ?Sized,
        P: Fn(f64) -> f64,
    {
        // The crate needs tf > t0 for its first step size; the horizon beyond is
        // irrelevant since we stop by ourselves.
        let context = Context {
            time: t0,
            max_steps: self.max_steps,
        };
        self.method
            .init(ode, t0, t_end, &x0.to_vec())
            .map(|_| ())
            .map_err(|e| solver_error(e, ode.mu, context))
    }

    fn step<S, P>(&mut self, ode: &Adapter<'_, S, P>) -> Result<bool, DynamicsError>
    where
        S: ParametrisedSystem + ?Sized,
        P: Fn(f64) -> f64,
    {
        let t_before = self.method.t();
        let context = Context {
            time: t_before,
            max_steps: self.max_steps,
        };
        self.method
            .step(ode)
            .map_err(|e| solver_error(e, ode.mu, context))?;
        Ok(self.method.t() != t_before)
    }

    fn t(&self) -> f64 {
        self.method.t()
    }

    fn y(&self) -> &[f64] {
        self.method.y()
    }

    fn interpolate<P: Fn(f64) -> f64>(
        &mut self,
        t: f64,
        mu: &P,
        out: &mut [f64],
    ) -> Result<(), DynamicsError> {
        let context = Context {
            time: self.method.t_prev(),
            max_steps: self.max_steps,
        };
        let xs = self
            .method
            .interpolate(t)
            .map_err(|e| solver_error(e, mu, context))?;
        out.copy_from_slice(&xs);
        Ok(())
    }
}

/// The stepping loop, generic over the method. Steps are never clipped at
/// `t_end` (an implicit method keeps factors for its current step size, so
/// changing it from outside would be wrong; the mesh of `flow_map` relies on
/// it too); the dense output gives the samples, including the last one.
#[allow(clippy::too_many_arguments)]
fn drive<M, S, P, O, R>(
    mut method: M,
    system: &S,
    mu: &P,
    t0: f64,
    x0: &[f64],
    t_end: f64,
    settings: &IntegratorSettings,
    mut observe: O,
    mut on_step: R,
) -> Result<RunEnd, DynamicsError>
where
    M: Stepper,
    S: ParametrisedSystem + ?Sized,
    P: Fn(f64) -> f64,
    O: FnMut(f64, &[f64]) -> ControlFlow<()>,
    R: FnMut(f64),
{
    let ode = Adapter {
        system,
        mu,
        error: RefCell::new(None),
        evaluations: Cell::new(0),
    };
    let mut work = Work::default();
    let dt = settings.sample_interval;
    let finish = |time: f64, state: Vec<f64>, mut work: Work, ode: &Adapter<'_, S, P>| {
        work.rhs_evaluations = ode.evaluations.get();
        work.simulated_time = time - t0;
        RunEnd { state, work }
    };

    let mut last = x0.to_vec();
    if observe(t0, &last).is_break() || t_end <= t0 {
        return Ok(finish(t0, last, work, &ode));
    }
    method.start(&ode, t0, t_end, x0)?;
    take_system_error(&ode, mu)?;

    let mut k: u64 = 1;
    let mut xs = vec![0.0; x0.len()];
    loop {
        let accepted = method.step(&ode)?;
        take_system_error(&ode, mu)?;
        if !accepted {
            work.steps_rejected += 1;
            if work.steps_rejected > settings.max_steps as u64 {
                let (largest_index, largest_value) = largest_component(method.y());
                return Err(DynamicsError::TooManySteps {
                    time: method.t(),
                    parameter: mu(method.t()),
                    steps: settings.max_steps,
                    largest_index,
                    largest_value,
                });
            }
            continue;
        }
        work.steps_accepted += 1;
        on_step(method.t());
        if work.steps_accepted > settings.max_steps as u64 {
            let (largest_index, largest_value) = largest_component(method.y());
            return Err(DynamicsError::TooManySteps {
                time: method.t(),
                parameter: mu(method.t()),
                steps: settings.max_steps,
                largest_index,
                largest_value,
            });
        }
        if let Some(index) = method.y().iter().position(|v| !v.is_finite()) {
            return Err(DynamicsError::NonFinite {
                what: "state",
                time: method.t(),
                parameter: mu(method.t()),
                index,
            });
        }
        // Samples inside (t_prev, t] of this step, never beyond t_end.
        let reach = method.t().min(t_end);
        loop {
            let ts = t0 + k as f64 * dt;
            // A sample within 1e-9 of the end counts as the end (rounding of k·dt).
            let ts = if (ts - t_end).abs() <= 1e-9 * dt.max(t_end.abs()) {
                t_end
            } else {
                ts
            };
            if ts > reach {
                break;
            }
            method.interpolate(ts, mu, &mut xs)?;
            k += 1;
            let stop = observe(ts, &xs).is_break();
            last.copy_from_slice(&xs);
            if stop || ts >= t_end {
                return Ok(finish(ts, last, work, &ode));
            }
        }
        if method.t() >= t_end {
            // t_end lies between two grid points: deliver it as the last sample.
            method.interpolate(t_end, mu, &mut xs)?;
            let _ = observe(t_end, &xs);
            return Ok(finish(t_end, xs, work, &ode));
        }
    }
}

/// Converts an error the system raised inside the solver's `diff`, with the largest component of
/// the (stage) state it was raised at: the state that failed, not the step's start or end.
fn take_system_error<S: ?Sized, P: Fn(f64) -> f64>(
    ode: &Adapter<'_, S, P>,
    mu: &P,
) -> Result<(), DynamicsError> {
    match ode.error.borrow_mut().take() {
        None => Ok(()),
        Some((_, e @ DynamicsError::NonFinite { .. }, _)) => Err(e),
        Some((time, source, (largest_index, largest_value))) => Err(DynamicsError::SystemFailed {
            time,
            parameter: mu(time),
            largest_index,
            largest_value,
            source: Box::new(source),
        }),
    }
}

/// What an error of the solver is reported with when it carries no time of its own.
#[derive(Debug, Clone, Copy)]
struct Context {
    time: f64,
    max_steps: usize,
}

/// Converts an error of the `differential-equations` crate.
fn solver_error<P: Fn(f64) -> f64>(
    e: SolverError<f64, Vec<f64>>,
    mu: &P,
    context: Context,
) -> DynamicsError {
    let summary = |t: f64, y: &[f64]| {
        let (largest_index, largest_value) = largest_component(y);
        (t, mu(t), largest_index, largest_value)
    };
    match e {
        SolverError::StepSize { t, y } => {
            let (time, parameter, largest_index, largest_value) = summary(t, &y);
            DynamicsError::StepSizeTooSmall {
                time,
                parameter,
                largest_index,
                largest_value,
            }
        }
        SolverError::MaxSteps { t, y } => {
            let (time, parameter, largest_index, largest_value) = summary(t, &y);
            DynamicsError::TooManySteps {
                time,
                parameter,
                steps: context.max_steps,
                largest_index,
                largest_value,
            }
        }
        SolverError::Stiffness { t, .. } => DynamicsError::Stiff {
            time: t,
            parameter: mu(t),
        },
        SolverError::LinearAlgebra { t, msg, .. } => DynamicsError::Integrator {
            time: t,
            parameter: mu(t),
            message: msg,
        },
        SolverError::BadInput { msg } => DynamicsError::Integrator {
            time: context.time,
            parameter: mu(context.time),
            message: msg,
        },
        SolverError::OutOfBounds {
            t_interp,
            t_prev,
            t_curr,
        } => DynamicsError::Integrator {
            time: t_interp,
            parameter: mu(t_interp),
            message: format!("dense output asked outside the last step [{t_prev}, {t_curr}]"),
        },
        SolverError::NoLags | SolverError::InsufficientHistory { .. } => {
            DynamicsError::Integrator {
                time: context.time,
                parameter: mu(context.time),
                message: "delay-equation error from an ODE method".to_owned(),
            }
        }
    }
}
