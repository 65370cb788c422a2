//! Ramp simulation: the parameter falls slowly and continuously, and the
//! envelope of the oscillation shows where the cycle collapses (a cross-check
//! of path following; the collapse lags the fold by the slow passage past it).

use std::ops::ControlFlow;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::classify::Window;
use super::integrator::integrate;
use super::{ParametrisedSystem, RampSettings, RunStats};
use crate::DynamicsError;

/// The envelope over one window of the ramp.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RampSample {
    /// Time at the end of the window, s (0 when the ramp begins).
    pub time: f64,
    /// Parameter at the end of the window (for the car: speed, m/s).
    pub parameter: f64,
    /// Amplitude of every observable over the window (same order as `RampResult::observables`).
    pub amplitudes: Vec<f64>,
    /// Frequency of the primary observable, Hz.
    pub frequency: Option<f64>,
    pub flange_contact: bool,
}

/// What a ramp simulation produced.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RampResult {
    /// Parameter at the end of the first window whose primary amplitude fell
    /// below `decay_fraction` × the first window's; `None` if the cycle
    /// survived to `end_parameter`.
    pub collapse_parameter: Option<f64>,
    pub observables: Vec<String>,
    pub envelope: Vec<RampSample>,
    pub stats: RunStats,
}

/// Simulates with the parameter decreasing at `settings.rate` from
/// `start_parameter` (after `settle_time` there, from the equilibrium
/// disturbed by `disturbance`) to `end_parameter`, window by window. The
/// equilibrium the amplitudes are measured from is x0(μ) at each window's start.
pub fn ramp<S: ParametrisedSystem + ?Sized>(
    system: &S,
    settings: &RampSettings,
) -> Result<RampResult, DynamicsError> {
    settings.validate()?;
    let wall = Instant::now();
    let observables = system.observables();
    let names = observables.iter().map(|o| o.name.clone()).collect();
    let (start, rate) = (settings.start_parameter, settings.rate);
    let mut x = system.equilibrium(start)?;
    system.disturb(&mut x, settings.disturbance);
    let mut work = super::integrator::Work::default();

    // On the cycle at the start parameter.
    if settings.settle_time > 0.0 {
        let end = integrate(
            system,
            &|_| start,
            0.0,
            &x,
            settings.settle_time,
            &settings.integrator,
            |_, _| ControlFlow::Continue(()),
        )?;
        work.add(&end.work);
        x = end.state;
    }

    let duration = (start - settings.end_parameter) / rate;
    let mu = move |t: f64| start - rate * t;
    let mut envelope = Vec::new();
    let mut collapse = None;
    let mut reference = None;
    let mut t = 0.0;
    while t < duration && collapse.is_none() {
        let t_end = (t + settings.window).min(duration);
        let mut window = Window::new(observables, &system.equilibrium(mu(t))?);
        let end = integrate(system, &mu, t, &x, t_end, &settings.integrator, |ts, xs| {
            window.add(ts, xs, system.flange_contact(xs));
            ControlFlow::Continue(())
        })?;
        work.add(&end.work);
        let amplitude = window.primary_amplitude();
        let reference = *reference.get_or_insert(amplitude);
        envelope.push(RampSample {
            time: t_end,
            parameter: mu(t_end),
            amplitudes: window.amplitudes(),
            frequency: window.frequency(),
            flange_contact: window.flange_contact,
        });
        if amplitude < settings.decay_fraction * reference {
            collapse = Some(mu(t_end));
        }
        x = end.state;
        t = t_end;
    }
    Ok(RampResult {
        collapse_parameter: collapse,
        observables: names,
        envelope,
        stats: RunStats::from_work(&work, wall.elapsed().as_secs_f64()),
    })
}
