//! The dynamics crate's SI results as the results contract's records (`hunting-results`,
//! docs/results-format.md): speeds in km/h, amplitudes in mm (or m where the field says so).
//! Glue only: which fold is adopted is decided in the dynamics crate
//! (`nonlinear::critical_speed`); here it is written down.

use hunting_dynamics::linear::RootLocus;
use hunting_dynamics::nonlinear::{
    AttractorKind as DynAttractorKind, BranchPoint, CheckRun as DynCheckRun, CriticalMethod,
    CrossCheck, MotionState, NonlinearAnalysis, NonlinearSettings, Outcome, Resolution,
    SearchResult,
};
use hunting_dynamics::{Car, DynamicsError};
use hunting_dynamics::{LinearOutcome as DynLinearOutcome, LinearResult, LinearSettings};
use hunting_results::linear::BodyShare;
use hunting_results::{
    AdoptedBranch, Attractor, AttractorKind, BifurcationPoint, BranchOutcome, BranchState,
    CheckRun, CrossCheckRecord, CycleBranch, DerailmentRecord, DescentRecord, Detail,
    EquilibriumRecord, FailureKind, FoldBoundsRecord, JobFailure, JobOutput, JobResult,
    JumpContact, KinematicCheck, LinearDetail, LinearOutcome, LinearRecord, MaxRealPart,
    NonlinearDetail, NonlinearMethod, NonlinearOutcome, NonlinearRecord, SearchBranch,
    SearchSummary, ShootingCandidateRecord, ShootingOrbit, ShootingSummary, UNLOADING_LIMIT,
    WheelsetEquilibrium,
};
use serde::Serialize;
use serde_json::Value;

use hunting_dynamics::units::KMH;

/// A serialisable diagnostic as JSON (`null` if it cannot be written, which the dynamics
/// crate's plain structs never are).
fn diagnostic<T: Serialize>(value: &T) -> Value {
    serde_json::to_value(value).unwrap_or(Value::Null)
}

/// A serde unit enum's word (`past_fold`), for the fields the contract keeps as strings.
fn word<T: Serialize>(value: &T) -> String {
    match serde_json::to_value(value) {
        Ok(Value::String(s)) => s,
        Ok(other) => other.to_string(),
        Err(e) => format!("<{e}>"),
    }
}

/// The linear job's record and detail, or why the result is a failure (unstable already at
/// the lowest speed: the answer lies below the range searched).
pub fn linear_output(r: &LinearResult, s: &LinearSettings) -> Result<JobOutput, JobFailure> {
    let record = match &r.outcome {
        DynLinearOutcome::Critical {
            speed,
            bracket,
            mode,
            kinematic,
        } => LinearRecord {
            critical_speed_kmh: Some(speed / KMH),
            outcome: LinearOutcome::Critical,
            search_limit_kmh: Some(s.speed_max / KMH),
            bracket_kmh: Some([bracket[0] / KMH, bracket[1] / KMH]),
            frequency_hz: Some(mode.frequency_hz),
            damping_ratio: Some(mode.damping_ratio),
            mode: Some(word(&mode.kind)),
            participation: mode
                .participation
                .iter()
                .map(|p| BodyShare {
                    body: p.body.clone(),
                    share: p.share,
                })
                .collect(),
            // A diagnostic: left out, rather than failing the job, if a figure is not finite.
            kinematic: kinematic
                .as_ref()
                .map(|k| KinematicCheck {
                    equivalent_conicity: k.equivalent_conicity,
                    kinematic_frequency_hz: k.kinematic_frequency_hz,
                    ratio: k.ratio,
                })
                .filter(|k| {
                    [k.equivalent_conicity, k.kinematic_frequency_hz, k.ratio]
                        .iter()
                        .all(|v| v.is_finite())
                }),
            max_real_part_at_limit: None,
            equivalent_conicity: None,
            wheel_lift_kmh: None,
            equilibrium: None,
        },
        DynLinearOutcome::StableToLimit {
            speed_max,
            max_real_part,
        } => LinearRecord {
            max_real_part_at_limit: Some(*max_real_part),
            ..LinearRecord::stable_to_limit(speed_max / KMH)
        },
        DynLinearOutcome::WheelLift { speed, .. } => LinearRecord {
            critical_speed_kmh: None,
            outcome: LinearOutcome::WheelLift,
            wheel_lift_kmh: Some(speed / KMH),
            ..LinearRecord::stable_to_limit(s.speed_max / KMH)
        },
        DynLinearOutcome::UnstableAtMinimum { speed_min, mode } => {
            return Err(JobFailure::new(
                FailureKind::OutOfRange,
                format!(
                    "unstable already at the lowest speed searched, {:.1} km/h (mode {:?}, \
                     {:.2} Hz, damping ratio {:.4}): the linear critical speed is below the \
                     search range",
                    speed_min / KMH,
                    mode.kind,
                    mode.frequency_hz,
                    mode.damping_ratio
                ),
            ));
        }
    };
    Ok(JobOutput {
        result: JobResult::Linear(record),
        detail: Some(Detail::Linear(linear_detail(
            &r.root_locus,
            &r.max_real_part,
        ))),
        stats: diagnostic(&r.stats),
    })
}

/// Root locus and largest real part against speed, for the report's Figs. 2 and 4.
pub fn linear_detail(rl: &RootLocus, max_real_part: &[f64]) -> LinearDetail {
    let speeds_kmh: Vec<f64> = rl.speeds.iter().map(|v| v / KMH).collect();
    LinearDetail {
        root_locus: Some(hunting_results::RootLocus {
            speeds_kmh: speeds_kmh.clone(),
            eigenvalues: rl
                .eigenvalues
                .iter()
                .map(|vs| vs.iter().map(|e| [e.re, e.im]).collect())
                .collect(),
        }),
        max_real_part: Some(MaxRealPart {
            speeds_kmh,
            values: max_real_part.to_vec(),
        }),
        hunting: Some(rl.tracked.iter().map(|e| [e.re, e.im]).collect()),
    }
}

/// The nonlinear job's record and detail, or why the result is a failure.
pub fn nonlinear_output(
    analysis: &NonlinearAnalysis,
    linear_kmh: Option<f64>,
    s: &NonlinearSettings,
) -> Result<JobOutput, JobFailure> {
    let r = &analysis.path;
    let mut record = match &r.outcome {
        Outcome::Critical {
            parameter,
            bracket,
            amplitude,
            frequency,
            by_trend,
        } => NonlinearRecord {
            path_following_kmh: Some(parameter / KMH),
            decided_by_trend: Some(*by_trend),
            bracket_kmh: Some([bracket[0] / KMH, bracket[1] / KMH]),
            amplitude_at_fold_mm: Some(amplitude * 1e3),
            frequency_hz: *frequency,
            linear_critical_speed_kmh: linear_kmh,
            ..NonlinearRecord::critical(parameter / KMH, NonlinearMethod::PathFollowing)
        },
        Outcome::NoLimitCycle { start_parameter } if linear_kmh.is_none() => NonlinearRecord {
            critical_speed_kmh: None,
            outcome: NonlinearOutcome::StableToLimit,
            method: None,
            search_limit_kmh: Some(start_parameter / KMH),
            note: Some(format!(
                "no limit cycle from a {:.1} mm disturbance at {:.0} km/h (linear: stable to \
                 its limit)",
                s.disturbance * 1e3,
                start_parameter / KMH
            )),
            ..NonlinearRecord::critical(0.0, NonlinearMethod::PathFollowing)
        },
        // The starts were capped below the Hopf point (`nonlinear.max_speed_kmh` under the
        // linear critical speed): the equilibrium is stable there, so no cycle from any start
        // is a finding of the search (no stable cycle up to the cap), not a failure.
        Outcome::NoLimitCycle { start_parameter }
            if linear_kmh.is_some_and(|v| start_parameter / KMH < v) =>
        {
            NonlinearRecord {
                critical_speed_kmh: None,
                outcome: NonlinearOutcome::StableToLimit,
                method: None,
                search_limit_kmh: Some(start_parameter / KMH),
                note: Some(format!(
                    "no limit cycle from any start at {:.0} km/h, the top of the search \
                     (nonlinear.max_speed_kmh), below the linear critical speed {:.1} km/h",
                    start_parameter / KMH,
                    linear_kmh.unwrap_or(f64::NAN)
                )),
                ..NonlinearRecord::critical(0.0, NonlinearMethod::PathFollowing)
            }
        }
        Outcome::NoLimitCycle { start_parameter } => {
            return Err(JobFailure::new(
                FailureKind::Solver,
                format!(
                    "no limit cycle at the start speed {:.1} km/h, above the linear critical \
                     speed {:.1} km/h, from a {:.1} mm disturbance",
                    start_parameter / KMH,
                    linear_kmh.unwrap_or(f64::NAN),
                    s.disturbance * 1e3
                ),
            ));
        }
        Outcome::CycleBelowRange { lowest_parameter } => {
            return Err(JobFailure::new(
                FailureKind::OutOfRange,
                format!(
                    "the limit cycle survives down to the lowest speed tried, {:.1} km/h: the \
                     nonlinear critical speed is below the search range",
                    lowest_parameter / KMH
                ),
            ));
        }
        Outcome::Failed { parameter, error } => {
            return Err(JobFailure::new(
                FailureKind::Solver,
                format!(
                    "path following failed at {:.1} km/h: {error}",
                    parameter / KMH
                ),
            ));
        }
    };
    let mut stats = diagnostic(&r.stats);
    if let Some(search) = &analysis.search {
        stats = diagnostic(&search.stats);
        record.search = Some(search_summary(search));
        record.branch = search.adopted.map(|b| {
            let branch = &search.branches[b];
            let start = &search.attractors[branch.attractor];
            let lowest = branch.path.lowest_cycle();
            AdoptedBranch {
                index: b,
                pattern: start.pattern.clone(),
                start_kmh: start.parameter / KMH,
                start_amplitude_mm: start.start_amplitude * 1e3,
                amplitude_at_fold_mm: lowest.and_then(|p| p.amplitudes.first()).map(|a| a * 1e3),
                flange_contact: lowest.map(|p| p.flange_contact),
            }
        });
    }
    match &analysis.cross_check {
        None => {}
        Some(Err(e)) => record.cross_check_error = Some(e.clone()),
        Some(Ok(c)) => record.cross_check = Some(cross_check_record(c)),
    }
    match &analysis.shooting {
        None => {}
        Some(Err(e)) => record.shooting_error = Some(e.clone()),
        Some(Ok(refined)) => {
            let sh = &refined.result;
            if let Value::Object(map) = &mut stats {
                map.insert("shooting".into(), diagnostic(&sh.stats));
            }
            record.shooting = Some(ShootingSummary {
                fold_kmh: sh.fold.map(|f| f.parameter / KMH),
                amplitude_at_fold_mm: sh.fold.map(|f| f.amplitude * 1e3),
                points: sh.branch.len(),
                end: word(&sh.end),
                candidates: refined
                    .candidates
                    .iter()
                    .map(|c| ShootingCandidateRecord {
                        start: c.start.clone(),
                        start_kmh: c.start_parameter / KMH,
                        fold_kmh: c.fold.map(|f| f / KMH),
                        end: c.end.as_ref().map(word),
                        error: c.error.clone(),
                    })
                    .collect(),
            });
        }
    }
    // The adopted speed and method are the dynamics crate's decision.
    if let Some((vn, CriticalMethod::Shooting)) = analysis.critical()
        && let Some(Ok(refined)) = &analysis.shooting
        && let Some(fold) = refined.result.fold
    {
        // The orbit nearest the fold gives the frequency there.
        let nearest = refined.result.branch.iter().min_by(|a, b| {
            (a.parameter - fold.parameter)
                .abs()
                .total_cmp(&(b.parameter - fold.parameter).abs())
        });
        record.critical_speed_kmh = Some(vn / KMH);
        record.method = Some(NonlinearMethod::Shooting);
        record.amplitude_at_fold_mm = Some(fold.amplitude * 1e3);
        record.frequency_hz = nearest.map(|o| 1.0 / o.period);
    }
    // Below a disagreeing cross-check (issue 33): the descents, and the adopted speed and
    // method are the last descent's when it found a fold.
    record.descents = analysis
        .descents
        .iter()
        .map(|d| DescentRecord {
            from_kmh: d.from_parameter / KMH,
            below_kmh: d.above_critical / KMH,
            fold_kmh: d.critical().map(|(v, _)| v / KMH),
            method: d.critical().map(|(_, m)| method_record(m)),
            outcome: match &d.path.outcome {
                Outcome::Critical { .. } => "critical",
                Outcome::NoLimitCycle { .. } => "no_limit_cycle",
                Outcome::CycleBelowRange { .. } => "cycle_below_range",
                Outcome::Failed { .. } => "failed",
            }
            .to_owned(),
            shooting_error: match &d.shooting {
                Some(Err(e)) => Some(e.clone()),
                _ => None,
            },
            cross_check: match &d.cross_check {
                Some(Ok(c)) => Some(cross_check_record(c)),
                _ => None,
            },
        })
        .collect();
    if analysis.descents.iter().any(|d| d.critical().is_some())
        && let Some((vn, method)) = analysis.critical()
    {
        record.critical_speed_kmh = Some(vn / KMH);
        record.method = Some(method_record(method));
        let (path, shooting) = analysis.adopting();
        let fold = match shooting {
            Some(Ok(r)) => r.result.fold.map(|f| f.amplitude),
            _ => None,
        };
        match (fold, &path.outcome) {
            (Some(amplitude), _) => record.amplitude_at_fold_mm = Some(amplitude * 1e3),
            (
                None,
                Outcome::Critical {
                    amplitude,
                    frequency,
                    ..
                },
            ) => {
                record.amplitude_at_fold_mm = Some(amplitude * 1e3);
                record.frequency_hz = *frequency;
            }
            _ => {}
        }
    }
    match analysis.resolution() {
        Resolution::Supercritical { hopf, fold } => {
            record.critical_speed_kmh = Some(hopf / KMH);
            record.method = Some(NonlinearMethod::Hopf);
            // The cycle's amplitude vanishes at a supercritical Hopf point.
            record.amplitude_at_fold_mm = Some(0.0);
            record.note = Some(format!(
                "supercritical Hopf bifurcation: the stable cycles begin at the linear critical \
                 speed {:.1} km/h (shooting from it found no fold; path following's {:.1} km/h \
                 was a slow decay the trend rule took for a cycle, and the cross-check above it \
                 decayed)",
                hopf / KMH,
                fold / KMH
            ));
        }
        Resolution::Unresolved { fold, lowest_cycle } => {
            record.outcome = NonlinearOutcome::Unresolved;
            record.unresolved_kmh = Some([lowest_cycle.map(|v| v / KMH), Some(fold / KMH)]);
            if let Some((vn, method)) = analysis.critical() {
                record.critical_speed_kmh = Some(vn / KMH);
                record.method = Some(method_record(method));
            }
        }
        Resolution::Agreed => {}
    }
    record.bounds = analysis.bounds().map(|b| FoldBoundsRecord {
        decayed_kmh: b.decayed.map(|(v, _)| v / KMH),
        decayed_by: b.decayed.map(|(_, r)| r.as_str().to_owned()),
        cycle_kmh: b.cycle.map(|(v, _)| v / KMH),
        cycle_by: b.cycle.map(|(_, r)| r.as_str().to_owned()),
    });
    Ok(JobOutput {
        result: JobResult::Nonlinear(record),
        detail: Some(Detail::Nonlinear(Box::new(nonlinear_detail(
            analysis, linear_kmh,
        )))),
        stats,
    })
}

/// The contract's word for the method that gave a nonlinear critical speed.
fn method_record(method: CriticalMethod) -> NonlinearMethod {
    match method {
        CriticalMethod::PathFollowing => NonlinearMethod::PathFollowing,
        CriticalMethod::Shooting => NonlinearMethod::Shooting,
        CriticalMethod::CrossCheck => NonlinearMethod::CrossCheck,
        CriticalMethod::Hopf => NonlinearMethod::Hopf,
    }
}

/// A derailment event in the contract's type (the same fields, SI).
fn derailment_record(d: &hunting_dynamics::nonlinear::DerailmentEvent) -> DerailmentRecord {
    DerailmentRecord {
        criterion: d.criterion.clone(),
        detail: d.detail.clone(),
        parameter: d.parameter,
        time: d.time,
    }
}

/// Path following's outcome in the contract's type (the same fields, SI).
fn branch_outcome(o: &Outcome) -> BranchOutcome {
    match o {
        Outcome::Critical {
            parameter,
            bracket,
            amplitude,
            frequency,
            by_trend,
        } => BranchOutcome::Critical {
            amplitude: *amplitude,
            bracket: *bracket,
            by_trend: *by_trend,
            frequency: *frequency,
            parameter: *parameter,
        },
        Outcome::NoLimitCycle { start_parameter } => BranchOutcome::NoLimitCycle {
            start_parameter: *start_parameter,
        },
        Outcome::CycleBelowRange { lowest_parameter } => BranchOutcome::CycleBelowRange {
            lowest_parameter: *lowest_parameter,
        },
        Outcome::Failed { parameter, error } => BranchOutcome::Failed {
            error: error.clone(),
            parameter: *parameter,
        },
    }
}

/// A cross-check in km/h and mm.
fn cross_check_record(c: &CrossCheck) -> CrossCheckRecord {
    let run = |r: &DynCheckRun| CheckRun {
        speed_kmh: r.parameter / KMH,
        first_amplitude_mm: r.first_amplitude * 1e3,
        last_amplitude_mm: r.last_amplitude * 1e3,
        oscillating: r.oscillating,
        derailment: r.derailment.as_ref().map(derailment_record),
    };
    CrossCheckRecord {
        above: run(&c.above),
        below: run(&c.below),
        agrees: c.agrees,
    }
}

/// The search in brief: the start speeds, the runs by what they ended on, and each branch's
/// start and fold.
fn search_summary(search: &SearchResult) -> SearchSummary {
    let count = |f: &dyn Fn(&DynAttractorKind) -> bool| {
        search.attractors.iter().filter(|a| f(&a.kind)).count()
    };
    SearchSummary {
        start_speeds_kmh: search.start_parameters.iter().map(|v| v / KMH).collect(),
        runs: search.attractors.len(),
        cycles: count(&|k| matches!(k, DynAttractorKind::Cycle)),
        decayed: count(&|k| matches!(k, DynAttractorKind::Decayed)),
        derailed: count(&|k| matches!(k, DynAttractorKind::Derailed(_))),
        failed: count(&|k| matches!(k, DynAttractorKind::Failed(_))),
        branches: search
            .branches
            .iter()
            .map(|b| {
                let a = &search.attractors[b.attractor];
                let lowest = b.path.lowest_cycle();
                SearchBranch {
                    pattern: a.pattern.clone(),
                    start_kmh: a.parameter / KMH,
                    start_amplitude_mm: a.start_amplitude * 1e3,
                    cycle_amplitude_mm: a.amplitude * 1e3,
                    fold_kmh: b.fold().map(|f| f / KMH),
                    joins: b.joins,
                    outcome: branch_outcome(&b.path.outcome),
                    amplitude_at_fold_mm: lowest
                        .and_then(|p| p.amplitudes.first())
                        .map(|v| v * 1e3),
                    flange_contact: lowest.map(|p| p.flange_contact),
                }
            })
            .collect(),
        adopted: search.adopted,
    }
}

/// The bifurcation diagram (seed Fig. 3) as the report reads it: the path-following runs,
/// every branch and run of the search, and the shooting branch when there is one.
pub fn nonlinear_detail(analysis: &NonlinearAnalysis, linear_kmh: Option<f64>) -> NonlinearDetail {
    let r = &analysis.path;
    let named = |amplitudes: &[f64]| {
        r.observables
            .iter()
            .cloned()
            .zip(amplitudes.iter().copied())
            .collect()
    };
    let point = |p: &BranchPoint| BifurcationPoint {
        speed_kmh: p.parameter / KMH,
        amplitudes_m: named(&p.amplitudes),
        frequency_hz: p.frequency,
        flange_contact: p.flange_contact,
        state: match p.state {
            MotionState::LimitCycle => BranchState::LimitCycle,
            MotionState::Decayed => BranchState::Decayed,
        },
        decided_by_trend: p.decided_by_trend,
        simulated_time_s: Some(p.stats.simulated_time),
    };
    let mut detail = NonlinearDetail {
        bifurcation: r.bifurcation.iter().map(point).collect(),
        linear_critical_speed_kmh: linear_kmh,
        branches: Vec::new(),
        attractors: Vec::new(),
        shooting_branch: Vec::new(),
        shooting_fold_kmh: None,
        cycle_forces: Vec::new(),
        cycle_forces_failed: Vec::new(),
    };
    if let Some(search) = &analysis.search {
        detail.branches = search
            .branches
            .iter()
            .enumerate()
            .map(|(i, b)| {
                let a = &search.attractors[b.attractor];
                CycleBranch {
                    index: i,
                    pattern: a.pattern.clone(),
                    start_kmh: a.parameter / KMH,
                    start_amplitude_mm: Some(a.start_amplitude * 1e3),
                    fold_kmh: b.fold().map(|f| f / KMH),
                    joins: b.joins,
                    adopted: search.adopted == Some(i),
                    method: "path_following".into(),
                    points: b.path.bifurcation.iter().map(point).collect(),
                }
            })
            .collect();
        detail.attractors = search
            .attractors
            .iter()
            .map(|a| Attractor {
                speed_kmh: a.parameter / KMH,
                pattern: a.pattern.clone(),
                start_amplitude_mm: Some(a.start_amplitude * 1e3),
                kind: match &a.kind {
                    DynAttractorKind::Cycle => AttractorKind::Cycle,
                    DynAttractorKind::Decayed => AttractorKind::Decayed,
                    DynAttractorKind::Derailed(event) => {
                        AttractorKind::Derailed(derailment_record(event))
                    }
                    DynAttractorKind::Failed(e) => AttractorKind::Failed(e.clone()),
                },
                amplitude_mm: Some(a.amplitude * 1e3),
                frequency_hz: a.frequency,
                flange_contact: a.flange_contact,
                branch: a.branch,
                mirror_of: a.mirror_of,
            })
            .collect();
    }
    if let Some(Ok(refined)) = &analysis.shooting {
        let sh = &refined.result;
        detail.shooting_branch = sh
            .branch
            .iter()
            .map(|o| ShootingOrbit {
                speed_kmh: o.parameter / KMH,
                amplitudes_m: named(&o.amplitudes),
                frequency_hz: Some(1.0 / o.period),
                max_multiplier: Some(o.max_multiplier),
                stable: o.stable,
            })
            .collect();
        detail.shooting_fold_kmh = sh.fold.map(|f| f.parameter / KMH);
    }
    detail
}

/// The stable cycles' safety as the record holds it, km/h and kN.
pub fn cycle_safety(
    s: &hunting_dynamics::assessment::BranchSafety,
) -> hunting_results::CycleSafety {
    let largest = s.largest_sum_y();
    hunting_results::CycleSafety {
        cycles: s.cycles.len(),
        failed: s.failed.len(),
        sum_y_limit_kn: s.sum_y_limit * 1e-3,
        sum_y_exceeded_kmh: s.first_sum_y_exceeded().map(|c| c.forces.speed / KMH),
        max_sum_y_ratio: largest.map(|c| c.forces.sum_y_ratio),
        max_sum_y_ratio_kmh: largest.map(|c| c.forces.speed / KMH),
        frame_exceeded_kmh: s.first_frame_exceeded().map(|c| c.forces.speed / KMH),
        max_frame_ratio: s
            .cycles
            .iter()
            .map(|c| c.forces.frame_ratio)
            .max_by(f64::total_cmp),
    }
}

/// Every assessed cycle's forces for the detail, in km/h, mm and kN.
pub fn cycle_forces_records(
    safety: &hunting_dynamics::assessment::BranchSafety,
) -> Vec<hunting_results::CycleForcesRecord> {
    safety
        .cycles
        .iter()
        .map(|c| {
            let f = &c.forces;
            hunting_results::CycleForcesRecord {
                path: c.path.clone(),
                speed_kmh: f.speed / KMH,
                amplitude_mm: c.amplitude * 1e3,
                frequency_hz: f.frequency,
                sum_y_rms_kn: f.sum_y_rms * 1e-3,
                sum_y_limit_kn: f.sum_y_limit * 1e-3,
                sum_y_ratio: f.sum_y_ratio,
                frame_rms_ms2: f.frame_rms,
                frame_limit_ms2: f.frame_limit,
                frame_ratio: f.frame_ratio,
                max_quotient: f.max_quotient,
                flange_contact: f.flange_contact,
            }
        })
        .collect()
}

/// The equilibrium of `car` at `speed` (m/s) as the record's [`EquilibriumRecord`]: offsets,
/// wheel loads and their unloading against the windless centred car's, local conicities, the
/// wheelsets resting on contact jumps (their loads and Δr Filippov's blend,
/// `Car::equilibrium_contact`), and how it was found; or why there is none (a wheel lift).
pub fn equilibrium_record(car: &Car, speed: f64) -> Result<EquilibriumRecord, DynamicsError> {
    use hunting_dynamics::car::state;
    let (x, info) = car.equilibrium_with_info(speed, None)?;
    let (loads, delta_r) = car.equilibrium_contact(speed, &x, &info)?;
    let q0 = car.static_wheel_loads(speed)?;
    let wheelsets: Vec<WheelsetEquilibrium> = (0..4)
        .map(|i| {
            let y = x[state::wheelset_lateral(i)];
            let unloading = [0, 1].map(|s| (q0[i][s] - loads[i][s]) / q0[i][s]);
            WheelsetEquilibrium {
                lateral_mm: y * 1e3,
                yaw_mrad: x[state::wheelset_yaw(i)] * 1e3,
                loads_kn: [loads[i][0] / 1e3, loads[i][1] / 1e3],
                unloading,
                local_conicity: (y.abs() >= 1e-6).then(|| delta_r[i] / (2.0 * y)),
                on_jump: info
                    .pinned
                    .iter()
                    .find(|p| p.wheelset == i)
                    .map(|p| JumpContact {
                        jump_mm: p.jump * 1e3,
                        share_below: p.share_below,
                    }),
            }
        })
        .collect();
    let max_wheel_unloading = wheelsets
        .iter()
        .flat_map(|w| w.unloading)
        .fold(f64::NEG_INFINITY, f64::max);
    // EN 14067-6: the mean over one running gear's wheels on one side (the windward side of
    // either wind direction).
    let max_bogie_unloading = [0usize, 2]
        .iter()
        .flat_map(|&b| {
            [0, 1].map(|s| 0.5 * (wheelsets[b].unloading[s] + wheelsets[b + 1].unloading[s]))
        })
        .fold(f64::NEG_INFINITY, f64::max);
    Ok(EquilibriumRecord {
        speed_kmh: speed / KMH,
        method: info.method.as_str().to_owned(),
        wheelsets,
        car_body_lateral_mm: x[state::CAR_BODY + state::LATERAL] * 1e3,
        car_body_roll_mrad: x[state::CAR_BODY + state::ROLL] * 1e3,
        max_wheel_unloading,
        max_bogie_unloading,
        unloading_exceeded: max_bogie_unloading >= UNLOADING_LIMIT,
    })
}

#[cfg(test)]
mod tests {
    use hunting_dynamics::nonlinear::{
        BranchEnd, CarShooting, Fold, Multiplier, NonlinearResult, Orbit, RunStats,
        ShootingCandidate, ShootingResult,
    };

    use super::*;

    fn path(by_trend: bool) -> NonlinearResult {
        NonlinearResult {
            outcome: Outcome::Critical {
                parameter: 300.0 * KMH,
                bracket: [299.5 * KMH, 300.5 * KMH],
                amplitude: 1e-3,
                frequency: Some(1.4),
                by_trend,
            },
            observables: vec!["wheelset1.y".into()],
            bifurcation: Vec::new(),
            stats: RunStats::default(),
        }
    }

    fn orbit(speed_kmh: f64, stable: bool) -> Orbit {
        Orbit {
            parameter: speed_kmh * KMH,
            period: 0.8,
            state: Vec::new(),
            amplitudes: vec![1.2e-3],
            trivial_multiplier: Multiplier { re: 1.0, im: 0.0 },
            max_multiplier: if stable { 0.9 } else { 1.1 },
            stable,
            multipliers_computed: true,
            newton_iterations: 2,
            mesh_steps: 200,
        }
    }

    fn shooting(fold_kmh: f64) -> ShootingResult {
        ShootingResult {
            fold: Some(Fold {
                parameter: fold_kmh * KMH,
                amplitude: 1.2e-3,
                lowest_computed: (fold_kmh + 0.01) * KMH,
            }),
            end: BranchEnd::PastFold,
            observables: vec!["wheelset1.y".into()],
            branch: vec![
                orbit(306.0, true),
                orbit(fold_kmh + 0.01, true),
                orbit(fold_kmh + 0.02, false),
            ],
            stats: RunStats::default(),
        }
    }

    fn nonlinear(out: &JobOutput) -> (&NonlinearRecord, &NonlinearDetail) {
        let JobResult::Nonlinear(r) = &out.result else {
            panic!("not a nonlinear result: {:?}", out.result)
        };
        let Some(Detail::Nonlinear(d)) = &out.detail else {
            panic!("no nonlinear detail")
        };
        (r, d)
    }

    fn close(value: Option<f64>, expected: f64) -> bool {
        value.is_some_and(|v| (v - expected).abs() < 1e-9)
    }

    #[test]
    fn a_shooting_fold_is_the_reported_speed_and_path_following_is_kept_beside_it() {
        let analysis = NonlinearAnalysis {
            search: None,
            cross_check: None,
            descents: Vec::new(),
            path: path(true),
            shooting: Some(Ok(CarShooting {
                result: shooting(305.0),
                candidates: vec![ShootingCandidate {
                    start: "hopf".into(),
                    start_parameter: 310.0 * KMH,
                    fold: Some(305.0 * KMH),
                    end: Some(BranchEnd::PastFold),
                    error: None,
                }],
            })),
        };
        assert_eq!(
            analysis.critical().map(|c| c.1),
            Some(CriticalMethod::Shooting)
        );
        let out = nonlinear_output(&analysis, Some(310.0), &NonlinearSettings::default()).unwrap();
        let (r, detail) = nonlinear(&out);
        assert_eq!(r.method, Some(NonlinearMethod::Shooting));
        assert!(close(r.critical_speed_kmh, 305.0), "{r:?}");
        assert!(close(r.path_following_kmh, 300.0), "{r:?}");
        assert_eq!(r.decided_by_trend, Some(true));
        let sh = r.shooting.as_ref().unwrap();
        assert_eq!(sh.points, 3);
        assert_eq!(sh.end, "past_fold");
        assert_eq!(sh.candidates[0].start, "hopf");
        assert!(close(r.frequency_hz, 1.0 / 0.8), "{r:?}");
        let stable: Vec<bool> = detail.shooting_branch.iter().map(|o| o.stable).collect();
        assert_eq!(stable, [true, true, false]);
        assert!(close(detail.shooting_fold_kmh, 305.0));
    }

    #[test]
    fn a_failed_shooting_keeps_path_following_and_records_why() {
        let analysis = NonlinearAnalysis {
            search: None,
            cross_check: None,
            descents: Vec::new(),
            path: path(true),
            shooting: Some(Err("continuation stalled".into())),
        };
        let out = nonlinear_output(&analysis, Some(310.0), &NonlinearSettings::default()).unwrap();
        let (r, detail) = nonlinear(&out);
        assert_eq!(r.method, Some(NonlinearMethod::PathFollowing));
        assert!(close(r.critical_speed_kmh, 300.0), "{r:?}");
        assert_eq!(r.shooting_error.as_deref(), Some("continuation stalled"));
        assert!(detail.shooting_branch.is_empty());
    }

    #[test]
    fn a_cycle_below_the_range_is_an_out_of_range_failure() {
        let mut p = path(false);
        p.outcome = Outcome::CycleBelowRange {
            lowest_parameter: 50.0 * KMH,
        };
        let analysis = NonlinearAnalysis {
            search: None,
            cross_check: None,
            descents: Vec::new(),
            path: p,
            shooting: None,
        };
        let err =
            nonlinear_output(&analysis, Some(310.0), &NonlinearSettings::default()).unwrap_err();
        assert_eq!(err.kind, FailureKind::OutOfRange);
        assert!(err.message.contains("50.0 km/h"), "{err}");
    }

    fn check_run(speed_kmh: f64, oscillating: bool) -> hunting_dynamics::nonlinear::CheckRun {
        hunting_dynamics::nonlinear::CheckRun {
            parameter: speed_kmh * KMH,
            first_amplitude: 0.4e-3,
            last_amplitude: if oscillating { 0.4e-3 } else { 0.1e-3 },
            oscillating,
            derailment: None,
            final_state: Vec::new(),
        }
    }

    /// Path following's fold at 300 km/h decided by trend, shooting from the Hopf point at
    /// 310 km/h supercritical (no fold), and the cross-check at 302 / 298 km/h: `below_keeps`
    /// says whether the run below kept its cycle.
    fn supercritical(below_keeps: bool) -> NonlinearAnalysis {
        let mut result = shooting(305.0);
        result.fold = None;
        result.end = BranchEnd::Supercritical;
        NonlinearAnalysis {
            search: None,
            cross_check: Some(Ok(hunting_dynamics::nonlinear::CrossCheck {
                above: check_run(302.0, false),
                below: check_run(298.0, below_keeps),
                agrees: false,
            })),
            descents: Vec::new(),
            path: path(true),
            shooting: Some(Ok(CarShooting {
                result,
                candidates: vec![ShootingCandidate {
                    start: "hopf".into(),
                    start_parameter: 310.0 * KMH,
                    fold: None,
                    end: Some(BranchEnd::Supercritical),
                    error: None,
                }],
            })),
        }
    }

    #[test]
    fn a_supercritical_hopf_point_is_adopted_where_the_cross_check_only_decays() {
        // The run above path following's fold decayed and shooting from the Hopf point found
        // no fold: the stable cycles begin at the Hopf point (S1002 on 60E1 1:30, 1434 mm).
        let out = nonlinear_output(
            &supercritical(false),
            Some(310.0),
            &NonlinearSettings::default(),
        )
        .unwrap();
        let (r, _) = nonlinear(&out);
        assert_eq!(r.outcome, NonlinearOutcome::Critical);
        assert_eq!(r.method, Some(NonlinearMethod::Hopf));
        assert!(close(r.critical_speed_kmh, 310.0), "{r:?}");
        assert!(
            r.note.as_deref().unwrap().contains("supercritical"),
            "{r:?}"
        );
        assert_eq!(r.unresolved_kmh, None);
        // A run below that kept its cycle is a cycle below the fold: no Hopf answer, the
        // safe side of an unresolved disagreement instead.
        let out = nonlinear_output(
            &supercritical(true),
            Some(310.0),
            &NonlinearSettings::default(),
        )
        .unwrap();
        let (r, _) = nonlinear(&out);
        assert_eq!(r.outcome, NonlinearOutcome::Unresolved);
        assert!(close(r.critical_speed_kmh, 298.0), "{r:?}");
    }

    fn no_cycle_from(start_kmh: f64) -> NonlinearAnalysis {
        let mut p = path(false);
        p.outcome = Outcome::NoLimitCycle {
            start_parameter: start_kmh * KMH,
        };
        NonlinearAnalysis {
            search: None,
            cross_check: None,
            descents: Vec::new(),
            path: p,
            shooting: None,
        }
    }

    #[test]
    fn no_cycle_below_the_hopf_point_is_stable_to_the_search_top_and_above_it_a_failure() {
        // Starts capped at 600 km/h under a linear critical speed of 1000 km/h: the
        // equilibrium is stable there, so no cycle is the search's finding.
        let out = nonlinear_output(
            &no_cycle_from(600.0),
            Some(1000.0),
            &NonlinearSettings::default(),
        )
        .unwrap();
        let (r, _) = nonlinear(&out);
        assert_eq!(r.outcome, NonlinearOutcome::StableToLimit);
        assert_eq!(r.critical_speed_kmh, None);
        assert!(close(r.search_limit_kmh, 600.0), "{r:?}");
        let note = r.note.as_deref().unwrap();
        assert!(
            note.contains("below the linear critical speed 1000.0"),
            "{note}"
        );
        assert!(
            note.contains("the top of the search (nonlinear.max_speed_kmh)"),
            "{note}"
        );
        // Above the Hopf point the equilibrium is unstable: no cycle there is a failure.
        let err = nonlinear_output(
            &no_cycle_from(1050.0),
            Some(1000.0),
            &NonlinearSettings::default(),
        )
        .unwrap_err();
        assert_eq!(err.kind, FailureKind::Solver);
        assert!(
            err.message
                .contains("above the linear critical speed 1000.0"),
            "{err}"
        );
    }
}
