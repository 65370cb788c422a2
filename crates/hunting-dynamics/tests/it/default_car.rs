//! The default car on its real LMA / 60E1 contact table with Kalker + SHE creep.

use std::sync::OnceLock;

use hunting_dynamics::car::state;
use hunting_dynamics::linear::{eigenvalues, max_real_part};
use hunting_dynamics::{
    Aerodynamics, Car, LinearOutcome, LinearSettings, VehicleParams, linear_critical_speed,
};

/// The default car without aerodynamic load (its table is built once per test binary).
fn default_car() -> &'static Car {
    static CAR: OnceLock<Car> = OnceLock::new();
    CAR.get_or_init(|| Car::new(&VehicleParams::crh2_default(), Aerodynamics::None).unwrap())
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

#[test]
fn new_builds_the_default_car() {
    let car = default_car();
    assert_eq!(Car::STATES, 52);
    assert!((car.geometry().nominal_radius() - 0.43).abs() < 1e-12);
    let mut p = VehicleParams::crh2_default();
    p.wheel_rail.wheel_profile = "XP55".into();
    let err = Car::new(&p, Aerodynamics::None).unwrap_err().to_string();
    assert!(
        err.contains("wheel_rail.wheel_profile") && err.contains("XP55"),
        "{err}"
    );
}

#[test]
fn centred_and_at_rest_without_aero_at_every_speed() {
    let car = default_car();
    let x = vec![0.0; Car::STATES];
    let mut dx = vec![1.0; Car::STATES];
    for v in [10.0, 60.0, 150.0, 400.0] {
        car.rhs(v, &x, &mut dx).unwrap();
        // The table is mirror-symmetric (contact tests), so the centred state balances
        // to rounding of the force sums.
        assert!(max_abs(&dx) < 1e-8, "{v} m/s: max |dx| {}", max_abs(&dx));
        assert!(max_abs(&car.equilibrium(v).unwrap()) < 1e-10);
    }
}

#[test]
fn all_eigenvalues_are_stable_at_50_kmh() {
    let car = default_car();
    let v = 50.0 / 3.6;
    let x = car.equilibrium(v).unwrap();
    let values = eigenvalues(&car.jacobian(v, &x).unwrap(), v).unwrap();
    assert!(
        max_real_part(&values) < 0.0,
        "max real part {}",
        max_real_part(&values)
    );
}

#[test]
fn crosswind_lowers_the_linear_critical_speed() {
    // Seed §6.1: the linear critical speeds with aerodynamic loads are always below
    // those without, and fall as the crosswind rises.
    let settings = LinearSettings {
        speed_max: 700.0 / 3.6,
        ..Default::default()
    };
    let a = linear_critical_speed(default_car(), &settings).unwrap();
    let c = linear_critical_speed(
        &default_car().with_aerodynamics(Aerodynamics::crosswind(10.7)),
        &settings,
    )
    .unwrap();
    let (Some(va), Some(vc)) = (a.outcome.critical_speed(), c.outcome.critical_speed()) else {
        panic!("expected crossings: {:?} / {:?}", a.outcome, c.outcome);
    };
    assert!(vc < va, "C {vc} m/s vs A {va} m/s");
    // Exactly one complex pair crosses: just above the crossing one eigenvalue pair is unstable.
    let LinearOutcome::Critical { bracket, .. } = a.outcome else {
        unreachable!()
    };
    let car = default_car();
    let v = bracket[1] + 1.0;
    let x = car.equilibrium(v).unwrap();
    let values = eigenvalues(&car.jacobian(v, &x).unwrap(), v).unwrap();
    let unstable: Vec<_> = values.iter().filter(|l| l.re > 0.0).collect();
    assert_eq!(unstable.len(), 2, "{unstable:?}");
    assert!(
        unstable[0].im != 0.0
            && (unstable[0].im + unstable[1].im).abs() < 1e-9 * unstable[0].im.abs()
    );
}

#[test]
fn mirrored_crosswind_mirrors_the_equilibrium_on_the_real_profiles() {
    let v = 300.0 / 3.6;
    let car = default_car().with_aerodynamics(Aerodynamics::crosswind(10.7));
    let twin = car.with_aerodynamics(car.aerodynamics().mirrored());
    let (a, b) = (car.equilibrium(v).unwrap(), twin.equilibrium(v).unwrap());
    let mut worst = 0.0f64;
    for p in 0..state::POSITIONS {
        let sign = if state::is_antisymmetric_position(p) {
            -1.0
        } else {
            1.0
        };
        worst = worst.max((sign * a[p] - b[p]).abs());
    }
    // Table symmetry is to spline accuracy (contact tests); 1e-9 m / rad is far below it.
    assert!(worst < 1e-9, "mirror mismatch {worst}");
    assert!(a[state::CAR_BODY + state::LATERAL] > 1e-4);
}
