//! The default car's nonlinear critical speed as the product computes it
//! (`nonlinear::critical_speed`: the multi-start search, shooting and
//! continuation where path following needed the trend rule, the cross-check),
//! held two-sided against time integration in situations A, B and C, with the
//! tolerance each method's own resolution gives; and the shooting fold's
//! convergence in the integrator tolerance and the difference step.
//!
//! The tolerances (issue 32):
//! - shooting's fold is the vertex of the quadratic through the three orbits
//!   around it (`continuation::locate_fold`); a cycle was computed at
//!   `lowest_computed`, so the true fold lies in [vertex, lowest_computed] up
//!   to the integration and difference errors, which the convergence test
//!   below bounds by [`CONVERGED`]: the fold's resolution is
//!   `lowest_computed − vertex + CONVERGED` ([`shooting_resolution`]);
//! - path following's bracket is [decayed, kept] of width `resolution` (1 km/h):
//!   a run that settled by the amplitude criterion (not by the end-of-time trend
//!   rule) is either a decay, which cannot happen where the stable cycle exists
//!   and the start lies in its basin (the start is the cycle one bracket width
//!   above), or a cycle, which cannot exist below the fold. So every settled
//!   decay lies below V_n + resolution + the shooting resolution, and every
//!   settled cycle above V_n − the same;
//! - the cross-check integrates 30 s at V_n ± 2 km/h (`cross_check_offset`) from
//!   the adopted cycle: sustained above and decaying below brackets the fold in
//!   time integration to ± that offset.
//!
//! Runs the trend rule decided are not bounded here: near the Hopf point a
//! transient outlasts `max_time`, and the trend rule may keep a slow transient
//! below the fold (measured on 4c5c306 in C: path following by trend 348.76 km/h,
//! the shooting fold 351.49 km/h, the cross-check decaying at 349.49 km/h). That
//! is why the product refines every trend-decided fold by shooting and checks
//! it by the cross-check; `refine_runs_wherever_the_trend_rule_decided` holds it
//! to that.

use hunting_dynamics::nonlinear::{
    CarShooting, CriticalMethod, CriticalSpeedSettings, IntegratorSettings, MotionState,
    NonlinearAnalysis, Outcome, ShootingSettings, critical_speed, refine_by_shooting,
};
use hunting_dynamics::{Aerodynamics, Car, LinearSettings, VehicleParams, linear_critical_speed};

const KMH: f64 = 1.0 / 3.6;

/// How far the shooting fold may move when the integrator tolerance is divided
/// by ten or the difference step multiplied by ten, m/s: the tenth of path
/// following's 1 km/h resolution that the runner's records quote shooting folds
/// to. Measured on 4c5c306 in C: both variants 351.488 km/h, against 351.49.
const CONVERGED: f64 = 0.1 * KMH;

/// The product's settings, as the runner resolves a design without `solver`
/// settings (`hunting_study::SolverSpec`): shooting stops at path following's
/// lowest speed.
fn product_settings() -> CriticalSpeedSettings {
    let mut s = CriticalSpeedSettings::default();
    s.shooting.min_parameter = s.nonlinear.min_parameter;
    s
}

fn car(aero: Aerodynamics) -> (Car, f64) {
    let car = Car::new(&VehicleParams::crh2_default(), aero).expect("default car");
    let vc = linear_critical_speed(&car, &LinearSettings::default())
        .expect("linear")
        .outcome
        .critical_speed()
        .expect("a linear critical speed");
    (car, vc)
}

/// The adopted shooting refinement, if it ran and succeeded.
fn shooting(analysis: &NonlinearAnalysis) -> Option<&CarShooting> {
    match analysis.adopting().1 {
        Some(Ok(s)) => Some(s),
        _ => None,
    }
}

/// The shooting fold's resolution (module docs), m/s.
fn shooting_resolution(s: &CarShooting) -> f64 {
    let fold = s.result.fold.as_ref().expect("a shooting fold");
    (fold.lowest_computed - fold.parameter).max(0.0) + CONVERGED
}

/// The product's answer in `aero`, held against time integration (module docs).
fn check_situation(aero: Aerodynamics, label: &str) {
    let (car, vc) = car(aero);
    let settings = product_settings();
    let analysis = critical_speed(&car, Some(vc), &settings).expect("nonlinear analysis");
    let (vn, method) = analysis.critical().expect("a nonlinear critical speed");
    let (path, _) = analysis.adopting();
    let by_trend = matches!(path.outcome, Outcome::Critical { by_trend: true, .. });
    let shoot = shooting(&analysis);
    let resolution = settings.nonlinear.resolution;
    // The method's own resolution: shooting's where it was adopted, else the bracket.
    let own = match method {
        CriticalMethod::Shooting => shooting_resolution(shoot.expect("shooting ran")),
        CriticalMethod::PathFollowing => resolution,
        CriticalMethod::CrossCheck => panic!("{label}: unresolved analysis"),
        // The Hopf point is the linear critical speed, bracketed to its search tolerance.
        CriticalMethod::Hopf => hunting_dynamics::linear::LinearSettings::default().tolerance,
    };
    eprintln!(
        "{label}: Vc {:.2} km/h, Vn {:.2} km/h by {} (its resolution {:.3} km/h), path \
         following {:?} km/h (by trend: {by_trend})",
        vc / KMH,
        vn / KMH,
        method.as_str(),
        own / KMH,
        path.critical().map(|v| v / KMH)
    );
    // Seed §5: the fold of the subcritical branch lies below the Hopf point.
    assert!(vn < vc, "{label}: Vn {} ≥ Vc {} km/h", vn / KMH, vc / KMH);
    // Path following's settled runs, two-sided.
    let band = resolution + own;
    for p in path.bifurcation.iter().filter(|p| !p.decided_by_trend) {
        match p.state {
            MotionState::Decayed => assert!(
                p.parameter < vn + band,
                "{label}: a settled decay at {:.2} km/h above Vn {:.2} + {:.2} km/h",
                p.parameter / KMH,
                vn / KMH,
                band / KMH
            ),
            MotionState::LimitCycle => assert!(
                p.parameter > vn - band,
                "{label}: a settled cycle at {:.2} km/h below Vn {:.2} − {:.2} km/h",
                p.parameter / KMH,
                vn / KMH,
                band / KMH
            ),
        }
    }
    // The cross-check: sustained at Vn + offset, decaying at Vn − offset.
    let check = analysis
        .last_cross_check()
        .expect("a cross-check ran")
        .as_ref()
        .expect("the cross-check integrated");
    eprintln!(
        "{label}: cross-check at {:.2} km/h {} ({:.3} → {:.3} mm), at {:.2} km/h {} ({:.3} → {:.3} mm)",
        check.above.parameter / KMH,
        if check.above.oscillating {
            "sustained"
        } else {
            "decayed"
        },
        check.above.first_amplitude * 1e3,
        check.above.last_amplitude * 1e3,
        check.below.parameter / KMH,
        if check.below.oscillating {
            "sustained"
        } else {
            "decayed"
        },
        check.below.first_amplitude * 1e3,
        check.below.last_amplitude * 1e3,
    );
    assert!(
        check.agrees,
        "{label}: the cross-check disagrees: {check:?}"
    );
    let offset = settings.nonlinear.search.cross_check_offset;
    assert!(
        check.below.parameter < vn
            && vn < check.above.parameter
            && check.above.parameter - check.below.parameter <= 2.0 * offset + 1e-9,
        "{label}: the cross-check ran at {} and {} m/s, not around Vn {vn} ± {offset}",
        check.below.parameter,
        check.above.parameter
    );
}

#[test]
fn situation_a_agrees_with_time_integration() {
    check_situation(Aerodynamics::None, "A");
}

#[test]
fn situation_b_agrees_with_time_integration() {
    check_situation(Aerodynamics::crosswind(5.4), "B");
}

#[test]
fn situation_c_agrees_with_time_integration() {
    check_situation(Aerodynamics::crosswind(10.7), "C");
}

/// Wherever path following needed the trend rule at its bracket, the product's
/// answer is shooting's (`Refine::ByTrend`, the default): the trend rule alone is
/// not trusted (module docs).
#[test]
fn refine_runs_wherever_the_trend_rule_decided() {
    let (car, vc) = car(Aerodynamics::crosswind(10.7));
    let analysis = critical_speed(&car, Some(vc), &product_settings()).expect("analysis");
    let (path, _) = analysis.adopting();
    if matches!(path.outcome, Outcome::Critical { by_trend: true, .. }) {
        let (_, method) = analysis.critical().expect("a nonlinear critical speed");
        assert_eq!(method, CriticalMethod::Shooting);
    }
}

/// The fold of situation C by shooting from the product's path following with `settings`, m/s.
fn fold_c(settings: &ShootingSettings) -> f64 {
    let (car, vc) = car(Aerodynamics::crosswind(10.7));
    let analysis = critical_speed(&car, Some(vc), &product_settings()).expect("analysis");
    let r = refine_by_shooting(&car, &analysis.path, Some(vc), settings)
        .expect("shooting")
        .result;
    let fold = r.fold.expect("a fold").parameter;
    eprintln!(
        "rtol {:e}, fd_step {:e}: fold {:.3} km/h, {} points, {} rhs evaluations",
        settings.integrator.rtol,
        settings.fd_step,
        fold / KMH,
        r.branch.len(),
        r.stats.rhs_evaluations
    );
    fold
}

#[test]
fn the_shooting_fold_is_converged_in_the_tolerance_and_the_difference_step() {
    let base = product_settings().shooting;
    let reference = fold_c(&base);
    let tight = fold_c(&ShootingSettings {
        integrator: IntegratorSettings {
            rtol: base.integrator.rtol / 10.0,
            atol: base.integrator.atol / 10.0,
            ..base.integrator.clone()
        },
        ..base.clone()
    });
    let coarse_difference = fold_c(&ShootingSettings {
        fd_step: base.fd_step * 10.0,
        ..base.clone()
    });
    for (what, fold) in [("rtol / 10", tight), ("fd_step × 10", coarse_difference)] {
        assert!(
            (fold - reference).abs() < CONVERGED,
            "{what}: {} vs {} km/h",
            fold / KMH,
            reference / KMH
        );
    }
}
