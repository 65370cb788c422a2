//! DYTSI's Cooperrider car ([`CooperriderCar`]) as a [`ParametrisedSystem`] (the parameter
//! is the running speed, m/s) and as a [`HuntingModel`].

use super::{HuntingModel, Observable, ParametrisedSystem, StartPattern};
use crate::DynamicsError;
use crate::cooperrider::{CooperriderCar, state};

/// The Cooperrider car seen by the nonlinear analyses: speed (m/s) is the parameter; the
/// observables are the wheelsets' lateral displacements (the leading one primary), the
/// frames' and the body's, as for [`CarSystem`](super::CarSystem).
#[derive(Debug, Clone)]
pub struct CooperriderSystem<'a> {
    car: &'a CooperriderCar,
    observables: Vec<Observable>,
}

impl<'a> CooperriderSystem<'a> {
    pub fn new(car: &'a CooperriderCar) -> Self {
        let mut observables: Vec<Observable> = (0..4)
            .map(|w| Observable::new(format!("wheelset{}.y", w + 1), state::wheelset(w)))
            .collect();
        observables.extend(
            (1..3).map(|b| Observable::new(format!("bogie{b}.y"), state::body(b) + state::Y)),
        );
        observables.push(Observable::new("body.y", state::body(0) + state::Y));
        Self { car, observables }
    }
}

impl ParametrisedSystem for CooperriderSystem<'_> {
    fn dim(&self) -> usize {
        CooperriderCar::STATES
    }
    fn rhs(&self, speed: f64, x: &[f64], dx: &mut [f64]) -> Result<(), DynamicsError> {
        self.car.rhs(speed, x, dx)
    }
    fn equilibrium(&self, speed: f64) -> Result<Vec<f64>, DynamicsError> {
        self.car.equilibrium_from(speed, None).map(|(x, _)| x)
    }
    fn observables(&self) -> &[Observable] {
        &self.observables
    }
    fn flange_contact(&self, x: &[f64]) -> bool {
        self.car.flange_contact(x)
    }
    /// Every wheelset `size` m toward the left rail (`size > 0`).
    fn disturb(&self, x: &mut [f64], size: f64) {
        for w in 0..4 {
            x[state::wheelset(w) + state::Y] += size;
        }
    }
    /// The same six shapes as the default car's (`StartPattern::four_wheelset_shapes`).
    fn start_patterns(&self) -> Vec<StartPattern> {
        StartPattern::four_wheelset_shapes(
            CooperriderCar::STATES,
            std::array::from_fn(|w| state::wheelset(w) + state::Y),
        )
    }
}

impl HuntingModel for CooperriderCar {
    fn system(&self) -> Box<dyn ParametrisedSystem + '_> {
        Box::new(CooperriderSystem::new(self))
    }
    fn model_name(&self) -> &'static str {
        "cooperrider"
    }
}
