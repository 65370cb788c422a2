//! Test fixture: writes a results directory in the `docs/results-format.md` format from a known
//! additive model on an L49(7^8) orthogonal array, so the analyses can be checked exactly.

use std::path::Path;

use serde_json::{Value, json};

/// Situations of the fixture, as in the seed: A no aerodynamic load, B and C crosswinds.
pub const SITUATIONS: [&str; 3] = ["A", "B", "C"];
pub const ANALYSES: [&str; 2] = ["linear", "nonlinear"];
pub const N_FACTORS: usize = 8;
pub const N_LEVELS: usize = 7;

/// Failures injected by [`Fixture::with_failures`].
pub const FAILED_LINEAR_C_CASE: usize = 17;
pub const MISSING_NONLINEAR_B_CASE: usize = 5;
pub const LIMIT_NONLINEAR_C_CASE: usize = 30;
/// This job first fails, then a later record for the same job id succeeds (supersedes it).
pub const SUPERSEDED_LINEAR_A_CASE: usize = 3;
pub const SEARCH_LIMIT_KMH: f64 = 1500.0;
/// Situation C's nonlinear speeds are "refined by shooting", `SHOOTING_DELTA_KMH` above
/// path following's, except this case, where shooting "failed" (with failures injected).
pub const SHOOTING_FAILED_C_CASE: usize = 12;
pub const SHOOTING_DELTA_KMH: f64 = 2.0;
/// The case whose nonlinear details (every situation) carry the multi-start search's
/// `branches` and `attractors`; the other cases' details are in the older format without.
pub const BRANCHES_CASE: usize = 1;
/// How far above the adopted fold (the critical speed) the other branch folds.
pub const OTHER_FOLD_ABOVE_KMH: f64 = 80.0;

/// The L49(7^8) array from GF(7): run (i, j) has levels i, j, i + k·j (k = 1..6), mod 7,
/// 1-based. Every pair of columns shows each of the 49 level pairs exactly once.
pub fn l49() -> Vec<[usize; N_FACTORS]> {
    let mut runs = Vec::new();
    for i in 0..7 {
        for j in 0..7 {
            let mut row = [0; N_FACTORS];
            row[0] = i + 1;
            row[1] = j + 1;
            for k in 1..=6 {
                row[k + 1] = (i + k * j) % 7 + 1;
            }
            runs.push(row);
        }
    }
    runs
}

/// Grand mean μ of each response in km/h (`analysis`, `situation`).
pub fn grand_mean(analysis: usize, situation: usize) -> f64 {
    [[520.0, 470.0, 430.0], [400.0, 405.0, 350.0]][analysis][situation]
}

/// Effect amplitude of each factor (km/h per unit of the shape) per response. The linear
/// responses share a ranking led by factor 4 (as the seed's Fig. 5); the nonlinear ones are
/// led by factor 6 and situation B promotes factor 7 (as the seed's Fig. 10 describes).
fn amplitude(analysis: usize, situation: usize, factor: usize) -> f64 {
    let linear = [8.0, 1.0, 0.5, 15.0, 0.7, 6.0, 0.3, 0.9];
    let nonlinear = [
        [7.0, 1.0, 0.5, 5.0, 0.6, 12.0, 0.4, 0.8],
        [7.0, 1.0, 0.5, 5.0, 0.6, 14.0, 9.0, 0.8],
        [6.0, 1.0, 0.5, 4.5, 0.6, 10.0, 0.4, 0.8],
    ];
    match analysis {
        0 => linear[factor] * [1.0, 0.8, 0.6][situation],
        _ => nonlinear[situation][factor],
    }
}

/// Zero-sum shape of each factor over its levels: a permutation of −3..3.
fn shape(factor: usize, level: usize) -> f64 {
    let m = [1, 2, 3, 4, 5, 6, 1, 2][factor];
    ((m * level + factor) % 7) as f64 - 3.0
}

/// The additive effect e_f(level) in km/h (Σ over levels = 0).
pub fn effect(analysis: usize, situation: usize, factor: usize, level: usize) -> f64 {
    amplitude(analysis, situation, factor) * shape(factor, level)
}

/// The model response y = μ + Σ_f e_f(level_f) in km/h.
pub fn model(analysis: usize, situation: usize, levels: &[usize; N_FACTORS]) -> f64 {
    grand_mean(analysis, situation)
        + (0..N_FACTORS)
            .map(|f| effect(analysis, situation, f, levels[f]))
            .sum::<f64>()
}

/// The critical speeds of one response as [`Fixture::with_failures`] writes them, from the
/// model and the injected failures: `(case, speed)` of the runs with a number.
pub fn speeds_with_failures(analysis: usize, situation: usize) -> Vec<(usize, f64)> {
    let skipped = [
        (0, 2, FAILED_LINEAR_C_CASE),
        (1, 1, MISSING_NONLINEAR_B_CASE),
        (1, 2, LIMIT_NONLINEAR_C_CASE),
    ];
    l49()
        .iter()
        .enumerate()
        .map(|(i, r)| (i + 1, model(analysis, situation, r)))
        .filter(|(case, _)| !skipped.contains(&(analysis, situation, *case)))
        .collect()
}

/// What the fixture writes.
#[derive(Debug, Clone, Copy)]
pub struct Fixture {
    /// Inject the failed, missing, stable-to-limit and superseded jobs.
    pub failures: bool,
    /// Write `manifest.json` and `vehicle.json`.
    pub manifest: bool,
}

impl Fixture {
    pub fn complete() -> Self {
        Fixture {
            failures: false,
            manifest: true,
        }
    }
    pub fn with_failures() -> Self {
        Fixture {
            failures: true,
            manifest: true,
        }
    }

    /// Writes the results directory `dir` (design name `fixture`).
    pub fn write(&self, dir: &Path) {
        std::fs::create_dir_all(dir.join("detail")).unwrap();
        let runs = l49();
        let factors: Vec<Value> = (0..N_FACTORS)
            .map(|f| {
                json!({
                    "name": format!("factor_{}", f + 1),
                    "label": format!("Suspension parameter {}", f + 1),
                    "parameter": format!("test.parameter_{}", f + 1),
                    "unit": "N/m",
                    "column": f + 1,
                    "levels": (1..=N_LEVELS).map(|l| 1.0e6 * l as f64).collect::<Vec<_>>(),
                })
            })
            .collect();
        let cases: Vec<Value> = runs
            .iter()
            .enumerate()
            .map(|(i, r)| json!({ "case": i + 1, "levels": r.to_vec() }))
            .collect();
        let design = json!({
            "name": "fixture",
            "title": "Fixture: additive model on L49(7^8)",
            "array": { "name": "L49(7^8)", "runs": 49, "columns": [7,7,7,7,7,7,7,7] },
            "factors": factors,
            "cases": cases,
            "situations": [
                { "name": "A", "label": "no aerodynamic load", "crosswind_ms": null },
                { "name": "B", "label": "crosswind 5.4 m/s", "crosswind_ms": 5.4 },
                { "name": "C", "label": "crosswind 10.7 m/s", "crosswind_ms": 10.7 },
            ],
            "analyses": ["linear", "nonlinear"],
            "solver": { "speed_step_kmh": 5.0, "tolerance": 1e-8 },
            "threads": 2,
        });
        write_json(&dir.join("design.resolved.json"), &design);

        let mut lines = Vec::new();
        for (ci, r) in runs.iter().enumerate() {
            let case = ci + 1;
            for (si, s) in SITUATIONS.iter().enumerate() {
                for (ai, a) in ANALYSES.iter().enumerate() {
                    let job_id = format!("c{case:02}-{s}-{a}");
                    let y = model(ai, si, r);
                    if self.failures {
                        if (ai, si, case) == (1, 1, MISSING_NONLINEAR_B_CASE) {
                            continue;
                        }
                        if (ai, si, case) == (0, 2, FAILED_LINEAR_C_CASE) {
                            lines.push(job(
                                &job_id,
                                case,
                                s,
                                a,
                                r,
                                None,
                                Some("NewtonDiverged at 512 km/h"),
                            ));
                            continue;
                        }
                        if (ai, si, case) == (1, 2, LIMIT_NONLINEAR_C_CASE) {
                            lines.push(job(&job_id, case, s, a, r, Some(None), None));
                            continue;
                        }
                        if (ai, si, case) == (0, 0, SUPERSEDED_LINEAR_A_CASE) {
                            lines.push(job(&job_id, case, s, a, r, None, Some("interrupted")));
                        }
                    }
                    let mut line = job(&job_id, case, s, a, r, Some(Some(y)), None);
                    if (ai, si) == (1, 2) {
                        let mut v: Value = serde_json::from_str(&line).unwrap();
                        let result = &mut v["result"];
                        result["decided_by_trend"] = json!(true);
                        if self.failures && case == SHOOTING_FAILED_C_CASE {
                            result["method"] = json!("path_following");
                            result["path_following_kmh"] = json!(y);
                            result["shooting_error"] =
                                json!("shooting start is not a stable periodic orbit");
                        } else {
                            result["method"] = json!("shooting");
                            result["path_following_kmh"] = json!(y - SHOOTING_DELTA_KMH);
                        }
                        line = v.to_string();
                    }
                    lines.push(line);
                    if ai == 0 && case == 1 {
                        write_json(
                            &dir.join("detail").join(format!("{job_id}.json")),
                            &linear_detail(y, si),
                        );
                    }
                    if ai == 1 {
                        let vc = model(0, si, r);
                        let mut detail = nonlinear_detail(y, vc);
                        if si == 2 {
                            detail["shooting_branch"] = shooting_branch(y);
                            detail["shooting_fold_kmh"] = json!(y);
                        }
                        if case == BRANCHES_CASE {
                            detail["branches"] = branches(y);
                            detail["attractors"] = attractors(y);
                        }
                        write_json(&dir.join("detail").join(format!("{job_id}.json")), &detail);
                    }
                }
            }
        }
        let text: String = lines.iter().map(|l| format!("{l}\n")).collect();
        std::fs::write(dir.join("jobs.jsonl"), text).unwrap();

        if self.manifest {
            write_json(
                &dir.join("manifest.json"),
                &json!({
                    "program": "hunting",
                    "version": "0.1.0 (fixture)",
                    "design": "fixture",
                    "started_at": "2026-12-14T10:00:00Z",
                    "finished_at": "2026-12-14T10:42:07Z",
                    "threads": 2,
                    "jobs": { "total": 294, "ok": 291, "failed": 1, "skipped": 0 },
                }),
            );
            write_json(
                &dir.join("vehicle.json"),
                &json!([
                    { "name": "car body mass", "value": 32000.0, "unit": "kg", "source": "seed Table 3 (estimate)" },
                    { "name": "wheel radius", "value": 0.43, "unit": "m", "source": "shared/reference/vehicle.md" },
                ]),
            );
        }
    }
}

fn job(
    job_id: &str,
    case: usize,
    situation: &str,
    analysis: &str,
    levels: &[usize; N_FACTORS],
    result: Option<Option<f64>>,
    error: Option<&str>,
) -> String {
    let result = result.map(|speed| match speed {
        Some(v) => json!({ "critical_speed_kmh": v, "outcome": "critical", "search_limit_kmh": SEARCH_LIMIT_KMH, "frequency_hz": 6.1 }),
        None => json!({ "critical_speed_kmh": null, "outcome": "stable_to_limit", "search_limit_kmh": SEARCH_LIMIT_KMH }),
    });
    let status = if error.is_some() { "failed" } else { "ok" };
    json!({
        "job_id": job_id, "case": case, "situation": situation, "analysis": analysis,
        "levels": levels.to_vec(), "values": {}, "input_hash": "0",
        "status": status, "result": result, "error": error,
        "stats": {}, "wall_time_s": 0.5, "finished_at": "2026-12-14T10:01:00Z",
    })
    .to_string()
}

/// A linear detail file whose hunting eigenvalue crosses Re = 0 at `vc` km/h.
fn linear_detail(vc: f64, situation: usize) -> Value {
    let speeds: Vec<f64> = (0..=24).map(|k| 100.0 + 25.0 * k as f64).collect();
    // Estimate for a plausible picture: damping grows linearly with speed through zero at vc,
    // frequency 5–7 Hz shifted a little by the situation.
    let hunting: Vec<[f64; 2]> = speeds
        .iter()
        .map(|v| {
            [
                2.0 * (v - vc) / vc,
                2.0 * std::f64::consts::PI * (5.0 + 0.003 * v + 0.2 * situation as f64),
            ]
        })
        .collect();
    let eigen: Vec<Vec<[f64; 2]>> = hunting
        .iter()
        .map(|h| vec![*h, [-3.0, 10.0], [-3.0, -10.0], [h[0], -h[1]]])
        .collect();
    json!({
        "root_locus": { "speeds_kmh": speeds, "eigenvalues": eigen },
        "max_real_part": { "speeds_kmh": speeds, "values": hunting.iter().map(|h| h[0]).collect::<Vec<_>>() },
        "hunting": hunting,
    })
}

/// A subcritical bifurcation: decayed below `vn`, limit cycles from `vn` upwards.
fn nonlinear_detail(vn: f64, vc: f64) -> Value {
    let points: Vec<Value> = (0..=20)
        .map(|k| {
            let v = vn - 50.0 + 10.0 * k as f64;
            let cycle = v >= vn;
            let amp = if cycle {
                0.004 + 0.002 * (v - vn) / 100.0
            } else {
                0.0
            };
            json!({
                "speed_kmh": v,
                "amplitudes_m": { "wheelset_1": amp, "bogie_1": 0.6 * amp, "car_body": 0.1 * amp },
                "frequency_hz": 6.0, "flange_contact": amp > 0.007,
                "state": if cycle { "limit_cycle" } else { "decayed" },
            })
        })
        .collect();
    json!({ "bifurcation": points, "linear_critical_speed_kmh": vc })
}

/// One run of a path-following branch (amplitude in m, 0 for a decayed run).
fn run(v: f64, amp: f64, by_trend: bool) -> Value {
    json!({
        "speed_kmh": v,
        "amplitudes_m": { "wheelset_1": amp, "bogie_1": 0.6 * amp, "car_body": 0.1 * amp },
        "frequency_hz": if amp > 0.0 { Some(6.0) } else { None },
        "flange_contact": amp > 0.007,
        "state": if amp > 0.0 { "limit_cycle" } else { "decayed" },
        "decided_by_trend": by_trend,
    })
}

/// The multi-start search's branches for a case whose critical speed is `vn`: branch 0 folds
/// [`OTHER_FOLD_ABOVE_KMH`] above `vn`; branch 1, adopted, folds at `vn` (its run just below
/// the fold was decided by trend); branch 2 started lower on branch 1's cycle and joins it.
fn branches(vn: f64) -> Value {
    let high = vn + OTHER_FOLD_ABOVE_KMH;
    let follow = |from: f64, to: f64, amp0: f64| -> Vec<Value> {
        let n = ((from - to) / 10.0).round() as usize;
        (0..=n)
            .map(|k| {
                let v = from - 10.0 * k as f64;
                run(v, amp0 + 0.002 * (v - to) / 100.0, false)
            })
            .collect()
    };
    let mut b0 = follow(vn + 150.0, high, 0.006);
    b0.push(run(high - 10.0, 0.0, false));
    let mut b1 = follow(vn + 150.0, vn, 0.004);
    b1.push(run(vn - 5.0, 0.0038, true));
    b1.push(run(vn - 10.0, 0.0, false));
    let b2 = follow(vn + 40.0, vn + 30.0, 0.004);
    let branch = |index: usize,
                  pattern: &str,
                  fold: Option<f64>,
                  joins: Option<usize>,
                  points: Vec<Value>| {
        json!({
            "index": index, "pattern": pattern,
            "start_kmh": points[0]["speed_kmh"], "start_amplitude_mm": 2.5,
            "fold_kmh": fold, "joins": joins, "adopted": fold == Some(vn),
            "method": "path_following", "points": points,
        })
    };
    json!([
        branch(0, "in_phase+", Some(high), None, b0),
        branch(1, "anti_phase+", Some(vn), None, b1),
        branch(2, "in_phase-", None, Some(1), b2),
    ])
}

/// The brute-force runs behind [`branches`], one of every kind the runner writes.
fn attractors(vn: f64) -> Value {
    let a = |v: f64, pattern: &str, kind: Value, amp_mm: f64, branch: Option<usize>| {
        json!({
            "speed_kmh": v, "pattern": pattern, "start_amplitude_mm": 2.5, "kind": kind,
            "amplitude_mm": amp_mm, "frequency_hz": if amp_mm > 0.0 { Some(6.0) } else { None },
            "flange_contact": false, "branch": branch,
        })
    };
    json!([
        a(vn + 150.0, "in_phase+", json!("cycle"), 9.0, Some(0)),
        a(vn + 150.0, "anti_phase+", json!("cycle"), 7.0, Some(1)),
        a(vn + 40.0, "in_phase-", json!("cycle"), 4.8, Some(2)),
        a(vn + 40.0, "anti_phase-", json!("decayed"), 0.0, None),
        a(
            vn + 150.0,
            "in_phase+",
            json!({ "derailed": { "criterion": "nadal", "detail": "Y/Q past the limit", "parameter": 125.0, "time": 1.5 } }),
            0.0,
            None
        ),
        a(
            vn + 150.0,
            "anti_phase-",
            json!({ "failed": "step size too small at t = 2.1 s" }),
            0.0,
            None
        ),
    ])
}

/// A shooting branch folding at `vn`: stable cycles above, then past the fold unstable ones
/// shrinking back up in speed (continuation order).
fn shooting_branch(vn: f64) -> Value {
    let orbit = |v: f64, amp: f64, stable: bool| {
        json!({ "speed_kmh": v, "amplitudes_m": { "wheelset_1": amp }, "frequency_hz": 6.0,
                "max_multiplier": if stable { 0.9 } else { 1.1 }, "stable": stable })
    };
    json!([
        orbit(vn + 30.0, 0.0046, true),
        orbit(vn + 5.0, 0.0041, true),
        orbit(vn, 0.0035, true),
        orbit(vn + 4.0, 0.0028, false),
        orbit(vn + 12.0, 0.0020, false),
    ])
}

fn write_json(path: &Path, v: &Value) {
    std::fs::write(path, serde_json::to_string_pretty(v).unwrap()).unwrap();
}
