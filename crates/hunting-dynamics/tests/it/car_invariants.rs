//! Physical invariants of the car (vehicle.md §5) on a knife-edge cone with linear creep.

use std::sync::Arc;

use hunting_dynamics::aero::{AeroRowSpec, AeroTable, AeroTableSpec};
use hunting_dynamics::car::state;
use hunting_dynamics::car::state::mirror;
use hunting_dynamics::linear::{StabilityModel, eigenvalues, max_real_part};
use hunting_dynamics::{Aerodynamics, Car, DynamicsError, VehicleParams};

use crate::common::{CREEP, CREEP_NO_SPIN, Cone, conical_car, conical_car_with};

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

#[test]
fn centred_car_without_aero_is_in_equilibrium_at_every_speed() {
    let car = conical_car(0.1, Aerodynamics::None);
    let x = vec![0.0; Car::STATES];
    let mut dx = vec![1.0; Car::STATES];
    for v in [5.0, 40.0, 120.0, 300.0] {
        car.rhs(v, &x, &mut dx).unwrap();
        // Rounding level of the force sums (~1e5 N × 1e-16) divided by masses.
        assert!(max_abs(&dx) < 1e-9, "{v} m/s: max |dx| = {}", max_abs(&dx));
        let eq = car.equilibrium(v).unwrap();
        assert!(
            max_abs(&eq) < 1e-12,
            "{v} m/s: equilibrium moved by {}",
            max_abs(&eq)
        );
    }
}

#[test]
fn centred_car_has_equal_static_wheel_loads() {
    let car = conical_car_with(0.1, Aerodynamics::None, CREEP_NO_SPIN);
    let p = VehicleParams::crh2_default();
    let n = car.normal_forces(80.0, &vec![0.0; Car::STATES]).unwrap();
    let expected = p.axle_load() / 2.0 / 0.1f64.atan().cos();
    for wheels in n {
        for f in wheels {
            assert!((f - expected).abs() < 1e-6 * expected, "{f} vs {expected}");
        }
    }
}

#[test]
fn default_car_is_stable_at_50_kmh() {
    let car = conical_car(0.1, Aerodynamics::None);
    let v = 50.0 / 3.6;
    let x = car.equilibrium(v).unwrap();
    let values = eigenvalues(&car.jacobian(v, &x).unwrap(), v).unwrap();
    assert_eq!(values.len(), 52);
    assert!(
        max_real_part(&values) < 0.0,
        "max real part {}",
        max_real_part(&values)
    );
}

#[test]
fn zero_conicity_leaves_no_mode_unstable() {
    let p = VehicleParams::crh2_default();
    let flat = Cone {
        conicity: 0.0,
        r0: 0.43,
        e: 0.7465,
        contact_angle: 0.0,
        roll_per_y: 0.0,
    };
    let car = Car::with_contact(&p, Aerodynamics::None, Arc::new(flat), Arc::new(CREEP)).unwrap();
    for v in [20.0, 100.0, 250.0, 440.0] {
        let x = car.equilibrium(v).unwrap();
        let values = eigenvalues(&car.jacobian(v, &x).unwrap(), v).unwrap();
        // Without conicity nothing restores the car laterally: translating it, and
        // running it straight at a small yaw angle ψ (ẏ = V ψ, all creepages zero),
        // are neutral, a defective double eigenvalue 0. Finite differences
        // (relative error δ ≈ 1e-10) split it by ~sqrt(δ·|J|) ≈ 1e-4 1/s; every
        // other eigenvalue must be clearly stable.
        let near_zero = values.iter().filter(|l| l.re.hypot(l.im) < 1e-2).count();
        assert_eq!(near_zero, 2, "{v} m/s: {near_zero} near-zero eigenvalues");
        for l in values.iter().filter(|l| l.re.hypot(l.im) >= 1e-2) {
            assert!(l.re < 0.0, "{v} m/s: unstable {l:?}");
        }
    }
}

#[test]
fn mirrored_crosswind_mirrors_the_equilibrium_and_keeps_the_eigenvalues() {
    let v = 300.0 / 3.6;
    let car = conical_car(0.1, Aerodynamics::crosswind(10.7));
    let twin = car.with_aerodynamics(car.aerodynamics().mirrored());
    let (a, b) = (car.equilibrium(v).unwrap(), twin.equilibrium(v).unwrap());
    assert!(max_abs(&a) > 1e-5, "the crosswind should move the car");
    let diff: Vec<f64> = mirror(&a).iter().zip(&b).map(|(p, q)| p - q).collect();
    // Newton converges both to ~1e-8 m/s² residual: positions agree to ~1e-12 m.
    assert!(
        max_abs(&diff) < 1e-9 * max_abs(&a).max(1e-3),
        "mirror mismatch {}",
        max_abs(&diff)
    );
    let mut ea = eigenvalues(&car.jacobian(v, &a).unwrap(), v).unwrap();
    let mut eb = eigenvalues(&twin.jacobian(v, &b).unwrap(), v).unwrap();
    let key = |e: &hunting_dynamics::linear::Eigenvalue| (e.re, e.im);
    ea.sort_by(|p, q| key(p).partial_cmp(&key(q)).unwrap());
    eb.sort_by(|p, q| key(p).partial_cmp(&key(q)).unwrap());
    for (p, q) in ea.iter().zip(&eb) {
        let scale = p.re.hypot(p.im).max(1.0);
        // Finite-difference Jacobians of mirrored states: ~1e-7 relative.
        assert!(
            (p.re - q.re).abs() < 1e-5 * scale && (p.im - q.im).abs() < 1e-5 * scale,
            "{p:?} vs {q:?}"
        );
    }
}

#[test]
fn crosswind_pushes_the_car_to_leeward_and_loads_the_lee_wheels() {
    let v = 300.0 / 3.6;
    let car = conical_car(0.1, Aerodynamics::crosswind(10.7));
    let x = car.equilibrium(v).unwrap();
    assert!(x[state::CAR_BODY + state::LATERAL] > 0.0);
    assert!(
        x[state::CAR_BODY + state::ROLL] < 0.0,
        "car body roll {}",
        x[state::CAR_BODY + state::ROLL]
    );
    let n = car.normal_forces(v, &x).unwrap();
    for wheels in n {
        assert!(
            wheels[0] > wheels[1],
            "lee (left) wheel {} vs windward {}",
            wheels[0],
            wheels[1]
        );
    }
}

#[test]
fn lift_reduces_the_wheel_loads_by_the_lift_force() {
    let row = |b: f64, lift: f64| AeroRowSpec {
        yaw_angle_deg: b,
        drag: 0.0,
        side: 0.0,
        lift,
        roll: 0.0,
        pitch: 0.0,
        yaw: 0.0,
    };
    let spec = AeroTableSpec {
        label: "lift only".into(),
        rows: vec![row(0.0, 0.3), row(90.0, 0.3)],
    };
    let aero = Aerodynamics::Crosswind {
        wind_speed: 0.0,
        table: Arc::new(AeroTable::from_spec(&spec).unwrap()),
    };
    let car = conical_car_with(0.1, aero, CREEP_NO_SPIN);
    let p = VehicleParams::crh2_default();
    let v = 100.0;
    let lift = car.aero_loads(v).lift;
    assert!((lift - 0.5 * 1.225 * v * v * 10.0 * 0.3).abs() < 1e-9 * lift);
    let x = car.equilibrium(v).unwrap();
    let n = car.normal_forces(v, &x).unwrap();
    let vertical: f64 = n.iter().flatten().sum::<f64>() * 0.1f64.atan().cos();
    let expected = 4.0 * p.axle_load() - lift;
    assert!(
        (vertical - expected).abs() < 1e-6 * expected,
        "{vertical} vs {expected}"
    );
}

#[test]
fn series_nodes_sit_where_the_dampers_carry_no_force() {
    let v = 250.0 / 3.6;
    let car = conical_car(0.1, Aerodynamics::crosswind(10.7));
    let x = car.equilibrium(v).unwrap();
    let p = car.params();
    for b in 0..2 {
        let xb = [
            p.geometry.half_bogie_distance,
            -p.geometry.half_bogie_distance,
        ][b];
        let c = state::CAR_BODY;
        // Lateral damper: end 2 on the car body at (x_b, 0, h_ld − h_c).
        let end2 = x[c + state::LATERAL] + x[c + state::YAW] * xb
            - x[c + state::ROLL] * (p.lateral_damper.height - p.car_body.cg_height);
        let force = p.lateral_damper.series_stiffness * (end2 - x[state::lateral_damper_node(b)]);
        // Node-rate residual ≤ 1e-8 m/s ⇒ damper force ≤ c·1e-8 ≈ 1e-3 N.
        assert!(force.abs() < 1e-2, "lateral damper {b} force {force} N");
        assert!(
            x[state::lateral_damper_node(b)].abs() > 1e-6,
            "the node should move with the car"
        );
    }
}

#[test]
fn bad_states_are_errors_not_panics() {
    let car = conical_car(0.1, Aerodynamics::None);
    let mut x = vec![0.0; Car::STATES];
    let mut dx = vec![0.0; Car::STATES];
    x[3] = f64::NAN;
    assert!(matches!(
        car.rhs(50.0, &x, &mut dx),
        Err(DynamicsError::NonFiniteState { index: 3, .. })
    ));
    assert!(matches!(
        car.rhs(50.0, &x[..10], &mut dx),
        Err(DynamicsError::StateLength { .. })
    ));
    x[3] = 0.0;
    assert!(matches!(
        car.rhs(0.0, &x, &mut dx),
        Err(DynamicsError::InvalidSpeed { .. })
    ));
    // A bogie rolled by 0.2 rad unloads one side of its wheelsets completely: those
    // wheels lift and carry nothing, and the equations go on (issue 10).
    x[state::bogie(0) + state::ROLL] = 0.2;
    car.rhs(50.0, &x, &mut dx)
        .expect("a lifted wheel is not an error");
    let forces = car.wheelset_forces(50.0, &x).unwrap();
    let lifted: Vec<_> = forces[..2].iter().map(|f| f.lifted).collect();
    assert!(
        lifted.iter().all(|l| l[0] != l[1]),
        "one wheel of each front wheelset lifts: {lifted:?}"
    );
    for f in &forces[..2] {
        for w in 0..2 {
            if f.lifted[w] {
                assert_eq!(f.normal[w], 0.0);
                assert_eq!(f.creep[w].lateral, 0.0);
            }
        }
    }
}

#[test]
fn flange_contact_is_reported() {
    // The test cone marks contact beyond 8 mm as flange contact (`Cone`; a pure
    // `ConicalContact` has no flange).
    let p = VehicleParams::crh2_default();
    let cone = Cone {
        conicity: 0.1,
        r0: p.wheel_rail.nominal_radius,
        e: 0.7465,
        contact_angle: 0.1f64.atan(),
        roll_per_y: 0.1 / 0.7465,
    };
    let car = Car::with_contact(&p, Aerodynamics::None, Arc::new(cone), Arc::new(CREEP)).unwrap();
    let mut x = vec![0.0; Car::STATES];
    assert!(!car.flange_contact(&x));
    x[state::wheelset_lateral(2)] = 9e-3;
    assert!(car.flange_contact(&x));
}

#[test]
fn car_model_exposes_52_states_and_seven_bodies() {
    let car = conical_car(0.1, Aerodynamics::None);
    assert_eq!(StabilityModel::state_count(&car), 52);
    assert_eq!(car.bodies().len(), 7);
}

#[test]
fn the_car_without_crosswind_is_mirror_symmetric_and_with_it_is_not() {
    use hunting_dynamics::nonlinear::{CarSystem, ParametrisedSystem};
    let v = 300.0 / 3.6;
    let car = Car::new(&VehicleParams::crh2_default(), Aerodynamics::None).unwrap();
    let system = CarSystem::new(&car);
    let xe = car.equilibrium(v).unwrap();
    // The equilibrium is its own mirror image (Newton's residual ~1e-12 m).
    let image = system.mirror(&xe).expect("symmetric without crosswind");
    let diff: Vec<f64> = image.iter().zip(&xe).map(|(a, b)| a - b).collect();
    assert!(max_abs(&diff) < 1e-10, "{}", max_abs(&diff));
    // f(M x) = M f(x) on states off the equilibrium (tread and flange contact, every
    // component moved), to the rounding of the force sums (~1e-13 of |f|).
    for (k, amplitude) in [1e-3, 8e-3].into_iter().enumerate() {
        let x: Vec<f64> = xe
            .iter()
            .enumerate()
            .map(|(i, e)| e + amplitude * (0.3 + 0.7 * ((i * 7 + k) as f64).sin()))
            .collect();
        let (mut f, mut fm) = (vec![0.0; Car::STATES], vec![0.0; Car::STATES]);
        system.rhs(v, &x, &mut f).unwrap();
        system.rhs(v, &system.mirror(&x).unwrap(), &mut fm).unwrap();
        let mf = system.mirror(&f).unwrap();
        let scale = max_abs(&f);
        let diff: Vec<f64> = mf.iter().zip(&fm).map(|(a, b)| a - b).collect();
        assert!(
            max_abs(&diff) < 1e-9 * scale,
            "f(Mx) − M f(x): {} of {scale}",
            max_abs(&diff)
        );
    }
    let windy = car.with_aerodynamics(Aerodynamics::crosswind(5.4));
    assert!(CarSystem::new(&windy).mirror(&xe).is_none());
}
