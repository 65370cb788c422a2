//! Track and wheelset geometry and contact material: the parameters of a wheel/rail pair.

use crate::DynamicsError;

/// Track and wheelset geometry on straight track (SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackGeometry {
    /// Track gauge, m (1.435, standard gauge; wheel-rail.md §2c).
    pub gauge: f64,
    /// Depth below the top of rail at which the gauge is measured, m (0.014, EN 13848-1; wheel-rail.md §2c).
    pub gauge_measuring_depth: f64,
    /// Rail inclination (cant toward the track centre), rad (atan(1/40) on Chinese lines; wheel-rail.md §2c).
    pub rail_inclination: f64,
    /// Distance between the flange back faces of the wheelset, m (1.353 for CRH wheelsets, wheel-rail.md §1a;
    /// 1.360 for European ones).
    pub flange_back_spacing: f64,
    /// Rolling radius at the taping line, m (0.43: new 860 mm CRH wheel, wheel-rail.md §1a).
    pub nominal_radius: f64,
}

impl Default for TrackGeometry {
    fn default() -> Self {
        Self {
            gauge: 1.435,
            gauge_measuring_depth: 0.014,
            rail_inclination: (1.0f64 / 40.0).atan(),
            flange_back_spacing: 1.353,
            nominal_radius: 0.43,
        }
    }
}

impl TrackGeometry {
    /// The European wheelset of the Manchester benchmark and of S1002 practice: flange back 1.360 m, r0 = 0.46 m.
    pub fn european() -> Self {
        Self {
            flange_back_spacing: 1.360,
            nominal_radius: 0.46,
            ..Self::default()
        }
    }

    /// Checks every field against its physical range.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        let checks: [(&'static str, f64, bool, &'static str); 5] = [
            (
                "gauge",
                self.gauge,
                self.gauge > 0.5 && self.gauge < 2.0,
                "a track gauge between 0.5 and 2 m",
            ),
            (
                "gauge_measuring_depth",
                self.gauge_measuring_depth,
                self.gauge_measuring_depth >= 0.0 && self.gauge_measuring_depth < 0.03,
                "a depth between 0 and 0.03 m",
            ),
            (
                "rail_inclination",
                self.rail_inclination,
                self.rail_inclination.abs() < 0.2,
                "an inclination below 0.2 rad (1:5)",
            ),
            (
                "flange_back_spacing",
                self.flange_back_spacing,
                self.flange_back_spacing > 0.5 && self.flange_back_spacing < self.gauge,
                "a spacing between 0.5 m and the gauge",
            ),
            (
                "nominal_radius",
                self.nominal_radius,
                self.nominal_radius > 0.1 && self.nominal_radius < 1.0,
                "a wheel radius between 0.1 and 1 m",
            ),
        ];
        for (field, value, ok, expected) in checks {
            if !ok || !value.is_finite() {
                return Err(DynamicsError::InvalidGeometry {
                    field,
                    value,
                    expected,
                });
            }
        }
        Ok(())
    }
}

/// Elastic and frictional properties of the wheel/rail contact (both bodies of the same steel).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactMaterial {
    /// Young's modulus, Pa (2.1e11, rail and wheel steel; seed §3.2 uses E of steel).
    pub young_modulus: f64,
    /// Poisson's ratio (0.3, steel).
    pub poisson_ratio: f64,
    /// Coefficient of friction f of the seed's Eq. (7) (0.3: dry rail; the value of the
    /// Manchester benchmark, wheel-rail.md §6, and the usual choice for hunting
    /// studies, which the seed does not state; estimate).
    pub friction: f64,
}

impl Default for ContactMaterial {
    fn default() -> Self {
        Self {
            young_modulus: 2.1e11,
            poisson_ratio: 0.3,
            friction: 0.3,
        }
    }
}

impl ContactMaterial {
    /// Shear modulus G = E / (2 (1 + ν)), Pa.
    pub fn shear_modulus(&self) -> f64 {
        self.young_modulus / (2.0 * (1.0 + self.poisson_ratio))
    }

    /// Sum of the elastic constants k_w + k_r = 2 (1 − ν²) / (π E), 1/Pa (wheel-rail.md §3).
    pub fn compliance_sum(&self) -> f64 {
        2.0 * (1.0 - self.poisson_ratio * self.poisson_ratio)
            / (std::f64::consts::PI * self.young_modulus)
    }
}
