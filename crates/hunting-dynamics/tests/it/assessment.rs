//! The on-track assessment (issue 28) against physical invariants of the default car: no
//! force on perfect track, forces proportional to a small irregularity, mirrored forces on a
//! mirrored track.

use hunting_dynamics::assessment::{AssessmentSettings, assess, run_on_track};
use hunting_dynamics::track::{Band, Spectrum, TrackIrregularity, realise};
use hunting_dynamics::{Aerodynamics, Car, VehicleParams};

use hunting_dynamics::units::KMH;

fn car() -> Car {
    Car::new(&VehicleParams::crh2_default(), Aerodynamics::None).expect("default car")
}

fn track(length: f64) -> TrackIrregularity {
    realise(Spectrum::GermanLow, Band::default(), length, 0.25, 11).expect("realisation")
}

/// The centred car on perfect track carries no creepage and no guiding force.
#[test]
fn on_perfect_track_the_centred_car_has_no_guiding_force() {
    let car = car();
    let settings = AssessmentSettings::default();
    let run = run_on_track(
        &car,
        300.0 * KMH,
        &TrackIrregularity::perfect(500.0, 0.25),
        &settings,
    )
    .expect("run");
    let largest = run
        .signals
        .sum_y
        .iter()
        .flat_map(|v| v.iter())
        .fold(0.0f64, |m, f| m.max(f.abs()));
    // The equilibrium's residual (Newton to 1e-10 relative of ~1e5 N loads) bounds it.
    assert!(largest < 1e-3, "ΣY {largest} N on perfect track");
    let a = assess(&car, &run, &settings);
    assert!(a.stable);
}

/// Below the nonlinear critical speed (377 km/h, default car) the response to a small
/// irregularity is linear: the track at half its amplitude (the spectrum times ¼) halves
/// the ΣY rms within 10 % (issue 28). 200 km/h, 1.5 km, with f0 fixed so that both runs are
/// filtered alike.
#[test]
fn halving_the_irregularity_halves_the_guiding_forces() {
    let car = car();
    let settings = AssessmentSettings {
        f0: Some(2.0),
        ..AssessmentSettings::default()
    };
    let full = track(1500.0);
    let v = 200.0 * KMH;
    let a = assess(
        &car,
        &run_on_track(&car, v, &full, &settings).unwrap(),
        &settings,
    );
    let b = assess(
        &car,
        &run_on_track(&car, v, &full.scaled(0.5), &settings).unwrap(),
        &settings,
    );
    let ratio = b.sum_y.max / a.sum_y.max;
    assert!(
        (ratio - 0.5).abs() < 0.05,
        "ΣY {} → {} N: ratio {ratio}",
        a.sum_y.max,
        b.sum_y.max
    );
}

/// The car is mirror symmetric without crosswind: on the mirrored track every wheelset's ΣY
/// is the negative of the original, sample by sample. Measured: within 1.6e-4 of the largest
/// force at rtol 1e-8 (1.2e-3 at the assessment's default 1e-5, falling with the tolerance:
/// the two runs take differently rounded steps through a lightly damped car); bound 1e-3.
#[test]
fn mirroring_the_track_mirrors_the_guiding_forces() {
    let car = car();
    let settings = AssessmentSettings {
        integrator: hunting_dynamics::nonlinear::IntegratorSettings {
            rtol: 1e-8,
            atol: 1e-11,
            ..Default::default()
        },
        ..AssessmentSettings::default()
    };
    let t = track(800.0);
    let v = 250.0 * KMH;
    let a = run_on_track(&car, v, &t, &settings).unwrap();
    let b = run_on_track(&car, v, &t.mirrored(), &settings).unwrap();
    let scale = a.signals.sum_y[0]
        .iter()
        .fold(0.0f64, |m, f| m.max(f.abs()));
    assert!(scale > 100.0, "an excited run: ΣY up to {scale} N");
    for i in 0..4 {
        let worst = a.signals.sum_y[i]
            .iter()
            .zip(&b.signals.sum_y[i])
            .map(|(x, y)| (x + y).abs())
            .fold(0.0f64, f64::max);
        assert!(
            worst < 1e-3 * scale,
            "wheelset {}: |ΣY + ΣY mirrored| up to {worst} N of {scale}",
            i + 1
        );
    }
}

/// Issue 28: on a stable hunting cycle, the per-branch figure (`cycle_forces` from the
/// shooting orbit's state, 4 s of whole periods) equals the ΣY rms of a long run on perfect
/// track that reached the cycle by itself after a kick, band-passed the same way (f ± 2 Hz,
/// `filter::band_pass`) and averaged over its last 20 s: within 2 % (the bound; the
/// two differ in the window only, whole periods of a settled cycle against 20 s of a run that
/// may still carry a little of its transient).
#[test]
fn a_cycle_s_guiding_forces_from_the_shooting_orbit_match_a_long_run_after_a_kick() {
    use hunting_dynamics::assessment::{cycle_forces, filter};
    use hunting_dynamics::nonlinear::{
        CarSystem, InitialState, ShootingSettings, ShootingStart, fold_by_shooting, simulate,
    };
    let car = car();
    // Above the default car's linear critical speed (380.9 km/h): the equilibrium is
    // unstable, so a kick ends on the cycle.
    let v = 400.0 * KMH;
    let settings = AssessmentSettings::default();
    let system = CarSystem::new(&car);
    let (duration, tail) = (60.0, 20.0);
    let run = simulate(
        &system,
        v,
        &InitialState::Disturbed { size: 10e-3 },
        duration,
        settings.sample_interval,
        &settings.integrator,
    )
    .expect("the long run");
    let last = run.states.last().expect("samples").clone();
    let shooting = ShootingSettings::default();
    let start = ShootingStart::by_simulation(&system, v, &last, 3.0, 5.0, &shooting.integrator)
        .expect("a cycle to start from");
    let branch = fold_by_shooting(&system, &start, &shooting).expect("shooting");
    let orbit = &branch.branch[0];
    assert!(
        (orbit.parameter - v).abs() < 1e-9,
        "first orbit at {} m/s",
        orbit.parameter
    );
    assert!(orbit.stable, "the cycle at 400 km/h is stable");
    let forces = cycle_forces(&car, v, &orbit.state, &settings).expect("cycle forces");
    // The long run's ΣY per wheelset, from the rail forces of each sample.
    let mut dx = vec![0.0; Car::STATES];
    let mut sum_y: [Vec<f64>; 4] = Default::default();
    for x in &run.states {
        let f = car.rhs_and_forces(v, x, &mut dx).expect("forces");
        for i in 0..4 {
            let r = &f[i].rail_forces;
            sum_y[i].push(r[0].lateral_outward - r[1].lateral_outward);
        }
    }
    let dt = settings.sample_interval;
    let frequency = 1.0 / orbit.period;
    let keep = (tail / dt) as usize;
    let long_rms = sum_y
        .iter()
        .map(|s| {
            let f = filter::band_pass(s, dt, frequency, 2.0);
            let t = &f[f.len() - keep..];
            (t.iter().map(|v| v * v).sum::<f64>() / keep as f64).sqrt()
        })
        .fold(0.0f64, f64::max);
    eprintln!(
        "cycle at 400 km/h: {:.3} Hz, ΣY rms {:.3} kN (orbit) vs {:.3} kN (60 s run), \
         amplitude {:.2} mm",
        frequency,
        forces.sum_y_rms * 1e-3,
        long_rms * 1e-3,
        orbit.amplitudes[0] * 1e3
    );
    assert!(
        (forces.sum_y_rms - long_rms).abs() <= 0.02 * long_rms,
        "ΣY rms {} N from the orbit, {} N from the long run",
        forces.sum_y_rms,
        long_rms
    );
}
