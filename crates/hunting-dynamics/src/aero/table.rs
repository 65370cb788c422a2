//! Aerodynamic coefficient tables in the yaw angle β: the user-supplied form and
//! the built-in ILLUSTRATIVE table.

use serde::{Deserialize, Serialize};

use crate::error::DynamicsError;

/// The six coefficients of seed Eq. (10), track axes (see `aero` module docs).
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
pub struct AeroCoefficients {
    /// Drag coefficient C_D (reacted by the train; recorded for completeness).
    pub drag: f64,
    /// Side (lateral) force coefficient C_C, positive toward +y.
    pub side: f64,
    /// Lift coefficient C_L, positive up.
    pub lift: f64,
    /// Roll (overturning) moment coefficient C_Mx about the reference point.
    pub roll: f64,
    /// Pitch moment coefficient C_My about the reference point.
    pub pitch: f64,
    /// Yaw moment coefficient C_Mz about the reference point.
    pub yaw: f64,
}

/// One row of a user table, as it appears in JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroRowSpec {
    /// Yaw angle, degrees (≥ 0).
    pub yaw_angle_deg: f64,
    pub drag: f64,
    pub side: f64,
    pub lift: f64,
    pub roll: f64,
    pub pitch: f64,
    pub yaw: f64,
}

/// A user table as it appears in JSON.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AeroTableSpec {
    /// What the table is and where it comes from.
    pub label: String,
    /// Rows with strictly increasing yaw angles starting at 0°.
    pub rows: Vec<AeroRowSpec>,
}

/// A validated table in β ≥ 0 (rad), linearly interpolated, held constant beyond
/// its last row. Negative β is the mirror image: side, roll and yaw are odd in β,
/// drag, lift and pitch even (a car symmetric about its vertical longitudinal plane).
#[derive(Debug, Clone, PartialEq)]
pub struct AeroTable {
    label: String,
    yaw_angles: Vec<f64>,
    coefficients: Vec<AeroCoefficients>,
}

impl AeroTableSpec {
    /// Reads a user table from JSON; errors name the file (and, through serde, the field and line).
    pub fn from_json_file(path: &std::path::Path) -> Result<AeroTableSpec, DynamicsError> {
        let text = std::fs::read_to_string(path).map_err(|source| DynamicsError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        serde_json::from_str(&text).map_err(|source| DynamicsError::Json {
            path: path.to_path_buf(),
            source,
        })
    }
}

impl AeroTable {
    /// Label of the table (the built-in one says ILLUSTRATIVE).
    pub fn label(&self) -> &str {
        &self.label
    }

    /// The table's yaw angles, rad, ascending.
    pub fn yaw_angles(&self) -> &[f64] {
        &self.yaw_angles
    }

    /// Validates a user table: at least two rows, first at 0°, strictly
    /// increasing angles up to 90°, finite values, and zero odd coefficients at 0°.
    pub fn from_spec(spec: &AeroTableSpec) -> Result<AeroTable, DynamicsError> {
        if spec.rows.len() < 2 {
            return Err(DynamicsError::InvalidAeroTable {
                row: spec.rows.len(),
                expected: "at least two rows",
            });
        }
        let mut yaw_angles = Vec::with_capacity(spec.rows.len());
        let mut coefficients = Vec::with_capacity(spec.rows.len());
        for (i, r) in spec.rows.iter().enumerate() {
            let values = [
                r.yaw_angle_deg,
                r.drag,
                r.side,
                r.lift,
                r.roll,
                r.pitch,
                r.yaw,
            ];
            if values.iter().any(|v| !v.is_finite()) {
                return Err(DynamicsError::InvalidAeroTable {
                    row: i,
                    expected: "finite numbers",
                });
            }
            if i == 0 && r.yaw_angle_deg != 0.0 {
                return Err(DynamicsError::InvalidAeroTable {
                    row: 0,
                    expected: "the first row at 0 degrees",
                });
            }
            if i == 0 && (r.side != 0.0 || r.roll != 0.0 || r.yaw != 0.0) {
                return Err(DynamicsError::InvalidAeroTable {
                    row: 0,
                    expected: "zero side, roll and yaw coefficients at 0 degrees (symmetric car)",
                });
            }
            if i > 0 && r.yaw_angle_deg <= spec.rows[i - 1].yaw_angle_deg {
                return Err(DynamicsError::InvalidAeroTable {
                    row: i,
                    expected: "strictly increasing yaw angles",
                });
            }
            if r.yaw_angle_deg > 90.0 {
                return Err(DynamicsError::InvalidAeroTable {
                    row: i,
                    expected: "a yaw angle of at most 90 degrees",
                });
            }
            yaw_angles.push(r.yaw_angle_deg.to_radians());
            coefficients.push(AeroCoefficients {
                drag: r.drag,
                side: r.side,
                lift: r.lift,
                roll: r.roll,
                pitch: r.pitch,
                yaw: r.yaw,
            });
        }
        Ok(AeroTable {
            label: spec.label.clone(),
            yaw_angles,
            coefficients,
        })
    }

    /// The built-in table. ILLUSTRATIVE: no middle-car coefficients were found
    /// (vehicle.md §4); values chosen inside the ranges given there for a middle
    /// car with A = 10 m², L = 3 m:
    /// - side C_C = 0.035 per degree up to 20° (middle of 0.02–0.05/deg), rising
    ///   more slowly beyond (flow separation), constant from 60°;
    /// - lift C_L = 0.025 per degree up to 20°, "of the same order as C_C";
    /// - roll about the track centre at rail level C_Mx = −0.7 C_C, i.e. the side
    ///   force acts 0.7 L = 2.1 m above the rail, near mid-height of a car about
    ///   3.7 m tall (inside 0.5–0.8 C_C);
    /// - drag 0.12 (middle-car order of magnitude; it only matters through pitch);
    /// - pitch and yaw moments 0 ("small" for a middle car).
    ///
    /// Only small β matters for hunting: β ≤ 7.3° at 300 km/h in situation C.
    pub fn illustrative() -> AeroTable {
        let rows: [(f64, f64, f64); 9] = [
            // (β deg, C_C, C_L)
            (0.0, 0.0, 0.0),
            (5.0, 0.175, 0.125),
            (10.0, 0.35, 0.25),
            (15.0, 0.525, 0.375),
            (20.0, 0.70, 0.50),
            (30.0, 0.95, 0.65),
            (45.0, 1.20, 0.80),
            (60.0, 1.30, 0.85),
            (90.0, 1.30, 0.85),
        ];
        let spec = AeroTableSpec {
            label: "ILLUSTRATIVE built-in middle-car coefficients (estimates, vehicle.md §4), not measured data"
                .to_string(),
            rows: rows
                .iter()
                .map(|&(b, side, lift)| AeroRowSpec {
                    yaw_angle_deg: b,
                    drag: 0.12,
                    side,
                    lift,
                    roll: -0.7 * side,
                    pitch: 0.0,
                    yaw: 0.0,
                })
                .collect(),
        };
        match AeroTable::from_spec(&spec) {
            Ok(table) => table,
            // The rows above satisfy every rule of `from_spec` (tested).
            Err(_) => unreachable!("the built-in aerodynamic table is valid"),
        }
    }

    /// Coefficients at yaw angle `beta` (rad, any sign).
    pub fn at(&self, beta: f64) -> AeroCoefficients {
        let b = beta.abs();
        let n = self.yaw_angles.len();
        let c = if b >= self.yaw_angles[n - 1] {
            self.coefficients[n - 1]
        } else {
            let k = self.yaw_angles.partition_point(|&a| a <= b).max(1) - 1;
            let t = (b - self.yaw_angles[k]) / (self.yaw_angles[k + 1] - self.yaw_angles[k]);
            let (c0, c1) = (self.coefficients[k], self.coefficients[k + 1]);
            let lerp = |a: f64, b: f64| a + t * (b - a);
            AeroCoefficients {
                drag: lerp(c0.drag, c1.drag),
                side: lerp(c0.side, c1.side),
                lift: lerp(c0.lift, c1.lift),
                roll: lerp(c0.roll, c1.roll),
                pitch: lerp(c0.pitch, c1.pitch),
                yaw: lerp(c0.yaw, c1.yaw),
            }
        };
        let s = beta.signum();
        AeroCoefficients {
            side: s * c.side,
            roll: s * c.roll,
            yaw: s * c.yaw,
            ..c
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn illustrative_table_is_labelled_and_interpolates() {
        let t = AeroTable::illustrative();
        assert!(t.label().contains("ILLUSTRATIVE"));
        let c = t.at(7.5_f64.to_radians());
        assert!((c.side - 0.2625).abs() < 1e-12);
        assert!((c.roll + 0.7 * 0.2625).abs() < 1e-12);
        assert_eq!(t.at(0.0).side, 0.0);
        assert_eq!(t.at(1.6).side, 1.3);
    }

    #[test]
    fn negative_yaw_angle_is_the_mirror_image() {
        let t = AeroTable::illustrative();
        let (a, b) = (t.at(0.1), t.at(-0.1));
        assert_eq!(a.side, -b.side);
        assert_eq!(a.roll, -b.roll);
        assert_eq!(a.lift, b.lift);
    }

    #[test]
    fn user_table_round_trips_through_json() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("aero.json");
        let row = |b: f64, side: f64| AeroRowSpec {
            yaw_angle_deg: b,
            drag: 0.1,
            side,
            lift: 0.0,
            roll: 0.0,
            pitch: 0.0,
            yaw: 0.0,
        };
        let spec = AeroTableSpec {
            label: "wind tunnel".into(),
            rows: vec![row(0.0, 0.0), row(10.0, 0.4)],
        };
        std::fs::write(&path, serde_json::to_string(&spec).unwrap()).unwrap();
        let table = AeroTable::from_spec(&AeroTableSpec::from_json_file(&path).unwrap()).unwrap();
        assert!((table.at(5f64.to_radians()).side - 0.2).abs() < 1e-12);
        std::fs::write(&path, "{\"label\": \"x\", \"rowz\": []}").unwrap();
        let msg = AeroTableSpec::from_json_file(&path)
            .unwrap_err()
            .to_string();
        assert!(msg.contains("aero.json") && msg.contains("rowz"), "{msg}");
    }

    #[test]
    fn bad_tables_name_the_row() {
        let row = |b: f64, side: f64| AeroRowSpec {
            yaw_angle_deg: b,
            drag: 0.1,
            side,
            lift: 0.0,
            roll: 0.0,
            pitch: 0.0,
            yaw: 0.0,
        };
        let spec = AeroTableSpec {
            label: "x".into(),
            rows: vec![row(0.0, 0.0), row(5.0, 0.1), row(5.0, 0.2)],
        };
        assert!(matches!(
            AeroTable::from_spec(&spec),
            Err(DynamicsError::InvalidAeroTable { row: 2, .. })
        ));
        let spec = AeroTableSpec {
            label: "x".into(),
            rows: vec![row(0.0, 0.3), row(5.0, 0.1)],
        };
        assert!(matches!(
            AeroTable::from_spec(&spec),
            Err(DynamicsError::InvalidAeroTable { row: 0, .. })
        ));
    }
}
