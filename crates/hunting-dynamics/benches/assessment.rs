//! The on-track assessment (issue 28): the default car over 5 km of German low track at
//! 350 km/h, the run and its assessment (target: at most 2 s on one core).

use criterion::{Criterion, criterion_group, criterion_main};
use hunting_dynamics::assessment::{AssessmentSettings, assess, run_on_track};
use hunting_dynamics::track::{Band, Spectrum, realise};
use hunting_dynamics::{Aerodynamics, Car, VehicleParams};

fn bench(c: &mut Criterion) {
    let car = Car::new(&VehicleParams::crh2_default(), Aerodynamics::None).expect("car");
    let track = realise(Spectrum::GermanLow, Band::default(), 5000.0, 0.25, 1).expect("track");
    let settings = AssessmentSettings::default();
    let mut group = c.benchmark_group("assessment");
    group.sample_size(10);
    group.bench_function("default car, 5 km German low, 350 km/h", |b| {
        b.iter(|| {
            let run = run_on_track(&car, 350.0 / 3.6, &track, &settings).expect("run");
            assess(&car, &run, &settings)
        })
    });
    group.bench_function("realisation, 5 km German low", |b| {
        b.iter(|| realise(Spectrum::GermanLow, Band::default(), 5000.0, 0.25, 1).expect("track"))
    });
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
