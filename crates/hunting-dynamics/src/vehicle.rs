//! Vehicle parameters: the parameter set of the 23-DOF car, its defaults and sources,
//! access by registry name, validation and JSON load/save.
//!
//! Every quantity is SI. Per-element conventions: primary values are per axle box
//! (8 per car); air-spring stiffnesses and secondary vertical dampers per element
//! (2 per bogie); the secondary lateral damper is one per bogie, mounted on the
//! centre line (the seed's two lateral-damper nodes `y_hL`, `y_hR` are read as the
//! dampers of the leading and trailing bogie, since CRH cars carry one per bogie);
//! yaw dampers per damper (2 per bogie, left and right: the seed's `y_sL1 y_sR1 y_sL2 y_sR2`).
//!
//! The default is the composite "CRH2-type trailer car" of
//! `shared/reference/vehicle.md` §3: masses and inertias from Huo & Dai (2019,
//! Table 1), geometry and heights from the 17-DOF model of Math. Probl. Eng. 2019
//! art. 7163732 (Table 2), the eight suspension factors at the seed's Table 1
//! level 4.

pub mod linear_creep;

use std::path::Path;

use serde::{Deserialize, Serialize};

use crate::error::DynamicsError;
use crate::parameters::{self, ParameterInfo};

/// Mass and inertia of a rigid body (car body or bogie frame).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyParams {
    /// Mass, kg.
    pub mass: f64,
    /// Roll moment of inertia about the CG, kg·m².
    pub roll_inertia: f64,
    /// Pitch moment of inertia about the CG, kg·m².
    pub pitch_inertia: f64,
    /// Yaw moment of inertia about the CG, kg·m².
    pub yaw_inertia: f64,
    /// CG height above the rail top, m.
    pub cg_height: f64,
}

/// Mass and inertia of a wheelset.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelsetParams {
    /// Mass, kg.
    pub mass: f64,
    /// Roll moment of inertia, kg·m².
    pub roll_inertia: f64,
    /// Moment of inertia about the axle, kg·m² (gyroscopic yaw/roll coupling).
    pub spin_inertia: f64,
    /// Yaw moment of inertia, kg·m².
    pub yaw_inertia: f64,
}

/// Longitudinal layout of the car.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GeometryParams {
    /// Half the distance between bogie centres, m.
    pub half_bogie_distance: f64,
    /// Half the bogie wheelbase, m.
    pub half_wheelbase: f64,
}

/// Primary suspension, per axle box; springs act at the wheelset centre height.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PrimaryParams {
    /// Longitudinal stiffness, N/m.
    pub longitudinal_stiffness: f64,
    /// Lateral stiffness, N/m.
    pub lateral_stiffness: f64,
    /// Vertical stiffness, N/m.
    pub vertical_stiffness: f64,
    /// Vertical damping, N·s/m.
    pub vertical_damping: f64,
    /// Half the lateral distance between the axle-box springs, m.
    pub lateral_half_spacing: f64,
}

/// Secondary suspension: two air springs, two vertical dampers and an anti-roll bar per bogie.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SecondaryParams {
    /// Air-spring lateral and longitudinal stiffness, per air spring, N/m.
    pub horizontal_stiffness: f64,
    /// Air-spring vertical stiffness, per air spring, N/m.
    pub vertical_stiffness: f64,
    /// Vertical damping, per damper, N·s/m.
    pub vertical_damping: f64,
    /// Half the lateral distance between the air springs, m.
    pub spring_lateral_half_spacing: f64,
    /// Half the lateral distance between the vertical dampers, m.
    pub damper_lateral_half_spacing: f64,
    /// Height of the air-spring plane above the rail top, m (vertical dampers act there too).
    pub height: f64,
    /// Anti-roll bar torsional stiffness per bogie, N·m/rad.
    pub anti_roll_stiffness: f64,
}

/// The secondary lateral damper (one per bogie, on the centre line), in series with a spring.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LateralDamperParams {
    /// Damping, N·s/m.
    pub damping: f64,
    /// Series stiffness, N/m.
    pub series_stiffness: f64,
    /// Height above the rail top, m.
    pub height: f64,
}

/// The yaw dampers (two per bogie, longitudinal), each in series with a spring.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct YawDamperParams {
    /// Damping, per damper, N·s/m.
    pub damping: f64,
    /// Series stiffness, per damper, N/m.
    pub series_stiffness: f64,
    /// Half the lateral distance between the two dampers of a bogie, m.
    pub lateral_half_spacing: f64,
    /// Height above the rail top, m.
    pub height: f64,
}

/// Wheel and rail: profiles, track and material.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WheelRailParams {
    /// Wheel profile name (`LMA`, `S1002`).
    pub wheel_profile: String,
    /// Rail profile name (`60E1`).
    pub rail_profile: String,
    /// Nominal rolling radius, m.
    pub nominal_radius: f64,
    /// Track gauge, m.
    pub track_gauge: f64,
    /// Back-to-back distance of the wheels, m.
    pub back_to_back: f64,
    /// Rail inclination, rad.
    pub rail_inclination: f64,
    /// Young's modulus, Pa.
    pub young_modulus: f64,
    /// Poisson's ratio.
    pub poisson_ratio: f64,
    /// Friction coefficient.
    pub friction: f64,
}

/// Aerodynamic reference values of seed Eq. (10).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroParams {
    /// Air density ρ, kg/m³.
    pub air_density: f64,
    /// Reference area A, m².
    pub reference_area: f64,
    /// Reference length L of the moment coefficients, m.
    pub reference_length: f64,
    /// Height of the moment reference point above the rail top, m.
    pub moment_reference_height: f64,
    /// Longitudinal position of the moment reference point, forward of the car centre, m.
    pub moment_reference_x: f64,
}

/// The full parameter set of the car.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VehicleParams {
    pub car_body: BodyParams,
    pub bogie: BodyParams,
    pub wheelset: WheelsetParams,
    pub geometry: GeometryParams,
    pub primary: PrimaryParams,
    pub secondary: SecondaryParams,
    pub lateral_damper: LateralDamperParams,
    pub yaw_damper: YawDamperParams,
    pub wheel_rail: WheelRailParams,
    pub aero: AeroParams,
    /// Gravitational acceleration, m/s².
    pub gravity: f64,
}

/// One parameter as `hunting vehicle show` prints it.
#[derive(Debug, Clone, PartialEq)]
pub struct ParameterEntry {
    pub info: &'static ParameterInfo,
    pub value: f64,
    /// Where the default value comes from.
    pub source: &'static str,
}

const HUO: &str = "Huo & Dai 2019 (Shock Vib. art. 2015465) Table 1";
const MPE: &str = "Math. Probl. Eng. 2019 art. 7163732 Table 2";
const MPE_DERIVED: &str =
    "derived from Math. Probl. Eng. 2019 art. 7163732 Table 2 with r0 = 0.43 m (vehicle.md §2b)";
const SEED_T1: &str = "seed Table 1, level 4";
const EST_ARB: &str = "estimate: vehicle.md §3 gives 2-3 MN·m/rad per bogie, mid value";
const EST_YAW_H: &str = "estimate: yaw damper at the air-spring plane (vehicle.md §3)";
const EST_SEC_DAMPER_H: &str = "estimate: secondary vertical dampers act in the air-spring plane";
const WR: &str = "vehicle.md §3 (LMA on 60E1 1:40)";
const EST_FRICTION: &str = "estimate: dry rail 0.3 (vehicle.md §3; the seed gives none)";
const ISA: &str = "ISA sea-level air density";
const EN14067: &str = "EN 14067-6 convention (vehicle.md §4)";
const EST_MOMENT_REF: &str =
    "EN 14067-6 convention: track centre line at rail level, car centre (vehicle.md §4)";
const STD_G: &str = "standard gravity";

/// The name → field table: one line per registry name, with the source of the default.
macro_rules! parameter_table {
    ($( $name:literal => $($field:ident).+ , $source:expr ;)*) => {
        impl VehicleParams {
            /// Value of a registry parameter by name; `None` for an unknown name.
            pub fn get(&self, name: &str) -> Option<f64> {
                match name {
                    $( $name => Some(self.$($field).+), )*
                    _ => None,
                }
            }

            /// Sets a registry parameter by name. Errors: unknown name, non-finite
            /// value, or a value that breaks the registry's positivity rule.
            pub fn set(&mut self, name: &str, value: f64) -> Result<(), DynamicsError> {
                let info = parameters::lookup(name)
                    .ok_or_else(|| DynamicsError::UnknownParameter { name: name.to_string() })?;
                check_value(info, value)?;
                match name {
                    $( $name => self.$($field).+ = value, )*
                    _ => return Err(DynamicsError::UnknownParameter { name: name.to_string() }),
                }
                Ok(())
            }

            /// The source of the built-in default of a parameter.
            pub fn default_source(name: &str) -> Option<&'static str> {
                match name {
                    $( $name => Some($source), )*
                    _ => None,
                }
            }

            /// Names covered by `get`/`set` (equal to the registry, checked by a test).
            pub fn parameter_names() -> &'static [&'static str] {
                &[$($name),*]
            }
        }
    };
}

parameter_table! {
    "primary.longitudinal_stiffness" => primary.longitudinal_stiffness, SEED_T1;
    "primary.lateral_stiffness" => primary.lateral_stiffness, SEED_T1;
    "yaw_damper.series_stiffness" => yaw_damper.series_stiffness, SEED_T1;
    "yaw_damper.damping" => yaw_damper.damping, SEED_T1;
    "lateral_damper.series_stiffness" => lateral_damper.series_stiffness, SEED_T1;
    "lateral_damper.damping" => lateral_damper.damping, SEED_T1;
    "secondary.horizontal_stiffness" => secondary.horizontal_stiffness, SEED_T1;
    "secondary.vertical_stiffness" => secondary.vertical_stiffness, SEED_T1;
    "car_body.mass" => car_body.mass, HUO;
    "car_body.roll_inertia" => car_body.roll_inertia, HUO;
    "car_body.pitch_inertia" => car_body.pitch_inertia, HUO;
    "car_body.yaw_inertia" => car_body.yaw_inertia, HUO;
    "car_body.cg_height" => car_body.cg_height, MPE_DERIVED;
    "bogie.mass" => bogie.mass, HUO;
    "bogie.roll_inertia" => bogie.roll_inertia, HUO;
    "bogie.pitch_inertia" => bogie.pitch_inertia, HUO;
    "bogie.yaw_inertia" => bogie.yaw_inertia, HUO;
    "bogie.cg_height" => bogie.cg_height, MPE_DERIVED;
    "wheelset.mass" => wheelset.mass, HUO;
    "wheelset.roll_inertia" => wheelset.roll_inertia, HUO;
    "wheelset.spin_inertia" => wheelset.spin_inertia, HUO;
    "wheelset.yaw_inertia" => wheelset.yaw_inertia, HUO;
    "geometry.half_bogie_distance" => geometry.half_bogie_distance, MPE;
    "geometry.half_wheelbase" => geometry.half_wheelbase, MPE;
    "primary.vertical_stiffness" => primary.vertical_stiffness, HUO;
    "primary.vertical_damping" => primary.vertical_damping, HUO;
    "primary.lateral_half_spacing" => primary.lateral_half_spacing, MPE;
    "secondary.vertical_damping" => secondary.vertical_damping, HUO;
    "secondary.spring_lateral_half_spacing" => secondary.spring_lateral_half_spacing, MPE;
    "secondary.damper_lateral_half_spacing" => secondary.damper_lateral_half_spacing, MPE;
    "secondary.height" => secondary.height, MPE_DERIVED;
    "secondary.anti_roll_stiffness" => secondary.anti_roll_stiffness, EST_ARB;
    "lateral_damper.height" => lateral_damper.height, MPE_DERIVED;
    "yaw_damper.lateral_half_spacing" => yaw_damper.lateral_half_spacing, MPE;
    "yaw_damper.height" => yaw_damper.height, EST_YAW_H;
    "wheel_rail.nominal_radius" => wheel_rail.nominal_radius, HUO;
    "wheel_rail.track_gauge" => wheel_rail.track_gauge, WR;
    "wheel_rail.back_to_back" => wheel_rail.back_to_back, WR;
    "wheel_rail.rail_inclination" => wheel_rail.rail_inclination, WR;
    "wheel_rail.young_modulus" => wheel_rail.young_modulus, WR;
    "wheel_rail.poisson_ratio" => wheel_rail.poisson_ratio, WR;
    "wheel_rail.friction" => wheel_rail.friction, EST_FRICTION;
    "aero.air_density" => aero.air_density, ISA;
    "aero.reference_area" => aero.reference_area, EN14067;
    "aero.reference_length" => aero.reference_length, EN14067;
    "aero.moment_reference_height" => aero.moment_reference_height, EST_MOMENT_REF;
    "aero.moment_reference_x" => aero.moment_reference_x, EST_MOMENT_REF;
    "gravity" => gravity, STD_G;
}

/// Source note for the secondary vertical dampers' height (they share `secondary.height`).
pub const SECONDARY_DAMPER_HEIGHT_SOURCE: &str = EST_SEC_DAMPER_H;

fn check_value(info: &ParameterInfo, value: f64) -> Result<(), DynamicsError> {
    if !value.is_finite() {
        return Err(DynamicsError::InvalidParameter {
            name: info.name.to_string(),
            value,
            expected: "a finite number",
        });
    }
    if info.positive && value <= 0.0 {
        return Err(DynamicsError::InvalidParameter {
            name: info.name.to_string(),
            value,
            expected: "a strictly positive value",
        });
    }
    Ok(())
}

fn invalid(name: &str, value: f64, expected: &'static str) -> DynamicsError {
    DynamicsError::InvalidParameter {
        name: name.to_string(),
        value,
        expected,
    }
}

impl VehicleParams {
    /// The composite CRH2-type trailer car of `vehicle.md` §3 on LMA / 60E1 1:40.
    pub fn crh2_default() -> VehicleParams {
        VehicleParams {
            car_body: BodyParams {
                mass: 34_500.0,
                roll_inertia: 124_304.0,
                pitch_inertia: 1_560_400.0,
                yaw_inertia: 1_521_000.0,
                cg_height: 1.592,
            },
            bogie: BodyParams {
                mass: 3_500.0,
                roll_inertia: 2_522.0,
                pitch_inertia: 1_722.0,
                yaw_inertia: 3_100.0,
                cg_height: 0.578,
            },
            wheelset: WheelsetParams {
                mass: 2_200.0,
                roll_inertia: 730.0,
                spin_inertia: 84.0,
                yaw_inertia: 990.0,
            },
            geometry: GeometryParams {
                half_bogie_distance: 8.75,
                half_wheelbase: 1.25,
            },
            primary: PrimaryParams {
                longitudinal_stiffness: 13.7e6,
                lateral_stiffness: 5.49e6,
                vertical_stiffness: 1.173e6,
                vertical_damping: 19.6e3,
                lateral_half_spacing: 1.0,
            },
            secondary: SecondaryParams {
                horizontal_stiffness: 0.1597e6,
                vertical_stiffness: 0.9908e6,
                vertical_damping: 9.8e3,
                spring_lateral_half_spacing: 1.23,
                damper_lateral_half_spacing: 1.323,
                height: 0.740,
                anti_roll_stiffness: 2.5e6,
            },
            lateral_damper: LateralDamperParams {
                damping: 117.6e3,
                series_stiffness: 34.3e6,
                height: 0.622,
            },
            yaw_damper: YawDamperParams {
                damping: 245.0e3,
                series_stiffness: 8.82e6,
                lateral_half_spacing: 1.35,
                height: 0.740,
            },
            wheel_rail: WheelRailParams {
                wheel_profile: "LMA".to_string(),
                rail_profile: "60E1".to_string(),
                nominal_radius: 0.43,
                track_gauge: 1.435,
                back_to_back: 1.353,
                rail_inclination: (1.0f64 / 40.0).atan(),
                young_modulus: 2.1e11,
                poisson_ratio: 0.3,
                friction: 0.3,
            },
            aero: AeroParams {
                air_density: 1.225,
                reference_area: 10.0,
                reference_length: 3.0,
                moment_reference_height: 0.0,
                moment_reference_x: 0.0,
            },
            gravity: 9.81,
        }
    }

    /// Checks physical validity: every registry value finite and, where the
    /// registry says so, positive; and a consistent geometry.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        for name in Self::parameter_names() {
            let info = parameters::lookup(name).ok_or_else(|| DynamicsError::UnknownParameter {
                name: name.to_string(),
            })?;
            let value = self.get(name).unwrap_or(f64::NAN);
            check_value(info, value)?;
        }
        let g = &self.geometry;
        if g.half_wheelbase >= g.half_bogie_distance {
            return Err(invalid(
                "geometry.half_wheelbase",
                g.half_wheelbase,
                "less than geometry.half_bogie_distance",
            ));
        }
        let wr = &self.wheel_rail;
        if wr.back_to_back >= wr.track_gauge {
            return Err(invalid(
                "wheel_rail.back_to_back",
                wr.back_to_back,
                "less than wheel_rail.track_gauge",
            ));
        }
        if !(0.0..0.5).contains(&wr.poisson_ratio) {
            return Err(invalid(
                "wheel_rail.poisson_ratio",
                wr.poisson_ratio,
                "a value in [0, 0.5)",
            ));
        }
        if wr.friction > 1.0 {
            return Err(invalid(
                "wheel_rail.friction",
                wr.friction,
                "a value in (0, 1]",
            ));
        }
        if wr.rail_inclination > 0.1 {
            return Err(invalid(
                "wheel_rail.rail_inclination",
                wr.rail_inclination,
                "a small cant, at most 0.1 rad",
            ));
        }
        let r0 = wr.nominal_radius;
        if self.secondary.height <= r0 {
            return Err(invalid(
                "secondary.height",
                self.secondary.height,
                "above the wheelset centre (nominal radius)",
            ));
        }
        if self.car_body.cg_height <= self.secondary.height {
            return Err(invalid(
                "car_body.cg_height",
                self.car_body.cg_height,
                "above the air-spring plane",
            ));
        }
        if self.bogie.cg_height >= self.car_body.cg_height {
            return Err(invalid(
                "bogie.cg_height",
                self.bogie.cg_height,
                "below the car body centre of gravity",
            ));
        }
        let half_contact = 0.5 * wr.track_gauge;
        if self.primary.lateral_half_spacing < 0.5 * wr.back_to_back * 0.5
            || self.primary.lateral_half_spacing > 2.0 * half_contact
        {
            return Err(invalid(
                "primary.lateral_half_spacing",
                self.primary.lateral_half_spacing,
                "a value between a quarter of the back-to-back distance and the track gauge",
            ));
        }
        Ok(())
    }

    /// Every parameter with its value, unit and the source of its default, in registry order.
    pub fn entries(&self) -> Vec<ParameterEntry> {
        parameters::REGISTRY
            .iter()
            .map(|info| ParameterEntry {
                info,
                value: self.get(info.name).unwrap_or(f64::NAN),
                source: Self::default_source(info.name).unwrap_or("-"),
            })
            .collect()
    }

    /// Reads and validates a vehicle from a JSON file; errors name the file and,
    /// through serde, the field, line and column.
    pub fn from_json_file(path: &Path) -> Result<VehicleParams, DynamicsError> {
        let text = std::fs::read_to_string(path).map_err(|source| DynamicsError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::from_json(&text, path)
    }

    /// Parses and validates vehicle JSON as [`Self::from_json_file`]; `path` names the source in errors.
    pub fn from_json(text: &str, path: &Path) -> Result<VehicleParams, DynamicsError> {
        let params: VehicleParams =
            serde_json::from_str(text).map_err(|source| DynamicsError::Json {
                path: path.to_path_buf(),
                source,
            })?;
        params.validate()?;
        Ok(params)
    }

    /// Writes the vehicle as pretty JSON.
    pub fn to_json_file(&self, path: &Path) -> Result<(), DynamicsError> {
        let text = serde_json::to_string_pretty(self).map_err(|source| DynamicsError::Json {
            path: path.to_path_buf(),
            source,
        })?;
        std::fs::write(path, text).map_err(|source| DynamicsError::Io {
            path: path.to_path_buf(),
            source,
        })
    }

    /// Static load carried by one primary spring (axle box), N:
    /// g·(M_c/8 + M_t/4) for a car body centred between its bogies.
    pub fn primary_static_load(&self) -> f64 {
        self.gravity * (self.car_body.mass / 8.0 + self.bogie.mass / 4.0)
    }

    /// Static load carried by one air spring, N: g·M_c/4.
    pub fn secondary_static_load(&self) -> f64 {
        self.gravity * self.car_body.mass / 4.0
    }

    /// Static vertical load of one wheelset on the rails, N: g·(M_c/4 + M_t/2 + M_w).
    pub fn axle_load(&self) -> f64 {
        self.gravity * (self.car_body.mass / 4.0 + self.bogie.mass / 2.0 + self.wheelset.mass)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn registry_and_accessors_agree() {
        let names = VehicleParams::parameter_names();
        assert_eq!(names.len(), parameters::REGISTRY.len());
        for info in parameters::REGISTRY {
            assert!(names.contains(&info.name), "{} has no accessor", info.name);
        }
    }

    #[test]
    fn default_is_valid_and_has_the_table1_level4_values() {
        let p = VehicleParams::crh2_default();
        p.validate().unwrap();
        // Seed Table 1, level 4.
        let level4 = [
            13.7e6, 5.49e6, 8.82e6, 245e3, 34.3e6, 117.6e3, 159.7e3, 990.8e3,
        ];
        for (info, want) in parameters::REGISTRY.iter().zip(level4) {
            assert_eq!(p.get(info.name), Some(want), "{}", info.name);
        }
    }

    #[test]
    fn set_round_trips_and_rejects_bad_values() {
        let mut p = VehicleParams::crh2_default();
        for name in VehicleParams::parameter_names() {
            let v = p.get(name).unwrap() * 1.1
                + if p.get(name).unwrap() == 0.0 {
                    0.5
                } else {
                    0.0
                };
            p.set(name, v).unwrap();
            assert_eq!(p.get(name), Some(v));
        }
        assert!(matches!(
            p.set("car_body.mass", -1.0),
            Err(DynamicsError::InvalidParameter { .. })
        ));
        assert!(matches!(
            p.set("car_body.mass", f64::NAN),
            Err(DynamicsError::InvalidParameter { .. })
        ));
        assert!(matches!(
            p.set("no.such", 1.0),
            Err(DynamicsError::UnknownParameter { .. })
        ));
        assert_eq!(p.get("no.such"), None);
    }

    #[test]
    fn validate_rejects_inconsistent_geometry() {
        let mut p = VehicleParams::crh2_default();
        p.geometry.half_wheelbase = 9.0;
        assert!(matches!(
            p.validate(),
            Err(DynamicsError::InvalidParameter { .. })
        ));
        let mut p = VehicleParams::crh2_default();
        p.car_body.cg_height = 0.5;
        assert!(p.validate().is_err());
    }

    #[test]
    fn json_round_trip_and_errors_name_file_and_field() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("car.json");
        let p = VehicleParams::crh2_default();
        p.to_json_file(&path).unwrap();
        assert_eq!(VehicleParams::from_json_file(&path).unwrap(), p);

        let text = std::fs::read_to_string(&path)
            .unwrap()
            .replace("\"mass\": 34500.0", "\"mas\": 34500.0");
        std::fs::write(&path, text).unwrap();
        let msg = VehicleParams::from_json_file(&path)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("car.json") && msg.contains("mas"), "{msg}");

        let missing = dir.path().join("absent.json");
        let msg = VehicleParams::from_json_file(&missing)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("absent.json"), "{msg}");
    }

    #[test]
    fn entries_list_every_parameter_with_a_source() {
        let entries = VehicleParams::crh2_default().entries();
        assert_eq!(entries.len(), parameters::REGISTRY.len());
        assert!(
            entries
                .iter()
                .all(|e| e.source != "-" && e.value.is_finite())
        );
    }
}
