//! Manchester contact benchmark case A-2.2 (S1002 on UIC60 1:40, gauge 1435, flange back 1360, r0 460):
//! rigid 2-D geometry against the CONTACT reference outputs.

use hunting_dynamics::contact::{
    ContactEllipse, ContactGeometry, ContactMaterial, ContactTable, Creepages, KalkerShe,
    RailProfile, TrackGeometry, WheelContact, WheelProfile,
};

use crate::data;

/// One case of a CONTACT output: wheelset shift (mm, CONTACT's y: toward the right rail), contact
/// angle in the track frame (rad), contact position on the wheel and the rail (mm).
#[derive(Debug, Clone, Copy)]
struct Case {
    shift: f64,
    angle: f64,
    /// Elastic approach of the bodies, mm.
    approach: f64,
    /// Wheelset roll given to CONTACT, rad, in our sign (positive lifts the left side).
    roll: f64,
    wheel: f64,
    rail: f64,
    /// CONTACT's loads and creep solution of the patch (CONTACT's units: N, N/mm², and its
    /// creepages CKSI, CETA (dimensionless) and CPHI (1/mm)).
    patch: Patch,
}

/// The normal problem and the tangential (creep) problem of one contact patch as CONTACT
/// solved them: exact elastic half-space theory with Coulomb friction on the actual profiles
/// (non-Hertzian), creepages prescribed from the wheelset's motion.
#[derive(Debug, Clone, Copy)]
struct Patch {
    /// Normal force, N.
    normal: f64,
    /// Longitudinal and lateral (in the contact plane) creep forces, N (the wheel's sign: the
    /// force opposes the creepage, Fx = −f11 ξ in the linear range).
    fx: f64,
    fs: f64,
    /// Creepages ξ, η (dimensionless) and the spin φ, 1/m.
    creepage: [f64; 3],
    /// Peak pressure, MPa.
    pmax: f64,
}

/// Parses the first contact patch of every case of a `.ref_out` file.
fn parse(path: &str) -> Vec<Case> {
    let text = std::fs::read_to_string(data(path)).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut cases = Vec::new();
    let mut shift = f64::NAN;
    let mut roll = f64::NAN;
    let mut i = 0;
    while i < lines.len() {
        let l = lines[i].trim_start();
        if l.starts_with("S_WS") {
            let v: Vec<f64> = lines[i + 1]
                .split_whitespace()
                .map(|t| t.parse().unwrap())
                .collect();
            shift = v[1];
            // ROLL_WS has the sign of our roll (negative when the right wheel climbs its rail).
            roll = v[3];
        }
        if l.starts_with("----- DATA FOR CONTACT PATCH  1") {
            // "XCP(TR) YCP(TR) ZCP(TR) DELTCP(TR) YCP(R) ZCP(R)", values, blank, "XCP(W) YCP(W) ZCP(W)", values.
            let j = i + lines[i..]
                .iter()
                .position(|s| s.contains("DELTCP(TR)"))
                .unwrap();
            let v: Vec<f64> = lines[j + 1]
                .split_whitespace()
                .map(|t| t.parse().unwrap())
                .collect();
            let k = j + lines[j..]
                .iter()
                .position(|s| s.contains("XCP(W)"))
                .unwrap();
            let w: Vec<f64> = lines[k + 1]
                .split_whitespace()
                .map(|t| t.parse().unwrap())
                .collect();
            let a = k + lines[k..]
                .iter()
                .position(|s| s.contains("APPROACH"))
                .unwrap();
            let numbers = |line: usize| -> Vec<f64> {
                lines[line]
                    .split_whitespace()
                    .map(|t| t.parse().unwrap())
                    .collect()
            };
            let last = numbers(a + 1); // FN/G, FX/FSTAT/FN, FS/FSTAT/FN, APPROACH, PMAX
            let approach = last[3];
            let after = |label: &str| {
                i + lines[i..]
                    .iter()
                    .position(|s| s.trim_start().starts_with(label))
                    .unwrap()
                    + 1
            };
            let forces = numbers(after("FN ")); // FN, FX, FS, MN, ELAST.EN., FRIC.POWER
            let kinematic = numbers(after("CHI ")); // CHI, DQ, VELOC, CKSI, CETA, CPHI
            let patch = Patch {
                normal: forces[0],
                fx: forces[1],
                fs: forces[2],
                creepage: [kinematic[3], kinematic[4], kinematic[5] * 1e3],
                pmax: last[4],
            };
            cases.push(Case {
                shift,
                angle: v[3],
                wheel: w[1],
                rail: v[4],
                approach,
                roll,
                patch,
            });
        }
        i += 1;
    }
    cases
}

fn benchmark_table() -> ContactTable {
    let wheel = WheelProfile::from_simpack(&data("profiles/MBench_S1002_v3.prw"), 0.070).unwrap();
    let rail = RailProfile::from_simpack(
        &data("profiles/MBench_UIC60_v3.prr"),
        (1.0f64 / 40.0).atan(),
    )
    .unwrap();
    ContactTable::build(&wheel, &rail, &TrackGeometry::european()).unwrap()
}

/// Right wheel (the one driven toward its flange by CONTACT's positive shift, our y < 0).
/// CONTACT mirrors the right side, so its wheel and rail y are positive toward the field side,
/// like ours, and DELTCP is minus our track-frame angle.
///
/// The reference includes a yaw of 2.4 mrad/mm, which moves the contact longitudinally (XCP up to
/// −7 mm) and laterally by up to ~0.08 mm here, and an elastic approach of ~16 µm; both are
/// absent from a rigid zero-yaw model. Tolerances: on the tread (1.5–4.5 mm; measured ≤ 0.078 mm
/// and 0.3 mrad) 0.1 mm and 1 mrad; on the flange (≥ 7 mm; measured ≤ 0.077 mm and 8.1 mrad,
/// falling from 8.1 mrad at 7 mm to 1.4 at 10 mm) 0.1 mm and 10 mrad, the angle being the
/// quantity a 17–24 mrad yaw changes most at a 61° contact. The wheelset roll is the rigid roll
/// CONTACT was given (ROLL_WS): 2 % on the flange (measured ≤ 0.4 %), 10 % on the tread, where
/// the roll is 50–300 µrad and set by both contact points (measured 7 % at 1 mm). After a jump (1.0, 5.5–6.5 mm) the contact lies on nearly conformal
/// surfaces, where these effects move the patch by tenths of a millimetre: checked there to
/// 0.5 mm and 0.012 rad. Less than 0.3 mm past a rigid jump (0.5 mm: 0.29 mm past it; 5.0 mm:
/// 0.15 mm past it) the elastic patch still spans the old and the new contact region
/// (CONTACT's point is 2.5 and 0.57 mm from the rigid one): there the test checks that
/// CONTACT's point lies inside the rigid geometry's patch, i.e. its rigid gap is below the
/// reference's elastic approach.
#[test]
fn right_wheel_contact_positions_and_angles() {
    let table = benchmark_table();
    let cases = parse("manchester-a22/mbench_a22_right.ref_out");
    assert_eq!(cases.len(), 21);
    for c in &cases[1..] {
        let s = table.at(-c.shift * 1e-3);
        let just_after_jump = table.jumps().iter().any(|j| {
            let y = -j.lateral_displacement * 1e3;
            y < c.shift && c.shift - y < 0.3
        });
        if just_after_jump {
            // The right wheel at (y, φ) is the left wheel of the mirrored pose (−y, −φ).
            let solver = table.solver();
            let drop = solver.left_minimum_gap(c.shift * 1e-3, -s.roll).unwrap();
            let gap = solver.left_gap(c.shift * 1e-3, -s.roll, c.wheel * 1e-3, drop);
            assert!(
                gap < c.approach * 1e-3,
                "shift {}: rigid gap {} mm at the reference point",
                c.shift,
                gap * 1e3
            );
            continue;
        }
        assert!(
            (s.roll - c.roll).abs() < if c.shift >= 7.0 { 0.02 } else { 0.1 } * c.roll.abs(),
            "shift {}: roll {} vs {}",
            c.shift,
            s.roll,
            c.roll
        );
        let angle = s.right.contact_angle - s.roll; // track frame (module docs of contact.rs)
        let wheel = s.right.wheel_profile_position * 1e3;
        let rail = s.right.rail_profile_position * 1e3;
        let (pos_tol, angle_tol) = if (1.5..=4.5).contains(&c.shift) {
            (0.1, 0.001)
        } else if c.shift >= 7.0 {
            (0.1, 0.01)
        } else {
            (0.5, 0.012)
        };
        assert!(
            (wheel - c.wheel).abs() < pos_tol,
            "shift {}: wheel {wheel} vs {}",
            c.shift,
            c.wheel
        );
        assert!(
            (rail - c.rail).abs() < pos_tol,
            "shift {}: rail {rail} vs {}",
            c.shift,
            c.rail
        );
        assert!(
            (angle + c.angle).abs() < angle_tol,
            "shift {}: angle {angle} vs {}",
            c.shift,
            -c.angle
        );
    }
}

/// The jumps of the right-wheel contact (wheel-rail.md §6): between 0 and 0.5 mm, to the gauge
/// corner between 4.5 and 5.0 mm, to the flange (δ ≈ 66°) between 6.0 and 6.5 mm. The rigid
/// table must place a jump in each interval where the reference jumps, and none elsewhere
/// (apart from sub-0.1 mm steps at profile joints, which the reference's 0.5 mm grid cannot see).
#[test]
fn right_wheel_jumps_where_the_reference_does() {
    let table = benchmark_table();
    let cases = parse("manchester-a22/mbench_a22_right.ref_out");
    let big: Vec<f64> = table
        .jumps()
        .iter()
        .filter(|j| j.lateral_displacement < 0.0)
        .filter(|j| {
            (j.after.right.wheel_profile_position - j.before.right.wheel_profile_position).abs()
                > 1e-3
        })
        .map(|j| -j.lateral_displacement * 1e3)
        .collect();
    // Reference jumps: the wheel position changes by more than 5 mm between neighbouring cases
    // (the jumps are 7.9, 11.3 and 9.2 mm; the largest continuous step is 3.0 mm, 0.5 → 1.0 mm).
    let reference: Vec<(f64, f64)> = cases
        .windows(2)
        .filter(|w| (w[1].wheel - w[0].wheel).abs() > 5.0)
        .map(|w| (w[0].shift, w[1].shift))
        .collect();
    assert_eq!(reference, vec![(0.0, 0.5), (4.5, 5.0), (6.0, 6.5)]);
    let mut found: Vec<f64> = big.clone();
    found.sort_by(f64::total_cmp);
    assert_eq!(found.len(), 3, "jumps at {found:?} mm");
    for ((lo, hi), y) in reference.iter().zip(&found) {
        assert!(lo < y && y < hi, "jump at {y} mm outside ({lo}, {hi})");
    }
    // After the flange jump the contact angle is ≈ 66° (reference 1.1591 rad at 6.5 mm).
    let s = table.at(-6.5e-3);
    assert!((s.right.contact_angle - s.roll - 1.1591).abs() < 0.02);
}

/// Centred wheelset: CONTACT reports the left contact 1.873 mm field-side of the taping line at
/// 0.0290 rad, 8.660 mm gauge-side of the rail top. At y = 0 the S1002/UIC60 1:40 gap is nearly
/// conformal (the contact jumps at y ≈ ±0.21 mm), so the elastic patch's reference point and the
/// rigid minimum differ by ~1.4 mm. The physical statement tested: the reference point lies inside
/// the contact patch of the rigid geometry, i.e. its rigid gap is below CONTACT's elastic approach
/// (0.01596 mm); and the rigid contact is within 1.5 mm / 0.006 rad of it.
#[test]
fn centred_contact_lies_in_the_reference_patch() {
    let table = benchmark_table();
    let cases = parse("manchester-a22/mbench_a22_left.ref_out");
    let c0 = cases[0];
    assert_eq!(c0.shift, 0.0);
    // Left file: CONTACT's left wheel y points away from the field side.
    let (ref_wheel, ref_rail, ref_angle) = (-c0.wheel, -c0.rail, c0.angle);
    assert!((ref_wheel - 1.8726).abs() < 1e-9 && (ref_rail - -8.66).abs() < 1e-9);
    let s = table.at(0.0);
    let solver = table.solver();
    let drop = solver.left_minimum_gap(0.0, 0.0).unwrap();
    let gap = solver.left_gap(0.0, 0.0, ref_wheel * 1e-3, drop);
    assert!(
        gap < 1.596e-5,
        "rigid gap {} mm at the reference point",
        gap * 1e3
    );
    assert!((s.left.wheel_profile_position * 1e3 - ref_wheel).abs() < 1.5);
    assert!((s.left.rail_profile_position * 1e3 - ref_rail).abs() < 1.5);
    assert!((s.left.contact_angle - ref_angle).abs() < 0.006);
}

/// The benchmark's material (its `.inp`: GG 82 000 N/mm², POISS 0.28, FSTAT 0.3; the same
/// steel on both bodies).
fn benchmark_material() -> ContactMaterial {
    let nu = 0.28;
    ContactMaterial {
        young_modulus: 82e9 * 2.0 * (1.0 + nu),
        poisson_ratio: nu,
        friction: 0.3,
    }
}

/// K(e), the complete elliptic integral of the first kind, of the complementary modulus
/// k' = sqrt(1 − e²), by the arithmetic-geometric mean (Abramowitz & Stegun 17.6.1): written
/// here, apart from the crate's, as a second implementation.
fn elliptic_k(k_prime: f64) -> f64 {
    let (mut a, mut b) = (1.0f64, k_prime);
    while (a - b).abs() > 1e-15 * a {
        (a, b) = ((a + b) / 2.0, (a * b).sqrt());
    }
    std::f64::consts::PI / (2.0 * a)
}

/// Hertz's approach and peak pressure for the ellipse `e` under `normal` (Johnson, *Contact
/// Mechanics*, §3.5 and §4.2): p0 = 3N / (2π a b) and δ = p0 b K(e) / E* with b the minor
/// semi-axis, e² = 1 − (b/a)², 1/E* = 2 (1 − ν²) / E for two equal bodies.
fn hertz_approach_and_peak(
    normal: f64,
    e: ContactEllipse,
    material: &ContactMaterial,
) -> (f64, f64) {
    let (major, minor) = (e.a.max(e.b), e.a.min(e.b));
    let p0 = 3.0 * normal / (2.0 * std::f64::consts::PI * e.a * e.b);
    let e_star = material.young_modulus / (2.0 * (1.0 - material.poisson_ratio.powi(2)));
    (p0 * minor * elliptic_k(minor / major) / e_star, p0)
}

/// How far our Hertz ellipse's peak pressure and approach may lie from CONTACT's, relative,
/// on a wide tread patch (both semi-axes ≥ 1 mm). Both are half-space elasticity with the
/// same E and ν; Hertz replaces the gap between the profiles by its quadratic at the contact
/// point, CONTACT solves on the actual gap with 0.2 mm elements. Where the gap is nearly
/// quadratic over the patch they agree to a few tenths of a per cent (measured: ≤ 0.5 % at
/// 1.5–4.5 mm on the right wheel and 0.5–10 mm on the left); 0.8 mm past the contact jump at
/// 0.21 mm (right wheel, 1.0 mm) the surfaces are nearly conformal, the gap is not quadratic
/// over the patch, and the peak pressure differs by 2.6 % (the position test allows 0.5 mm
/// there for the same reason). 3 % covers that case, the worst the tread has.
const HERTZ_TREAD: f64 = 0.03;

/// The same on a narrow patch (a semi-axis under 1 mm: the gauge corner and the flange,
/// 5.5–10 mm on the right wheel): the 0.7–2 mm wide patch lies across the rail's 13 mm gauge
/// corner radius and the S1002 flange root, whose curvature changes within the patch, so
/// the quadratic gap at the contact point is a coarser model there (measured: ≤ 2.4 % in the
/// peak pressure, 0.6 % in the approach; 4.4 % at 6.0 mm, 0.2 mm before the jump to the
/// flange). An estimate with a margin over those figures, not a bound from theory.
const HERTZ_NARROW: f64 = 0.05;

/// How far the Kalker + Shen–Hedrick–Elkins creep forces may lie from CONTACT's, as a share of
/// μN, on a wide tread patch: SHE against exact Kalker theory differs by up to 0.039 μN at the
/// knee of the pure-creepage curve (wheel-rail.md §5, the table of `creep.rs`'s test), the
/// largest difference of the two theories there; the spin here is small (|φ| √(ab) ≤ 1e-4).
/// Measured: ≤ 0.027 μN.
const SHE_TREAD: f64 = 0.04;

/// The same on the gauge corner and the flange, where the spin creepage is large (contact
/// angle up to 66°, φ ≈ sin δ / r0 ≈ 2 1/m, |φ| √(ab) ≈ 3e-3, as large as the translational
/// creepages): SHE saturates Kalker's linear spin terms together with the others, which
/// misplaces the force direction under large spin (the reason for Polach's 2000 spin
/// correction, Vehicle Syst. Dyn. 33 suppl.). Measured: ≤ 0.074 μN in Fx, 0.045 in Fy. An
/// estimate with a margin over those figures, from no published bound.
const SHE_NARROW: f64 = 0.1;

/// Our chain on CONTACT's single-patch cases: CONTACT's normal force on our contact point's
/// Hertz ellipse (curvatures of our rigid geometry) gives the approach and the peak pressure,
/// and CONTACT's creepages through Kalker's linear theory with the Shen–Hedrick–Elkins
/// saturation give the creep forces. Left out, as in the position test: a case less than
/// 0.3 mm past a rigid jump of the contact (the centred one among them), where the elastic
/// patch still spans the old and the new contact region and no single ellipse describes it.
#[test]
fn hertz_and_creep_forces_against_contact() {
    let table = benchmark_table();
    let material = benchmark_material();
    let law = KalkerShe::new(material);
    let mut checked = [0usize; 2];
    for (file, right) in [
        ("manchester-a22/mbench_a22_right.ref_out", true),
        ("manchester-a22/mbench_a22_left.ref_out", false),
    ] {
        for c in parse(file) {
            let just_after_jump = table.jumps().iter().any(|j| {
                let y = -j.lateral_displacement * 1e3;
                y < c.shift && c.shift - y < 0.3
            });
            if just_after_jump {
                continue;
            }
            let s = table.at(-c.shift * 1e-3);
            let contact: &WheelContact = if right { &s.right } else { &s.left };
            let p = c.patch;
            let e = law.ellipse(p.normal, contact);
            let (approach, peak) = hertz_approach_and_peak(p.normal, e, &material);
            let f = law.forces_on_ellipse(
                p.normal,
                e,
                &Creepages {
                    longitudinal: p.creepage[0],
                    lateral: p.creepage[1],
                    spin: p.creepage[2],
                },
            );
            let narrow = e.a.min(e.b) < 1e-3;
            let (hertz, she) = if narrow {
                (HERTZ_NARROW, SHE_NARROW)
            } else {
                (HERTZ_TREAD, SHE_TREAD)
            };
            checked[usize::from(narrow)] += 1;
            let what = format!(
                "{} wheel at {} mm ({} patch, a {:.2} b {:.2} mm)",
                if right { "right" } else { "left" },
                c.shift,
                if narrow { "narrow" } else { "wide" },
                e.a * 1e3,
                e.b * 1e3
            );
            let relative = |ours: f64, theirs: f64| (ours / theirs - 1.0).abs();
            assert!(
                relative(peak / 1e6, p.pmax) < hertz,
                "{what}: peak pressure {:.0} MPa, CONTACT {:.0}",
                peak / 1e6,
                p.pmax
            );
            assert!(
                relative(approach * 1e3, c.approach) < hertz,
                "{what}: approach {:.5} mm, CONTACT {:.5}",
                approach * 1e3,
                c.approach
            );
            let limit = material.friction * p.normal;
            for (name, ours, theirs) in [("Fx", f.longitudinal, p.fx), ("Fy", f.lateral, p.fs)] {
                assert!(
                    (ours - theirs).abs() < she * limit,
                    "{what}: {name} {:.3} μN, CONTACT {:.3}",
                    ours / limit,
                    theirs / limit
                );
            }
        }
    }
    // What was compared: the tread cases of both wheels and the right wheel's gauge corner
    // and flange (41 of 42 cases have one patch; 4 lie just past a jump).
    assert!(checked[0] >= 25 && checked[1] >= 8, "checked {checked:?}");
}
