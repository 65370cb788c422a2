//! [`VehicleSpec`]: a vehicle file of either model, the default car's parameters
//! ([`VehicleParams`]) or DYTSI's Cooperrider car's ([`CooperriderParams`]), and the one place
//! a vehicle becomes a car in a situation ([`VehicleSpec::build`]). The seam the analyses see a
//! built car through is `nonlinear::HuntingModel`.

use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use crate::aero::Aerodynamics;
use crate::car::Car;
use crate::contact::ContactTable;
use crate::cooperrider::{CooperriderCar, CooperriderParams, RsgeoTable};
use crate::error::DynamicsError;
use crate::nonlinear::HuntingModel;
use crate::vehicle::{VehicleParams, WheelRailParams};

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

impl VehicleSpec {
    /// The car of this vehicle in a situation of aerodynamic load `aero`, on the contact data
    /// of `cache` (built there on first use).
    ///
    /// The policy every caller shares: the CRH2-type car takes the contact table of its wheel/rail
    /// pair and the Kalker + Shen–Hedrick–Elkins creep law (`Car::with_contact`); the Cooperrider
    /// car takes its RSGEO table and has no aerodynamic model (DYTSI defines none), so a situation
    /// with a crosswind is an input error for it, not a silently windless run.
    pub fn build(
        &self,
        aero: Aerodynamics,
        cache: &ContactCache,
    ) -> Result<BuiltCar, DynamicsError> {
        self.validate()?;
        match self {
            VehicleSpec::Crh2(params) => {
                let table = cache.contact_table(params)?;
                Car::with_contact(params, aero, table, Car::creep_law(params))
                    .map(|car| BuiltCar::Crh2(Box::new(car)))
            }
            VehicleSpec::Cooperrider(params) => {
                if let Aerodynamics::Crosswind { wind_speed, .. } = aero {
                    return Err(DynamicsError::NoAerodynamicModel {
                        model: "cooperrider",
                        wind_speed,
                    });
                }
                let table = cache.rsgeo_table(&params.rsgeo_table)?;
                CooperriderCar::with_table(params, table)
                    .map(|car| BuiltCar::Cooperrider(Box::new(car)))
            }
        }
    }
}

/// A car of either model kind, as [`VehicleSpec::build`] makes it.
#[derive(Debug, Clone)]
pub enum BuiltCar {
    /// The 23-DOF CRH2-type car: the model whose wheel forces the EN 14363 quantities and the
    /// running on irregular track are defined for.
    Crh2(Box<Car>),
    /// DYTSI's Cooperrider car.
    Cooperrider(Box<CooperriderCar>),
}

impl BuiltCar {
    /// The car as the analyses see it.
    pub fn model(&self) -> &dyn HuntingModel {
        match self {
            BuiltCar::Crh2(car) => car.as_ref(),
            BuiltCar::Cooperrider(car) => car.as_ref(),
        }
    }

    /// The CRH2-type car, if this is one.
    pub fn as_crh2(&self) -> Option<&Car> {
        match self {
            BuiltCar::Crh2(car) => Some(car),
            BuiltCar::Cooperrider(_) => None,
        }
    }
}

/// The contact data cars are built on, kept between builds: a CRH2 contact table takes about
/// 0.5 s to build and design factors rarely change the wheel/rail pair, so each pair's table is
/// built once; the Cooperrider car's RSGEO table is read once per file. Safe to share between
/// the threads of a run.
#[derive(Debug, Default)]
pub struct ContactCache {
    tables: Mutex<Vec<(WheelRailParams, Arc<ContactTable>)>>,
    rsgeo: Mutex<Vec<(PathBuf, Arc<RsgeoTable>)>>,
}

impl ContactCache {
    /// The contact table of the wheel/rail pair of `params` (`Car::contact_table`).
    pub fn contact_table(
        &self,
        params: &VehicleParams,
    ) -> Result<Arc<ContactTable>, DynamicsError> {
        let mut tables = self.tables.lock().unwrap_or_else(|p| p.into_inner());
        if let Some((_, t)) = tables.iter().find(|(wr, _)| *wr == params.wheel_rail) {
            return Ok(t.clone());
        }
        let table = Car::contact_table(params)?;
        tables.push((params.wheel_rail.clone(), table.clone()));
        Ok(table)
    }

    /// The RSGEO table in `path`, read on first use.
    pub fn rsgeo_table(&self, path: &Path) -> Result<Arc<RsgeoTable>, DynamicsError> {
        let mut tables = self.rsgeo.lock().unwrap_or_else(|p| p.into_inner());
        if let Some((_, t)) = tables.iter().find(|(p, _)| p == path) {
            return Ok(t.clone());
        }
        let table = Arc::new(RsgeoTable::from_file(path)?);
        tables.push((path.to_path_buf(), table.clone()));
        Ok(table)
    }
}
