//! Benchmarks: the fold of the default car's hunting cycles by shooting and
//! continuation from the Hopf point (the method that sets the nonlinear critical
//! speed of every job of the seed's study) in each situation (A: no wind, B:
//! 5.4 m/s, C: 10.7 m/s crosswind), and the whole nonlinear critical speed of a
//! job in situation A (`critical_speed`: the multi-start search, path following,
//! shooting where the trend rule decided, the cross-check).
//!
//! Where the time goes is printed once before the measurement (right-hand-side
//! evaluations, steps and simulated seconds per speed), since criterion only
//! reports the total.

use criterion::{Criterion, criterion_group, criterion_main};
use hunting_dynamics::nonlinear::{
    CarSystem, CriticalSpeedSettings, ShootingSettings, critical_speed, fold_from_hopf,
};
use hunting_dynamics::{Aerodynamics, Car, LinearSettings, VehicleParams, linear_critical_speed};
use std::hint::black_box;

fn default_car() -> Car {
    Car::new(&VehicleParams::crh2_default(), Aerodynamics::None).expect("default car")
}

fn bench(c: &mut Criterion) {
    let car = default_car();
    let vc = linear_critical_speed(&car, &LinearSettings::default())
        .expect("linear analysis")
        .outcome
        .critical_speed();
    // The product's settings, as the runner resolves a design without `solver` settings.
    let mut settings = CriticalSpeedSettings::default();
    settings.shooting.min_parameter = settings.nonlinear.min_parameter;
    let analysis = critical_speed(&car, vc, &settings).expect("nonlinear analysis");
    let result = &analysis.path;
    println!(
        "nonlinear critical speed {:.2} km/h (linear {:.2} km/h); adopted path: {} runs, {} rhs \
         evaluations, {} steps ({} rejected), {:.0} s simulated, {:.2} s wall",
        analysis.critical().map_or(f64::NAN, |(v, _)| v) * 3.6,
        vc.unwrap_or(f64::NAN) * 3.6,
        result.bifurcation.len(),
        result.stats.rhs_evaluations,
        result.stats.steps_accepted,
        result.stats.steps_rejected,
        result.stats.simulated_time,
        result.stats.wall_time
    );
    for p in &result.bifurcation {
        println!(
            "  {:7.2} km/h {:?}: {:5.1} s simulated, {:6} steps, {:7} rhs, {:.2} s",
            p.parameter * 3.6,
            p.state,
            p.stats.simulated_time,
            p.stats.steps_accepted,
            p.stats.rhs_evaluations,
            p.stats.wall_time
        );
    }
    let mut group = c.benchmark_group("nonlinear");
    group.sample_size(10);
    let shooting = ShootingSettings::default();
    for (name, wind) in [("A", None), ("B", Some(5.4)), ("C", Some(10.7))] {
        let car = car.with_aerodynamics(wind.map_or(Aerodynamics::None, Aerodynamics::crosswind));
        let hopf = linear_critical_speed(&car, &LinearSettings::default())
            .expect("linear analysis")
            .outcome
            .critical_speed()
            .expect("a Hopf point");
        let system = CarSystem::new(&car);
        let r = fold_from_hopf(&system, hopf, 1e-4, &shooting).expect("shooting");
        println!(
            "{name}: fold {:.2} km/h from the Hopf point at {:.2} km/h: {} orbits, {} rhs evaluations",
            r.fold.map_or(f64::NAN, |f| f.parameter * 3.6),
            hopf * 3.6,
            r.branch.len(),
            r.stats.rhs_evaluations
        );
        group.bench_function(format!("shooting_fold_from_hopf_default_car_{name}"), |b| {
            b.iter(|| fold_from_hopf(&system, black_box(hopf), 1e-4, &shooting).expect("shooting"))
        });
    }
    group.bench_function("critical_speed_default_car_A", |b| {
        b.iter(|| critical_speed(black_box(&car), vc, &settings).expect("nonlinear analysis"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
