//! The mode that crosses at the linear critical speed, chosen by where it goes rather than
//! by the largest real part at the crossing itself.
//!
//! At the interpolated critical speed the crossing eigenvalue has a real part of about
//! the threshold, so a neutral mode (real part ~ −1e-7/s, e.g. the bogie pitch of DYTSI's
//! Cooperrider car, whose primary vertical suspension has no damping) can have the largest
//! real part there and be reported instead. The crossing mode is the one that is unstable
//! at the unstable end of the final bracket: the eigenvalue of largest real part there,
//! followed to the critical speed by nearest neighbour (0.1 km/h away).

use super::mode::{ModeShape, identify};
use super::{LinearOutcome, LinearResult, StabilityModel, eigen, eigenvalues};
use crate::error::DynamicsError;

/// The mode crossing at the critical speed of `result`, or `None` when it has none.
pub fn crossing_mode<M: StabilityModel + ?Sized>(
    model: &M,
    result: &LinearResult,
) -> Result<Option<ModeShape>, DynamicsError> {
    let LinearOutcome::Critical { speed, bracket, .. } = &result.outcome else {
        return Ok(None);
    };
    let (x_hi, _) = model.equilibrium_near(bracket[1], None)?;
    let values_hi = eigenvalues(&model.jacobian(bracket[1], &x_hi)?, bracket[1])?;
    let Some(target) = values_hi
        .iter()
        .filter(|e| e.im >= 0.0)
        .max_by(|a, b| a.re.total_cmp(&b.re))
        .copied()
    else {
        return Ok(None);
    };
    let (x, _) = model.equilibrium_near(*speed, Some(&x_hi))?;
    let (values, vectors) = eigen(&model.jacobian(*speed, &x)?, *speed)?;
    let k = (0..values.len())
        .filter(|&k| values[k].im >= 0.0)
        .min_by(|&a, &b| {
            let d = |k: usize| (values[k].re - target.re).hypot(values[k].im - target.im);
            d(a).total_cmp(&d(b))
        });
    Ok(k.map(|k| identify(&model.bodies(), values[k], &vectors[k])))
}

/// Replaces the outcome's crossing mode by [`crossing_mode`] (unchanged when the two agree,
/// as on the default car).
pub fn with_crossing_mode<M: StabilityModel + ?Sized>(
    model: &M,
    mut result: LinearResult,
) -> Result<LinearResult, DynamicsError> {
    if let Some(found) = crossing_mode(model, &result)?
        && let LinearOutcome::Critical { mode, .. } = &mut result.outcome
        && (found.eigenvalue.re != mode.eigenvalue.re || found.eigenvalue.im != mode.eigenvalue.im)
    {
        *mode = found;
    }
    Ok(result)
}
