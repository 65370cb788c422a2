//! Track-irregularity spectra: one-sided power spectral densities of the four irregularity
//! quantities, in the angular spatial frequency Ω (rad/m), S in m²/(rad/m).
//!
//! - **German high-speed spectra** (ORE B176, "low" and "high interference"), the forms and
//!   constants of `stability-assessment.md` §2(a): vertical and alignment
//!   A Ω_c² / ((Ω² + Ω_r²)(Ω² + Ω_c²)); cross level (A_v/b²) Ω_c² Ω² /
//!   ((Ω² + Ω_r²)(Ω² + Ω_c²)(Ω² + Ω_s²)); gauge A_g Ω_c² Ω² / (same). Status: the high
//!   level's A_a, A_v, Ω_c, Ω_r are confirmed by GENSYS's TRC_IPSD table to 4–5 digits
//!   ([READ] in that note); the low level, A_g and Ω_s = 0.4380 come from code that quotes
//!   them ([READ-2nd]); some papers give Ω_s = 0.8210 for the high level (unresolved, the
//!   note). The cross-level form is the PSD of the cross-level **angle** (rad², the units of
//!   A_v/b²): the height difference z_L − z_R is that angle times 2b, so its PSD here is the
//!   form times (2b)² ([`CROSS_LEVEL_ANGLE_TO_HEIGHT`], a dimensional reading the note marks
//!   [MEM]).
//! - **Chinese high-speed (ballastless) spectrum**, TB/T 3352-2014: piecewise power laws
//!   S(f) = A / fⁿ, f in 1/m, S in mm²/(1/m), over 2–200 m (§2(b), [READ-2nd] in three code
//!   files; the standard text was not read). Converted here to S_Ω = S_f / (2π) in m².
//!
//! Conventions (§2(d)): one-sided, σ² = ∫₀^∞ S(Ω) dΩ; S_f(f) = 2π S_Ω(2πf).

use serde::{Deserialize, Serialize};

/// b of the German spectra: half the distance between the rolling circles, m (§2(a)).
pub const GERMAN_HALF_GAUGE: f64 = 0.75;

/// Factor from the German cross-level angle PSD to the PSD of the height difference
/// z_L − z_R: (2b)², m² (a dimensional reading of A_v/b², [MEM] in `stability-assessment.md`).
pub const CROSS_LEVEL_ANGLE_TO_HEIGHT: f64 = 4.0 * GERMAN_HALF_GAUGE * GERMAN_HALF_GAUGE;

/// The four irregularity quantities (rail-level composition of §2(a)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Component {
    /// Lateral alignment a = (y_L + y_R)/2, m.
    Alignment,
    /// Vertical profile v = (z_L + z_R)/2, m.
    Vertical,
    /// Cross level c = z_L − z_R (left rail higher positive), m.
    CrossLevel,
    /// Gauge deviation g = y_L − y_R (wider positive; y toward the left), m.
    Gauge,
}

impl Component {
    /// All four, in the order of files and tables.
    pub const ALL: [Component; 4] = [
        Component::Alignment,
        Component::Vertical,
        Component::CrossLevel,
        Component::Gauge,
    ];

    /// `alignment`, `vertical`, `cross_level`, `gauge`.
    pub fn as_str(self) -> &'static str {
        match self {
            Component::Alignment => "alignment",
            Component::Vertical => "vertical",
            Component::CrossLevel => "cross_level",
            Component::Gauge => "gauge",
        }
    }
}

/// A track-irregularity spectrum.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Spectrum {
    /// German high-speed spectrum, low interference (good track).
    GermanLow,
    /// German high-speed spectrum, high interference.
    GermanHigh,
    /// Chinese high-speed ballastless track, TB/T 3352-2014.
    ChineseHighSpeed,
}

/// Constants of a German spectrum (§2(a) table), m·rad and rad/m.
struct German {
    a_a: f64,
    a_v: f64,
    a_g: f64,
    omega_c: f64,
    omega_r: f64,
    omega_s: f64,
}

const GERMAN_LOW: German = German {
    a_a: 2.119e-7,
    a_v: 4.032e-7,
    a_g: 0.532e-7,
    omega_c: 0.8246,
    omega_r: 0.0206,
    omega_s: 0.4380,
};

const GERMAN_HIGH: German = German {
    a_a: 6.125e-7,
    a_v: 10.80e-7,
    a_g: 1.032e-7,
    omega_c: 0.8246,
    omega_r: 0.0206,
    omega_s: 0.4380,
};

/// One Chinese component: break points f (1/m) and A (mm²·(1/m)^(n−1)), n per segment.
struct PowerLaw {
    breaks: &'static [f64],
    a: &'static [f64],
    n: &'static [f64],
}

impl PowerLaw {
    /// S_f(f), mm²/(1/m).
    fn at(&self, f: f64) -> f64 {
        let k = self.breaks.iter().take_while(|&&b| f > b).count();
        self.a[k] / f.powf(self.n[k])
    }
}

const CHINESE_VERTICAL: PowerLaw = PowerLaw {
    breaks: &[0.0187, 0.0474, 0.1533],
    a: &[1.0544e-5, 3.5588e-3, 1.9784e-2, 3.9488e-4],
    n: &[3.3891, 1.9271, 1.3643, 3.4516],
};
const CHINESE_ALIGNMENT: PowerLaw = PowerLaw {
    breaks: &[0.0450, 0.1234],
    a: &[3.9513e-3, 1.1047e-2, 7.5633e-4],
    n: &[1.8670, 1.5354, 2.8171],
};
const CHINESE_CROSS_LEVEL: PowerLaw = PowerLaw {
    breaks: &[0.0258, 0.1163],
    a: &[3.6148e-3, 4.3685e-2, 4.5867e-3],
    n: &[1.7278, 1.0461, 2.0939],
};
const CHINESE_GAUGE: PowerLaw = PowerLaw {
    breaks: &[0.1090, 0.2938],
    a: &[5.4978e-2, 5.0701e-3, 1.8778e-4],
    n: &[0.8282, 1.9037, 4.5948],
};

impl Spectrum {
    /// Every spectrum, for help texts.
    pub const ALL: [Spectrum; 3] = [
        Spectrum::GermanLow,
        Spectrum::GermanHigh,
        Spectrum::ChineseHighSpeed,
    ];

    /// The name in files and on the command line (`german-low`, `german-high`,
    /// `chinese-high-speed`).
    pub fn as_str(self) -> &'static str {
        match self {
            Spectrum::GermanLow => "german-low",
            Spectrum::GermanHigh => "german-high",
            Spectrum::ChineseHighSpeed => "chinese-high-speed",
        }
    }

    /// The spectrum of that name, if any.
    pub fn from_name(name: &str) -> Option<Spectrum> {
        Self::ALL.into_iter().find(|s| s.as_str() == name)
    }

    /// One-sided PSD of `component` at angular spatial frequency `omega` (rad/m, > 0),
    /// m²/(rad/m).
    pub fn psd(self, component: Component, omega: f64) -> f64 {
        match self {
            Spectrum::GermanLow => german(&GERMAN_LOW, component, omega),
            Spectrum::GermanHigh => german(&GERMAN_HIGH, component, omega),
            Spectrum::ChineseHighSpeed => {
                let law = match component {
                    Component::Vertical => &CHINESE_VERTICAL,
                    Component::Alignment => &CHINESE_ALIGNMENT,
                    Component::CrossLevel => &CHINESE_CROSS_LEVEL,
                    Component::Gauge => &CHINESE_GAUGE,
                };
                let f = omega / (2.0 * std::f64::consts::PI);
                // mm²/(1/m) → m²/(1/m) → per rad/m.
                law.at(f) * 1e-6 / (2.0 * std::f64::consts::PI)
            }
        }
    }

    /// σ² = ∫ S dΩ over the wavelength band `[lambda_min, lambda_max]` (m), m², by Simpson's
    /// rule on ln Ω (4096 intervals: the integrand is smooth in ln Ω; converged to < 1e-8
    /// relative, against 8192).
    pub fn band_variance(self, component: Component, lambda_min: f64, lambda_max: f64) -> f64 {
        let (lo, hi) = (
            (2.0 * std::f64::consts::PI / lambda_max).ln(),
            (2.0 * std::f64::consts::PI / lambda_min).ln(),
        );
        let n = 4096;
        let h = (hi - lo) / n as f64;
        let g = |u: f64| {
            let omega = u.exp();
            self.psd(component, omega) * omega
        };
        let mut sum = g(lo) + g(hi);
        for k in 1..n {
            let w = if k % 2 == 1 { 4.0 } else { 2.0 };
            sum += w * g(lo + k as f64 * h);
        }
        sum * h / 3.0
    }
}

fn german(c: &German, component: Component, omega: f64) -> f64 {
    let w2 = omega * omega;
    let base =
        c.omega_c * c.omega_c / ((w2 + c.omega_r * c.omega_r) * (w2 + c.omega_c * c.omega_c));
    let turn = w2 / (w2 + c.omega_s * c.omega_s);
    match component {
        Component::Alignment => c.a_a * base,
        Component::Vertical => c.a_v * base,
        Component::CrossLevel => {
            c.a_v / (GERMAN_HALF_GAUGE * GERMAN_HALF_GAUGE)
                * base
                * turn
                * CROSS_LEVEL_ANGLE_TO_HEIGHT
        }
        Component::Gauge => c.a_g * base * turn,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// GENSYS TRC_IPSD's ORE B176 high level, tabulated as 2π·S(2πf) in m²/(1/m)
    /// (`stability-assessment.md` §2(a), [READ]): f = 0.02, 0.1, 0.2 1/m.
    #[test]
    fn german_high_matches_the_gensys_table() {
        let two_pi = 2.0 * std::f64::consts::PI;
        for (f, lateral, vertical) in [
            (0.02, 2.3194e-4, 4.0897e-4),
            (0.1, 6.1608e-6, 1.0863e-5),
            (0.2, 7.3333e-7, 1.2931e-6),
        ] {
            let a = two_pi * Spectrum::GermanHigh.psd(Component::Alignment, two_pi * f);
            let v = two_pi * Spectrum::GermanHigh.psd(Component::Vertical, two_pi * f);
            // 4–5 digits in the note: 5e-4 relative.
            assert!((a / lateral - 1.0).abs() < 5e-4, "alignment at {f}: {a}");
            assert!((v / vertical - 1.0).abs() < 5e-4, "vertical at {f}: {v}");
        }
    }

    /// Band rms, computed in the note ([CALC]): German low 3–150 m vertical 2.86 mm,
    /// alignment 2.08 mm, gauge 0.33 mm, cross level 1.82 mm (height); German high vertical
    /// 4.69, alignment 3.53 mm; Chinese 2–200 m vertical 1.2203, alignment 0.6678, cross level
    /// 0.5235, gauge 0.3437 mm (the reference values of the code's own test file). Tolerance:
    /// half a unit of the last digit given for the German values (the note rounds), 0.2 % for
    /// the Chinese ones (their source integrates on its own grid).
    #[test]
    // 0.5235 mm is a reference rms that happens to look like π/6, not the constant.
    #[allow(clippy::approx_constant)]
    fn band_rms_matches_the_reference_values() {
        let rms = |s: Spectrum, c, lo, hi| s.band_variance(c, lo, hi).sqrt() * 1e3;
        for (s, c, lo, hi, want, tol) in [
            (
                Spectrum::GermanLow,
                Component::Vertical,
                3.0,
                150.0,
                2.86,
                0.005,
            ),
            (
                Spectrum::GermanLow,
                Component::Alignment,
                3.0,
                150.0,
                2.08,
                0.005,
            ),
            (
                Spectrum::GermanLow,
                Component::Gauge,
                3.0,
                150.0,
                0.33,
                0.005,
            ),
            (
                Spectrum::GermanLow,
                Component::CrossLevel,
                3.0,
                150.0,
                1.82,
                0.005,
            ),
            (
                Spectrum::GermanHigh,
                Component::Vertical,
                3.0,
                150.0,
                4.69,
                0.005,
            ),
            (
                Spectrum::GermanHigh,
                Component::Alignment,
                3.0,
                150.0,
                3.53,
                0.005,
            ),
            (
                Spectrum::ChineseHighSpeed,
                Component::Vertical,
                2.0,
                200.0,
                1.2203,
                0.0024,
            ),
            (
                Spectrum::ChineseHighSpeed,
                Component::Alignment,
                2.0,
                200.0,
                0.6678,
                0.0013,
            ),
            (
                Spectrum::ChineseHighSpeed,
                Component::CrossLevel,
                2.0,
                200.0,
                0.5235,
                0.0010,
            ),
            (
                Spectrum::ChineseHighSpeed,
                Component::Gauge,
                2.0,
                200.0,
                0.3437,
                0.0007,
            ),
        ] {
            let got = rms(s, c, lo, hi);
            assert!(
                (got - want).abs() <= tol,
                "{s:?} {c:?}: {got} mm against {want}"
            );
        }
    }
}
