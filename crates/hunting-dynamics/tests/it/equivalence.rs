//! The faster methods of issue 12 against the methods before them, on the same physics:
//! the adaptive linear scan with Illinois refinement and Schur eigenvalues against the
//! fixed 10 km/h scan with bisection; shooting with Broyden-updated chord matrices and
//! multipliers at every 4th orbit against multipliers everywhere and the plain chord.
//! The old values are frozen in `tests/data/equivalence/before-issue-12.jsonl`
//! (`tests/data/README.md` says how they were made). The classified runs' tolerance (rtol
//! 1e-4 now, 1e-6 before) and shooting's subspace builds (`subspace_threshold`; 0 builds
//! Newton's matrix column by column, as before) stay settings, so those comparisons run
//! both live.
//!
//! Tolerances are the equivalence targets: 0.1 km/h for the linear critical speed
//! (the search tolerance of both methods: each brackets the crossing to 0.1 km/h) and
//! 0.5 km/h for the fold (both solve the same shooting equations to the same Newton
//! tolerance; they differ in the continuation points, hence in the quadratic that locates
//! the fold between them).

use hunting_dynamics::nonlinear::{
    CarSystem, CriticalSpeedSettings, IntegratorSettings, NonlinearAnalysis, NonlinearSettings,
    ShootingSettings, critical_speed, fold_from_hopf,
};
use hunting_dynamics::{Aerodynamics, Car, LinearSettings, VehicleParams, linear_critical_speed};
use serde::Deserialize;

#[derive(Debug, Deserialize)]
struct Frozen {
    case: u32,
    situation: String,
    linear_critical_speed_kmh: f64,
    hopf_fold_kmh: Option<f64>,
}

const NAMES: [&str; 8] = [
    "lateral_damper.damping",
    "lateral_damper.series_stiffness",
    "primary.lateral_stiffness",
    "primary.longitudinal_stiffness",
    "secondary.horizontal_stiffness",
    "secondary.vertical_stiffness",
    "yaw_damper.damping",
    "yaw_damper.series_stiffness",
];

/// The factor values of cases 1, 25 and 49 of `designs/l49.json`: levels 1, 4 and 7 of the
/// first seven factors, and level 1 of the eighth (secondary vertical stiffness) in all three
/// (seed Table 2, rows 1, 25 and 49); the example `equivalence_data` uses the same.
fn car(case: u32, situation: &str) -> Car {
    let values: [f64; 8] = match case {
        1 => [
            96432.0, 28126000.0, 4501800.0, 11234000.0, 130954.0, 812456.0, 200900.0, 7232400.0,
        ],
        25 => [
            117600.0, 34300000.0, 5490000.0, 13700000.0, 159700.0, 812456.0, 245000.0, 8820000.0,
        ],
        49 => [
            138768.0, 40474000.0, 6478200.0, 16166000.0, 188446.0, 812456.0, 289100.0, 10407600.0,
        ],
        other => panic!("no case {other} in the frozen data"),
    };
    let mut p = VehicleParams::crh2_default();
    for (name, value) in NAMES.iter().zip(values) {
        p.set(name, value).expect("a registry parameter");
    }
    let aero = match situation {
        "A" => Aerodynamics::None,
        "B" => Aerodynamics::crosswind(5.4),
        "C" => Aerodynamics::crosswind(10.7),
        other => panic!("no situation {other}"),
    };
    Car::new(&p, aero).expect("car")
}

fn frozen() -> Vec<Frozen> {
    let path = crate::data("equivalence/before-issue-12.jsonl");
    let text = std::fs::read_to_string(&path).expect("frozen data");
    text.lines()
        .map(|l| serde_json::from_str(l).expect("a frozen record"))
        .collect()
}

#[test]
fn the_adaptive_linear_scan_gives_the_old_critical_speeds() {
    let records = frozen();
    assert_eq!(records.len(), 9);
    for r in &records {
        let car = car(r.case, &r.situation);
        let result = linear_critical_speed(&car, &LinearSettings::default()).expect("linear");
        let vc = result.outcome.critical_speed().expect("a crossing") * 3.6;
        assert!(
            (vc - r.linear_critical_speed_kmh).abs() < 0.1,
            "case {} {}: {vc:.4} km/h now, {:.4} before",
            r.case,
            r.situation,
            r.linear_critical_speed_kmh
        );
        // The old scan took 156 points and 7 bisections; the adaptive one must do fewer.
        assert!(
            result.stats.scan_points + result.stats.refinement_points < 100,
            "{:?}",
            result.stats
        );
    }
}

fn check_fold(case: u32, situation: &str) {
    let r = frozen()
        .into_iter()
        .find(|r| r.case == case && r.situation == situation)
        .expect("a frozen record");
    let car = car(case, situation);
    let vc = r.linear_critical_speed_kmh / 3.6;
    let system = CarSystem::new(&car);
    let result = fold_from_hopf(&system, vc, 1e-4, &ShootingSettings::default()).expect("shooting");
    match (result.fold, r.hopf_fold_kmh) {
        (Some(fold), Some(old)) => {
            let now = fold.parameter * 3.6;
            assert!(
                (now - old).abs() < 0.5,
                "case {case} {situation}: fold {now:.3} km/h now, {old:.3} before"
            );
        }
        (None, None) => {}
        (now, old) => panic!("case {case} {situation}: fold {now:?} now, {old:?} before"),
    }
}

#[test]
fn shooting_gives_the_old_fold_in_situation_a() {
    check_fold(25, "A");
}

#[test]
fn shooting_gives_the_old_fold_in_situation_c() {
    check_fold(25, "C");
}

#[test]
fn a_supercritical_hopf_point_stays_supercritical() {
    check_fold(1, "B");
}

#[test]
#[ignore = "≈ 15 s: the remaining four folds of the frozen data"]
fn shooting_gives_the_old_folds_of_the_other_cases() {
    for (case, situation) in [
        (1, "A"),
        (1, "C"),
        (25, "B"),
        (49, "A"),
        (49, "B"),
        (49, "C"),
    ] {
        check_fold(case, situation);
    }
}

/// The cases of the ignored tests: the frozen ones but case 25 in situation B, which the
/// tests that always run take.
const OTHER_CASES: [(u32, &str); 8] = [
    (1, "A"),
    (1, "B"),
    (1, "C"),
    (25, "A"),
    (25, "C"),
    (49, "A"),
    (49, "B"),
    (49, "C"),
];

/// The whole nonlinear analysis (search, shooting, cross-check) with the classified runs at
/// their old tolerance, rtol 1e-6, and at today's default, rtol 1e-4
/// (`IntegratorSettings::classification`).
fn both_tolerances(case: u32, situation: &str) -> (NonlinearAnalysis, NonlinearAnalysis) {
    let car = car(case, situation);
    let vc = linear_critical_speed(&car, &LinearSettings::default())
        .expect("linear")
        .outcome
        .critical_speed();
    let new = CriticalSpeedSettings::default();
    let old = CriticalSpeedSettings {
        nonlinear: NonlinearSettings {
            integrator: IntegratorSettings::default(),
            ..new.nonlinear.clone()
        },
        ..new.clone()
    };
    assert_eq!(old.nonlinear.integrator.rtol, 1e-6);
    assert_eq!(new.nonlinear.integrator.rtol, 1e-4);
    let run = |s: &CriticalSpeedSettings| critical_speed(&car, vc, s).expect("nonlinear analysis");
    (run(&old), run(&new))
}

/// Same method, same adopted branch (start pattern and flange contact), the same runs'
/// outcomes, and the critical speed within the 0.5 km/h.
fn check_tolerance(case: u32, situation: &str) {
    let (old, new) = both_tolerances(case, situation);
    let (v_old, m_old) = old.critical().expect("a critical speed before");
    let (v_new, m_new) = new.critical().expect("a critical speed now");
    let what = format!(
        "case {case} {situation}: {:.3} km/h ({m_new:?}) now, {:.3} km/h ({m_old:?}) before",
        v_new * 3.6,
        v_old * 3.6
    );
    assert_eq!(m_old, m_new, "{what}");
    assert!((v_new - v_old).abs() * 3.6 < 0.5, "{what}");
    let (s_old, s_new) = (old.search.expect("search"), new.search.expect("search"));
    let adopted = |s: &hunting_dynamics::nonlinear::SearchResult| {
        let b = &s.branches[s.adopted.expect("an adopted branch")];
        let a = &s.attractors[b.attractor];
        (
            a.pattern.clone(),
            a.parameter,
            a.start_amplitude,
            a.flange_contact,
        )
    };
    assert_eq!(adopted(&s_old), adopted(&s_new), "{what}");
    let kinds = |s: &hunting_dynamics::nonlinear::SearchResult| {
        s.attractors
            .iter()
            .map(|a| std::mem::discriminant(&a.kind))
            .collect::<Vec<_>>()
    };
    assert_eq!(kinds(&s_old), kinds(&s_new), "{what}");
    eprintln!(
        "{what}; search rhs {} before, {} now",
        s_old.stats.rhs_evaluations, s_new.stats.rhs_evaluations
    );
}

#[test]
fn the_looser_run_tolerance_gives_the_old_critical_speed_in_situation_b() {
    check_tolerance(25, "B");
}

#[test]
#[ignore = "≈ a minute: eight more nonlinear analyses, twice each"]
fn the_looser_run_tolerance_gives_the_old_critical_speeds_of_the_other_cases() {
    for (case, situation) in OTHER_CASES {
        check_tolerance(case, situation);
    }
}

/// Shooting from the Hopf point with Newton's matrix on the dominant subspace (today's
/// default, shooting docs "Subspace builds") and column by column (`subspace_threshold` 0,
/// the method before): both live. The same end, the same changes of stability along the
/// branch within 0.5 km/h, the fold within the 0.5 km/h (both solve the same
/// shooting equations to the same Newton tolerance; measured on the default car within
/// 2e-4 km/h), and fewer rhs evaluations.
fn check_subspace(case: u32, situation: &str) {
    let car = car(case, situation);
    let vc = linear_critical_speed(&car, &LinearSettings::default())
        .expect("linear")
        .outcome
        .critical_speed()
        .expect("a crossing");
    let system = CarSystem::new(&car);
    let new = ShootingSettings::default();
    assert!(new.subspace_threshold > 0.0);
    let old = ShootingSettings {
        subspace_threshold: 0.0,
        ..new.clone()
    };
    let run = |s: &ShootingSettings| fold_from_hopf(&system, vc, 1e-4, s).expect("shooting");
    let (old, new) = (run(&old), run(&new));
    let what = format!(
        "case {case} {situation}: fold {:?} km/h now, {:?} before; {} points now, {} before; \
         rhs {} now, {} before",
        new.fold.as_ref().map(|f| f.parameter * 3.6),
        old.fold.as_ref().map(|f| f.parameter * 3.6),
        new.branch.len(),
        old.branch.len(),
        new.stats.rhs_evaluations,
        old.stats.rhs_evaluations
    );
    eprintln!("{what}");
    assert_eq!(new.end, old.end, "{what}");
    match (&new.fold, &old.fold) {
        (Some(a), Some(b)) => assert!((a.parameter - b.parameter).abs() * 3.6 < 0.5, "{what}"),
        (None, None) => {}
        _ => panic!("{what}"),
    }
    // The changes of stability along the branch: where (km/h, between the two orbits) and
    // which way; the continuations may take other points (other Newton iteration counts,
    // other step sizes), so the changes are compared, not the points.
    let changes = |r: &hunting_dynamics::nonlinear::ShootingResult| {
        r.branch
            .windows(2)
            .filter(|w| w[0].stable != w[1].stable)
            .map(|w| ((w[0].parameter + w[1].parameter) / 2.0 * 3.6, w[1].stable))
            .collect::<Vec<_>>()
    };
    let (c_new, c_old) = (changes(&new), changes(&old));
    assert_eq!(
        c_new.len(),
        c_old.len(),
        "{what}: {c_new:?} against {c_old:?}"
    );
    for ((v_new, s_new), (v_old, s_old)) in c_new.iter().zip(&c_old) {
        assert_eq!(s_new, s_old, "{what}: {c_new:?} against {c_old:?}");
        assert!(
            (v_new - v_old).abs() < 0.5,
            "{what}: {c_new:?} against {c_old:?}"
        );
    }
    assert!(
        new.stats.rhs_evaluations < old.stats.rhs_evaluations,
        "{what}"
    );
}

#[test]
fn subspace_builds_give_the_column_by_column_fold_in_situation_b() {
    check_subspace(25, "B");
}

#[test]
#[ignore = "≈ 20 s: eight more continuations from the Hopf point, twice each"]
fn subspace_builds_give_the_column_by_column_folds_of_the_other_cases() {
    for (case, situation) in OTHER_CASES {
        check_subspace(case, situation);
    }
}
