//! Benchmark: one nonlinear critical speed of the default car (situation A),
//! path following from 5 % above the linear critical speed to 1 km/h.
//!
//! Where the time goes is printed once before the measurement (right-hand-side
//! evaluations, steps and simulated seconds per speed), since criterion only
//! reports the total.

use criterion::{Criterion, criterion_group, criterion_main};
use hunting_dynamics::nonlinear::{NonlinearSettings, nonlinear_critical_speed};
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
    let settings = NonlinearSettings::default();
    let result = nonlinear_critical_speed(&car, vc, &settings).expect("path following");
    println!(
        "nonlinear critical speed {:.2} km/h (linear {:.2} km/h); {} runs, {} rhs evaluations, \
         {} steps ({} rejected), {:.0} s simulated, {:.2} s wall",
        result.critical().unwrap_or(f64::NAN) * 3.6,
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
    group.bench_function("critical_speed_default_car_A", |b| {
        b.iter(|| nonlinear_critical_speed(black_box(&car), vc, &settings).expect("path following"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
