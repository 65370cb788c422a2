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

/// Seed Table 1, levels 1..7 of the eight factors (registry order).
const TABLE1: [[f64; 7]; 8] = [
    [
        11_234_000.0,
        12_056_000.0,
        12_878_000.0,
        13_700_000.0,
        14_522_000.0,
        15_344_000.0,
        16_166_000.0,
    ],
    [
        4_501_800.0,
        4_831_200.0,
        5_160_600.0,
        5_490_000.0,
        5_819_400.0,
        6_148_800.0,
        6_478_200.0,
    ],
    [
        7_232_400.0,
        7_761_600.0,
        8_290_800.0,
        8_820_000.0,
        9_349_200.0,
        9_878_400.0,
        10_407_600.0,
    ],
    [
        200_900.0, 215_600.0, 230_300.0, 245_000.0, 259_700.0, 274_400.0, 289_100.0,
    ],
    [
        28_126_000.0,
        30_184_000.0,
        32_242_000.0,
        34_300_000.0,
        36_358_000.0,
        38_416_000.0,
        40_474_000.0,
    ],
    [
        96_432.0, 103_488.0, 110_544.0, 117_600.0, 124_656.0, 131_712.0, 138_768.0,
    ],
    [
        130_954.0, 140_536.0, 150_118.0, 159_700.0, 169_282.0, 178_864.0, 188_446.0,
    ],
    [
        812_456.0,
        871_904.0,
        931_352.0,
        990_800.0,
        1_050_248.0,
        1_109_696.0,
        1_169_144.0,
    ],
];

#[test]
#[ignore = "prints report numbers"]
fn table1_levels_1_and_7() {
    use hunting_dynamics::parameters::REGISTRY;
    use hunting_dynamics::{Car, VehicleParams};
    let base = VehicleParams::crh2_default();
    for (k, levels) in TABLE1.iter().enumerate() {
        assert_eq!(
            base.get(REGISTRY[k].name),
            Some(levels[3]),
            "level 4 is the default"
        );
    }
    let table = Car::contact_table(&base).unwrap();
    let speed = |p: &VehicleParams, aero: Aerodynamics| {
        let car = Car::with_contact(p, aero, table.clone(), Car::creep_law(p)).unwrap();
        let r = linear_critical_speed(&car, &LinearSettings::default()).unwrap();
        match r.outcome {
            LinearOutcome::Critical { speed, mode, .. } => format!(
                "{:7.1} ({:.2} Hz {:?})",
                speed * 3.6,
                mode.frequency_hz,
                mode.kind
            ),
            other => format!("{other:?}"),
        }
    };
    for (name, aero) in [
        ("A", Aerodynamics::None),
        ("B", Aerodynamics::crosswind(5.4)),
        ("C", Aerodynamics::crosswind(10.7)),
    ] {
        println!(
            "situation {name}: all level 4: {}",
            speed(&base, aero.clone())
        );
        for (k, levels) in TABLE1.iter().enumerate() {
            let mut lo = base.clone();
            lo.set(REGISTRY[k].name, levels[0]).unwrap();
            let mut hi = base.clone();
            hi.set(REGISTRY[k].name, levels[6]).unwrap();
            println!(
                "  factor {} {:34} level 1: {}  level 7: {}",
                k + 1,
                REGISTRY[k].name,
                speed(&lo, aero.clone()),
                speed(&hi, aero.clone())
            );
        }
    }
}
