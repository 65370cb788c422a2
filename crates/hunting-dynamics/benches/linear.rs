//! Benchmarks of the car model and the linear analysis: one right-hand side, one
//! Jacobian, the eigenvalues of the 52×52 Jacobian (nalgebra's Hessenberg reduction and
//! our Q-free Francis QR, used by the scan, and faer's, for comparison), one
//! equilibrium + Jacobian, and one linear critical speed of the default car in each
//! situation (A: no wind, B: 5.4 m/s, C: 10.7 m/s crosswind).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hunting_dynamics::linear::eigenvalues;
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
    // States of a large hunting cycle, where the study spends its time: the wheelsets
    // up to 9.3 mm and 2 Hz (LMA on 60E1, `hunting contact`: the contact jumps toward
    // the flange root at 7.01 mm, its angle passes 45° near 9.2 mm), so the peaks are in
    // flange contact with the creep law saturated; 64 phases evaluated in turn so that
    // the branches (saturation, flange) vary as they do along an orbit.
    let cycle = hunting_cycle_states(&windy.equilibrium(v).unwrap());
    let mut group = c.benchmark_group("rhs_on_a_hunting_cycle");
    group.throughput(criterion::Throughput::Elements(cycle.len() as u64));
    group.bench_function("64 phases, 9.3 mm, 2 Hz (C, 300 km/h)", |b| {
        b.iter(|| {
            for x in &cycle {
                windy.rhs(black_box(v), black_box(x), &mut dx).unwrap();
            }
        })
    });
    group.finish();
    let xe = windy.equilibrium(v).unwrap();
    c.bench_function("jacobian (C, 300 km/h)", |b| {
        b.iter(|| windy.jacobian(black_box(v), black_box(&xe)).unwrap())
    });
    let jac = windy.jacobian(v, &xe).unwrap();
    c.bench_function(
        "eigenvalues of the 52x52 Jacobian (Hessenberg + Francis QR, no Schur vectors)",
        |b| b.iter(|| eigenvalues(black_box(&jac), v).unwrap()),
    );
    let faer_jac = faer::Mat::from_fn(jac.nrows(), jac.ncols(), |i, j| jac[(i, j)]);
    c.bench_function(
        "eigenvalues of the 52x52 Jacobian (faer, comparison)",
        |b| b.iter(|| black_box(&faer_jac).eigenvalues().unwrap()),
    );
    c.bench_function("equilibrium+jacobian (C, 300 km/h)", |b| {
        b.iter(|| {
            let x = windy.equilibrium(black_box(v)).unwrap();
            windy.jacobian(v, &x).unwrap()
        })
    });
    let settings = LinearSettings::default();
    let mut group = c.benchmark_group("linear_critical_speed");
    group.sample_size(20);
    for (name, wind) in [("A", None), ("B", Some(5.4)), ("C", Some(10.7))] {
        let car = car.with_aerodynamics(wind.map_or(Aerodynamics::None, Aerodynamics::crosswind));
        group.bench_function(format!("default car, {name}"), |b| {
            b.iter(|| linear_critical_speed(&car, &settings).unwrap())
        });
    }
    group.finish();
    // The same right-hand side after the eigenvalue kernels have run in this process:
    // equal to `rhs` when built for the native CPU (.cargo/config.toml), 1.9× slower
    // with the baseline x86-64 build (AVX–SSE transition penalty after faer's kernels).
    c.bench_function("rhs after a linear analysis", |b| {
        b.iter(|| windy.rhs(black_box(v), black_box(&x), &mut dx).unwrap())
    });
}

/// A synthetic hunting cycle about the equilibrium `xe`: every wheelset at 9.3 mm and
/// 2 Hz (yaw 2 mrad, a quarter period ahead; the rear bogie's wheelsets half a period
/// behind, and each wheelset 0.3 rad behind the one before), the bogies at 3.5 mm. Not
/// an orbit of the car, only states of the kind its orbits pass through.
fn hunting_cycle_states(xe: &[f64]) -> Vec<Vec<f64>> {
    use hunting_dynamics::car::state;
    let omega = 2.0 * std::f64::consts::PI * 2.0;
    (0..64)
        .map(|k| {
            let theta = 2.0 * std::f64::consts::PI * k as f64 / 64.0;
            let mut x = xe.to_vec();
            for w in 0..4 {
                let ph = theta + if w < 2 { 0.0 } else { std::f64::consts::PI } + 0.3 * w as f64;
                let (s, c) = ph.sin_cos();
                x[state::wheelset_lateral(w)] += 9.3e-3 * s;
                x[state::wheelset_yaw(w)] += 2e-3 * c;
                x[state::velocity(state::wheelset_lateral(w))] += 9.3e-3 * omega * c;
                x[state::velocity(state::wheelset_yaw(w))] -= 2e-3 * omega * s;
            }
            for b in 0..2 {
                let ph = theta + if b == 0 { 0.0 } else { std::f64::consts::PI };
                let (s, c) = ph.sin_cos();
                x[state::bogie(b) + state::LATERAL] += 3.5e-3 * s;
                x[state::velocity(state::bogie(b) + state::LATERAL)] += 3.5e-3 * omega * c;
            }
            x
        })
        .collect()
}

criterion_group!(linear, benches);
criterion_main!(linear);
