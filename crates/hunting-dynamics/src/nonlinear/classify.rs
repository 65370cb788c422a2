//! Classification of a run at one parameter value: sustained limit cycle or
//! decay to the equilibrium, judged on successive observation windows.
//!
//! Criteria (primary observable, amplitude = (max − min)/2 of its deviation
//! from the equilibrium x0(μ) over one window; `A_ref` = amplitude of the
//! cycle the run started from, or for the first run the amplitude of its
//! first window, which is then not itself tested for decay):
//!
//! 1. **Decayed** as soon as a window's amplitude is below
//!    `decay_fraction · A_ref`.
//! 2. **Limit cycle** as soon as the relative change of the amplitude between
//!    successive windows is below `steady_tolerance` twice in a row.
//! 3. Otherwise one more window is simulated, up to `max_time`. If still
//!    undecided there and at least six windows were judged, the motion is a
//!    (sustained, not necessarily periodic) **limit cycle** when no window of
//!    the last third fell below half the mean amplitude of the middle third:
//!    measured in the L49 study (cases 29 and 33, situation B, 5 % above the
//!    linear critical speed) the hunting motion beats between 1.5 and 2.6 mm
//!    and never settles by rule 2, and the three-window trend below, made for
//!    monotone transients, then read the beating as a fall. Else the trend of
//!    the last three windows decides: if the
//!    changes are shrinking (|ΔA_k| < |ΔA_{k−1}|, a transient converging to
//!    an attractor) and the Aitken extrapolation
//!    `A_∞ = A_k − ΔA_k² / (ΔA_k − ΔA_{k−1})` stays above the decay
//!    threshold, or if the amplitude is growing, it is a limit cycle;
//!    otherwise (accelerating fall, the passage past a fold) it has decayed.
//!
//! 4. **A flat amplitude is not a decay** (issue 33). Rule 3's trend may read
//!    small accelerating wiggles of a flat amplitude as "an accelerating fall".
//!    Its decay verdict therefore needs evidence: the last window's amplitude
//!    below [`DECAY_EVIDENCE_RATIO`] (0.9) of the largest window amplitude of
//!    the run, i.e. a fall by at least 10 %. Without it the run is undecided
//!    and is **extended** from where it stopped by [`EXTENSION_FACTOR`] × (the
//!    time already run) at most, judged window by window by rules 1 and 2 as
//!    before; at the end of the extension rule 3 with this evidence decides
//!    once more, and an amplitude that is still flat is a sustained motion (a
//!    limit cycle, flagged `decided_by_trend`). The safe side: a run that never
//!    showed a fall is never the decayed end of a fold's bracket.
//!    Why 10 %: the cross-check's sustained ratio is the same 0.9
//!    (`search::SUSTAINED_RATIO`, measured: a run 2 km/h below a fold loses
//!    24 % in 30 s), and a steady cycle moves by `steady_tolerance` (2e-3) per
//!    window, so 10 % over the run is far outside a steady cycle's wobble.
//!    Why an extension of 2× (300 s in all at the defaults): in the fold's
//!    bottleneck the passage time goes as 1/sqrt(δμ) (below), so tripling the
//!    time resolves a fold nine times closer to the bracket's end.
//!
//! Why not the initial disturbance as the first run's `A_ref`: with crosswind
//! the cycle at the start (5 % above the linear critical speed) can be much
//! smaller than the 8 mm disturbance. Measured in the L49 study, cases 29 and
//! 33 in situation B: the motion settled on a small cycle that lay below 5 %
//! of 8 mm, and the first run was declared decayed although the equilibrium
//! is unstable there. A decaying start (below the linear critical speed)
//! still decays relative to its own first window.
//!
//! Why this is robust near the fold: just below the fold of cycles at
//! distance δμ, the amplitude lingers in a bottleneck for a time ∝ 1/sqrt(δμ)
//! (normal form u' = δμ − (u − u_f)², passage time π/sqrt(δμ)), changing by a
//! relative amount ~δμ per unit time there. Rule 2 can mistake that for a
//! steady cycle only if `δμ · window < steady_tolerance`, i.e. much closer to
//! the fold than the resolution for the defaults; rule 3 separates the
//! converging approach to a stable cycle (decelerating) from the escape out of
//! the bottleneck (accelerating).

use std::ops::ControlFlow;

use serde::{Deserialize, Serialize};

use super::{ClassifySettings, Observable};

/// The motion at one parameter value after the settling time.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MotionState {
    /// A sustained limit cycle (hunting).
    LimitCycle,
    /// The motion fell back to the equilibrium x0(μ).
    Decayed,
}

/// Extremes of every observable and the crossings of the primary one over one window.
#[derive(Debug, Clone)]
pub(crate) struct Window {
    /// Index into the state and equilibrium value of each observable.
    observed: Vec<(usize, f64)>,
    min: Vec<f64>,
    max: Vec<f64>,
    /// Times of upward crossings of the equilibrium by the primary observable.
    crossings: Vec<f64>,
    previous: Option<(f64, f64)>,
    pub flange_contact: bool,
    pub samples: usize,
}

impl Window {
    pub(crate) fn new(observables: &[Observable], equilibrium: &[f64]) -> Self {
        let observed: Vec<(usize, f64)> = observables
            .iter()
            .map(|o| (o.index, equilibrium[o.index]))
            .collect();
        let n = observed.len();
        Self {
            observed,
            min: vec![f64::INFINITY; n],
            max: vec![f64::NEG_INFINITY; n],
            crossings: Vec::new(),
            previous: None,
            flange_contact: false,
            samples: 0,
        }
    }

    /// Starts a new window, keeping the last sample for crossing detection.
    pub(crate) fn restart(&mut self) {
        self.min.fill(f64::INFINITY);
        self.max.fill(f64::NEG_INFINITY);
        self.crossings.clear();
        self.flange_contact = false;
        self.samples = 0;
    }

    pub(crate) fn add(&mut self, t: f64, x: &[f64], flange_contact: bool) {
        for (j, &(index, x0)) in self.observed.iter().enumerate() {
            let d = x[index] - x0;
            self.min[j] = self.min[j].min(d);
            self.max[j] = self.max[j].max(d);
        }
        if let Some(&(index, x0)) = self.observed.first() {
            let d = x[index] - x0;
            if let Some((tp, dp)) = self.previous
                && dp < 0.0
                && d >= 0.0
            {
                // Linear interpolation of the crossing time between samples.
                self.crossings.push(tp + (t - tp) * (-dp) / (d - dp));
            }
            self.previous = Some((t, d));
        }
        self.flange_contact |= flange_contact;
        self.samples += 1;
    }

    /// (max − min)/2 of each observable's deviation from the equilibrium.
    pub(crate) fn amplitudes(&self) -> Vec<f64> {
        self.min
            .iter()
            .zip(&self.max)
            .map(|(lo, hi)| if hi >= lo { 0.5 * (hi - lo) } else { 0.0 })
            .collect()
    }

    /// Amplitude of the primary observable.
    pub(crate) fn primary_amplitude(&self) -> f64 {
        match (self.min.first(), self.max.first()) {
            (Some(lo), Some(hi)) if hi >= lo => 0.5 * (hi - lo),
            _ => 0.0,
        }
    }

    /// Frequency from the upward crossings of the primary observable, Hz;
    /// `None` with fewer than two crossings.
    pub(crate) fn frequency(&self) -> Option<f64> {
        match (self.crossings.first(), self.crossings.last()) {
            (Some(first), Some(last)) if self.crossings.len() >= 2 && last > first => {
                Some((self.crossings.len() - 1) as f64 / (last - first))
            }
            _ => None,
        }
    }
}

/// Rule 4: the trend rule may call a run decayed only when its last window's
/// amplitude is below this fraction of the run's largest window amplitude, -.
pub(crate) const DECAY_EVIDENCE_RATIO: f64 = 0.9;

/// Rule 4: an undecided run is extended by at most this factor of the time it
/// has already run, -.
pub(crate) const EXTENSION_FACTOR: f64 = 2.0;

/// What rule 3 (with rule 4's evidence) says when the time is up.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Trend {
    /// The trend decides.
    Verdict(MotionState),
    /// The trend reads a fall, but the amplitude has not fallen by the stated factor.
    Flat,
}

/// The window-by-window decision of the module docs.
#[derive(Debug, Clone)]
pub(crate) struct Classifier {
    steady_tolerance: f64,
    decay_fraction: f64,
    /// `None` until the first window sets it (no reference given).
    decay_threshold: Option<f64>,
    history: Vec<f64>,
}

impl Classifier {
    /// `reference` is `A_ref` of the module docs; `None`: the first window's amplitude.
    pub(crate) fn new(settings: &ClassifySettings, reference: Option<f64>) -> Self {
        Self {
            steady_tolerance: settings.steady_tolerance,
            decay_fraction: settings.decay_fraction,
            decay_threshold: reference.map(|r| settings.decay_fraction * r.abs()),
            history: Vec::new(),
        }
    }

    fn threshold(&self) -> f64 {
        self.decay_threshold.unwrap_or(0.0)
    }

    /// Rules 1 and 2 after one more window; `Continue` when undecided.
    pub(crate) fn judge(&mut self, amplitude: f64) -> ControlFlow<MotionState> {
        self.history.push(amplitude);
        let Some(threshold) = self.decay_threshold else {
            self.decay_threshold = Some(self.decay_fraction * amplitude);
            return ControlFlow::Continue(());
        };
        if amplitude < threshold {
            return ControlFlow::Break(MotionState::Decayed);
        }
        let n = self.history.len();
        if n >= 3 {
            let a = &self.history[n - 3..];
            let (d0, d1) = (a[1] - a[0], a[2] - a[1]);
            let tol = self.steady_tolerance * a[2];
            if d0.abs() <= tol && d1.abs() <= tol {
                return ControlFlow::Break(MotionState::LimitCycle);
            }
        }
        ControlFlow::Continue(())
    }

    /// Rules 3 and 4 when the time is up: a decay verdict needs the amplitude to
    /// have fallen below `DECAY_EVIDENCE_RATIO` of the run's largest window.
    pub(crate) fn trend(&self) -> Trend {
        match self.trend_rule() {
            MotionState::Decayed if !self.fell() => Trend::Flat,
            state => Trend::Verdict(state),
        }
    }

    /// The final verdict after an extension: a still flat amplitude is sustained.
    pub(crate) fn final_verdict(&self) -> MotionState {
        match self.trend() {
            Trend::Verdict(state) => state,
            Trend::Flat => MotionState::LimitCycle,
        }
    }

    /// Whether the last window's amplitude lies below `DECAY_EVIDENCE_RATIO` of the
    /// largest window amplitude of the run.
    fn fell(&self) -> bool {
        let largest = self.history.iter().copied().fold(0.0, f64::max);
        self.history
            .last()
            .is_some_and(|&last| last < DECAY_EVIDENCE_RATIO * largest)
    }

    /// Rule 3, when the time is up.
    fn trend_rule(&self) -> MotionState {
        let n = self.history.len();
        if n >= 6 {
            let third = n / 3;
            let middle = &self.history[third..2 * third];
            let middle_mean = middle.iter().sum::<f64>() / middle.len() as f64;
            let late_min = self.history[n - third..]
                .iter()
                .copied()
                .fold(f64::INFINITY, f64::min);
            if late_min >= 0.5 * middle_mean && late_min >= self.threshold() {
                return MotionState::LimitCycle;
            }
        }
        if n < 3 {
            return match self.history.last() {
                Some(&a) if a >= self.threshold() && a > 0.0 => MotionState::LimitCycle,
                _ => MotionState::Decayed,
            };
        }
        let a = &self.history[n - 3..];
        let (d0, d1) = (a[1] - a[0], a[2] - a[1]);
        if d1 > 0.0 && d0 > 0.0 {
            return MotionState::LimitCycle;
        }
        if d1.abs() < d0.abs() {
            let limit = if d1 == d0 {
                a[2]
            } else {
                a[2] - d1 * d1 / (d1 - d0)
            };
            if limit >= self.threshold() {
                return MotionState::LimitCycle;
            }
        }
        MotionState::Decayed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn settings() -> ClassifySettings {
        ClassifySettings {
            steady_tolerance: 1e-3,
            decay_fraction: 0.05,
            ..ClassifySettings::default()
        }
    }

    fn run(amplitudes: &[f64]) -> Option<MotionState> {
        let mut c = Classifier::new(&settings(), Some(1.0));
        for &a in amplitudes {
            if let ControlFlow::Break(s) = c.judge(a) {
                return Some(s);
            }
        }
        None
    }

    #[test]
    fn converging_geometric_sequence_is_a_cycle() {
        // A = 0.5 + 0.1·0.5^k: changes halve each window, so two successive
        // changes fall below 1e-3·0.5 once 0.1·0.5^k < 1e-3 (k ≈ 7).
        let seq: Vec<f64> = (0..12).map(|k| 0.5 + 0.1 * 0.5f64.powi(k)).collect();
        assert_eq!(run(&seq), Some(MotionState::LimitCycle));
    }

    #[test]
    fn falling_below_the_threshold_is_decay() {
        assert_eq!(run(&[0.6, 0.3, 0.1, 0.04]), Some(MotionState::Decayed));
    }

    #[test]
    fn final_verdict_separates_converging_from_accelerating() {
        let mut converging = Classifier::new(&settings(), Some(1.0));
        // Changes -0.1, -0.05: decelerating, Aitken limit 0.4 - 0.05²/0.05 = 0.35.
        for a in [0.55, 0.45, 0.4] {
            let _ = converging.judge(a);
        }
        assert_eq!(converging.final_verdict(), MotionState::LimitCycle);

        let mut escaping = Classifier::new(&settings(), Some(1.0));
        // Changes -0.04, -0.11: accelerating, the escape past a fold; the last window
        // (0.55) is below 0.9 of the largest (0.7), so the fall is evidence (rule 4).
        for a in [0.7, 0.66, 0.55] {
            let _ = escaping.judge(a);
        }
        assert_eq!(escaping.trend(), Trend::Verdict(MotionState::Decayed));
        assert_eq!(escaping.final_verdict(), MotionState::Decayed);
    }

    #[test]
    fn a_flat_amplitude_is_never_a_decay() {
        // Issue 33: 0.29 → 0.29 mm with wiggles that accelerate (changes +1e-4, −3e-4):
        // rule 3 alone reads an accelerating fall; rule 4 finds no fall, so the run is
        // undecided (extended), and after the extension it is sustained.
        let mut flat = Classifier::new(&settings(), Some(0.29));
        for a in [0.2901, 0.2902, 0.2899] {
            let _ = flat.judge(a);
        }
        assert_eq!(flat.trend_rule(), MotionState::Decayed);
        assert_eq!(flat.trend(), Trend::Flat);
        assert_eq!(flat.final_verdict(), MotionState::LimitCycle);
        // A constant amplitude over many windows: never decayed, by any rule.
        let mut constant = Classifier::new(&settings(), None);
        for _ in 0..40 {
            let verdict = constant.judge(0.29);
            assert_ne!(verdict, ControlFlow::Break(MotionState::Decayed));
        }
        assert_ne!(constant.final_verdict(), MotionState::Decayed);
        assert_ne!(constant.trend(), Trend::Verdict(MotionState::Decayed));
    }

    #[test]
    fn window_measures_amplitude_and_frequency_of_a_sine() {
        // x = 0.3 + 0.2 sin(2π·1.5 t) about the equilibrium 0.3, sampled at 1 ms.
        let obs = [Observable::new("x", 0)];
        let mut w = Window::new(&obs, &[0.3]);
        for k in 0..=4000 {
            let t = k as f64 * 1e-3;
            w.add(
                t,
                &[0.3 + 0.2 * (2.0 * std::f64::consts::PI * 1.5 * t).sin()],
                false,
            );
        }
        // Sampling at 1 ms misses the peak by at most 1 − cos(π·1.5·1e-3) ≈ 1.1e-5.
        assert!((w.primary_amplitude() - 0.2).abs() < 0.2 * 1.2e-5);
        // Crossings from linear interpolation: error ≪ 1e-6 s on a 0.67 s period.
        let f = w.frequency().expect("six crossings");
        assert!((f - 1.5).abs() < 1e-5, "frequency {f}");
    }

    #[test]
    fn without_a_reference_the_first_window_sets_it() {
        // A small cycle (0.3) after a large disturbance (8): measured against 5 % of
        // the disturbance it would be "decayed" at once; against its first window it is steady.
        let mut small = Classifier::new(&settings(), Some(8.0));
        assert_eq!(small.judge(0.3), ControlFlow::Break(MotionState::Decayed));
        let mut own = Classifier::new(&settings(), None);
        let verdicts: Vec<_> = [0.3, 0.3, 0.3].iter().map(|&a| own.judge(a)).collect();
        assert_eq!(verdicts[2], ControlFlow::Break(MotionState::LimitCycle));
        // A decaying start still decays, relative to its own first window.
        let mut decaying = Classifier::new(&settings(), None);
        assert_eq!(decaying.judge(1.0), ControlFlow::Continue(()));
        assert_eq!(decaying.judge(0.3), ControlFlow::Continue(()));
        assert_eq!(
            decaying.judge(0.04),
            ControlFlow::Break(MotionState::Decayed)
        );
    }

    #[test]
    fn a_beating_motion_that_never_settles_is_sustained_not_decayed() {
        // Amplitudes beating between 1.5 and 2.6 (no two steady windows, the last three
        // windows falling), as measured in L49 case 29 B: sustained hunting.
        let beat = [2.6, 1.5, 2.4, 1.9, 2.6, 1.6, 2.5, 2.2, 1.8, 2.4, 2.0, 1.7];
        let mut c = Classifier::new(&settings(), None);
        for a in beat {
            assert_eq!(c.judge(a), ControlFlow::Continue(()));
        }
        assert_eq!(c.final_verdict(), MotionState::LimitCycle);
        // A slow fall that has reached a fifth of its middle level is left to the trend rule.
        let mut falling = Classifier::new(&settings(), Some(3.0));
        for a in [2.9, 2.7, 2.4, 2.0, 1.6, 1.2, 0.9, 0.6, 0.4] {
            let _ = falling.judge(a);
        }
        assert_eq!(falling.final_verdict(), MotionState::Decayed);
    }
}
