//! Steady aerodynamic loads on the car body (seed Eq. (10)): the situation
//! (no load, or a crosswind), the coefficient table in the yaw angle, and the
//! forces and moments transferred to the car body centre of gravity.
//!
//! Conventions: the crosswind blows perpendicular to the track **toward +y**
//! (from the right-hand side to the left-hand side of a car running in +x), with
//! speed `U` (m/s, negative for a wind from the left). The yaw angle of the
//! relative flow is β = atan(U / V) and the dynamic pressure is
//! q = ½ ρ |V + U|² = ½ ρ (V² + U²) (seed Eq. (10); EN 14067-6). Forces
//! F = q A C, moments M = q A L C_M. Coefficients are components along the
//! track axes (x forward, y left, z up) with the right-hand rule, so a positive
//! wind gives a positive side coefficient (force toward +y) and a negative roll
//! coefficient (the car rolls toward the lee side, lifting the windward right side).
//! Moment coefficients are about the moment reference point (by default the track
//! centre line at rail level under the car centre, EN 14067-6 convention); they are
//! transferred to the car body CG. The longitudinal degree of freedom is not
//! modelled: the drag is taken to be reacted by the train at the reference point,
//! so it enters only through the pitch coefficient.

mod table;

use std::sync::Arc;

pub use table::{AeroCoefficients, AeroRowSpec, AeroTable, AeroTableSpec};

use crate::vehicle::VehicleParams;

/// The aerodynamic situation of a run.
#[derive(Debug, Clone, PartialEq)]
pub enum Aerodynamics {
    /// No aerodynamic load at all (the seed's situation A).
    None,
    /// Steady loads from the running speed and a crosswind of `wind_speed` m/s
    /// toward +y (seed situations B: 5.4 m/s, C: 10.7 m/s).
    Crosswind {
        wind_speed: f64,
        table: Arc<AeroTable>,
    },
}

/// Steady aerodynamic loads on the car body at its CG, track axes.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize)]
pub struct AeroLoads {
    /// Lateral force, N (positive toward +y).
    pub lateral: f64,
    /// Vertical force (lift), N (positive up).
    pub lift: f64,
    /// Roll moment about the CG, N·m (positive lifts the left side).
    pub roll: f64,
    /// Pitch moment about the CG, N·m (positive lowers the nose).
    pub pitch: f64,
    /// Yaw moment about the CG, N·m (positive turns the nose left).
    pub yaw: f64,
}

impl Aerodynamics {
    /// A crosswind with the built-in ILLUSTRATIVE coefficient table.
    pub fn crosswind(wind_speed: f64) -> Aerodynamics {
        Aerodynamics::Crosswind {
            wind_speed,
            table: Arc::new(AeroTable::illustrative()),
        }
    }

    /// The same situation with the wind reversed (mirror image about the track centre line).
    pub fn mirrored(&self) -> Aerodynamics {
        match self {
            Aerodynamics::None => Aerodynamics::None,
            Aerodynamics::Crosswind { wind_speed, table } => Aerodynamics::Crosswind {
                wind_speed: -wind_speed,
                table: Arc::clone(table),
            },
        }
    }

    /// Yaw angle β = atan(U / V), rad (0 without aerodynamic load).
    pub fn yaw_angle(&self, speed: f64) -> f64 {
        match self {
            Aerodynamics::None => 0.0,
            Aerodynamics::Crosswind { wind_speed, .. } => wind_speed.atan2(speed),
        }
    }

    /// Loads at the car body CG at running speed `speed` (m/s), seed Eq. (10).
    pub fn loads(&self, speed: f64, params: &VehicleParams) -> AeroLoads {
        let Aerodynamics::Crosswind { wind_speed, table } = self else {
            return AeroLoads::default();
        };
        let beta = wind_speed.atan2(speed);
        let c = table.at(beta);
        let a = &params.aero;
        // Seed Eq. (10): F = ½ρA C |V+U|², M = ½ρA L C_M |V+U|², |V+U|² = V² + U².
        let q = 0.5 * a.air_density * (speed * speed + wind_speed * wind_speed);
        let force = q * a.reference_area;
        let moment = force * a.reference_length;
        let (fy, fz) = (force * c.side, force * c.lift);
        let (mx, my, mz) = (moment * c.roll, moment * c.pitch, moment * c.yaw);
        // Transfer to the CG: M_cg = M_ref + (r_ref − r_cg) × F, r_ref − r_cg = (dx, 0, dz).
        let dx = a.moment_reference_x;
        let dz = a.moment_reference_height - params.car_body.cg_height;
        AeroLoads {
            lateral: fy,
            lift: fz,
            roll: mx - dz * fy,
            pitch: my - dx * fz,
            yaw: mz + dx * fy,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn no_load_without_aerodynamics() {
        let p = VehicleParams::crh2_default();
        assert_eq!(Aerodynamics::None.loads(100.0, &p), AeroLoads::default());
    }

    #[test]
    fn yaw_angle_and_dynamic_pressure_follow_eq10() {
        let p = VehicleParams::crh2_default();
        let aero = Aerodynamics::crosswind(10.7);
        let v = 300.0 / 3.6;
        // vehicle.md §4: β = 7.32° at 300 km/h in situation C.
        assert!((aero.yaw_angle(v).to_degrees() - 7.32).abs() < 0.01);
        let loads = aero.loads(v, &p);
        let c = AeroTable::illustrative().at(aero.yaw_angle(v));
        let q = 0.5 * 1.225 * (v * v + 10.7 * 10.7);
        assert!((loads.lateral - q * 10.0 * c.side).abs() < 1e-9 * loads.lateral.abs());
        assert!(loads.lateral > 0.0 && loads.lift > 0.0 && loads.roll < 0.0);
    }

    #[test]
    fn mirrored_wind_mirrors_lateral_roll_yaw_and_keeps_lift() {
        let p = VehicleParams::crh2_default();
        let aero = Aerodynamics::crosswind(5.4);
        let (a, b) = (aero.loads(90.0, &p), aero.mirrored().loads(90.0, &p));
        assert_eq!(a.lateral, -b.lateral);
        assert_eq!(a.roll, -b.roll);
        assert_eq!(a.yaw, -b.yaw);
        assert_eq!(a.lift, b.lift);
        assert_eq!(a.pitch, b.pitch);
    }
}
