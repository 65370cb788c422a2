//! Numbers for the report (run with `--ignored --nocapture`): linear critical
//! speeds of the default car on a knife-edge cone.

use hunting_dynamics::{Aerodynamics, LinearOutcome, LinearSettings, linear_critical_speed};

use crate::common::conical_car;

fn describe(outcome: &LinearOutcome) -> String {
    match outcome {
        LinearOutcome::Critical {
            speed,
            mode,
            kinematic,
            ..
        } => format!(
            "{:.1} km/h, {:.2} Hz, {:?}, kinematic ratio {:?}",
            speed * 3.6,
            mode.frequency_hz,
            mode.kind,
            kinematic.map(|k| (k.equivalent_conicity, k.ratio))
        ),
        other => format!("{other:?}"),
    }
}

#[test]
#[ignore = "prints report numbers"]
fn conical_car_critical_speeds() {
    for conicity in [0.05, 0.1, 0.15, 0.2] {
        for (name, aero) in [
            ("A", Aerodynamics::None),
            ("B", Aerodynamics::crosswind(5.4)),
            ("C", Aerodynamics::crosswind(10.7)),
        ] {
            let car = conical_car(conicity, aero);
            let r = linear_critical_speed(&car, &LinearSettings::default()).unwrap();
            println!(
                "cone λ={conicity} {name}: {} ({:?})",
                describe(&r.outcome),
                r.stats
            );
        }
    }
}

#[test]
#[ignore = "prints report numbers"]
fn default_car_critical_speeds() {
    use hunting_dynamics::{Car, VehicleParams};
    let p = VehicleParams::crh2_default();
    let t = std::time::Instant::now();
    let table = Car::contact_table(&p).unwrap();
    println!("contact table built in {:.2} s", t.elapsed().as_secs_f64());
    for (name, aero) in [
        ("A", Aerodynamics::None),
        ("B", Aerodynamics::crosswind(5.4)),
        ("C", Aerodynamics::crosswind(10.7)),
    ] {
        let car = Car::with_contact(&p, aero, table.clone(), Car::creep_law(&p)).unwrap();
        let t = std::time::Instant::now();
        let r = linear_critical_speed(&car, &LinearSettings::default()).unwrap();
        println!(
            "default car {name}: {} ({:?}) in {:.2} s",
            describe(&r.outcome),
            r.stats,
            t.elapsed().as_secs_f64()
        );
        if let LinearOutcome::Critical { mode, .. } = &r.outcome {
            println!(
                "  participation {:?}",
                mode.participation
                    .iter()
                    .map(|b| format!("{} {:.2}", b.body, b.share))
                    .collect::<Vec<_>>()
            );
        }
    }
}
