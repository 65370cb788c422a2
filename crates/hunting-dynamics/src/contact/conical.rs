//! `ConicalContact`: an exactly linear coned wheelset on knife-edge-like rails, the analytic oracle of stability tests.

use super::hertz::hertz_shape;
use crate::contact::{ContactGeometry, WheelContact, WheelsetContact};

/// A coned wheelset with exactly linear geometry (Wickens, *Fundamentals of Rail Vehicle Dynamics*, §2.2):
/// r_L,R = r0 ± λ y; contact angles δ_L,R = atan(λ) ± ε y; roll φ = λ y / e (both wheels stay
/// on the rails); vertical displacement 0 (second order, neglected exactly in linear theory).
///
/// The gravitational stiffness follows from the contact angles through seed Eq. (14):
/// the lateral normal-force resultant is N[sin(δ_R − φ) − sin(δ_L + φ)] ≈ −2N(ε + λ/e) y.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConicalContact {
    /// Conicity λ = tan γ, dimensionless.
    pub conicity: f64,
    /// Nominal rolling radius r0, m.
    pub nominal_radius: f64,
    /// Half the lateral distance between the contact points, e, m.
    pub half_contact_distance: f64,
    /// Contact-angle parameter: dδ_L/dy = −dδ_R/dy, rad/m (0 for a pure cone on knife-edge rails).
    pub contact_angle_slope: f64,
    /// Transverse wheel curvature, 1/m (0: a cone is straight across).
    pub wheel_curvature: f64,
    /// Transverse rail-head curvature, 1/m (1/0.3: the 60E1 crown radius).
    pub rail_curvature: f64,
}

impl ConicalContact {
    /// A pure cone of conicity `conicity` on 60E1-crowned rails (ε = 0).
    pub fn new(conicity: f64, nominal_radius: f64, half_contact_distance: f64) -> Self {
        Self {
            conicity,
            nominal_radius,
            half_contact_distance,
            contact_angle_slope: 0.0,
            wheel_curvature: 0.0,
            rail_curvature: 1.0 / 0.3,
        }
    }

    fn wheel(&self, y: f64, side: f64) -> WheelContact {
        let r = self.nominal_radius + side * self.conicity * y;
        let angle = self.conicity.atan() + side * self.contact_angle_slope * y;
        // Hertz shape at the centred geometry so that the creep coefficients stay constant (linear model).
        let a = 0.5 * self.conicity.atan().cos() / self.nominal_radius;
        let b = 0.5 * (self.wheel_curvature + self.rail_curvature);
        let shape = hertz_shape(a, b);
        WheelContact {
            rolling_radius: r,
            contact_angle: angle,
            wheel_curvature: self.wheel_curvature,
            rail_curvature: self.rail_curvature,
            lateral_position: side * self.half_contact_distance,
            wheel_profile_position: -y * side,
            rail_profile_position: 0.0,
            on_flange: false,
            hertz_rolling: shape.rolling,
            hertz_lateral: shape.lateral,
            curvature_sum: a + b,
        }
    }
}

impl ContactGeometry for ConicalContact {
    fn at(&self, y: f64) -> WheelsetContact {
        WheelsetContact {
            left: self.wheel(y, 1.0),
            right: self.wheel(y, -1.0),
            roll: self.conicity * y / self.half_contact_distance,
            vertical: 0.0,
        }
    }

    fn nominal_radius(&self) -> f64 {
        self.nominal_radius
    }

    fn half_contact_distance(&self) -> f64 {
        self.half_contact_distance
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Exactly linear: Δr = 2λy at every y, and the contact angles are symmetric.
    #[test]
    fn is_exactly_conical() {
        let c = ConicalContact::new(0.05, 0.43, 0.7465);
        for y in [-0.01, -0.001, 0.0, 0.003, 0.012] {
            let s = c.at(y);
            assert!((s.rolling_radius_difference() - 2.0 * 0.05 * y).abs() < 1e-15);
            assert!((s.left.contact_angle - s.right.contact_angle).abs() < 1e-15);
            assert!((s.roll - 0.05 * y / 0.7465).abs() < 1e-15);
        }
    }
}
