//! The seam between a car model and the analyses: [`HuntingModel`] (linear stability plus
//! the model as a speed-parametrised system), implemented by the default car ([`Car`]) and
//! DYTSI's Cooperrider car ([`CooperriderCar`]); and [`VehicleSpec`], a vehicle file of
//! either kind.
//!
//! A third car implements [`StabilityModel`] and [`HuntingModel`] (and a
//! [`ParametrisedSystem`] view of itself) and runs through `linear_critical_speed`,
//! `search_critical`, `refine_by_shooting` and `cross_check` unchanged.

use std::path::Path;

use crate::car::Car;
use crate::cooperrider::{CooperriderCar, CooperriderParams, CooperriderSystem};
use crate::error::DynamicsError;
use crate::linear::StabilityModel;
use crate::nonlinear::{CarSystem, ParametrisedSystem};
use crate::vehicle::VehicleParams;

/// A car the linear and nonlinear hunting analyses run on.
pub trait HuntingModel: StabilityModel {
    /// The model as a system parametrised by the running speed (m/s), for path following,
    /// the multi-start search, shooting and the cross-check.
    fn system(&self) -> Box<dyn ParametrisedSystem + '_>;
    /// A short name for output, e.g. `crh2` or `cooperrider`.
    fn model_name(&self) -> &'static str;
}

impl HuntingModel for Car {
    fn system(&self) -> Box<dyn ParametrisedSystem + '_> {
        Box::new(CarSystem::new(self))
    }
    fn model_name(&self) -> &'static str {
        "crh2"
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

/// A vehicle file: the default car's parameters (no `model` field, the original form) or
/// a tagged model (`"model": "cooperrider"`). Serialised as the file's own form.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(untagged)]
pub enum VehicleSpec {
    /// The 23-DOF CRH2-type car (`VehicleParams`).
    Crh2(VehicleParams),
    /// DYTSI's Cooperrider car.
    Cooperrider(CooperriderParams),
}

impl VehicleSpec {
    /// Reads a vehicle file of either kind; errors name the file and field (serde's line
    /// and column).
    pub fn from_json_file(path: &Path) -> Result<VehicleSpec, DynamicsError> {
        let text = std::fs::read_to_string(path).map_err(|source| DynamicsError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_json(&text, path)
    }

    /// Parses a vehicle of either kind as [`Self::from_json_file`]; `path` names the source
    /// in errors and is the base of a relative `rsgeo_table`.
    pub fn from_json(text: &str, path: &Path) -> Result<VehicleSpec, DynamicsError> {
        let model = serde_json::from_str::<serde_json::Value>(text)
            .ok()
            .and_then(|v| v.get("model").cloned());
        match model {
            None => VehicleParams::from_json(text, path).map(VehicleSpec::Crh2),
            Some(serde_json::Value::String(s)) if s == "cooperrider" => {
                CooperriderParams::from_json(text, path).map(VehicleSpec::Cooperrider)
            }
            Some(other) => Err(DynamicsError::InvalidVehicleModel {
                path: path.to_path_buf(),
                found: other.to_string(),
            }),
        }
    }

    /// The model kind as written in files (`crh2` for the default form).
    pub fn kind(&self) -> &'static str {
        match self {
            VehicleSpec::Crh2(_) => "crh2",
            VehicleSpec::Cooperrider(_) => "cooperrider",
        }
    }

    /// Sets a registry parameter of this kind (SI).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), DynamicsError> {
        match self {
            VehicleSpec::Crh2(p) => p.set(name, value),
            VehicleSpec::Cooperrider(p) => p.set(name, value),
        }
    }

    /// Checks every value.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        match self {
            VehicleSpec::Crh2(p) => p.validate(),
            VehicleSpec::Cooperrider(p) => p.validate(),
        }
    }
}
