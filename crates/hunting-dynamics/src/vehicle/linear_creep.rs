//! A linear creep law with constant coefficients (Kalker's linear theory without
//! saturation, seed Eq. (5)): the law of the analytic oracle and of simple studies.

use crate::contact::{CreepForces, CreepLaw, Creepages, WheelContact};

/// Kalker's linear creep law, seed Eq. (5), with coefficients fixed in advance
/// (they do not follow the normal force): F_x = −f11 ξx, F_y = −f22 ξy − f23 φ,
/// M_z = f23 ξy − f33 φ. A non-positive normal force gives zero forces (the
/// wheel has lifted), as the `CreepLaw` contract requires.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LinearCreep {
    /// Longitudinal creep coefficient, N.
    pub f11: f64,
    /// Lateral creep coefficient, N.
    pub f22: f64,
    /// Lateral/spin creep coefficient, N·m.
    pub f23: f64,
    /// Spin creep coefficient, N·m².
    pub f33: f64,
}

impl CreepLaw for LinearCreep {
    fn forces(&self, normal_force: f64, _contact: &WheelContact, c: &Creepages) -> CreepForces {
        if normal_force <= 0.0 {
            return CreepForces::default();
        }
        CreepForces {
            longitudinal: -self.f11 * c.longitudinal,
            lateral: -self.f22 * c.lateral - self.f23 * c.spin,
            spin_moment: self.f23 * c.lateral - self.f33 * c.spin,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn opposes_the_creepage_and_vanishes_without_load() {
        let law = LinearCreep {
            f11: 1e7,
            f22: 9e6,
            f23: 1e4,
            f33: 100.0,
        };
        let c = Creepages {
            longitudinal: 1e-3,
            lateral: -2e-3,
            spin: 0.0,
        };
        let f = law.forces(5e4, &WheelContact::default(), &c);
        assert_eq!(f.longitudinal, -1e4);
        assert_eq!(f.lateral, 1.8e4);
        assert_eq!(f.spin_moment, -20.0);
        assert_eq!(
            law.forces(0.0, &WheelContact::default(), &c),
            CreepForces::default()
        );
    }
}
