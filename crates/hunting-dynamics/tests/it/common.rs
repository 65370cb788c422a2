//! Test support: a coned wheelset on knife-edge rails and a linear creep law.

use std::sync::Arc;

use hunting_dynamics::contact::{ConicalContact, ContactGeometry, WheelContact, WheelsetContact};
use hunting_dynamics::{Aerodynamics, Car, LinearCreep, VehicleParams};

/// Coned wheels with the contact angle and the roll set apart from the conicity: r = r0 ± λ y,
/// one contact angle, roll `roll_per_y`·y, contacts at ±e. The oracles need that freedom
/// (a cone with a zero contact angle, a roll σ of its own: `oracle.rs`, and a flat wheel,
/// `car_invariants.rs`), which [`ConicalContact`] does not give: it ties the angle to atan λ
/// and the roll to λ/e, as a consistent cone must. The consistent cone of the car tests is
/// `ConicalContact` itself (`conical_car_with`).
#[derive(Debug, Clone, Copy)]
pub struct Cone {
    pub conicity: f64,
    pub r0: f64,
    pub e: f64,
    pub contact_angle: f64,
    pub roll_per_y: f64,
}

impl ContactGeometry for Cone {
    fn at(&self, y: f64) -> WheelsetContact {
        let wheel = |r: f64, lateral_position: f64| WheelContact {
            rolling_radius: r,
            contact_angle: self.contact_angle,
            wheel_curvature: 0.0,
            rail_curvature: 1.0 / 0.3,
            lateral_position,
            wheel_profile_position: 0.0,
            rail_profile_position: 0.0,
            on_flange: y.abs() > 8e-3,
            ..Default::default()
        };
        WheelsetContact {
            left: wheel(self.r0 + self.conicity * y, self.e),
            right: wheel(self.r0 - self.conicity * y, -self.e),
            roll: self.roll_per_y * y,
            vertical: 0.0,
        }
    }
    fn nominal_radius(&self) -> f64 {
        self.r0
    }
    fn half_contact_distance(&self) -> f64 {
        self.e
    }
}

/// Kalker linear coefficients of the order of a 60 kN CRH wheel load (f11 ≈ f22 ≈ 1e7 N).
pub const CREEP: LinearCreep = LinearCreep {
    f11: 1.0e7,
    f22: 9.0e6,
    f23: 1.2e4,
    f33: 30.0,
};

/// The same without the spin coupling f23, for tests that sum the normal forces
/// (at a contact angle δ the centred wheels have spin creepage ∓ sin δ / r0, whose
/// lateral forces cancel but carry part of the vertical load).
pub const CREEP_NO_SPIN: LinearCreep = LinearCreep { f23: 0.0, ..CREEP };

/// The default car on a knife-edge cone of conicity λ with a given creep law.
pub fn conical_car_with(conicity: f64, aero: Aerodynamics, creep: LinearCreep) -> Car {
    let p = VehicleParams::crh2_default();
    let cone = ConicalContact::new(conicity, p.wheel_rail.nominal_radius, 0.7465);
    Car::with_contact(&p, aero, Arc::new(cone), Arc::new(creep)).unwrap()
}

/// The default car on a knife-edge cone of conicity λ with linear creep.
pub fn conical_car(conicity: f64, aero: Aerodynamics) -> Car {
    conical_car_with(conicity, aero, CREEP)
}
