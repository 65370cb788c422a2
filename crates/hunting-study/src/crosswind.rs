//! The characteristic wind (EN 14067-6, quasi-static, as crosswind-and-robust-design.md §1
//! defines it for this project): at each running speed, the steady crosswind at which the
//! largest running-gear mean of the windward wheels' unloading ΔQ/Q0 reaches
//! [`UNLOADING_LIMIT`]. The aerodynamic coefficients are the car's (the built-in table is
//! ILLUSTRATIVE, and so is a curve drawn from it).

use hunting_dynamics::{Aerodynamics, Car, DynamicsError};
use hunting_results::{MAX_CROSSWIND, UNLOADING_LIMIT};

use crate::record::equilibrium_record;

/// The characteristic wind at one running speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CharacteristicWind {
    /// Running speed, m/s.
    pub speed: f64,
    /// The crosswind at which the unloading reaches the limit, m/s; `None` when it stays
    /// below up to [`MAX_CROSSWIND`].
    pub wind: Option<f64>,
    /// The unloading at `wind` (the limit, to the search's resolution), or at
    /// [`MAX_CROSSWIND`] when it is not reached, -.
    pub unloading: f64,
}

/// The search's resolution in the wind speed, m/s.
pub const WIND_RESOLUTION: f64 = 0.01;

/// The running-gear unloading of `car` in a steady crosswind `wind` at `speed`: the equilibrium's
/// largest bogie-side mean ΔQ/Q0, or 1 where the wind lifts a wheel (Q = 0: ΔQ/Q0 = 1).
pub fn unloading_at(car: &Car, speed: f64, wind: f64) -> Result<f64, DynamicsError> {
    let windy = car.with_aerodynamics(match car.aerodynamics() {
        Aerodynamics::Crosswind { table, .. } => Aerodynamics::Crosswind {
            wind_speed: wind,
            table: table.clone(),
        },
        Aerodynamics::None => Aerodynamics::crosswind(wind),
    });
    match equilibrium_record(&windy, speed) {
        Ok(r) => Ok(r.max_bogie_unloading),
        Err(DynamicsError::WheelLift { .. }) => Ok(1.0),
        Err(e) => Err(e),
    }
}

/// The characteristic wind of `car` at `speed` (m/s): bisection in the wind speed on
/// [0, MAX_CROSSWIND] to [`WIND_RESOLUTION`] (the unloading grows with the wind: its side
/// force and roll moment grow with the relative wind's speed and yaw angle, seed Eq. (10)).
pub fn characteristic_wind(car: &Car, speed: f64) -> Result<CharacteristicWind, DynamicsError> {
    let top = unloading_at(car, speed, MAX_CROSSWIND)?;
    if top < UNLOADING_LIMIT {
        return Ok(CharacteristicWind {
            speed,
            wind: None,
            unloading: top,
        });
    }
    let (mut lo, mut hi) = (0.0, MAX_CROSSWIND);
    let mut at_hi = top;
    while hi - lo > WIND_RESOLUTION {
        let mid = 0.5 * (lo + hi);
        let u = unloading_at(car, speed, mid)?;
        if u >= UNLOADING_LIMIT {
            (hi, at_hi) = (mid, u);
        } else {
            lo = mid;
        }
    }
    Ok(CharacteristicWind {
        speed,
        wind: Some(hi),
        unloading: at_hi,
    })
}
