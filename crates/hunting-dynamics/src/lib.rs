//! Physics of railway-vehicle hunting: wheel/rail contact, the 23-DOF car with
//! steady aerodynamic loads, its equilibrium, linear and nonlinear stability.
//!
//! Conventions used throughout this crate (SI units everywhere):
//! - track frame: x forward (direction of travel), y lateral positive to the
//!   **left**, z **up**; right-handed.
//! - rotations by the right-hand rule: roll φ about x (positive lifts the
//!   left side), pitch β about y (positive lowers the nose), yaw ψ about z
//!   (positive turns the nose to the left).
//! - lateral wheelset displacement y > 0 moves the wheelset toward the left rail.
//!
//! This crate knows nothing of designs, JSON runs, schedulers or charts.
//!
//! The car's linear critical speed in a crosswind (seed §5):
//!
//! ```no_run
//! use hunting_dynamics::{Aerodynamics, Car, LinearSettings, VehicleParams, linear_critical_speed};
//!
//! let params = VehicleParams::crh2_default();
//! let car = Car::new(&params, Aerodynamics::crosswind(10.7))?;
//! let result = linear_critical_speed(&car, &LinearSettings::default())?;
//! if let Some(v) = result.outcome.critical_speed() {
//!     println!("linear critical speed {:.1} km/h", v * 3.6);
//! }
//! # Ok::<(), hunting_dynamics::DynamicsError>(())
//! ```

pub use aero::{AeroLoads, AeroTable, Aerodynamics};
pub use car::Car;
pub use cooperrider::{CooperriderCar, CooperriderParams};
pub use error::DynamicsError;
pub use linear::{LinearOutcome, LinearResult, LinearSettings, linear_critical_speed};
pub use model::{BuiltCar, ContactCache, VehicleSpec};
pub use nonlinear::HuntingModel;
pub use vehicle::VehicleParams;
pub use vehicle::linear_creep::LinearCreep;

pub mod aero;
pub mod assessment;
pub mod car;
pub mod contact;
pub mod cooperrider;
pub mod error;
pub mod linear;
pub mod model;
pub mod nonlinear;
pub mod numerics;
pub mod parameters;
pub mod track;
pub mod units;
pub mod vehicle;
pub mod wheelset;
