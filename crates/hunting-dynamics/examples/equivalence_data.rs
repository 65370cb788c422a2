//! Prints the linear critical speed and the shooting fold from the Hopf point
//! for cases 1, 25 and 49 of the L49 design in situations A, B and C, one JSON
//! line each (the frozen data of tests/it/equivalence.rs). Run:
//! `cargo run --release -p hunting-dynamics --example equivalence_data`.

use hunting_dynamics::nonlinear::{CarSystem, ShootingSettings, fold_from_hopf};
use hunting_dynamics::{Aerodynamics, Car, LinearSettings, VehicleParams, linear_critical_speed};

fn main() {
    let names = [
        "lateral_damper.damping",
        "lateral_damper.series_stiffness",
        "primary.lateral_stiffness",
        "primary.longitudinal_stiffness",
        "secondary.horizontal_stiffness",
        "secondary.vertical_stiffness",
        "yaw_damper.damping",
        "yaw_damper.series_stiffness",
    ];
    let cases: [(u32, [f64; 8]); 3] = [
        (
            1,
            [
                96432.0, 28126000.0, 4501800.0, 11234000.0, 130954.0, 812456.0, 200900.0, 7232400.0,
            ],
        ),
        (
            25,
            [
                117600.0, 34300000.0, 5490000.0, 13700000.0, 159700.0, 812456.0, 245000.0,
                8820000.0,
            ],
        ),
        (
            49,
            [
                138768.0, 40474000.0, 6478200.0, 16166000.0, 188446.0, 812456.0, 289100.0,
                10407600.0,
            ],
        ),
    ];
    for (case, values) in cases {
        let mut p = VehicleParams::crh2_default();
        for (n, v) in names.iter().zip(values) {
            p.set(n, v).expect("parameter");
        }
        for (situation, wind) in [("A", None), ("B", Some(5.4)), ("C", Some(10.7))] {
            let aero = wind.map_or(Aerodynamics::None, Aerodynamics::crosswind);
            let car = Car::new(&p, aero).expect("car");
            let t = std::time::Instant::now();
            let lin = linear_critical_speed(&car, &LinearSettings::default()).expect("linear");
            let t_lin = t.elapsed().as_secs_f64();
            let vc = lin.outcome.critical_speed().expect("critical");
            let t = std::time::Instant::now();
            let system = CarSystem::new(&car);
            let attempt = fold_from_hopf(&system, vc, 1e-4, &ShootingSettings::default());
            if let Err(e) = &attempt {
                eprintln!("case {case} {situation}: {e}");
            }
            let fold = attempt.ok().and_then(|r| {
                r.fold
                    .map(|f| (f.parameter, f.amplitude, r.stats.rhs_evaluations))
            });
            let t_fold = t.elapsed().as_secs_f64();
            println!(
                "{{\"case\": {case}, \"situation\": \"{situation}\", \"linear_critical_speed_kmh\": {:.6}, \"hopf_fold_kmh\": {}, \"hopf_fold_amplitude_mm\": {}, \"fold_rhs_evaluations\": {}, \"scan_points\": {}, \"refinement_points\": {}, \"linear_s\": {t_lin:.4}, \"fold_s\": {t_fold:.3}}}",
                vc * 3.6,
                fold.map_or("null".into(), |f| format!("{:.6}", f.0 * 3.6)),
                fold.map_or("null".into(), |f| format!("{:.6}", f.1 * 1e3)),
                fold.map_or("null".into(), |f| f.2.to_string()),
                lin.stats.scan_points,
                lin.stats.refinement_points,
            );
        }
    }
}
