//! Benchmarks of the car model: one right-hand side, one equilibrium + Jacobian,
//! and one linear critical speed of the default car (situations A and C).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hunting_dynamics::{Aerodynamics, Car, LinearSettings, VehicleParams, linear_critical_speed};

fn benches(c: &mut Criterion) {
    let p = VehicleParams::crh2_default();
    let car = Car::new(&p, Aerodynamics::None).unwrap();
    let windy = car.with_aerodynamics(Aerodynamics::crosswind(10.7));
    let v = 300.0 / 3.6;
    let mut x = windy.equilibrium(v).unwrap();
    x[23] = 1e-3; // some lateral velocity so the creep terms are exercised
    let mut dx = vec![0.0; Car::STATES];
    c.bench_function("rhs", |b| {
        b.iter(|| windy.rhs(black_box(v), black_box(&x), &mut dx).unwrap())
    });
    c.bench_function("equilibrium+jacobian (C, 300 km/h)", |b| {
        b.iter(|| {
            let x = windy.equilibrium(black_box(v)).unwrap();
            windy.jacobian(v, &x).unwrap()
        })
    });
    let settings = LinearSettings::default();
    let mut group = c.benchmark_group("linear_critical_speed");
    group.sample_size(10);
    group.bench_function("default car, A", |b| {
        b.iter(|| linear_critical_speed(&car, &settings).unwrap())
    });
    group.bench_function("default car, C", |b| {
        b.iter(|| linear_critical_speed(&windy, &settings).unwrap())
    });
    group.finish();
    // The same right-hand side after faer's AVX eigenvalue kernels have run in this
    // process: equal to `rhs` when built for the native CPU (.cargo/config.toml), 1.9×
    // slower with the baseline x86-64 build (AVX–SSE transition penalty).
    c.bench_function("rhs after a linear analysis", |b| {
        b.iter(|| windy.rhs(black_box(v), black_box(&x), &mut dx).unwrap())
    });
}

criterion_group!(linear, benches);
criterion_main!(linear);
