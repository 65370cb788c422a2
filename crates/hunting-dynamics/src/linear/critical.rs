//! The linear critical speed: a scan of the largest real part of the
//! eigenvalues over speed, refinement of the first crossing to the requested
//! tolerance, the mode at the crossing, and root-locus data.
//!
//! **The scan's step adapts, and why no crossing is missed.** The scan starts
//! at `speed_min` with the step `speed_step` (10 km/h by default, the step of
//! the fixed scan this replaces). At every later point each eigenvalue
//! (im ≥ 0) is matched to its nearest neighbour at the previous point and its
//! rate of rise r_i = Δ Re λ_i / ΔV is taken; an eigenvalue still in the left
//! half-plane and rising reaches the axis after −Re λ_i / r_i if it keeps that
//! rate. The next step is `step_safety` (½) of the smallest such distance,
//! within [`speed_step`, `max_speed_step`]. So wherever any eigenvalue nears
//! the axis the scan is exactly as fine as the fixed 10 km/h scan, and a
//! crossing between two points is missed only if an eigenvalue's real part
//! rises more than 1/`step_safety` = 2 times as fast as it did over the
//! previous interval, or rises and falls back within one `speed_step` (which
//! the fixed scan missed as well). Far from any crossing (every real part
//! well below zero and rising slowly) the steps grow to `max_speed_step`.
//! Past the first crossing the scan goes on for `scan_past_crossing` (root
//! locus and chart only) with the largest step.
//!
//! **Refinement** of the bracket [stable, unstable] from the scan: the
//! Illinois variant of regula falsi on m(V) = max Re λ(V) − threshold
//! (Dowell & Jarratt, BIT 11, 1971), which keeps a bracket and converges
//! superlinearly on the smooth m(V) near a crossing, until the bracket is
//! narrower than `tolerance`; the crossing is then interpolated linearly in
//! the final bracket, as before.
//!
//! **The crossing mode** is chosen by where it goes rather than by the largest
//! real part at the crossing itself. At the interpolated critical speed the
//! crossing eigenvalue has a real part of about the threshold, so a neutral
//! mode (real part ~ −1e-7/s, e.g. the bogie pitch of DYTSI's Cooperrider car,
//! whose primary vertical suspension has no damping) can have the largest real
//! part there. The crossing mode is the one that is unstable at the unstable
//! end of the final bracket: the eigenvalue of largest real part there,
//! followed to the critical speed by nearest neighbour (at most 0.1 km/h
//! away). Its frequency also sets the kinematic ratio.

use serde::{Deserialize, Serialize};

use super::mode::{ModeShape, identify};
use super::{Eigenvalue, StabilityModel, eigen, eigenvalues, max_real_part};
use crate::error::DynamicsError;

/// Settings of the critical-speed search (speeds in m/s).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct LinearSettings {
    /// Lowest speed of the scan, m/s (default 50 km/h, where the default car must be stable).
    pub speed_min: f64,
    /// Highest speed of the scan, m/s (default 1600 km/h: the seed's values reach ~1300 km/h).
    pub speed_max: f64,
    /// Finest scan step, m/s (default 10 km/h, the fixed step the adaptive
    /// scan replaced: module docs).
    pub speed_step: f64,
    /// Largest scan step, m/s (default 50 km/h: estimate, a fifth of the
    /// lowest critical speeds of the seed's designs, ~250 km/h, so that even a
    /// fast-rising mode is seen at several points before it crosses).
    pub max_speed_step: f64,
    /// Fraction of the predicted distance to the nearest crossing taken as the
    /// next step (module docs). Default 0.5.
    pub step_safety: f64,
    /// How far past the first crossing the scan goes on (root locus and
    /// charts only), m/s. Default 50 km/h; `f64::INFINITY` scans to `speed_max`.
    pub scan_past_crossing: f64,
    /// Width of the final bracket of the crossing, m/s (default 0.1 km/h).
    pub tolerance: f64,
    /// A real part above this counts as unstable, 1/s (default 1e-6: a growth time of
    /// 11 days, i.e. neutral; it keeps rounding noise on exactly neutral modes from
    /// reading as instability).
    pub real_part_threshold: f64,
}

impl Default for LinearSettings {
    fn default() -> Self {
        LinearSettings {
            speed_min: 50.0 / 3.6,
            speed_max: 1600.0 / 3.6,
            speed_step: 10.0 / 3.6,
            max_speed_step: 50.0 / 3.6,
            step_safety: 0.5,
            scan_past_crossing: 50.0 / 3.6,
            tolerance: 0.1 / 3.6,
            real_part_threshold: 1e-6,
        }
    }
}

impl LinearSettings {
    fn validate(&self) -> Result<(), DynamicsError> {
        let bad = |field, value, expected| {
            Err(DynamicsError::InvalidSetting {
                field,
                value,
                expected,
            })
        };
        if !(self.speed_min.is_finite() && self.speed_min > 0.0) {
            return bad("speed_min", self.speed_min, "a positive speed");
        }
        if !(self.speed_max.is_finite() && self.speed_max > self.speed_min) {
            return bad("speed_max", self.speed_max, "a speed above speed_min");
        }
        if !(self.speed_step.is_finite() && self.speed_step > 0.0) {
            return bad("speed_step", self.speed_step, "a positive step");
        }
        if !(self.max_speed_step.is_finite() && self.max_speed_step >= self.speed_step) {
            return bad(
                "max_speed_step",
                self.max_speed_step,
                "a step of at least speed_step",
            );
        }
        if !(self.step_safety > 0.0 && self.step_safety <= 1.0) {
            return bad("step_safety", self.step_safety, "a fraction in (0, 1]");
        }
        if self.scan_past_crossing.is_nan() || self.scan_past_crossing < 0.0 {
            return bad(
                "scan_past_crossing",
                self.scan_past_crossing,
                "a non-negative speed (or infinity)",
            );
        }
        if !(self.tolerance.is_finite() && self.tolerance > 0.0) {
            return bad("tolerance", self.tolerance, "a positive tolerance");
        }
        if !(self.real_part_threshold.is_finite() && self.real_part_threshold >= 0.0) {
            return bad(
                "real_part_threshold",
                self.real_part_threshold,
                "a non-negative value",
            );
        }
        Ok(())
    }
}

/// The kinematic reference frequency at the crossing and its ratio to the hunting frequency.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct KinematicCheck {
    /// Linearised conicity ½ dΔr/dy at the equilibrium.
    pub equivalent_conicity: f64,
    /// Kinematic (Klingel) frequency of the rigid bogie, Hz.
    pub kinematic_frequency_hz: f64,
    /// Hunting frequency / kinematic frequency.
    pub ratio: f64,
}

/// The outcome of the search.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum LinearOutcome {
    /// The largest real part crosses zero at `speed`.
    Critical {
        /// Linear critical speed, m/s.
        speed: f64,
        /// Final bracket [stable, unstable], m/s.
        bracket: [f64; 2],
        /// The crossing mode.
        mode: ModeShape,
        kinematic: Option<KinematicCheck>,
    },
    /// Stable at every scanned speed up to `speed_max`.
    StableToLimit { speed_max: f64, max_real_part: f64 },
    /// Already unstable at the lowest speed.
    UnstableAtMinimum { speed_min: f64, mode: ModeShape },
    /// The steady loads lift a wheel at `speed` (m/s) before any crossing: no equilibrium in
    /// contact there, so no critical speed (the equilibrium is stable at every scanned speed
    /// below, up to `stable_to`, m/s). Crosswind safety, not hunting, limits the car.
    WheelLift {
        speed: f64,
        stable_to: Option<f64>,
        message: String,
    },
}

impl LinearOutcome {
    /// The critical speed, m/s, if there is one.
    pub fn critical_speed(&self) -> Option<f64> {
        match self {
            LinearOutcome::Critical { speed, .. } => Some(*speed),
            _ => None,
        }
    }
}

/// Root-locus data: every eigenvalue with im ≥ 0 at every scan speed, and the
/// tracked hunting eigenvalue (nearest-neighbour continuation from the crossing
/// mode, or from the least-damped mode at the top speed when stable).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct RootLocus {
    /// Scan speeds, m/s.
    pub speeds: Vec<f64>,
    /// Eigenvalues with im ≥ 0 at each speed.
    pub eigenvalues: Vec<Vec<Eigenvalue>>,
    /// The hunting eigenvalue at each speed.
    pub tracked: Vec<Eigenvalue>,
}

/// Work counters.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LinearStats {
    pub scan_points: usize,
    pub refinement_points: usize,
    pub newton_iterations: usize,
    /// Speed (m/s) at which the scan stopped above the crossing because the
    /// equilibrium could not be found, if it did.
    pub scan_stopped_at: Option<f64>,
    /// Why it stopped.
    pub scan_stop_reason: Option<String>,
    /// Scan and refinement points whose equilibrium had a wheelset on a contact jump, where
    /// the less stable of the two one-sided linearisations was taken.
    #[serde(default)]
    pub one_sided_points: usize,
}

/// Everything the linear analysis produces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LinearResult {
    pub outcome: LinearOutcome,
    pub root_locus: RootLocus,
    /// Largest real part (1/s) at each `root_locus.speeds` entry (the seed's Fig. 2).
    pub max_real_part: Vec<f64>,
    pub stats: LinearStats,
}

struct Point {
    equilibrium: Vec<f64>,
    values: Vec<Eigenvalue>,
}

fn analyse<M: StabilityModel + ?Sized>(
    model: &M,
    speed: f64,
    guess: Option<&[f64]>,
    stats: &mut LinearStats,
) -> Result<Point, DynamicsError> {
    let (equilibrium, it) = model.equilibrium_near(speed, guess)?;
    stats.newton_iterations += it;
    let states = model.linearisation_states(&equilibrium);
    if states.len() > 1 {
        stats.one_sided_points += 1;
    }
    let mut values: Option<Vec<Eigenvalue>> = None;
    for state in &states {
        let jac = model.jacobian(speed, state)?;
        let v = eigenvalues(&jac, speed)?;
        if values
            .as_ref()
            .is_none_or(|best| max_real_part(&v) > max_real_part(best))
        {
            values = Some(v);
        }
    }
    Ok(Point {
        values: values.unwrap_or_default(),
        equilibrium,
    })
}

/// Of the model's linearisation states at the equilibrium `x`
/// ([`StabilityModel::linearisation_states`]), the less stable one.
fn less_stable_state<M: StabilityModel + ?Sized>(
    model: &M,
    speed: f64,
    x: &[f64],
) -> Result<Vec<f64>, DynamicsError> {
    let mut states = model.linearisation_states(x);
    if states.len() == 1 {
        return Ok(states.remove(0));
    }
    let mut best: Option<(f64, Vec<f64>)> = None;
    for state in states {
        let m = max_real_part(&eigenvalues(&model.jacobian(speed, &state)?, speed)?);
        if best.as_ref().is_none_or(|(b, _)| m > *b) {
            best = Some((m, state));
        }
    }
    Ok(best.map(|(_, s)| s).unwrap_or_else(|| x.to_vec()))
}

fn dominant_mode<M: StabilityModel + ?Sized>(
    model: &M,
    speed: f64,
    x: &[f64],
) -> Result<ModeShape, DynamicsError> {
    let jac = model.jacobian(speed, &less_stable_state(model, speed, x)?)?;
    let (values, vectors) = eigen(&jac, speed)?;
    // The eigenvalue of largest real part, the one with im ≥ 0 of a pair.
    let k = (0..values.len())
        .max_by(|&a, &b| {
            let key = |k: usize| (values[k].re, values[k].im >= 0.0);
            key(a).0.total_cmp(&key(b).0).then(key(a).1.cmp(&key(b).1))
        })
        .unwrap_or(0);
    Ok(identify(&model.bodies(), values[k], &vectors[k]))
}

/// The mode that crosses at `speed` (module docs, "The crossing mode"): the
/// eigenvalue (im ≥ 0) nearest to the one of largest real part among
/// `unstable`, the eigenvalues at the bracket's unstable end; the one of
/// largest real part when `unstable` has none.
fn crossing_mode<M: StabilityModel + ?Sized>(
    model: &M,
    speed: f64,
    x: &[f64],
    unstable: &[Eigenvalue],
) -> Result<ModeShape, DynamicsError> {
    let Some(target) = unstable
        .iter()
        .filter(|e| e.im >= 0.0)
        .max_by(|a, b| a.re.total_cmp(&b.re))
        .copied()
    else {
        return dominant_mode(model, speed, x);
    };
    let jac = model.jacobian(speed, &less_stable_state(model, speed, x)?)?;
    let (values, vectors) = eigen(&jac, speed)?;
    let k = (0..values.len())
        .filter(|&k| values[k].im >= 0.0)
        .min_by(|&a, &b| {
            let d = |k: usize| (values[k].re - target.re).hypot(values[k].im - target.im);
            d(a).total_cmp(&d(b))
        })
        .unwrap_or(0);
    Ok(identify(&model.bodies(), values[k], &vectors[k]))
}

/// The next scan step (module docs): `step_safety` of the smallest predicted
/// distance to the axis of a rising eigenvalue, within the step limits.
fn adaptive_step(
    previous: &[Eigenvalue],
    current: &[Eigenvalue],
    last_step: f64,
    threshold: f64,
    settings: &LinearSettings,
) -> f64 {
    let mut nearest = f64::INFINITY;
    for e in current {
        let Some(p) = previous.iter().min_by(|a, b| {
            let d = |q: &Eigenvalue| (q.re - e.re).hypot(q.im - e.im);
            d(a).total_cmp(&d(b))
        }) else {
            continue;
        };
        let rate = (e.re - p.re) / last_step;
        let margin = threshold - e.re;
        if rate > 0.0 && margin > 0.0 {
            nearest = nearest.min(margin / rate);
        }
    }
    (settings.step_safety * nearest).clamp(settings.speed_step, settings.max_speed_step)
}

/// The linear critical speed of `model` (seed §5): the lowest speed in the
/// scan range where the largest real part of the Jacobian's eigenvalues at the
/// equilibrium exceeds the threshold, refined to `tolerance` (module docs).
pub fn linear_critical_speed<M: StabilityModel + ?Sized>(
    model: &M,
    settings: &LinearSettings,
) -> Result<LinearResult, DynamicsError> {
    settings.validate()?;
    let mut stats = LinearStats::default();
    let thr = settings.real_part_threshold;
    let mut locus = RootLocus::default();
    let mut max_re = Vec::new();
    let mut last_eq: Option<Vec<f64>> = None;
    let mut crossing: Option<usize> = None;
    let mut equilibria = Vec::new();
    let mut v = settings.speed_min;
    let mut lifted: Option<(f64, String)> = None;
    loop {
        let point = match analyse(model, v, last_eq.as_deref(), &mut stats) {
            Ok(point) => point,
            // Past the crossing the scan only feeds the root locus: where the
            // equilibrium is lost (e.g. a strong crosswind pushes the wheelsets
            // into a contact jump at very high speed) it stops there, and says so.
            Err(err) if crossing.is_some() => {
                stats.scan_stopped_at = Some(v);
                stats.scan_stop_reason = Some(err.to_string());
                break;
            }
            Err(err @ DynamicsError::WheelLift { .. }) => {
                stats.scan_stopped_at = Some(v);
                stats.scan_stop_reason = Some(err.to_string());
                lifted = Some((v, err.to_string()));
                break;
            }
            Err(err) => return Err(err),
        };
        stats.scan_points += 1;
        let m = max_real_part(&point.values);
        let upper: Vec<Eigenvalue> = point
            .values
            .iter()
            .copied()
            .filter(|e| e.im >= 0.0)
            .collect();
        let step = match (crossing, locus.eigenvalues.last(), locus.speeds.last()) {
            (None, Some(previous), Some(&v_previous)) => {
                adaptive_step(previous, &upper, v - v_previous, thr, settings)
            }
            // Past the crossing (root locus only) the largest step.
            (Some(_), ..) => settings.max_speed_step,
            _ => settings.speed_step,
        };
        locus.speeds.push(v);
        locus.eigenvalues.push(upper);
        max_re.push(m);
        equilibria.push(point.equilibrium.clone());
        last_eq = Some(point.equilibrium);
        if m > thr && crossing.is_none() {
            crossing = Some(locus.speeds.len() - 1);
        }
        let done = crossing.is_some_and(|c| v >= locus.speeds[c] + settings.scan_past_crossing);
        if done || v >= settings.speed_max {
            break;
        }
        v = (v + step).min(settings.speed_max);
    }

    if let Some((speed, message)) = lifted {
        // The scan ends at the lift (before any crossing): no root locus past it.
        let stable_to = locus.speeds.last().copied();
        let mut tracked = Vec::new();
        for vals in &locus.eigenvalues {
            tracked.push(
                vals.iter()
                    .copied()
                    .max_by(|a, b| a.re.total_cmp(&b.re))
                    .unwrap_or(Eigenvalue {
                        re: f64::NAN,
                        im: f64::NAN,
                    }),
            );
        }
        locus.tracked = tracked;
        return Ok(LinearResult {
            outcome: LinearOutcome::WheelLift {
                speed,
                stable_to,
                message,
            },
            root_locus: locus,
            max_real_part: max_re,
            stats,
        });
    }
    let outcome = match crossing {
        Some(0) => LinearOutcome::UnstableAtMinimum {
            speed_min: locus.speeds[0],
            mode: dominant_mode(model, locus.speeds[0], &equilibria[0])?,
        },
        None => LinearOutcome::StableToLimit {
            speed_max: settings.speed_max,
            max_real_part: *max_re.last().unwrap_or(&f64::NAN),
        },
        Some(k) => {
            let (mut lo, mut hi) = (locus.speeds[k - 1], locus.speeds[k]);
            let (mut f_lo, mut f_hi) = (max_re[k - 1] - thr, max_re[k] - thr);
            let mut guess = equilibria[k - 1].clone();
            // The eigenvalues at the bracket's unstable end, for the crossing mode.
            let mut unstable = locus.eigenvalues[k].clone();
            // Illinois (module docs): the regula-falsi point, with the value at
            // an end kept twice in a row halved; bisection if the values do not
            // bracket. After the first step the point is aimed 0.4 tolerance past
            // the estimate, toward the end that has not moved: a good estimate
            // then straddles the root and closes the bracket (regula falsi alone
            // approaches the root from one side and shrinks the bracket slowly).
            let mut kept: i8 = 0;
            let (mut g_lo, mut g_hi) = (f_lo, f_hi);
            while hi - lo > settings.tolerance {
                let edge = 1e-3 * settings.tolerance;
                let mid = if g_hi > g_lo {
                    let falsi = lo + (hi - lo) * (-g_lo) / (g_hi - g_lo);
                    let aim = falsi + 0.4 * settings.tolerance * f64::from(kept.signum());
                    aim.clamp(lo + edge, hi - edge)
                } else {
                    0.5 * (lo + hi)
                };
                let point = analyse(model, mid, Some(&guess), &mut stats)?;
                stats.refinement_points += 1;
                let f = max_real_part(&point.values) - thr;
                if f > 0.0 {
                    (hi, f_hi, g_hi) = (mid, f, f);
                    unstable = point.values;
                    kept = if kept < 0 { kept.saturating_sub(1) } else { -1 };
                    if kept <= -2 {
                        g_lo *= 0.5;
                    }
                } else {
                    (lo, f_lo, g_lo) = (mid, f, f);
                    guess = point.equilibrium;
                    kept = if kept > 0 { kept.saturating_add(1) } else { 1 };
                    if kept >= 2 {
                        g_hi *= 0.5;
                    }
                }
            }
            // Linear interpolation of the crossing inside the final bracket.
            let speed = if f_hi > f_lo {
                lo + (hi - lo) * (-f_lo) / (f_hi - f_lo)
            } else {
                0.5 * (lo + hi)
            };
            let (x, it) = model.equilibrium_near(speed, Some(&guess))?;
            stats.newton_iterations += it;
            let mode = crossing_mode(model, speed, &x, &unstable)?;
            let kinematic = model.kinematic_reference(speed, &x).map(|mut c| {
                c.ratio = mode.frequency_hz / c.kinematic_frequency_hz;
                c
            });
            LinearOutcome::Critical {
                speed,
                bracket: [lo, hi],
                mode,
                kinematic,
            }
        }
    };

    // Track the hunting eigenvalue through the scan by nearest neighbour.
    let start_k = match crossing {
        Some(k) => k,
        None => locus.speeds.len() - 1,
    };
    let pick_start = |vals: &[Eigenvalue]| {
        vals.iter()
            .copied()
            .max_by(|a, b| a.re.total_cmp(&b.re))
            .unwrap_or(Eigenvalue {
                re: f64::NAN,
                im: f64::NAN,
            })
    };
    let mut tracked = vec![
        Eigenvalue {
            re: f64::NAN,
            im: f64::NAN
        };
        locus.speeds.len()
    ];
    tracked[start_k] = pick_start(&locus.eigenvalues[start_k]);
    let nearest = |vals: &[Eigenvalue], prev: Eigenvalue| {
        vals.iter()
            .copied()
            .min_by(|a, b| {
                let d = |e: &Eigenvalue| (e.re - prev.re).hypot(e.im - prev.im);
                d(a).total_cmp(&d(b))
            })
            .unwrap_or(prev)
    };
    for k in (0..start_k).rev() {
        tracked[k] = nearest(&locus.eigenvalues[k], tracked[k + 1]);
    }
    for k in start_k + 1..locus.speeds.len() {
        tracked[k] = nearest(&locus.eigenvalues[k], tracked[k - 1]);
    }
    locus.tracked = tracked;

    Ok(LinearResult {
        outcome,
        root_locus: locus,
        max_real_part: max_re,
        stats,
    })
}
