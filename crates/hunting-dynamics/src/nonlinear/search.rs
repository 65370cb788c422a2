//! The nonlinear critical speed as the lowest fold of **any** stable cycle
//! branch (issue 10): brute-force starts on large and small cycles above the
//! linear critical speed, every distinct attractor kept, each stable branch
//! followed down by path following, and a cheap cross-check of the result.
//!
//! Why: the lowest speed at which a stable hunting cycle exists often lies on a
//! large-amplitude, flange-contact branch that is not connected to the Hopf
//! point (True, "On the theory of nonlinear dynamics and its applications in
//! vehicle systems dynamics", VSD 31 (1999); Polach & Kaiser, "Comparison of
//! methods analyzing bifurcation and hunting of complex rail vehicle models",
//! J. Comput. Nonlinear Dyn. 7 (2012), who compare path following with brute
//! force). A search that starts at the Hopf point, or from one disturbance,
//! finds the fold of the inner branch: a higher, unsafe speed
//! (`normal-forms.md`: μ₁ ≈ −15.92 from the Hopf point against μ₃ = −101.25).
//!
//! The method:
//! 1. **Brute force**: at each start parameter (ascending; for the car factors of
//!    the linear critical speed, 1.05 and 1.25 by default), from the equilibrium
//!    plus each of the system's start patterns ([`ParametrisedSystem::start_patterns`])
//!    times each start amplitude (above the lowest start parameter, the largest
//!    amplitude only), one classified run ([`classify_run`]) gives an
//!    attractor: a cycle with its amplitude, frequency and flange contact, a decay,
//!    or a derailment. Runs that end on the same cycle (primary amplitude and
//!    frequency within `same_attractor_tolerance`) are one attractor; the mirror
//!    images of a symmetric system fall together this way.
//! 2. **Branches**: every distinct cycle at the lowest start parameter is followed
//!    down by path following ([`follow_from`]) to its fold. A cycle found only at
//!    a higher start parameter is followed down to the lowest start parameter; if
//!    it is there the same cycle as one already followed, it *joins* that branch,
//!    else it is followed on to its own fold.
//! 3. **Result**: the branch with the lowest fold; every branch, its points and
//!    its start are kept.
//! 4. **Cross-check** ([`cross_check`]): from the last cycle state of the adopted
//!    branch, runs at V_n + offset (it must still oscillate after
//!    `cross_check_time`) and V_n − offset (it must decay).

use rayon::prelude::*;
use serde::{Deserialize, Serialize};

use super::classify::MotionState;
use super::path_following::{Classified, classify_run, follow_from};
use super::simulate::DerailmentEvent;
use super::{NonlinearResult, NonlinearSettings, Outcome, ParametrisedSystem, RunStats};
use crate::DynamicsError;

use crate::units::KMH;

/// Settings of the multi-start search. Parameters in the system's unit (for the
/// car: m/s and m); the defaults are written for the car.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct SearchSettings {
    /// Start parameters as factors of the linear critical parameter, -.
    /// Default [1.05, 1.25]: above the Hopf point the equilibrium is unstable, so
    /// every start must go to a cycle (or derail); 1.25 reaches cycles whose
    /// basin is small just above the Hopf point. Estimate after True (1999),
    /// who starts brute force well above the linear critical speed.
    pub start_factors: Vec<f64>,
    /// Explicit start parameters; when not empty they replace `start_factors`.
    pub start_parameters: Vec<f64>,
    /// Start amplitudes (for the car: lateral displacement of the wheelsets, m).
    /// Default [2.5 mm, 10 mm]: on the tread, and on the flange (LMA / 60E1:
    /// the contact jumps to the flange root at ±7.01 mm and lies on the flange,
    /// contact angle above 45°, from ±9.2 mm; at 10 mm it is at 63°, `hunting
    /// contact`).
    pub amplitudes: Vec<f64>,
    /// Two runs end on the same cycle when their primary amplitudes and their
    /// frequencies differ by less than this fraction, -. Default 0.15: measured
    /// in the L49 study, runs from 2.5 and 8 mm at 1.05 V_c were judged settled
    /// at 2.29 and 2.15 mm (6 % apart) on one weakly attracting cycle, whose
    /// follow-downs then met the same fold (6 of 49 jobs in situation A with a
    /// tolerance of 0.05); distinct branches differ by factors (a tread cycle of
    /// ≈ 2 mm against a flange cycle of ≥ 9 mm).
    pub same_attractor_tolerance: f64,
    /// Longest time of a brute-force run, s. Default 40 s: estimate; far from
    /// any fold (5 % and more above the Hopf point) a run settles in < 20 s.
    pub attractor_max_time: f64,
    /// Offset of the cross-check runs from the critical parameter. Default 2 km/h.
    pub cross_check_offset: f64,
    /// Time simulated by each cross-check run, s. Default 30 s (issue 10).
    pub cross_check_time: f64,
    /// On a mirror-symmetric system ([`ParametrisedSystem::mirror`]: the car
    /// without crosswind) a start that is the mirror image of an earlier one of
    /// the same start parameter (to 1e-12 of the state's size, rounding) is not
    /// run: its run is the mirror image of the earlier run, so it ends on the
    /// mirror image of that attractor, with the same amplitude, frequency,
    /// flange contact and fold, and is recorded as such (`Attractor::mirror_of`).
    /// Default true. Measured in the L49 study before this (all 49 cases,
    /// situation A): every mirrored run ended on its twin's cycle and no branch
    /// started from one. False runs every start.
    pub skip_mirror_images: bool,
}

impl Default for SearchSettings {
    fn default() -> Self {
        Self {
            start_factors: vec![1.05, 1.25],
            start_parameters: Vec::new(),
            amplitudes: vec![2.5e-3, 10e-3],
            same_attractor_tolerance: 0.15,
            attractor_max_time: 40.0,
            cross_check_offset: 2.0 * KMH,
            cross_check_time: 30.0,
            skip_mirror_images: true,
        }
    }
}

impl SearchSettings {
    /// Checks the ranges of every field.
    pub fn validate(&self) -> Result<(), DynamicsError> {
        let bad = |field: &'static str, value: f64, expected: &'static str| {
            Err(DynamicsError::InvalidSetting {
                field,
                value,
                expected,
            })
        };
        if self.start_parameters.is_empty() && self.start_factors.is_empty() {
            return bad(
                "search.start_factors",
                0.0,
                "at least one start factor (or start parameter)",
            );
        }
        for &f in &self.start_factors {
            if !(f.is_finite() && f > 0.0) {
                return bad("search.start_factors", f, "positive finite factors");
            }
        }
        for &p in &self.start_parameters {
            if !p.is_finite() {
                return bad("search.start_parameters", p, "finite parameters");
            }
        }
        if self.amplitudes.is_empty() {
            return bad("search.amplitudes", 0.0, "at least one start amplitude");
        }
        for &a in &self.amplitudes {
            if !(a.is_finite() && a > 0.0) {
                return bad("search.amplitudes", a, "positive finite amplitudes");
            }
        }
        if !(self.same_attractor_tolerance > 0.0 && self.same_attractor_tolerance < 1.0) {
            return bad(
                "search.same_attractor_tolerance",
                self.same_attractor_tolerance,
                "a fraction strictly between 0 and 1",
            );
        }
        for (field, v) in [
            ("search.attractor_max_time", self.attractor_max_time),
            ("search.cross_check_offset", self.cross_check_offset),
            ("search.cross_check_time", self.cross_check_time),
        ] {
            if !(v.is_finite() && v > 0.0) {
                return bad(field, v, "a positive finite value");
            }
        }
        Ok(())
    }
}

/// What one brute-force run ended on.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum AttractorKind {
    /// A sustained oscillation (limit cycle, or a beating motion that did not settle).
    Cycle,
    /// The motion returned to the equilibrium.
    Decayed,
    /// The run derailed (an outcome, with its event).
    Derailed(DerailmentEvent),
    /// The run failed for another reason (the error message).
    Failed(String),
}

/// One brute-force run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Attractor {
    /// Parameter of the run.
    pub parameter: f64,
    /// Start pattern name.
    pub pattern: String,
    /// Start amplitude.
    pub start_amplitude: f64,
    pub kind: AttractorKind,
    /// Primary amplitude of the last window, 0 when none.
    pub amplitude: f64,
    /// Frequency of the primary observable, Hz.
    pub frequency: Option<f64>,
    pub flange_contact: bool,
    /// Whether the run needed the end-of-time trend rule.
    pub decided_by_trend: bool,
    /// Index of the branch this run started or joined (into `SearchResult::branches`).
    pub branch: Option<usize>,
    /// When the start was the mirror image of an earlier run's, that run's index
    /// (into `SearchResult::attractors`): this one was not run but taken as its
    /// mirror image (`SearchSettings::skip_mirror_images`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mirror_of: Option<usize>,
}

/// One followed branch of stable cycles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Branch {
    /// Index of the brute-force run it starts from (into `SearchResult::attractors`).
    pub attractor: usize,
    /// Path following from that run (its first point is the run itself).
    pub path: NonlinearResult,
    /// When this branch, followed down from a higher start, reached the lowest
    /// start parameter on a cycle already followed: that branch's index.
    pub joins: Option<usize>,
}

impl Branch {
    /// The fold of this branch (path following's critical parameter).
    pub fn fold(&self) -> Option<f64> {
        self.path.critical()
    }
}

/// Everything the search found.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SearchResult {
    /// Start parameters used, ascending.
    pub start_parameters: Vec<f64>,
    pub attractors: Vec<Attractor>,
    pub branches: Vec<Branch>,
    /// The branch with the lowest fold; `None` when no branch has one.
    pub adopted: Option<usize>,
    /// Totals over every run.
    pub stats: RunStats,
}

impl SearchResult {
    /// The adopted branch's path following, the result the rest of the tool reads.
    pub fn adopted_path(&self) -> Option<&NonlinearResult> {
        self.adopted.map(|b| &self.branches[b].path)
    }

    /// The lowest fold over all branches.
    pub fn critical(&self) -> Option<f64> {
        self.adopted.and_then(|b| self.branches[b].fold())
    }
}

fn same_cycle(a: &Classified, b: &Classified, tolerance: f64) -> bool {
    let (aa, ab) = (primary(a), primary(b));
    let close = |x: f64, y: f64| (x - y).abs() <= tolerance * x.abs().max(y.abs());
    let frequency = match (a.point.frequency, b.point.frequency) {
        (Some(fa), Some(fb)) => close(fa, fb),
        (None, None) => true,
        _ => false,
    };
    close(aa, ab) && frequency
}

/// The earlier run (index, and its cycle's index into `distinct`) whose start's mirror
/// image is `x` to 1e-12 of |x| (`SearchSettings::skip_mirror_images`), on a
/// mirror-symmetric system.
fn mirror_twin<S: ParametrisedSystem + ?Sized>(
    system: &S,
    x: &[f64],
    started: &[(Vec<f64>, usize, Option<usize>)],
) -> Option<(usize, Option<usize>)> {
    let size = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    started.iter().find_map(|(start, index, cycle)| {
        let image = system.mirror(start)?;
        let apart = image
            .iter()
            .zip(x)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        (apart <= 1e-12 * size).then_some((*index, *cycle))
    })
}

fn primary(c: &Classified) -> f64 {
    c.point.amplitudes.first().copied().unwrap_or(0.0)
}

/// The multi-start search of the module docs. `linear_critical` scales
/// `start_factors` (ignored when `start_parameters` are given); without either,
/// `settings.max_parameter` is the one start.
pub fn search_critical<S: ParametrisedSystem + ?Sized>(
    system: &S,
    linear_critical: Option<f64>,
    settings: &NonlinearSettings,
) -> Result<SearchResult, DynamicsError> {
    settings.validate()?;
    let search = &settings.search;
    let mut starts: Vec<f64> = if !search.start_parameters.is_empty() {
        search.start_parameters.clone()
    } else if let Some(vc) = linear_critical {
        search
            .start_factors
            .iter()
            .map(|f| (f * vc).min(settings.max_parameter))
            .collect()
    } else {
        vec![settings.max_parameter]
    };
    starts.sort_by(f64::total_cmp);
    starts.dedup();
    let patterns = system.start_patterns();
    for p in &patterns {
        if p.direction.len() != system.dim() {
            return Err(DynamicsError::StateLength {
                expected: system.dim(),
                found: p.direction.len(),
            });
        }
    }
    let brute = NonlinearSettings {
        classify: super::ClassifySettings {
            max_time: search
                .attractor_max_time
                .max(settings.classify.settle_time + 3.0 * settings.classify.window),
            ..settings.classify.clone()
        },
        ..settings.clone()
    };
    let mut stats = RunStats::default();
    let mut attractors: Vec<Attractor> = Vec::new();
    let mut branches: Vec<Branch> = Vec::new();
    // Cycles at the lowest start parameter with their branch, for joining.
    let mut lowest_cycles: Vec<(Classified, usize)> = Vec::new();
    for (k, &mu) in starts.iter().enumerate() {
        let x0 = system.equilibrium(mu)?;
        // Distinct cycles of this start parameter with their run's index, and the
        // runs that ended on one of them (run index, index into `distinct`).
        let mut distinct: Vec<(Classified, usize)> = Vec::new();
        let mut repeats: Vec<(usize, usize)> = Vec::new();
        // This start parameter's runs: start state, run index, and the index into
        // `distinct` of the cycle it ended on (for mirror images).
        let mut started: Vec<(Vec<f64>, usize, Option<usize>)> = Vec::new();
        // Above the first start parameter only the largest amplitude: the higher starts
        // look for cycles whose basin near the Hopf point is small, the large ones.
        let largest = search.amplitudes.iter().copied().fold(0.0, f64::max);
        let amplitudes: &[f64] = if k == 0 {
            &search.amplitudes
        } else {
            std::slice::from_ref(&largest)
        };
        // The runs of this start parameter are independent: those that are not a mirror
        // image of an earlier start (which take their twin's result below) run in parallel
        // (issue 40: a one-car command uses every core), then are taken in the order the
        // sequential search took them, so the result is the same on any number of threads.
        let start_states: Vec<Vec<f64>> = patterns
            .iter()
            .flat_map(|pattern| {
                amplitudes.iter().map(|&amplitude| {
                    x0.iter()
                        .zip(&pattern.direction)
                        .map(|(x, d)| x + amplitude * d)
                        .collect::<Vec<f64>>()
                })
            })
            .collect();
        let is_twin: Vec<bool> = (0..start_states.len())
            .map(|i| {
                let earlier: Vec<(Vec<f64>, usize, Option<usize>)> = start_states[..i]
                    .iter()
                    .map(|x| (x.clone(), 0, None))
                    .collect();
                search.skip_mirror_images
                    && mirror_twin(system, &start_states[i], &earlier).is_some()
            })
            .collect();
        let mut runs: Vec<Option<Result<Classified, DynamicsError>>> = start_states
            .par_iter()
            .zip(&is_twin)
            .map(|(x, &twin)| (!twin).then(|| classify_run(system, mu, x, None, &brute)))
            .collect();
        let mut position = 0;
        for pattern in &patterns {
            for &amplitude in amplitudes {
                let x = start_states[position].clone();
                let run_result = runs[position].take();
                position += 1;
                let mut attractor = Attractor {
                    parameter: mu,
                    pattern: pattern.name.clone(),
                    start_amplitude: amplitude,
                    kind: AttractorKind::Decayed,
                    amplitude: 0.0,
                    frequency: None,
                    flange_contact: false,
                    decided_by_trend: false,
                    branch: None,
                    mirror_of: None,
                };
                let twin = if search.skip_mirror_images {
                    mirror_twin(system, &x, &started)
                } else {
                    None
                };
                if let Some((twin, cycle)) = twin {
                    let t = &attractors[twin];
                    attractor = Attractor {
                        pattern: pattern.name.clone(),
                        branch: None,
                        mirror_of: Some(twin),
                        ..t.clone()
                    };
                    if let Some(d) = cycle {
                        repeats.push((attractors.len(), d));
                    }
                    started.push((x, attractors.len(), cycle));
                    attractors.push(attractor);
                    continue;
                }
                let mut cycle = None;
                let run_result = match run_result {
                    Some(r) => r,
                    // Not a twin by the start states alone, yet found one above: cannot
                    // happen (the same test on the same states); solved here all the same.
                    None => classify_run(system, mu, &x, None, &brute),
                };
                match run_result {
                    Ok(run) => {
                        stats.add(&run.point.stats);
                        attractor.amplitude = primary(&run);
                        attractor.frequency = run.point.frequency;
                        attractor.flange_contact = run.point.flange_contact;
                        attractor.decided_by_trend = run.point.decided_by_trend;
                        if run.point.state == MotionState::LimitCycle {
                            attractor.kind = AttractorKind::Cycle;
                            let known = distinct.iter().position(|(c, _)| {
                                same_cycle(c, &run, search.same_attractor_tolerance)
                            });
                            match known {
                                Some(d) => {
                                    repeats.push((attractors.len(), d));
                                    cycle = Some(d);
                                }
                                None => {
                                    cycle = Some(distinct.len());
                                    distinct.push((run, attractors.len()));
                                }
                            }
                        }
                    }
                    Err(e) => {
                        attractor.kind = match DerailmentEvent::from_error(&e) {
                            Some(event) => AttractorKind::Derailed(event),
                            None => AttractorKind::Failed(e.to_string()),
                        };
                    }
                }
                started.push((x, attractors.len(), cycle));
                attractors.push(attractor);
            }
        }
        // Follow every distinct cycle of this start parameter.
        let first_branch = branches.len();
        for &(run_index, d) in &repeats {
            attractors[run_index].branch = Some(first_branch + d);
        }
        // Each distinct cycle is followed down on its own, in parallel; the branches are then
        // numbered and their work counted in the sequential order.
        let followed: Vec<Followed> = distinct
            .into_par_iter()
            .map(|(run, index)| {
                if k == 0 {
                    let path = follow_from(system, run.clone(), settings);
                    return Followed::Lowest { run, index, path };
                }
                // Down to the lowest start parameter, then compare with the cycles there.
                let floor = NonlinearSettings {
                    min_parameter: starts[0],
                    ..settings.clone()
                };
                let upper = follow_from(system, run, &floor);
                let reached = match upper.outcome {
                    Outcome::CycleBelowRange { .. } => upper
                        .bifurcation
                        .iter()
                        .find(|p| p.parameter <= starts[0] && p.state == MotionState::LimitCycle)
                        .cloned(),
                    _ => None,
                };
                let Some(point) = reached else {
                    return Followed::Upper {
                        index,
                        upper,
                        joins: None,
                        lower: None,
                    };
                };
                let at_floor = Classified {
                    final_state: point.final_state.clone(),
                    point,
                };
                let joins = lowest_cycles
                    .iter()
                    .find(|(c, _)| same_cycle(c, &at_floor, search.same_attractor_tolerance))
                    .map(|(_, b)| *b);
                let lower = joins
                    .is_none()
                    .then(|| follow_from(system, at_floor, settings));
                Followed::Upper {
                    index,
                    upper,
                    joins,
                    lower,
                }
            })
            .collect();
        for f in followed {
            let branch = branches.len();
            match f {
                Followed::Lowest { run, index, path } => {
                    attractors[index].branch = Some(branch);
                    stats.add(&path.stats);
                    lowest_cycles.push((run, branch));
                    branches.push(Branch {
                        attractor: index,
                        path,
                        joins: None,
                    });
                }
                Followed::Upper {
                    index,
                    upper,
                    joins,
                    lower,
                } => {
                    attractors[index].branch = Some(branch);
                    stats.add(&upper.stats);
                    let path = match lower {
                        Some(lower) => {
                            stats.add(&lower.stats);
                            merge(upper, lower)
                        }
                        None => upper,
                    };
                    branches.push(Branch {
                        attractor: index,
                        path,
                        joins,
                    });
                }
            }
        }
    }
    let adopted = branches
        .iter()
        .enumerate()
        .filter(|(_, b)| b.joins.is_none())
        .filter_map(|(i, b)| b.fold().map(|f| (i, f)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i);
    Ok(SearchResult {
        start_parameters: starts,
        attractors,
        branches,
        adopted,
        stats,
    })
}

/// A distinct cycle followed down (`search_critical`): from the lowest start parameter, or
/// from a higher one to the lowest and, unless it joins a branch there, below it.
enum Followed {
    Lowest {
        run: Classified,
        index: usize,
        path: NonlinearResult,
    },
    Upper {
        index: usize,
        upper: NonlinearResult,
        joins: Option<usize>,
        lower: Option<NonlinearResult>,
    },
}

/// The path followed down to the floor, continued by the path below it.
fn merge(upper: NonlinearResult, lower: NonlinearResult) -> NonlinearResult {
    let mut points = upper.bifurcation;
    // The floor point is the first point of `lower` as well.
    let seen: Vec<f64> = points.iter().map(|p| p.parameter).collect();
    points.extend(
        lower
            .bifurcation
            .into_iter()
            .filter(|p| !seen.contains(&p.parameter)),
    );
    points.sort_by(|a, b| b.parameter.total_cmp(&a.parameter));
    let mut stats = upper.stats;
    stats.add(&lower.stats);
    NonlinearResult {
        outcome: lower.outcome,
        observables: upper.observables,
        bifurcation: points,
        stats,
    }
}

/// Amplitude ratio (last window / first window) above which a cross-check run
/// counts as sustained. On a stable cycle the ratio is 1 within the classifier's
/// steady tolerance (2e-3); just below a fold the motion leaves the ghost of the
/// cycle slowly (measured on the default car, situation A, 2 km/h below the
/// shooting fold: 2.14 → 1.62 mm in 30 s, ratio 0.76), so 0.9 separates the two
/// with a margin on both sides. Estimate.
const SUSTAINED_RATIO: f64 = 0.9;

/// One cross-check run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckRun {
    /// Parameter of the run.
    pub parameter: f64,
    /// Primary amplitude of the first and of the last window.
    pub first_amplitude: f64,
    pub last_amplitude: f64,
    /// True when the motion is sustained: the last window's amplitude is at least
    /// `SUSTAINED_RATIO` of the first's (or the run derailed).
    pub oscillating: bool,
    /// Set when the run derailed.
    pub derailment: Option<DerailmentEvent>,
    /// The state at the end of the run (where a descent below a disagreeing check starts,
    /// `nonlinear::critical`); not written to results.
    #[serde(skip)]
    pub final_state: Vec<f64>,
}

/// Both cross-check runs and whether they agree with the critical parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CrossCheck {
    /// At V_n + offset: must still oscillate.
    pub above: CheckRun,
    /// At V_n − offset: must decay.
    pub below: CheckRun,
    /// `above.oscillating && !below.oscillating`.
    pub agrees: bool,
}

/// Runs `settings.search.cross_check_time` at `critical ± cross_check_offset` from
/// `cycle_state` (a state on the adopted branch's lowest cycle). Amplitudes are
/// (max − min)/2 of the primary observable's deviation from the equilibrium over
/// the first and the last `classify.window`.
pub fn cross_check<S: ParametrisedSystem + ?Sized>(
    system: &S,
    critical: f64,
    cycle_state: &[f64],
    settings: &NonlinearSettings,
) -> Result<CrossCheck, DynamicsError> {
    let search = &settings.search;
    let run = |mu: f64| -> Result<CheckRun, DynamicsError> {
        let history = super::simulate(
            system,
            mu,
            &super::InitialState::State(cycle_state.to_vec()),
            search.cross_check_time,
            settings.integrator.sample_interval,
            &settings.integrator,
        )?;
        let primary = system.observables().first().map_or(0, |o| o.index);
        let x0 = history.equilibrium[primary];
        let window = settings.classify.window;
        let end = history.time.last().copied().unwrap_or(0.0);
        let amplitude = |from: f64, to: f64| {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for (t, x) in history.time.iter().zip(&history.states) {
                if *t >= from && *t <= to {
                    lo = lo.min(x[primary] - x0);
                    hi = hi.max(x[primary] - x0);
                }
            }
            if hi >= lo { 0.5 * (hi - lo) } else { 0.0 }
        };
        let first_amplitude = amplitude(0.0, window);
        let last_amplitude = amplitude(end - window, end);
        Ok(CheckRun {
            parameter: mu,
            first_amplitude,
            last_amplitude,
            oscillating: history.derailment.is_some()
                || last_amplitude >= SUSTAINED_RATIO * first_amplitude,
            derailment: history.derailment,
            final_state: history.states.last().cloned().unwrap_or_default(),
        })
    };
    let above = run(critical + search.cross_check_offset)?;
    let below = run(critical - search.cross_check_offset)?;
    Ok(CrossCheck {
        agrees: above.oscillating && !below.oscillating,
        above,
        below,
    })
}
