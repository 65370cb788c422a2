//! [`VehicleSpec`]: a vehicle file of either model, the default car's parameters
//! ([`VehicleParams`]) or DYTSI's Cooperrider car's ([`CooperriderParams`]). The seam the
//! analyses see a built car through is `nonlinear::HuntingModel`.

use std::path::Path;

use crate::cooperrider::CooperriderParams;
use crate::error::DynamicsError;
use crate::vehicle::VehicleParams;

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
