//! [`HuntingModel`]: the seam between a car and the analyses, linear stability plus the car
//! as a speed-parametrised system. The default car ([`Car`](crate::Car), in `nonlinear/car.rs`
//! beside [`CarSystem`](super::CarSystem)) and DYTSI's Cooperrider car
//! ([`CooperriderCar`](crate::CooperriderCar), in `nonlinear/cooperrider.rs` beside
//! [`CooperriderSystem`](super::CooperriderSystem)) implement it.
//!
//! A third car implements [`StabilityModel`] (in `linear::models`) and [`HuntingModel`]
//! (with a [`ParametrisedSystem`] view of itself, here) and runs through
//! `linear_critical_speed`, `search_critical`, `refine_by_shooting` and `cross_check`
//! unchanged.

use super::ParametrisedSystem;
use crate::linear::StabilityModel;

/// A car the linear and nonlinear hunting analyses run on.
pub trait HuntingModel: StabilityModel {
    /// The model as a system parametrised by the running speed (m/s), for path following,
    /// the multi-start search, shooting and the cross-check.
    fn system(&self) -> Box<dyn ParametrisedSystem + '_>;
    /// A short name for output, e.g. `crh2` or `cooperrider`.
    fn model_name(&self) -> &'static str;
}
