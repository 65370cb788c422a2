//! A realisation of a spectrum by the inverse FFT with random phases
//! (`stability-assessment.md` §2(d), method 2, as TTB-2D's `B19_GenerateProfile.m`):
//! at f_n = n / (N Δx) inside the band, the amplitude a_n = sqrt(2 S_f(f_n) Δf) with
//! Δf = 1 / (N Δx) and a phase uniform in [0, 2π); z_k = Σ a_n cos(2π n k / N + φ_n), so
//! σ² = Σ a_n² / 2 = Σ S_f Δf → ∫_band S_f df. N is the next power of two above the length,
//! so the realisation does not repeat within it. Each component has its own phases, from
//! a ChaCha8 stream seeded by the seed and the component (reproducible on every machine).
//!
//! [`welch`]: Welch's averaged periodogram (Hann window, 50 % overlap; Welch 1967), one-sided
//! in the angular spatial frequency, to check a realisation against its spectrum.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use rustfft::FftPlanner;
use rustfft::num_complex::Complex;
use serde::{Deserialize, Serialize};

use super::{Component, Spectrum, TrackIrregularity};
use crate::DynamicsError;

/// A wavelength band, m.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Band {
    /// Shortest wavelength, m.
    pub lambda_min: f64,
    /// Longest wavelength, m.
    pub lambda_max: f64,
}

impl Default for Band {
    /// 3–150 m: the band of the German spectra's use in EN 14363-type assessments and of the
    /// note's rms table (D1 + D2 + D3 wavelength ranges of EN 13848, [MEM]).
    fn default() -> Self {
        Band {
            lambda_min: 3.0,
            lambda_max: 150.0,
        }
    }
}

/// A realisation of `spectrum` over `length` m, sampled every `dx` m, in `band`.
pub fn realise(
    spectrum: Spectrum,
    band: Band,
    length: f64,
    dx: f64,
    seed: u64,
) -> Result<TrackIrregularity, DynamicsError> {
    if !(dx > 0.0 && dx.is_finite()) {
        return Err(DynamicsError::InvalidSetting {
            field: "track.dx",
            value: dx,
            expected: "a positive sample spacing in m",
        });
    }
    if !(band.lambda_min >= 2.0 * dx && band.lambda_max > band.lambda_min) {
        return Err(DynamicsError::InvalidSetting {
            field: "track.band",
            value: band.lambda_min,
            expected: "a band with lambda_min ≥ 2 dx (Nyquist) and lambda_max > lambda_min",
        });
    }
    if !(length.is_finite() && length >= band.lambda_max) {
        return Err(DynamicsError::InvalidSetting {
            field: "track.length",
            value: length,
            expected: "a length of at least the longest wavelength, in m",
        });
    }
    let samples = (length / dx).ceil() as usize + 1;
    let n = samples.next_power_of_two();
    let df = 1.0 / (n as f64 * dx);
    let (f_lo, f_hi) = (1.0 / band.lambda_max, 1.0 / band.lambda_min);
    let two_pi = 2.0 * std::f64::consts::PI;
    let mut planner = FftPlanner::<f64>::new();
    let fft = planner.plan_fft_inverse(n);
    let values = std::array::from_fn(|c| {
        let component = Component::ALL[c];
        let mut rng = ChaCha8Rng::seed_from_u64(seed.wrapping_mul(4).wrapping_add(c as u64));
        let mut buffer = vec![Complex::new(0.0, 0.0); n];
        for k in 1..n / 2 {
            let f = k as f64 * df;
            // Phases drawn for every bin, so a band change keeps the other bins' phases.
            let phase = two_pi * rng.random::<f64>();
            if f < f_lo || f > f_hi {
                continue;
            }
            let s_f = two_pi * spectrum.psd(component, two_pi * f);
            let a = (2.0 * s_f * df).sqrt();
            buffer[k] = Complex::from_polar(0.5 * a, phase);
            buffer[n - k] = buffer[k].conj();
        }
        fft.process(&mut buffer);
        buffer[..samples].iter().map(|z| z.re).collect()
    });
    Ok(TrackIrregularity {
        dx,
        values,
        source: format!(
            "{} spectrum, {:.0}–{:.0} m, seed {seed}",
            spectrum.as_str(),
            band.lambda_min,
            band.lambda_max
        ),
    })
}

/// Welch's estimate of the one-sided PSD of `signal` (sampled every `dx` m), in segments of
/// `segment` samples (Hann window, 50 % overlap): (Ω_n, S_Ω(Ω_n)) for n = 1 … segment/2 − 1,
/// Ω in rad/m and S in m²/(rad/m).
pub fn welch(signal: &[f64], dx: f64, segment: usize) -> Vec<(f64, f64)> {
    if segment < 4 || signal.len() < segment {
        return Vec::new();
    }
    let window: Vec<f64> = (0..segment)
        .map(|k| 0.5 - 0.5 * (2.0 * std::f64::consts::PI * k as f64 / segment as f64).cos())
        .collect();
    let u: f64 = window.iter().map(|w| w * w).sum();
    let mut planner = FftPlanner::<f64>::new();
    let fft = planner.plan_fft_forward(segment);
    let mut sum = vec![0.0; segment / 2];
    let mut count = 0;
    let mut start = 0;
    while start + segment <= signal.len() {
        let part = &signal[start..start + segment];
        let mean = part.iter().sum::<f64>() / segment as f64;
        let mut buffer: Vec<Complex<f64>> = part
            .iter()
            .zip(&window)
            .map(|(x, w)| Complex::new((x - mean) * w, 0.0))
            .collect();
        fft.process(&mut buffer);
        for (s, z) in sum.iter_mut().zip(&buffer) {
            *s += z.norm_sqr();
        }
        count += 1;
        start += segment / 2;
    }
    let two_pi = 2.0 * std::f64::consts::PI;
    // One-sided S_f = 2 |X|² dx / U, averaged; S_Ω = S_f / (2π).
    (1..segment / 2)
        .map(|k| {
            let f = k as f64 / (segment as f64 * dx);
            let s_f = 2.0 * sum[k] / count as f64 * dx / u;
            (two_pi * f, s_f / two_pi)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rms(v: &[f64]) -> f64 {
        (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt()
    }

    /// Issue 28: the realisation's rms equals √∫_band S dΩ within 2 % on a long realisation
    /// (the note's suggested test: length ≥ 100 λ_max; here 20 km = 133 λ_max), for every
    /// component and spectrum.
    #[test]
    fn realisation_rms_matches_the_band_integral() {
        let band = Band::default();
        for spectrum in Spectrum::ALL {
            let track = realise(spectrum, band, 20_000.0, 0.25, 7).expect("realisation");
            for c in Component::ALL {
                let want = spectrum
                    .band_variance(c, band.lambda_min, band.lambda_max)
                    .sqrt();
                let got = rms(track.component(c));
                assert!(
                    (got / want - 1.0).abs() < 0.02,
                    "{spectrum:?} {c:?}: {got} vs {want}"
                );
            }
        }
    }

    /// Issue 28: a Welch estimate of the realisation matches the spectrum within 10 % at
    /// λ = 5, 20 and 60 m (German low, vertical; the note measured 1–3 %). 160 km, segments of
    /// 2¹⁴ samples (4096 m): 77 segments, so the estimate's own scatter is ≈ 1/√77 = 11 % per
    /// bin; it is averaged over the bins within ±5 % of each wavelength's frequency
    /// (7–80 bins), which brings it to a few per cent.
    #[test]
    fn a_welch_estimate_matches_the_spectrum() {
        let spectrum = Spectrum::GermanLow;
        let track = realise(spectrum, Band::default(), 160_000.0, 0.25, 3).expect("realisation");
        let estimate = welch(track.component(Component::Vertical), 0.25, 1 << 14);
        for lambda in [5.0, 20.0, 60.0] {
            let omega = 2.0 * std::f64::consts::PI / lambda;
            let near: Vec<f64> = estimate
                .iter()
                .filter(|(w, _)| (w / omega - 1.0).abs() < 0.05)
                .map(|(w, s)| s / spectrum.psd(Component::Vertical, *w))
                .collect();
            assert!(near.len() >= 4, "{lambda} m: {} bins", near.len());
            let ratio = near.iter().sum::<f64>() / near.len() as f64;
            assert!(
                (ratio - 1.0).abs() < 0.1,
                "λ = {lambda} m: estimate / spectrum = {ratio}"
            );
        }
    }

    #[test]
    fn the_same_seed_gives_the_same_track_and_another_seed_another() {
        let a = realise(Spectrum::GermanHigh, Band::default(), 1000.0, 0.25, 1).unwrap();
        let b = realise(Spectrum::GermanHigh, Band::default(), 1000.0, 0.25, 1).unwrap();
        let c = realise(Spectrum::GermanHigh, Band::default(), 1000.0, 0.25, 2).unwrap();
        assert_eq!(a, b);
        assert_ne!(a.values[0], c.values[0]);
    }
}
