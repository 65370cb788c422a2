//! The Cooperrider car's parameters (SI), named as DYTSI's input names them, with units,
//! descriptions and sources; the registry a design's factors are checked against.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::error::DynamicsError;
use crate::parameters::ParameterInfo;

/// Source of the geometry, stiffness and damping values.
pub const SOURCE_INPUT: &str = "DYTSI inputBifurcation-Cooperrider-straight.xml (commit 8c3d600), \
    <CooperriderOrthogonalModel>";
/// Source of the masses, inertias and contact constants (hard-coded in DYTSI's model).
pub const SOURCE_MODEL: &str = "DYTSI src/Models/CooperriderOrthogonalModel.cpp, setupModel";
/// Source of gravity (`DYTSI_Modelling::g` in `Component.h`).
pub const SOURCE_GRAVITY: &str = "DYTSI src/GeneralModel/Component.h";

/// The model kind tag of a vehicle file.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CooperriderKind {
    Cooperrider,
}

/// The Cooperrider car as DYTSI's `CooperriderOrthogonalModel` defines it. Lengths in m,
/// stiffnesses in N/m, dampings in N·s/m, masses in kg, inertias in kg·m².
///
/// The geometry names are DYTSI's (its input gives no description; the meaning below is
/// read from where `setupModel` places each attachment point).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CooperriderParams {
    /// Always `"cooperrider"`.
    pub model: CooperriderKind,
    /// The RSGEO contact table, relative to the vehicle file's folder.
    pub rsgeo_table: PathBuf,
    /// Where the values come from, by group (informative).
    #[serde(default)]
    pub sources: BTreeMap<String, String>,
    pub r0: f64,
    pub h1: f64,
    pub h2: f64,
    pub a: f64,
    pub l1: f64,
    pub l2: f64,
    pub l3: f64,
    pub v1: f64,
    pub v2: f64,
    pub v3: f64,
    pub v4: f64,
    pub u1: f64,
    pub u2: f64,
    pub x1: f64,
    pub s1: f64,
    pub s2: f64,
    pub s3: f64,
    pub s4: f64,
    pub k1: f64,
    pub k2: f64,
    pub k3: f64,
    pub k4: f64,
    pub k5: f64,
    pub k6: f64,
    #[serde(rename = "D1")]
    pub d1: f64,
    #[serde(rename = "D2")]
    pub d2: f64,
    #[serde(rename = "D3")]
    pub d3: f64,
    #[serde(rename = "D4")]
    pub d4: f64,
    #[serde(rename = "D5")]
    pub d5: f64,
    #[serde(rename = "D6")]
    pub d6: f64,
    pub car_body_mass: f64,
    pub car_body_roll_inertia: f64,
    pub car_body_pitch_inertia: f64,
    pub car_body_yaw_inertia: f64,
    pub bogie_mass: f64,
    pub bogie_roll_inertia: f64,
    pub bogie_pitch_inertia: f64,
    pub bogie_yaw_inertia: f64,
    pub wheelset_mass: f64,
    pub wheelset_roll_inertia: f64,
    pub wheelset_pitch_inertia: f64,
    pub wheelset_yaw_inertia: f64,
    /// Coefficient of friction μ, -.
    pub friction_coefficient: f64,
    /// Young's modulus E of wheel and rail, Pa.
    pub young_modulus: f64,
    /// Poisson's ratio ν, -.
    pub poisson_ratio: f64,
    /// Gravitational acceleration, m/s².
    pub gravity: f64,
}

/// One parameter: registry entry, value and source.
#[derive(Debug, Clone, PartialEq)]
pub struct CooperriderEntry {
    pub info: &'static ParameterInfo,
    pub value: f64,
    pub source: &'static str,
}

const fn pos(name: &'static str, unit: &'static str, description: &'static str) -> ParameterInfo {
    ParameterInfo {
        name,
        unit,
        description,
        positive: true,
    }
}

const fn any(name: &'static str, unit: &'static str, description: &'static str) -> ParameterInfo {
    ParameterInfo {
        name,
        unit,
        description,
        positive: false,
    }
}

/// Every parameter a design may set on the Cooperrider car (`cooperrider.<DYTSI name>`).
pub static REGISTRY: &[ParameterInfo] = &[
    pos(
        "cooperrider.r0",
        "m",
        "nominal wheel radius (heights of the bodies above the rail)",
    ),
    pos(
        "cooperrider.h1",
        "m",
        "height of the bogie frame's centre above the axle",
    ),
    pos(
        "cooperrider.h2",
        "m",
        "height of the car body's centre above the bogie frame's",
    ),
    pos(
        "cooperrider.a",
        "m",
        "half distance of the primary lateral springs' wheelset ends",
    ),
    pos(
        "cooperrider.l1",
        "m",
        "lateral arm of the primary lateral springs beyond a",
    ),
    pos(
        "cooperrider.l2",
        "m",
        "lateral offset of the secondary lateral springs' bogie ends",
    ),
    pos(
        "cooperrider.l3",
        "m",
        "length of the secondary lateral springs",
    ),
    any(
        "cooperrider.v1",
        "m",
        "height of the primary vertical springs' bogie ends",
    ),
    any(
        "cooperrider.v2",
        "m",
        "added height of the secondary vertical springs' bogie ends",
    ),
    any(
        "cooperrider.v3",
        "m",
        "unused by DYTSI's model (read from the input only)",
    ),
    any(
        "cooperrider.v4",
        "m",
        "depth of the secondary vertical springs' body ends",
    ),
    pos("cooperrider.u1", "m", "half bogie-centre distance"),
    pos("cooperrider.u2", "m", "half wheelbase"),
    any(
        "cooperrider.x1",
        "m",
        "longitudinal position of the primary longitudinal springs' bogie ends",
    ),
    pos(
        "cooperrider.s1",
        "m",
        "lateral semi-spacing of the primary vertical and longitudinal springs",
    ),
    any(
        "cooperrider.s2",
        "m",
        "height of the secondary lateral springs above the bogie centre",
    ),
    pos(
        "cooperrider.s3",
        "m",
        "lateral semi-spacing of the secondary vertical springs",
    ),
    pos(
        "cooperrider.s4",
        "m",
        "length of the yaw springs and dampers",
    ),
    pos(
        "cooperrider.k1",
        "N/m",
        "primary lateral stiffness, per spring",
    ),
    pos(
        "cooperrider.k2",
        "N/m",
        "primary longitudinal stiffness, per spring",
    ),
    pos(
        "cooperrider.k3",
        "N/m",
        "primary vertical stiffness, per spring",
    ),
    pos(
        "cooperrider.k4",
        "N/m",
        "secondary lateral stiffness, per spring",
    ),
    pos(
        "cooperrider.k5",
        "N/m",
        "secondary vertical stiffness, per spring",
    ),
    pos(
        "cooperrider.k6",
        "N/m",
        "secondary longitudinal (yaw) stiffness, per spring",
    ),
    any(
        "cooperrider.D1",
        "N·s/m",
        "secondary vertical damping, per damper",
    ),
    any(
        "cooperrider.D2",
        "N·s/m",
        "secondary lateral damping, per damper",
    ),
    any(
        "cooperrider.D3",
        "N·s/m",
        "primary longitudinal damping, per damper",
    ),
    any(
        "cooperrider.D4",
        "N·s/m",
        "primary vertical damping, per damper",
    ),
    any(
        "cooperrider.D5",
        "N·s/m",
        "primary lateral damping, per damper",
    ),
    any(
        "cooperrider.D6",
        "N·s/m",
        "secondary longitudinal (yaw) damping, per damper",
    ),
    pos("cooperrider.car_body_mass", "kg", "car body mass"),
    pos(
        "cooperrider.car_body_roll_inertia",
        "kg·m²",
        "car body roll inertia (DYTSI also divides the pitch moment by it)",
    ),
    pos(
        "cooperrider.car_body_pitch_inertia",
        "kg·m²",
        "car body pitch inertia (unused by DYTSI's equations, see the model header)",
    ),
    pos(
        "cooperrider.car_body_yaw_inertia",
        "kg·m²",
        "car body yaw inertia",
    ),
    pos("cooperrider.bogie_mass", "kg", "bogie frame mass"),
    pos(
        "cooperrider.bogie_roll_inertia",
        "kg·m²",
        "bogie frame roll inertia (also its pitch divisor)",
    ),
    pos(
        "cooperrider.bogie_pitch_inertia",
        "kg·m²",
        "bogie frame pitch inertia (unused, as for the body)",
    ),
    pos(
        "cooperrider.bogie_yaw_inertia",
        "kg·m²",
        "bogie frame yaw inertia",
    ),
    pos("cooperrider.wheelset_mass", "kg", "wheelset mass"),
    pos(
        "cooperrider.wheelset_roll_inertia",
        "kg·m²",
        "wheelset roll inertia",
    ),
    pos(
        "cooperrider.wheelset_pitch_inertia",
        "kg·m²",
        "wheelset spin inertia",
    ),
    pos(
        "cooperrider.wheelset_yaw_inertia",
        "kg·m²",
        "wheelset yaw inertia",
    ),
    pos(
        "cooperrider.friction_coefficient",
        "-",
        "wheel-rail coefficient of friction",
    ),
    pos(
        "cooperrider.young_modulus",
        "Pa",
        "Young's modulus of wheel and rail",
    ),
    pos(
        "cooperrider.poisson_ratio",
        "-",
        "Poisson's ratio of wheel and rail",
    ),
    pos("cooperrider.gravity", "m/s²", "gravitational acceleration"),
];

/// The registry entry of `name`, if it is a Cooperrider parameter.
pub fn lookup(name: &str) -> Option<&'static ParameterInfo> {
    REGISTRY.iter().find(|p| p.name == name)
}

impl CooperriderParams {
    /// DYTSI's values (input file and model source), with the table at `rsgeo_table`.
    pub fn dytsi(rsgeo_table: PathBuf) -> CooperriderParams {
        let mut sources = BTreeMap::new();
        sources.insert("geometry, stiffness, damping".into(), SOURCE_INPUT.into());
        sources.insert(
            "masses, inertias, friction, elastic constants".into(),
            SOURCE_MODEL.into(),
        );
        sources.insert("gravity".into(), SOURCE_GRAVITY.into());
        CooperriderParams {
            model: CooperriderKind::Cooperrider,
            rsgeo_table,
            sources,
            r0: 0.425,
            h1: 0.0762,
            h2: 1.5584,
            a: 0.75,
            l1: 0.30,
            l2: 0.30,
            l3: 0.30,
            v1: 0.6488,
            v2: 0.30,
            v3: 0.30,
            v4: 0.3096,
            u1: 7.5,
            u2: 1.074,
            x1: 0.349,
            s1: 0.62,
            s2: 0.6584,
            s3: 0.68,
            s4: 0.759,
            k1: 1_823_000.0,
            k2: 3_646_000.0,
            k3: 3_646_000.0,
            k4: 182_300.0,
            k5: 333_300.0,
            k6: 903_350.0,
            d1: 20_000.0,
            d2: 29_200.0,
            d3: 0.0,
            d4: 0.0,
            d5: 0.0,
            d6: 166_669.0,
            car_body_mass: 44_388.0,
            car_body_roll_inertia: 2.80e5,
            car_body_pitch_inertia: 5.0e5,
            car_body_yaw_inertia: 5.0e5,
            bogie_mass: 2918.9,
            bogie_roll_inertia: 6780.0,
            bogie_pitch_inertia: 6780.0,
            bogie_yaw_inertia: 6780.0,
            wheelset_mass: 1022.0,
            wheelset_roll_inertia: 678.0,
            wheelset_pitch_inertia: 80.0,
            wheelset_yaw_inertia: 678.0,
            friction_coefficient: 0.15,
            young_modulus: 2.1e11,
            poisson_ratio: 0.27,
            gravity: 9.81,
        }
    }

    /// The RSGEO table shipped with the crate (`data/dytsi-cooperrider/RSGEO.dat`).
    pub fn bundled_table() -> PathBuf {
        PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data/dytsi-cooperrider/RSGEO.dat")
    }

    /// Reads a vehicle file; `rsgeo_table` is resolved against the file's folder. Errors
    /// name the file and (serde) the field, line and column.
    pub fn from_json_file(path: &Path) -> Result<CooperriderParams, DynamicsError> {
        let text = std::fs::read_to_string(path).map_err(|source| DynamicsError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_json(&text, path)
    }

    /// Parses vehicle JSON as [`Self::from_json_file`]; `path` names the source in errors and
    /// is the base of a relative `rsgeo_table` (the table itself is not read here).
    pub fn from_json(text: &str, path: &Path) -> Result<CooperriderParams, DynamicsError> {
        let mut params: CooperriderParams =
            serde_json::from_str(text).map_err(|source| DynamicsError::Json {
                path: path.to_path_buf(),
                source,
            })?;
        if params.rsgeo_table.is_relative() {
            let base = path.parent().unwrap_or(Path::new("."));
            params.rsgeo_table = base.join(&params.rsgeo_table);
        }
        params.validate()?;
        Ok(params)
    }

    fn slot(&mut self, name: &str) -> Option<&mut f64> {
        let short = name.strip_prefix("cooperrider.")?;
        Some(match short {
            "r0" => &mut self.r0,
            "h1" => &mut self.h1,
            "h2" => &mut self.h2,
            "a" => &mut self.a,
            "l1" => &mut self.l1,
            "l2" => &mut self.l2,
            "l3" => &mut self.l3,
            "v1" => &mut self.v1,
            "v2" => &mut self.v2,
            "v3" => &mut self.v3,
            "v4" => &mut self.v4,
            "u1" => &mut self.u1,
            "u2" => &mut self.u2,
            "x1" => &mut self.x1,
            "s1" => &mut self.s1,
            "s2" => &mut self.s2,
            "s3" => &mut self.s3,
            "s4" => &mut self.s4,
            "k1" => &mut self.k1,
            "k2" => &mut self.k2,
            "k3" => &mut self.k3,
            "k4" => &mut self.k4,
            "k5" => &mut self.k5,
            "k6" => &mut self.k6,
            "D1" => &mut self.d1,
            "D2" => &mut self.d2,
            "D3" => &mut self.d3,
            "D4" => &mut self.d4,
            "D5" => &mut self.d5,
            "D6" => &mut self.d6,
            "car_body_mass" => &mut self.car_body_mass,
            "car_body_roll_inertia" => &mut self.car_body_roll_inertia,
            "car_body_pitch_inertia" => &mut self.car_body_pitch_inertia,
            "car_body_yaw_inertia" => &mut self.car_body_yaw_inertia,
            "bogie_mass" => &mut self.bogie_mass,
            "bogie_roll_inertia" => &mut self.bogie_roll_inertia,
            "bogie_pitch_inertia" => &mut self.bogie_pitch_inertia,
            "bogie_yaw_inertia" => &mut self.bogie_yaw_inertia,
            "wheelset_mass" => &mut self.wheelset_mass,
            "wheelset_roll_inertia" => &mut self.wheelset_roll_inertia,
            "wheelset_pitch_inertia" => &mut self.wheelset_pitch_inertia,
            "wheelset_yaw_inertia" => &mut self.wheelset_yaw_inertia,
            "friction_coefficient" => &mut self.friction_coefficient,
            "young_modulus" => &mut self.young_modulus,
            "poisson_ratio" => &mut self.poisson_ratio,
            "gravity" => &mut self.gravity,
            _ => return None,
        })
    }

    /// The value of the registry parameter `name`.
    pub fn get(&self, name: &str) -> Result<f64, DynamicsError> {
        self.clone()
            .slot(name)
            .map(|v| *v)
            .ok_or_else(|| DynamicsError::UnknownParameter {
                name: name.to_string(),
            })
    }

    /// Sets the registry parameter `name` (SI); checks it is finite (and positive where
    /// the registry says so).
    pub fn set(&mut self, name: &str, value: f64) -> Result<(), DynamicsError> {
        let info = lookup(name).ok_or_else(|| DynamicsError::UnknownParameter {
            name: name.to_string(),
        })?;
        check(info, value)?;
        match self.slot(name) {
            Some(slot) => {
                *slot = value;
                Ok(())
            }
            None => Err(DynamicsError::UnknownParameter {
                name: name.to_string(),
            }),
        }
    }

    /// Every value finite, positive where it must be; Poisson's ratio below 1 (DYTSI's
    /// shear modulus E / (2 (1 − ν)) needs it).
    pub fn validate(&self) -> Result<(), DynamicsError> {
        for info in REGISTRY {
            check(info, self.get(info.name)?)?;
        }
        if self.poisson_ratio >= 1.0 {
            return Err(DynamicsError::InvalidParameter {
                name: "cooperrider.poisson_ratio".into(),
                value: self.poisson_ratio,
                expected: "below 1",
            });
        }
        Ok(())
    }

    /// Every parameter with value and source.
    pub fn entries(&self) -> Vec<CooperriderEntry> {
        REGISTRY
            .iter()
            .map(|info| {
                let short = info.name.trim_start_matches("cooperrider.");
                let source = if short == "gravity" {
                    SOURCE_GRAVITY
                } else if short.starts_with(|c: char| c.is_ascii_lowercase()) && short.len() <= 2
                    || short.starts_with('D')
                {
                    SOURCE_INPUT
                } else {
                    SOURCE_MODEL
                };
                CooperriderEntry {
                    info,
                    value: self.get(info.name).unwrap_or(f64::NAN),
                    source,
                }
            })
            .collect()
    }
}

fn check(info: &ParameterInfo, value: f64) -> Result<(), DynamicsError> {
    let ok = value.is_finite() && (!info.positive || value > 0.0);
    if ok {
        Ok(())
    } else {
        Err(DynamicsError::InvalidParameter {
            name: info.name.to_string(),
            value,
            expected: if info.positive {
                "a positive finite value"
            } else {
                "a finite value"
            },
        })
    }
}
