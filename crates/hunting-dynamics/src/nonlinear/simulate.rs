//! A plain time history at one parameter value, for `hunting simulate`.

use std::ops::ControlFlow;
use std::time::Instant;

use serde::{Deserialize, Serialize};

use super::integrator::integrate;
use super::{IntegratorSettings, Observable, ParametrisedSystem, RunStats};
use crate::DynamicsError;

/// Where a simulation starts.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InitialState {
    /// The equilibrium x0(μ) with `ParametrisedSystem::disturb(size)` applied
    /// (for the car: `size` metres of lateral displacement of every wheelset).
    Disturbed { size: f64 },
    /// An explicit state vector.
    State(Vec<f64>),
}

/// The time series of a simulation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TimeHistory {
    /// Parameter of the run (for the car: speed, m/s).
    pub parameter: f64,
    /// The system's observables (names and state indices).
    pub observables: Vec<Observable>,
    /// Equilibrium x0(μ) at the parameter.
    pub equilibrium: Vec<f64>,
    /// Sample times, s, uniformly spaced by the output interval from 0.
    pub time: Vec<f64>,
    /// Full state at each sample.
    pub states: Vec<Vec<f64>>,
    /// Flange contact at each sample.
    pub flange_contact: Vec<bool>,
    pub stats: RunStats,
}

impl TimeHistory {
    /// The series of one observable (by position in `observables`).
    pub fn observable(&self, j: usize) -> Option<Vec<f64>> {
        let index = self.observables.get(j)?.index;
        Some(self.states.iter().map(|x| x[index]).collect())
    }
}

/// Simulates `duration` seconds at parameter `parameter` from `initial`,
/// sampling the state every `output_interval` seconds.
pub fn simulate<S: ParametrisedSystem + ?Sized>(
    system: &S,
    parameter: f64,
    initial: &InitialState,
    duration: f64,
    output_interval: f64,
    settings: &IntegratorSettings,
) -> Result<TimeHistory, DynamicsError> {
    let wall = Instant::now();
    if !(duration > 0.0 && duration.is_finite()) {
        return Err(DynamicsError::InvalidSetting {
            field: "duration",
            value: duration,
            expected: "a positive finite time in s",
        });
    }
    let settings = IntegratorSettings {
        sample_interval: output_interval,
        ..settings.clone()
    };
    let equilibrium = system.equilibrium(parameter)?;
    let x = match initial {
        InitialState::Disturbed { size } => {
            let mut x = equilibrium.clone();
            system.disturb(&mut x, *size);
            x
        }
        InitialState::State(x) => x.clone(),
    };
    let mut time = Vec::new();
    let mut states = Vec::new();
    let mut flange_contact = Vec::new();
    let end = integrate(
        system,
        &|_| parameter,
        0.0,
        &x,
        duration,
        &settings,
        |t, x| {
            time.push(t);
            states.push(x.to_vec());
            flange_contact.push(system.flange_contact(x));
            ControlFlow::Continue(())
        },
    )?;
    Ok(TimeHistory {
        parameter,
        observables: system.observables().to_vec(),
        equilibrium,
        time,
        states,
        flange_contact,
        stats: RunStats::from_work(&end.work, wall.elapsed().as_secs_f64()),
    })
}
