//! The car as a `ParametrisedSystem` (the parameter is the running speed, m/s)
//! and its nonlinear critical speed.

use super::{NonlinearResult, NonlinearSettings, Observable, ParametrisedSystem, follow_branch};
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
