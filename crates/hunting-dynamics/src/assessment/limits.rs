//! The EN 14363 running-stability limits, as named constants with how sure each figure is
//! (`stability-assessment.md` §1; the standard's text was not available: every figure here
//! is [MEM] or [READ-2nd] there, and the code says which).

/// Constant term of the limit of the sum of guiding forces, kN: (ΣY)rms,lim =
/// (10 + 2Q0/3)/2 kN with 2Q0 the static axle load in kN. [MEM]: EN 14363:2016 writes the
/// track-shift (Prud'homme) limit as α(10 + 2Q0/3) kN, α = 1 for passenger vehicles; the rms
/// limit of the stability criterion is half of it. A public code citing EN 14363 has the
/// same form ([READ-2nd], low authority).
pub const SUM_Y_CONSTANT_KN: f64 = 10.0;

/// Factor of the static axle load in that limit, -: 2Q0/3 ([MEM], as above).
pub const SUM_Y_AXLE_LOAD_FACTOR: f64 = 1.0 / 3.0;

/// Constant term of the bogie-frame acceleration limit, m/s²: (ÿ+)rms,lim = (12 − m+/5)/2
/// with m+ the bogie mass in t ([MEM]: the peak form 12 − m+/5 is UIC 518's bogie-frame
/// limit).
pub const FRAME_ACCELERATION_CONSTANT: f64 = 12.0;

/// Factor of the bogie mass (t) in that limit, m/s² per t ([MEM]). Whether m+ includes the
/// wheelsets is not verified: the frame's own mass is used here.
pub const FRAME_ACCELERATION_MASS_FACTOR: f64 = 1.0 / 5.0;

/// Limit of the 2 m sliding mean of Y/Q on straight track and large radii, -: 0.8 for
/// R ≥ 250 m in EN 14363 ([MEM]; Nadal's formula gives 1.20 for 70° and μ = 0.36, so 0.8
/// includes a margin).
pub const DERAILMENT_QUOTIENT_LIMIT: f64 = 0.8;

/// Half width of the band-pass around the instability frequency f0, Hz: f0 ± 2 Hz
/// ([READ-2nd]: gensys.se's UIC 518 table, "ΣY – instability criterion – f0 ± 2 Hz –
/// sliding r.m.s.").
pub const BAND_HALF_WIDTH: f64 = 2.0;

/// Length of the sliding rms window, m ([MEM]: 100 m in UIC 518 / EN 14363 as remembered).
pub const RMS_WINDOW: f64 = 100.0;

/// Step of the sliding rms window, m ([MEM]: 10 m).
pub const RMS_STEP: f64 = 10.0;

/// Low-pass cut-off of Y and Q before their quotient, Hz ([READ-2nd] gensys.se: "≥ 20 Hz";
/// [MEM] EN 14363 uses 20 Hz).
pub const QUOTIENT_LOW_PASS: f64 = 20.0;

/// Window of the Y/Q sliding mean, m ([READ-2nd]: (Y/Q)2m, a sliding mean over 2 m).
pub const QUOTIENT_WINDOW: f64 = 2.0;

/// (ΣY)rms,lim in N for a static axle load `axle_load` (2Q0) in N.
pub fn sum_y_limit(axle_load: f64) -> f64 {
    let kn = axle_load * 1e-3;
    0.5 * (SUM_Y_CONSTANT_KN + SUM_Y_AXLE_LOAD_FACTOR * kn) * 1e3
}

/// (ÿ+)rms,lim in m/s² for a bogie mass `bogie_mass` in kg.
pub fn frame_acceleration_limit(bogie_mass: f64) -> f64 {
    0.5 * (FRAME_ACCELERATION_CONSTANT - FRAME_ACCELERATION_MASS_FACTOR * bogie_mass * 1e-3)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The worked values of `stability-assessment.md` ([CALC]): 2Q0 = 137 kN → 27.8 kN rms,
    /// 160 kN → 31.7 kN; m+ = 3.0 t → 5.70 m/s², 2.5 t → 5.75 m/s² (rounded there to the
    /// digits given).
    #[test]
    fn the_limits_give_the_worked_values() {
        assert!((sum_y_limit(137e3) - 27.83e3).abs() < 0.01e3);
        assert!((sum_y_limit(160e3) - 31.67e3).abs() < 0.01e3);
        assert!((frame_acceleration_limit(3000.0) - 5.70).abs() < 1e-12);
        assert!((frame_acceleration_limit(2500.0) - 5.75).abs() < 1e-12);
    }
}
