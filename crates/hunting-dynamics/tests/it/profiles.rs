//! Built-in profiles against the benchmark's SIMPACK files.

use hunting_dynamics::contact::{RailProfile, WheelProfile};

use crate::data;

/// Analytic S1002 against `MBench_S1002_v3.prw`: wheel-rail.md §1b finds 1.6e-6 mm at the file's
/// points; between points the file's spline adds its own interpolation error, so the check
/// evaluates at the data points through the spline (which passes through them): 1e-5 mm.
/// Beyond the joints at −26 and −35 mm the analytic profile is shifted by the steps the
/// printed coefficients leave there (`Profile::from_pieces` makes the pieces meet; measured
/// before: 3.66e-5 and 1.183e-4 mm), which the file keeps, so the bound grows by them there.
#[test]
fn s1002_matches_the_benchmark_file() {
    let analytic = WheelProfile::s1002();
    let file = WheelProfile::from_simpack(&data("profiles/MBench_S1002_v3.prw"), 0.070).unwrap();
    let mut worst: f64 = 0.0;
    for piece in file.profile.pieces() {
        let hunting_dynamics::contact::Piece::Cubic { start, .. } = piece else {
            panic!("file profiles are splines")
        };
        let u = start * 1e-3;
        if !(-0.069..=0.060).contains(&u) {
            continue;
        }
        let shifted = match u {
            u if u < -0.035 => 3.66e-8 + 1.183e-7,
            u if u < -0.026 => 3.66e-8,
            _ => 0.0,
        };
        worst = worst.max((analytic.profile.eval(u).z - file.profile.eval(u).z).abs() - shifted);
    }
    assert!(
        worst < 1e-8,
        "worst deviation beyond the continuity shifts {} mm",
        worst * 1e3
    );
}

/// The upright 60E1 rotated by 1:40 against `MBench_UIC60_v3.prr` (already canted, origin at
/// its highest point). wheel-rail.md §2a reports 0.020 mm rms. Measured here over |u| ≤ 30 mm:
/// rms 0.025 mm; the deviation is systematic, zero on the R300 crown and growing on the R80/R13
/// arcs to 0.06 mm at u = +28 mm and 0.027 mm at −29 mm (the benchmark's v3 profile is not
/// exactly the EN 13674-1 arcs), and reaches 0.13 mm only on the steep gauge/field corners where
/// a lateral offset of microns shows as a vertical one. Bounds: rms < 0.03 mm over |u| ≤ 30 mm and
/// max < 0.003 mm over the canted R300 crown (u from −17 to +2.5 mm; measured 0.0023 mm).
#[test]
fn inclined_uic60_matches_the_benchmark_file() {
    let rail = RailProfile::uic60();
    let file = RailProfile::from_simpack(
        &data("profiles/MBench_UIC60_v3.prr"),
        (1.0f64 / 40.0).atan(),
    )
    .unwrap();
    let alpha = (1.0f64 / 40.0).atan();
    let (ca, sa) = (alpha.cos(), alpha.sin());
    // Rotate the upright rail so its top tilts toward the gauge side (−u), which lifts the field side:
    // (u, z) → (u ca − z sa, u sa + z ca); then shift its highest point to the origin, the .prr convention (u positive toward the field side).
    let pts: Vec<(f64, f64)> = (-3600..=3600)
        .map(|i| {
            let u = i as f64 * 1e-5;
            let z = rail.profile.eval(u).z;
            (u * ca - z * sa, u * sa + z * ca)
        })
        .collect();
    let top = pts.iter().cloned().fold(
        (0.0, f64::NEG_INFINITY),
        |a, p| if p.1 > a.1 { p } else { a },
    );
    let (mut sum, mut count, mut worst_crown): (f64, usize, f64) = (0.0, 0, 0.0);
    for &(u, z) in &pts {
        let (u, z) = (u - top.0, z - top.1);
        if u.abs() > 0.030 {
            continue;
        }
        let d = file.profile.eval(u).z - z;
        sum += d * d;
        count += 1;
        if (-0.017..=0.0025).contains(&u) {
            worst_crown = worst_crown.max(d.abs());
        }
    }
    let rms = (sum / count as f64).sqrt();
    assert!(
        rms < 3e-5 && worst_crown < 3e-6,
        "rms {} mm, crown max {} mm",
        rms * 1e3,
        worst_crown * 1e3
    );
}
