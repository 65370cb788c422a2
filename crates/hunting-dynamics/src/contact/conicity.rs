//! EN 15302 equivalent conicity from the rolling radius difference Δr(y), by integrating Klingel's nonlinear equation.
//!
//! EN 15302:2008+A1:2010 Annex B: the kinematic motion of a free wheelset obeys
//! y'' = −Δr(y) / (2 e r0) (x the distance travelled). With the potential
//! U(y) = ∫ Δr dy / (2 e r0), a motion between the turning points y1 < y2
//! (U(y1) = U(y2), amplitude ŷ = (y2 − y1)/2) has the wavelength
//! λ = 2 ∫ dy / sqrt(2 (U(y2) − U(y))); the equivalent conicity is the cone
//! whose Klingel wavelength λ = 2π sqrt(e r0 / tan γe) is the same:
//! tan γe = (2π/λ)² e r0. e and r0 cancel, so the result depends on Δr alone.
//! Δr between the given samples is linear, so U is exact (piecewise quadratic).
//! The wavelength integral uses y = c + ŷ sin θ, which removes the inverse-square-root
//! end singularities, and a 4000-point midpoint rule in θ.

use crate::DynamicsError;
use crate::contact::ContactGeometry;

/// An equivalent-conicity curve: tan γe at each amplitude.
#[derive(Debug, Clone, PartialEq)]
pub struct ConicityCurve {
    /// Amplitudes ŷ, m.
    pub amplitude: Vec<f64>,
    /// Equivalent conicity tan γe, dimensionless (0 where Δr is flat over the whole motion).
    pub conicity: Vec<f64>,
}

/// Piecewise-linear Δr and its integral.
struct Potential<'a> {
    y: &'a [f64],
    dr: &'a [f64],
    /// ∫ Δr dy from y[0] to y[i].
    integral: Vec<f64>,
}

impl<'a> Potential<'a> {
    fn new(y: &'a [f64], dr: &'a [f64]) -> Self {
        let mut integral = vec![0.0; y.len()];
        for i in 1..y.len() {
            integral[i] = integral[i - 1] + 0.5 * (dr[i] + dr[i - 1]) * (y[i] - y[i - 1]);
        }
        Self { y, dr, integral }
    }

    /// ∫ Δr dy from y[0] to `x` (x inside the data).
    fn at(&self, x: f64) -> f64 {
        let i = self
            .y
            .partition_point(|&v| v <= x)
            .clamp(1, self.y.len() - 1)
            - 1;
        let t = x - self.y[i];
        let slope = (self.dr[i + 1] - self.dr[i]) / (self.y[i + 1] - self.y[i]);
        self.integral[i] + self.dr[i] * t + 0.5 * slope * t * t
    }
}

/// Equivalent conicity tan γe at amplitude `amplitude` (m) from Δr samples (`y` m, increasing; `delta_r` m).
pub fn equivalent_conicity(
    y: &[f64],
    delta_r: &[f64],
    amplitude: f64,
) -> Result<f64, DynamicsError> {
    if y.len() < 2 || y.len() != delta_r.len() || y.windows(2).any(|w| w[1] <= w[0]) {
        return Err(DynamicsError::InvalidConicityInput {
            points: y.len(),
            amplitude,
        });
    }
    if amplitude.is_nan() || amplitude <= 0.0 || 2.0 * amplitude > y[y.len() - 1] - y[0] {
        return Err(DynamicsError::InvalidConicityInput {
            points: y.len(),
            amplitude,
        });
    }
    let u = Potential::new(y, delta_r);
    // Turning points: y1 with ∫_{y1}^{y1+2ŷ} Δr = 0, by bisection (the integral rises with y1 for a restoring Δr).
    let f = |y1: f64| u.at(y1 + 2.0 * amplitude) - u.at(y1);
    let (mut lo, mut hi) = (y[0], y[y.len() - 1] - 2.0 * amplitude);
    let (flo, fhi) = (f(lo), f(hi));
    if flo > 0.0 || fhi < 0.0 {
        return Err(DynamicsError::InvalidConicityInput {
            points: y.len(),
            amplitude,
        });
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) < 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let y1 = 0.5 * (lo + hi);
    let centre = y1 + amplitude;
    let u_end = u.at(y1 + 2.0 * amplitude).max(u.at(y1));
    // Wavelength with e·r0 = 1: y'' = −Δr/2, ψ² = 2·(U(y2) − U(y)) with U = ∫Δr/2 → ψ² = u_end − ∫Δr.
    let n = 4000;
    let mut half_wavelength = 0.0;
    for k in 0..n {
        let theta =
            -std::f64::consts::FRAC_PI_2 + std::f64::consts::PI * (k as f64 + 0.5) / n as f64;
        let yy = centre + amplitude * theta.sin();
        let psi2 = u_end - u.at(yy);
        if psi2 <= 0.0 {
            // The wheelset would stop inside the motion (flat or negative Δr): no oscillation, zero conicity.
            return Ok(0.0);
        }
        half_wavelength += amplitude * theta.cos() / psi2.sqrt();
    }
    half_wavelength *= std::f64::consts::PI / n as f64;
    let wavelength = 2.0 * half_wavelength;
    Ok((2.0 * std::f64::consts::PI / wavelength).powi(2))
}

/// tan γe at each amplitude of `amplitudes` (m).
pub fn conicity_curve(
    y: &[f64],
    delta_r: &[f64],
    amplitudes: &[f64],
) -> Result<ConicityCurve, DynamicsError> {
    let conicity = amplitudes
        .iter()
        .map(|&a| equivalent_conicity(y, delta_r, a))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(ConicityCurve {
        amplitude: amplitudes.to_vec(),
        conicity,
    })
}

/// Spacing of the Δr(y) samples behind [`pair_conicity`], m: the contact table's own node
/// spacing (0.05 mm, `TableGrid`), so that the samples are the table's nodes and `hunting
/// contact` (which samples at the same points) prints the same value.
pub const PAIR_CONICITY_STEP: f64 = 0.05e-3;

/// The amplitude at which a wheel/rail pair's equivalent conicity is quoted, m: 3 mm, the
/// amplitude EN 15302 and the TSI use for a pair's design and in-service values.
pub const PAIR_CONICITY_AMPLITUDE: f64 = 3e-3;

/// EN 15302 equivalent conicity of the pair that `geometry` describes at `amplitude` (m), from
/// Δr sampled every [`PAIR_CONICITY_STEP`] over the geometry's lateral range (±(amplitude +
/// 10 mm) where it has none, e.g. a cone).
pub fn pair_conicity(geometry: &dyn ContactGeometry, amplitude: f64) -> Result<f64, DynamicsError> {
    let (lo, hi) = geometry
        .lateral_range()
        .unwrap_or((-(amplitude + 0.010), amplitude + 0.010));
    let n = ((hi - lo) / PAIR_CONICITY_STEP).floor() as usize;
    let y: Vec<f64> = (0..=n)
        .map(|i| lo + i as f64 * PAIR_CONICITY_STEP)
        .collect();
    let delta_r: Vec<f64> = y
        .iter()
        .map(|&v| geometry.at(v).rolling_radius_difference())
        .collect();
    equivalent_conicity(&y, &delta_r, amplitude)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A pure cone: Δr = 2λy gives tan γe = λ at every amplitude (Klingel).
    #[test]
    fn cone_gives_its_conicity() {
        let y: Vec<f64> = (-100..=100).map(|i| i as f64 * 1e-4).collect();
        let dr: Vec<f64> = y.iter().map(|v| 2.0 * 0.15 * v).collect();
        for a in [1e-3, 3e-3, 5e-3] {
            let g = equivalent_conicity(&y, &dr, a).unwrap();
            // Midpoint rule on a smooth periodic integrand: far below 1e-6.
            assert!((g - 0.15).abs() < 1e-6, "{g}");
        }
    }

    /// Invariant: the result does not depend on a constant lateral offset of Δr's zero (asymmetric wheelset).
    #[test]
    fn shifted_cone_is_the_same_cone() {
        let y: Vec<f64> = (-100..=100).map(|i| i as f64 * 1e-4).collect();
        let dr: Vec<f64> = y.iter().map(|v| 2.0 * 0.2 * (v - 1e-3)).collect();
        let g = equivalent_conicity(&y, &dr, 3e-3).unwrap();
        assert!((g - 0.2).abs() < 1e-6, "{g}");
    }
}
