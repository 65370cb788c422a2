//! Contact tables: interpolation error against the direct computation, symmetry, speed of building.

use hunting_dynamics::contact::{ContactGeometry, ContactTable, TrackGeometry};

/// Interpolation error of the LMA/60E1 table at cell midpoints (the worst place for a cubic)
/// against the direct solver, away from jumps (±0.1 mm). Measured: 4.1e-7 m on the rolling
/// radius and Δr, 5.1e-5 rad on the contact angle, both where the contact crosses the tangent
/// joint of the R450 arc and the 1:40 line (y ≈ 2.2 mm): the curvature jumps there, so r(y)
/// has a kink that a cubic through 0.05 mm knots rounds off by ~h·Δ(dr/dy)/8. Elsewhere the
/// error is below 1e-8 m. Bounds: 5e-7 m and 1e-4 rad (the measured values plus ~20 %, so that
/// a change of the interpolant or the knot refinement that makes it worse fails).
#[test]
fn interpolation_error_against_direct_computation() {
    let track = TrackGeometry::default();
    let table = ContactTable::lma_60e1(&track).unwrap();
    let solver = table.solver();
    let jumps: Vec<f64> = table
        .jumps()
        .iter()
        .map(|j| j.lateral_displacement)
        .collect();
    let (mut worst_r, mut worst_angle): (f64, f64) = (0.0, 0.0);
    for i in -395..395 {
        let y = (i as f64 + 0.5) * 5e-5;
        if jumps.iter().any(|j| (j - y).abs() < 1e-4) {
            continue;
        }
        let t = table.at(y);
        let d = solver.solve(y, t.roll).unwrap();
        worst_r = worst_r.max((t.left.rolling_radius - d.left.rolling_radius).abs());
        worst_r =
            worst_r.max((t.rolling_radius_difference() - d.rolling_radius_difference()).abs());
        worst_angle = worst_angle.max((t.left.contact_angle - d.left.contact_angle).abs());
    }
    eprintln!(
        "LMA/60E1 interpolation error: radius {:.3e} m, angle {:.3e} rad",
        worst_r, worst_angle
    );
    assert!(
        worst_r < 5e-7 && worst_angle < 1e-4,
        "radius {worst_r}, angle {worst_angle}"
    );
}

/// Invariant: a symmetric wheelset on a symmetric track gives a mirror-symmetric table:
/// Δr(−y) = −Δr(y), roll(−y) = −roll(y), left(y) = right(−y).
#[test]
fn table_is_mirror_symmetric() {
    let table = ContactTable::lma_60e1(&TrackGeometry::default()).unwrap();
    for i in 0..200 {
        let y = i as f64 * 9.7e-5;
        let (p, m) = (table.at(y), table.at(-y));
        assert!(
            (p.rolling_radius_difference() + m.rolling_radius_difference()).abs() < 1e-9,
            "Δr at {y}"
        );
        assert!((p.roll + m.roll).abs() < 1e-9);
        assert!((p.left.contact_angle - m.right.contact_angle).abs() < 1e-7);
    }
    // Centred: zero Δr and roll, positive equal contact angles ≈ the 1:40 tread.
    let c = table.at(0.0);
    assert!(c.rolling_radius_difference().abs() < 1e-12 && c.roll.abs() < 1e-12);
    assert!((c.left.contact_angle - 0.025).abs() < 1e-3);
    assert!((table.half_contact_distance() - 0.7465).abs() < 0.01);
}

#[test]
fn the_table_does_not_depend_on_the_number_of_threads() {
    // The two sides of the centre, the jump search and the knot bisections run in
    // parallel; each keeps its serial order, so one and two threads must build the same
    // table.
    let build = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("a thread pool")
            .install(|| ContactTable::lma_60e1(&TrackGeometry::default()).expect("table"))
    };
    let (one, two) = (build(1), build(2));
    for k in -2000..=2000 {
        let y = k as f64 * 1e-5;
        assert_eq!(one.at(y), two.at(y), "y = {y}");
    }
}

/// The table's quick flange test (two cubics) answers as its full lookup does, everywhere:
/// on the tread, at the jumps to the flange root (±1e-9 m around each), on the flange and
/// beyond the range; and the flanges are reached (so the comparison covers both answers).
#[test]
fn the_quick_flange_test_agrees_with_the_full_lookup() {
    let table = ContactTable::lma_60e1(&TrackGeometry::default()).unwrap();
    let mut ys: Vec<f64> = (-4400..=4400).map(|i| i as f64 * 5e-6).collect();
    for j in table.jumps() {
        ys.extend([-1e-9, 0.0, 1e-9].map(|d| j.lateral_displacement + d));
    }
    let mut flange = [false; 2];
    for y in ys {
        let c = table.at(y);
        let full = [c.left.on_flange, c.right.on_flange];
        assert_eq!(table.on_flange(y), full, "y = {y:e} m");
        flange[0] |= full[0];
        flange[1] |= full[1];
    }
    assert_eq!(
        flange,
        [true, true],
        "both flanges are reached within ±22 mm"
    );
}
