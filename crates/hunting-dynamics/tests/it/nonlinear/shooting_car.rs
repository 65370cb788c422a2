//! The default car's nonlinear critical speed by shooting and continuation,
//! compared with path following by time integration (`nonlinear_critical_speed`).
//!
//! Both are slow (tens of seconds to minutes on one core at opt-level 3),
//! hence `#[ignore]`; run with `cargo test -p hunting-dynamics --test it
//! shooting_car -- --ignored --nocapture` to see the numbers.

use std::time::Instant;

use hunting_dynamics::nonlinear::{
    CarSystem, IntegratorSettings, NonlinearSettings, ParametrisedSystem, ShootingSettings,
    ShootingStart, fold_by_shooting, nonlinear_critical_speed,
};
use hunting_dynamics::{Aerodynamics, Car, LinearSettings, VehicleParams, linear_critical_speed};

const KMH: f64 = 1.0 / 3.6;

/// Shooting settings for the car. rtol 1e-8 (not the default 1e-10): a
/// Jacobian takes 54 period-long integrations, and at 1e-10 a branch point
/// costs several times more; fd_step 1e-5 keeps rtol / fd_step = 1e-3, and
/// the Newton tolerance 1e-6 of the orbit size (≈ nm) stays 100× above the
/// flow's error. Steps up to 0.2 scaled (≈ 6 km/h where the amplitude
/// hardly changes): measured, ~1 Newton iteration per point far from the fold.
fn car_settings(min_parameter: f64) -> ShootingSettings {
    let base = ShootingSettings::default();
    ShootingSettings {
        integrator: IntegratorSettings {
            rtol: 1e-8,
            atol: 1e-10,
            ..base.integrator.clone()
        },
        fd_step: 1e-5,
        newton_tolerance: 1e-6,
        max_step: 0.2,
        min_parameter,
        points_after_fold: 3,
        ..base
    }
}

/// Shooting fold and time-integration fold of the default car in `aero`, m/s.
fn both_folds(aero: Aerodynamics, label: &str) -> (f64, f64, f64) {
    let car = Car::new(&VehicleParams::crh2_default(), aero).expect("default car");
    let vc = linear_critical_speed(&car, &LinearSettings::default())
        .expect("linear")
        .outcome
        .critical_speed()
        .expect("a linear critical speed");
    let system = CarSystem::new(&car);

    let clock = Instant::now();
    let settings = NonlinearSettings::default();
    let path = nonlinear_critical_speed(&car, Some(vc), &settings).expect("path following");
    let path_time = clock.elapsed().as_secs_f64();
    let vn_path = path.critical().expect("a fold by path following");

    // The start: the same as path following's (5 % above Vc, every wheelset
    // displaced 8 mm), settled for 30 s on the cycle by time integration.
    let clock = Instant::now();
    let v0 = vc * (1.0 + settings.start_margin);
    let mut x = system.equilibrium(v0).expect("equilibrium");
    system.disturb(&mut x, settings.disturbance);
    let start =
        ShootingStart::by_simulation(&system, v0, &x, 30.0, 5.0, &IntegratorSettings::default())
            .expect("start");
    let shooting = car_settings(0.5 * vc);
    let result = fold_by_shooting(&system, &start, &shooting).expect("shooting");
    let shoot_time = clock.elapsed().as_secs_f64();
    for o in &result.branch {
        eprintln!(
            "  {:.3} km/h  A {:.3} mm  f {:.3} Hz  max|ρ| {:.4}  trivial {:.4}  stable {}  it {}",
            o.parameter / KMH,
            o.amplitudes[0] * 1e3,
            1.0 / o.period,
            o.max_multiplier,
            o.trivial_multiplier.re,
            o.stable,
            o.newton_iterations
        );
    }
    let Some(fold) = result.fold else {
        panic!(
            "{label}: no fold by shooting, continuation ended {:?}",
            result.end
        );
    };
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
