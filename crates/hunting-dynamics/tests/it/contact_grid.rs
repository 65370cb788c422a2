//! Contact that never gives up (issue 29): over a grid of the conditions a car meets — wheel
//! profile, rail inclination, gauge, flange-back spacing — the contact table is built to the
//! flange on both wheels, and its physics holds everywhere on it. The CI grid is the issue's
//! (1:20, 1:30, 1:40 × 1433, 1435, 1437 mm × LMA, S1002 on 60E1); the long grid (1:10 to 1:80,
//! 1430 to 1445 mm, three flange-back spacings) runs with `cargo test -- --ignored`.

use hunting_dynamics::contact::{
    ContactGeometry, ContactTable, PAIR_CONICITY_AMPLITUDE, PAIR_CONICITY_STEP, RailProfile,
    TrackGeometry, WheelProfile, pair_conicity,
};

/// How far the touch point may lie from its mirror image, in the wheel coordinate s, m. The
/// roll agrees to 1e-17 rad between the two sides; the touch point does not: where wheel and
/// rail are nearly conformal the gap is flat in s and Newton stops anywhere within δs of the
/// minimum (measured: 9e-9 m between the mirrored searches on LMA / 60E1 1:30 at 8.75 mm).
/// Δr then differs by tan γ·δs, so a node's bound is `MIRROR_TOUCH · tan γ` with γ the larger
/// contact angle there; 5e-8 m is five times the measured δs.
const MIRROR_TOUCH: f64 = 5e-8;

/// The properties every table in the grid must have.
///
/// - It is built (no error, no panic).
/// - Both flanges are reached within its lateral range: the left wheel as the wheelset moves
///   left, the right wheel as it moves right (beyond flange contact the table goes on over
///   the flange's climb, where the contact angle falls again).
/// - Mirror symmetry, an invariant of a symmetric wheelset on a symmetric track: the direct
///   contact at −y is the mirror image of the table's at y, at the table's nodes, to
///   [`MIRROR_TOUCH`]·tan γ (the table reads y < 0 as that mirror image).
/// - Δr(y) never decreases as the wheelset moves left (a wheel that climbs toward its flange
///   rolls on a larger radius: the profiles are convex toward the flange), to 1e-9 m.
/// - A centred wheelset has Δr = 0 and no roll, and the pair has an EN 15302 equivalent
///   conicity at 3 mm.
fn check(wheel_name: &str, wheel: &WheelProfile, rail: &RailProfile, track: &TrackGeometry) {
    let what = format!(
        "{wheel_name} on 60E1 1:{:.0}, gauge {:.1} mm, flange back {:.1} mm",
        1.0 / track.rail_inclination.tan(),
        track.gauge * 1e3,
        track.flange_back_spacing * 1e3
    );
    let table = ContactTable::build(wheel, rail, track)
        .unwrap_or_else(|e| panic!("{what}: the table was not built: {e}"));
    let (lo, hi) = table.range();
    let centre = table.at(0.0);
    assert!(
        centre.rolling_radius_difference().abs() < 1e-12 && centre.roll.abs() < 1e-12,
        "{what}: centred wheelset Δr {} roll {}",
        centre.rolling_radius_difference(),
        centre.roll
    );
    // Every 20 µm: finite, Δr non-decreasing, the flanges reached.
    let n = (hi / 2e-5).floor() as i64;
    let mut last = f64::NEG_INFINITY;
    let mut flange = [false; 2];
    let mut clearance = f64::INFINITY;
    for k in -n..=n {
        let y = k as f64 * 2e-5;
        let p = table.at(y);
        if y > 0.0 && p.left.on_flange {
            clearance = clearance.min(y);
        }
        flange[0] |= y > 0.0 && p.left.on_flange;
        flange[1] |= y < 0.0 && p.right.on_flange;
        let dr = p.rolling_radius_difference();
        assert!(dr.is_finite() && p.roll.is_finite(), "{what}: at {y} m");
        assert!(
            dr >= last - 1e-9,
            "{what}: Δr falls at {y} m: {last} → {dr}"
        );
        last = dr;
    }
    // Mirror symmetry: the table reads y < 0 as the mirror image of −y (`table.rs`), so it is
    // exact there by construction; what is physics is that the mirror image is the contact at
    // −y. At the table's nodes (every PAIR_CONICITY_STEP, contact solutions of the positive
    // half), the direct solution at −y agrees with the table's mirror image to
    // [`MIRROR_TOUCH`]·tan γ.
    let nodes = (hi / PAIR_CONICITY_STEP).floor() as i64;
    let mut roll = 0.0;
    for k in 0..=nodes {
        let y = k as f64 * PAIR_CONICITY_STEP;
        let m = table.at(-y);
        let direct = table
            .solver()
            .solve(-y, roll)
            .unwrap_or_else(|e| panic!("{what}: no direct contact at −{y} m: {e}"));
        roll = direct.roll;
        let gamma = m.left.contact_angle.max(m.right.contact_angle);
        assert!(
            (m.rolling_radius_difference() - direct.rolling_radius_difference()).abs()
                <= MIRROR_TOUCH * gamma.tan() + 1e-12,
            "{what}: Δr at −{y} m: mirror image {} against the direct contact {}",
            m.rolling_radius_difference(),
            direct.rolling_radius_difference()
        );
        assert_eq!(
            m.rolling_radius_difference(),
            -table.at(y).rolling_radius_difference(),
            "{what}: the table's mirror at ±{y} m"
        );
    }
    assert_eq!(
        flange,
        [true, true],
        "{what}: the flanges reached (left, right) within {:.1} mm",
        hi * 1e3
    );
    let conicity = pair_conicity(&table as &dyn ContactGeometry, PAIR_CONICITY_AMPLITUDE)
        .unwrap_or_else(|e| panic!("{what}: no equivalent conicity at 3 mm: {e}"));
    // Below 1 on the tread. Where the flange is reached within the 3 mm amplitude (a narrow
    // gauge with a wide flange back: S1002 on 1:10 at 1430 mm with 1363 mm has 1.5 mm of
    // clearance) the amplitude spans the flange and Δr/2y exceeds 1; EN 15302 defines the
    // equivalent conicity within the flange clearance only.
    assert!(
        conicity > 0.0 && (conicity < 1.0 || clearance < PAIR_CONICITY_AMPLITUDE),
        "{what}: conicity {conicity}, flange clearance {:.2} mm",
        clearance * 1e3
    );
    eprintln!(
        "{what}: range {:.2}…{:.2} mm, conicity {conicity:.3}, flange clearance {:.2} mm",
        lo * 1e3,
        hi * 1e3,
        clearance * 1e3
    );
}

/// The wheel profiles of the grid with their flange-back spacing: LMA on CRH wheelsets
/// (1.353 m), S1002 on European ones (1.360 m); `TrackGeometry`'s sources.
fn wheels() -> [(&'static str, WheelProfile, f64); 2] {
    [
        ("LMA", WheelProfile::lma(), 1.353),
        ("S1002", WheelProfile::s1002(), 1.360),
    ]
}

#[test]
fn every_table_of_the_ci_grid_reaches_both_flanges() {
    let rail = RailProfile::uic60();
    for (name, wheel, flange_back) in wheels() {
        for n in [20.0, 30.0, 40.0] {
            for gauge in [1.433, 1.435, 1.437] {
                let track = TrackGeometry {
                    gauge,
                    rail_inclination: (1.0f64 / n).atan(),
                    flange_back_spacing: flange_back,
                    ..TrackGeometry::default()
                };
                check(name, &wheel, &rail, &track);
            }
        }
    }
    // The long grid's first failure, kept in CI: LMA / 60E1 1:60, gauge 1440 mm, flange back
    // 1356 mm, where Δr fell by 1.4 µm at y = −7.44 mm. The cause was a 22 nm step of the
    // LMA profile at its R90 / R450 joint (arcs of rounded published centres), which put the
    // right wheel's touch on one side of the step, then the other; `Profile::from_pieces` now
    // makes the pieces meet.
    let track = TrackGeometry {
        gauge: 1.440,
        rail_inclination: (1.0f64 / 60.0).atan(),
        flange_back_spacing: 1.356,
        ..TrackGeometry::default()
    };
    check("LMA", &WheelProfile::lma(), &rail, &track);
}

#[test]
#[ignore = "the long grid, 2 × 6 × 4 × 3 tables (23 s in the debug profile): cargo test -- --ignored"]
fn every_table_of_the_long_grid_reaches_both_flanges() {
    let rail = RailProfile::uic60();
    for (name, wheel, flange_back) in wheels() {
        for n in [10.0, 20.0, 30.0, 40.0, 60.0, 80.0] {
            for gauge in [1.430, 1.435, 1.440, 1.445] {
                for d in [-0.003, 0.0, 0.003] {
                    let track = TrackGeometry {
                        gauge,
                        rail_inclination: (1.0f64 / n).atan(),
                        flange_back_spacing: flange_back + d,
                        ..TrackGeometry::default()
                    };
                    check(name, &wheel, &rail, &track);
                }
            }
        }
    }
}
