//! The default car's nonlinear critical speed by shooting and continuation,
//! compared with path following by time integration (`nonlinear_critical_speed`).
//!
//! Both are slow (tens of seconds to minutes on one core at opt-level 3),
//! hence `#[ignore]`; run with `cargo test -p hunting-dynamics --test it
//! shooting_car -- --ignored --nocapture` to see the numbers.

use std::time::Instant;

use hunting_dynamics::nonlinear::{
    NonlinearSettings, ShootingSettings, nonlinear_critical_speed, refine_by_shooting,
};
use hunting_dynamics::{Aerodynamics, Car, LinearSettings, VehicleParams, linear_critical_speed};

const KMH: f64 = 1.0 / 3.6;

/// Shooting fold and time-integration fold of the default car in `aero`, m/s,
/// with the default settings of both methods, shooting started from path
/// following's cycles (`refine_by_shooting`).
fn both_folds(aero: Aerodynamics, label: &str) -> (f64, f64, f64) {
    let car = Car::new(&VehicleParams::crh2_default(), aero).expect("default car");
    let vc = linear_critical_speed(&car, &LinearSettings::default())
        .expect("linear")
        .outcome
        .critical_speed()
        .expect("a linear critical speed");

    let clock = Instant::now();
    let path = nonlinear_critical_speed(&car, Some(vc), &NonlinearSettings::default())
        .expect("path following");
    let path_time = clock.elapsed().as_secs_f64();
    let vn_path = path.critical().expect("a fold by path following");

    let clock = Instant::now();
    // A budget 10× the default: in situation A the cycle branch runs over the flange
    // (meshes of ≈ 1000 steps) and its continuation to the fold takes ≈ 3e7 evaluations.
    let settings = ShootingSettings {
        max_rhs_evaluations: 100_000_000,
        ..ShootingSettings::default()
    };
    let refined = refine_by_shooting(&car, &path, Some(vc), &settings).expect("shooting");
    for c in &refined.candidates {
        eprintln!(
            "  start {} at {:.2} km/h: fold {:?} km/h, end {:?}, error {:?}",
            c.start,
            c.start_parameter / KMH,
            c.fold.map(|f| f / KMH),
            c.end,
            c.error
        );
    }
    let result = refined.result;
    let shoot_time = clock.elapsed().as_secs_f64();
    for o in &result.branch {
        eprintln!(
            "  {:.3} km/h  A {:.3} mm  f {:.3} Hz  max|ρ| {:.6}  trivial {:.2e}  stable {}  it {}  mesh {}",
            o.parameter / KMH,
            o.amplitudes[0] * 1e3,
            1.0 / o.period,
            o.max_multiplier,
            (o.trivial_multiplier.re - 1.0).hypot(o.trivial_multiplier.im),
            o.stable,
            o.newton_iterations,
            o.mesh_steps
        );
    }
    let fold = result.fold.expect("a fold");
    eprintln!(
        "{label}: Vc {:.2} km/h; shooting fold {:.2} km/h (amplitude {:.2} mm, {} points, \
         {} rhs evaluations, {:.1} s); path following {:.2} km/h (by trend: {}, {:.1} s)",
        vc / KMH,
        fold.parameter / KMH,
        fold.amplitude * 1e3,
        result.branch.len(),
        result.stats.rhs_evaluations,
        shoot_time,
        vn_path / KMH,
        matches!(
            path.outcome,
            hunting_dynamics::nonlinear::Outcome::Critical { by_trend: true, .. }
        ),
        path_time
    );
    (vc, fold.parameter, vn_path)
}

#[test]
#[ignore = "≈ minutes: shooting continuation plus path following of the car"]
fn situation_a_shooting_fold_matches_path_following() {
    let (vc, shoot, path) = both_folds(Aerodynamics::None, "A");
    // Seed §5: the fold lies below the Hopf point.
    assert!(shoot < vc);
    // In situation A path following is settled (40 s and 100 s agree within
    // 0.6 km/h, `ClassifySettings::max_time` docs), resolution 1 km/h.
    assert!(
        (shoot - path).abs() < 1.5 * KMH,
        "{} vs {} km/h",
        shoot / KMH,
        path / KMH
    );
}

#[test]
#[ignore = "≈ minutes: shooting continuation plus path following of the car"]
fn situation_c_shooting_fold_is_below_the_linear_critical_speed() {
    let (vc, shoot, path) = both_folds(Aerodynamics::crosswind(10.7), "C");
    assert!(shoot < vc);
    // The cycle exists down to the shooting fold, so path following from it
    // cannot lose it above (resolution 1 km/h); it may keep it below, where
    // the decay is too slow for `max_time` and the trend rule decides (measured:
    // shooting 310.3 km/h, path following 304.5 km/h by trend).
    assert!(
        path <= shoot + 1.0 * KMH,
        "{} vs {} km/h",
        path / KMH,
        shoot / KMH
    );
}

/// The fold of situation C by shooting from path following's cycles with `settings`, m/s.
fn fold_c(settings: &ShootingSettings) -> f64 {
    let car = Car::new(
        &VehicleParams::crh2_default(),
        Aerodynamics::crosswind(10.7),
    )
    .expect("default car");
    let vc = linear_critical_speed(&car, &LinearSettings::default())
        .expect("linear")
        .outcome
        .critical_speed()
        .expect("a linear critical speed");
    let path = nonlinear_critical_speed(&car, Some(vc), &NonlinearSettings::default())
        .expect("path following");
    let r = refine_by_shooting(&car, &path, Some(vc), settings)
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
#[ignore = "≈ a minute: three shooting continuations of the car"]
fn the_shooting_fold_is_converged_in_the_tolerance_and_the_difference_step() {
    let base = ShootingSettings::default();
    let reference = fold_c(&base);
    let tight = fold_c(&ShootingSettings {
        integrator: hunting_dynamics::nonlinear::IntegratorSettings {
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
    // The resolution the runner reports is 0.1 km/h for shooting folds (a tenth
    // of path following's 1 km/h): both changes must stay below it.
    for (what, fold) in [("rtol / 10", tight), ("fd_step × 10", coarse_difference)] {
        assert!(
            (fold - reference).abs() < 0.1 * KMH,
            "{what}: {} vs {} km/h",
            fold / KMH,
            reference / KMH
        );
    }
}
