//! Signal processing of the assessment: the band-pass around f0, the sliding rms and the
//! sliding mean, and the dominant frequency of a signal.
//!
//! **Band-pass** (EN 14363: f0 ± 2 Hz; filter type and order [MEM] in
//! `stability-assessment.md` §1(a): "Butterworth with at least 4 poles overall, zero-phase
//! forward–backward is common practice"): applied in the frequency domain (FFT of the
//! zero-padded, mean-free signal) with the zero-phase gain
//! G(f) = 1 / (1 + ((f − f0)/Δ)^8), Δ = 2 Hz: the squared magnitude of a 4th-order
//! Butterworth low-pass prototype shifted to f0, i.e. a forward–backward pass (8 poles
//! overall) with its −3 dB points at f0 ± Δ and unit gain at f0. At f0 ± 3Δ the gain is
//! 1/(1 + 3^8) = 1.52e-4 ([`band_pass_gain`]). A shifted prototype rather than the
//! geometric band-pass transform because it keeps f0 ± 2 Hz exactly, also where f0 < 2 Hz
//! (the default car's 1.6 Hz body mode), where a geometric band has no lower edge; the
//! mean (the quasi-static part, e.g. of a crosswind) is removed before filtering.

use rustfft::FftPlanner;
use rustfft::num_complex::Complex;

/// Exponent 2n of the gain (n = 4: the 4th-order prototype's squared magnitude).
const GAIN_EXPONENT: i32 = 8;

/// Zero-phase gain of the band-pass at `f` (Hz) for centre `f0` and half width `half` (Hz).
pub fn band_pass_gain(f: f64, f0: f64, half: f64) -> f64 {
    1.0 / (1.0 + ((f - f0) / half).powi(GAIN_EXPONENT))
}

/// `signal` sampled every `dt` s, band-passed around `f0` ± `half` (module docs).
pub fn band_pass(signal: &[f64], dt: f64, f0: f64, half: f64) -> Vec<f64> {
    zero_phase(signal, dt, |f| band_pass_gain(f, f0, half), false)
}

/// `signal` low-passed at `cutoff` Hz with the zero-phase gain 1 / (1 + (f/f_c)^8) (a 4th-order
/// Butterworth's squared magnitude: forward–backward), mean kept: EN 14363's 20 Hz low-pass
/// of Y and Q before Y/Q ([MEM], `stability-assessment.md` §1(d)).
pub fn low_pass(signal: &[f64], dt: f64, cutoff: f64) -> Vec<f64> {
    zero_phase(
        signal,
        dt,
        |f| 1.0 / (1.0 + (f / cutoff).powi(GAIN_EXPONENT)),
        true,
    )
}

/// `signal` (mean removed, zero-padded to twice its length) times `gain(f)` in the frequency
/// domain; the mean is added back when `keep_mean`.
fn zero_phase(signal: &[f64], dt: f64, gain: impl Fn(f64) -> f64, keep_mean: bool) -> Vec<f64> {
    let n = signal.len();
    if n < 2 {
        return if keep_mean {
            signal.to_vec()
        } else {
            vec![0.0; n]
        };
    }
    let mean = signal.iter().sum::<f64>() / n as f64;
    let m = (2 * n).next_power_of_two();
    let mut buffer: Vec<Complex<f64>> = signal
        .iter()
        .map(|v| Complex::new(v - mean, 0.0))
        .chain(std::iter::repeat(Complex::new(0.0, 0.0)))
        .take(m)
        .collect();
    let mut planner = FftPlanner::<f64>::new();
    planner.plan_fft_forward(m).process(&mut buffer);
    let df = 1.0 / (m as f64 * dt);
    buffer[0] = Complex::new(0.0, 0.0);
    for k in 1..=m / 2 {
        let g = gain(k as f64 * df);
        buffer[k] *= g;
        if k != m - k {
            buffer[m - k] *= g;
        }
    }
    planner.plan_fft_inverse(m).process(&mut buffer);
    let offset = if keep_mean { mean } else { 0.0 };
    buffer[..n]
        .iter()
        .map(|z| offset + z.re / m as f64)
        .collect()
}

/// The rms of `signal` over windows of `window` samples starting every `step` samples:
/// (index of the window's first sample, rms).
pub fn sliding_rms(signal: &[f64], window: usize, step: usize) -> Vec<(usize, f64)> {
    sliding(signal, window, step, |x| x * x)
        .into_iter()
        .map(|(k, m)| (k, m.sqrt()))
        .collect()
}

/// The mean of `signal` over windows of `window` samples starting every `step` samples.
pub fn sliding_mean(signal: &[f64], window: usize, step: usize) -> Vec<(usize, f64)> {
    sliding(signal, window, step, |x| x)
}

fn sliding(
    signal: &[f64],
    window: usize,
    step: usize,
    f: impl Fn(f64) -> f64,
) -> Vec<(usize, f64)> {
    if window == 0 || step == 0 || signal.len() < window {
        return Vec::new();
    }
    // Prefix sums (Kahan-free: ≤ 1e5 samples of like magnitude).
    let mut prefix = Vec::with_capacity(signal.len() + 1);
    prefix.push(0.0);
    for &x in signal {
        prefix.push(prefix.last().copied().unwrap_or(0.0) + f(x));
    }
    (0..=signal.len() - window)
        .step_by(step)
        .map(|k| (k, (prefix[k + window] - prefix[k]) / window as f64))
        .collect()
}

/// The frequency (Hz) of the largest peak of the periodogram of `signal` (sampled every
/// `dt` s, mean removed, Hann window) between `lo` and `hi` Hz, refined by a parabola
/// through the peak bin and its neighbours; `None` for a signal without one.
pub fn dominant_frequency(signal: &[f64], dt: f64, lo: f64, hi: f64) -> Option<f64> {
    let n = signal.len();
    if n < 16 {
        return None;
    }
    let mean = signal.iter().sum::<f64>() / n as f64;
    let m = n.next_power_of_two();
    let mut buffer: Vec<Complex<f64>> = signal
        .iter()
        .enumerate()
        .map(|(k, v)| {
            let w = 0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / n as f64).cos();
            Complex::new((v - mean) * w, 0.0)
        })
        .chain(std::iter::repeat(Complex::new(0.0, 0.0)))
        .take(m)
        .collect();
    FftPlanner::<f64>::new()
        .plan_fft_forward(m)
        .process(&mut buffer);
    let df = 1.0 / (m as f64 * dt);
    let power: Vec<f64> = buffer[..m / 2].iter().map(|z| z.norm_sqr()).collect();
    let (k, &p) = power
        .iter()
        .enumerate()
        .filter(|(k, _)| {
            let f = *k as f64 * df;
            f >= lo && f <= hi && *k > 0 && *k + 1 < m / 2
        })
        .max_by(|a, b| a.1.total_cmp(b.1))?;
    if p.is_nan() || p <= 0.0 {
        return None;
    }
    let (a, c) = (power[k - 1].ln(), power[k + 1].ln());
    let b = p.ln();
    let denominator = a - 2.0 * b + c;
    let shift = if denominator.abs() > 0.0 {
        0.5 * (a - c) / denominator
    } else {
        0.0
    };
    Some((k as f64 + shift.clamp(-0.5, 0.5)) * df)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sine(f: f64, amplitude: f64, dt: f64, n: usize) -> Vec<f64> {
        (0..n)
            .map(|k| amplitude * (2.0 * std::f64::consts::PI * f * k as f64 * dt).sin())
            .collect()
    }

    fn rms(v: &[f64]) -> f64 {
        (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
    }

    /// Issue 28: a sine at f0 passes with its amplitude (within 1 %), one at f0 ± 6 Hz is
    /// attenuated by the stated factor 1/(1 + 3^8) (within 1 % of it). Judged by the rms of
    /// the middle half (away from the ends, where the zero padding tapers the response).
    #[test]
    fn the_band_pass_passes_f0_and_attenuates_by_its_stated_factor() {
        let (dt, n) = (2e-3, 40_000);
        for f0 in [1.6, 4.7, 8.7] {
            let middle = n / 4..3 * n / 4;
            let passed = band_pass(&sine(f0, 3.0, dt, n), dt, f0, BAND);
            let a = rms(&passed[middle.clone()]) * 2f64.sqrt();
            assert!((a / 3.0 - 1.0).abs() < 0.01, "f0 {f0}: amplitude {a}");
            for f in [f0 + 6.0, f0 - 6.0].into_iter().filter(|f| *f > 0.5) {
                let out = band_pass(&sine(f, 1.0, dt, n), dt, f0, BAND);
                let factor = rms(&out[middle.clone()]) * 2f64.sqrt();
                let stated = band_pass_gain(f, f0, BAND);
                assert!((stated - 1.0 / (1.0 + 3f64.powi(8))).abs() < 1e-15);
                assert!(
                    (factor / stated - 1.0).abs() < 0.01,
                    "f0 {f0}, f {f}: {factor} vs {stated}"
                );
            }
        }
    }

    const BAND: f64 = 2.0;

    /// Issue 28: the sliding rms of a sine of amplitude A is A/√2 (whole periods per window:
    /// 100 samples of a 10-sample period).
    #[test]
    fn the_sliding_rms_of_a_sine_is_its_amplitude_over_root_two() {
        let s = sine(10.0, 2.5, 1e-2, 1000);
        for (_, r) in sliding_rms(&s, 100, 10) {
            assert!((r - 2.5 / 2f64.sqrt()).abs() < 1e-12, "{r}");
        }
        let m = sliding_mean(&[1.0, 2.0, 3.0, 4.0], 2, 1);
        assert_eq!(m, vec![(0, 1.5), (1, 2.5), (2, 3.5)]);
    }

    #[test]
    fn the_dominant_frequency_of_a_sine_in_noise_is_its_frequency() {
        let dt = 2e-3;
        let mut s = sine(6.5, 1.0, dt, 20_000);
        for (k, v) in s.iter_mut().enumerate() {
            *v += 0.3 * (2.0 * std::f64::consts::PI * 0.7 * k as f64 * dt).sin();
        }
        let f = dominant_frequency(&s, dt, 1.0, 20.0).expect("a peak");
        // Bin width 1/(2^15 · 2 ms) = 0.015 Hz; the parabola refines it to well within that.
        assert!((f - 6.5).abs() < 0.015, "{f}");
    }
}
