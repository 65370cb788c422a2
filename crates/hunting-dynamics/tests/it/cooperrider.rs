//! DYTSI's Cooperrider car (peer case, `shared/reference/peer-cases/dytsi-cooperrider/`):
//! its transient case, invariants (centred creepages, mirror symmetry), the linear critical
//! speed against an independent sign change, and the RSGEO reader's errors.

use std::path::Path;

use hunting_dynamics::cooperrider::{CooperriderCar, CooperriderParams, RsgeoTable, state};
use hunting_dynamics::linear::{eigenvalues, max_real_part};
use hunting_dynamics::nonlinear::{CooperriderSystem, InitialState, IntegratorSettings, simulate};
use hunting_dynamics::{
    DynamicsError, LinearOutcome, LinearSettings, VehicleSpec, linear_critical_speed,
};

fn car() -> CooperriderCar {
    CooperriderCar::new(&CooperriderParams::dytsi(CooperriderParams::bundled_table())).unwrap()
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

#[test]
fn the_bundled_table_is_dytsis_and_the_vehicle_file_loads_it() {
    let t = RsgeoTable::from_file(&CooperriderParams::bundled_table()).unwrap();
    // −17.00 … +17.01 mm by 0.01 mm (peer-cases README).
    assert_eq!(t.rows(), 3402);
    assert_eq!(t.max_displacement(), 0.017);
    // The centred row of the file: N, δ, rolling radius at y = 0 (a knot: the spline is exact).
    let p = t.at(0.0).unwrap();
    assert!((p.normal_force - 6.6661236634e4).abs() < 1e-3);
    assert!((p.rolling_radius - 4.2488290000e-1).abs() < 1e-9);
    let file =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../designs/vehicles/dytsi-cooperrider.json");
    let spec = VehicleSpec::from_json_file(&file).unwrap();
    let VehicleSpec::Cooperrider(params) = spec else {
        panic!("{} is not a cooperrider vehicle", file.display());
    };
    let mut expected = CooperriderParams::dytsi(params.rsgeo_table.clone());
    expected.sources = params.sources.clone();
    assert_eq!(params, expected, "the vehicle file states DYTSI's values");
    assert!(params.rsgeo_table.is_file());
}

#[test]
fn dytsis_transient_case_decays() {
    // inputTransient-Cooperrider.xml: 40 m/s, leading wheelset 0.1 mm, the trailing bogie's
    // leading wheelset 8 mm, everything else at rest; 10 s.
    let car = car();
    let v = 40.0;
    let (mut x, _) = car.equilibrium_from(v, None).unwrap();
    x[state::wheelset(0) + state::Y] += 1e-4;
    x[state::wheelset(2) + state::Y] += 8e-3;
    let h = simulate(
        &CooperriderSystem::new(&car),
        v,
        &InitialState::State(x),
        10.0,
        0.01,
        &IntegratorSettings::default(),
    )
    .unwrap();
    assert!(h.derailment.is_none());
    let last = h.time.len() - 100;
    for w in 0..4 {
        let y = h.observable(w).unwrap();
        let late = max_abs(&y[last..]);
        // Decayed: below 5 % of the 8 mm start, the path-following classifier's
        // `decay_fraction` (measured: 4.8 µm, 0.06 %).
        assert!(
            late < 0.05 * 8e-3,
            "wheelset {w}: {late} m in the last second"
        );
    }
}

#[test]
fn the_centred_car_has_no_longitudinal_or_lateral_creepage() {
    let car = car();
    for v in [20.0, 60.0, 120.0] {
        let (x, _) = car.equilibrium_from(v, None).unwrap();
        let r0 = car.contact_constants().centred_rolling_radius;
        for w in 0..4 {
            let c = car.wheelset_contact(v, &x, w).unwrap();
            for (k, wheel) in c.wheels.iter().enumerate() {
                // Rounding of 1 − r/r0 with r = r0 (both from the same spline value).
                assert!(
                    wheel.creepages.longitudinal.abs() < 1e-12,
                    "{v} {w} {k}: {:?}",
                    wheel.creepages
                );
                assert!(
                    wheel.creepages.lateral.abs() < 1e-12,
                    "{v} {w} {k}: {:?}",
                    wheel.creepages
                );
                // Spin of a coned wheel at rest: ∓ sin δ0 / r0 (DYTSI `xi_fls`, `xi_frs`).
                let side = if k == 0 { -1.0 } else { 1.0 };
                let expected = side * wheel.contact_angle.sin() / r0;
                assert!((wheel.creepages.spin - expected).abs() < 1e-12 * expected.abs().max(1.0));
            }
        }
    }
}

#[test]
fn mirror_symmetry_gives_the_same_rates_and_eigenvalues() {
    let car = car();
    let v = 70.0;
    let (x0, _) = car.equilibrium_from(v, None).unwrap();
    // The equilibrium of the symmetric car is its own mirror image.
    let m0 = CooperriderCar::mirror(&x0);
    assert!(max_abs(&x0.iter().zip(&m0).map(|(a, b)| a - b).collect::<Vec<_>>()) < 1e-12);
    // A displaced, moving state (on the tread of one wheel and near the flange of the other).
    let mut x = x0.clone();
    for w in 0..4 {
        let o = state::wheelset(w);
        x[o + state::Y] += 1e-3 * (w as f64 + 1.5);
        x[o + state::Y_DOT] += 0.01;
        x[o + state::ROLL] += 2e-4;
        x[o + state::WS_YAW] += -1e-3;
        x[o + state::WS_YAW_DOT] += 0.02;
    }
    x[state::body(1) + state::Y] += 2e-3;
    x[state::body(0) + state::YAW] += 1e-4;
    let mx = CooperriderCar::mirror(&x);
    let (mut f, mut fm) = (vec![0.0; 66], vec![0.0; 66]);
    car.rhs(v, &x, &mut f).unwrap();
    car.rhs(v, &mx, &mut fm).unwrap();
    let mf = CooperriderCar::mirror(&f);
    let scale = max_abs(&f);
    let diff = max_abs(&mf.iter().zip(&fm).map(|(a, b)| a - b).collect::<Vec<_>>());
    // Rounding of force sums (~1e5 N × 1e-16 / 80 kg·m² ≈ 1e-13 of |f| ~ 1e2…1e4).
    assert!(diff < 1e-9 * scale, "f(Mx) − M f(x): {diff} of {scale}");
    let mut e = eigenvalues(&car.jacobian(v, &x).unwrap(), v).unwrap();
    let mut em = eigenvalues(&car.jacobian(v, &mx).unwrap(), v).unwrap();
    let key = |a: &hunting_dynamics::linear::Eigenvalue,
               b: &hunting_dynamics::linear::Eigenvalue| {
        a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im))
    };
    e.sort_by(key);
    em.sort_by(key);
    let biggest = e.iter().fold(0.0f64, |m, l| m.max(l.re.hypot(l.im)));
    for (a, b) in e.iter().zip(&em) {
        // The two Jacobians are similar (M J M) up to rounding: eigenvalue noise ≪ 1e-8 |λ|max.
        assert!(
            (a.re - b.re).hypot(a.im - b.im) < 1e-8 * biggest,
            "{a:?} vs {b:?}"
        );
    }
}

#[test]
fn the_linear_critical_speed_is_where_the_largest_real_part_changes_sign() {
    let car = car();
    let r = linear_critical_speed(&car, &LinearSettings::default()).unwrap();
    let LinearOutcome::Critical { speed, mode, .. } = &r.outcome else {
        panic!("no crossing: {:?}", r.outcome);
    };
    // Independently: the equilibrium and the full spectrum at Vc ± the search's own
    // tolerance (its final bracket is narrower, so both points lie outside it).
    let tolerance = LinearSettings::default().tolerance;
    let max_re = |v: f64| {
        let (x, _) = car.equilibrium_from(v, None).unwrap();
        max_real_part(&eigenvalues(&car.jacobian(v, &x).unwrap(), v).unwrap())
    };
    let (below, above) = (max_re(speed - tolerance), max_re(speed + tolerance));
    assert!(
        below < 0.0 && above > 0.0,
        "{below} at Vc − {tolerance}, {above} at Vc + {tolerance} m/s"
    );
    // The crossing mode is the one that goes unstable, a lateral bogie mode (|Re λ| at Vc
    // within the bracket: d Re λ / dV ≈ 0.04 /s per m/s measured between 100 and 120 m/s,
    // times the 0.1 km/h bracket, 1e-3 /s; 1e-2 allows a tenfold steeper crossing), not the
    // undamped 7.9 Hz bogie pitch (D4 = 0), whose Re λ ≈ −1e-7 /s is the largest at Vc.
    assert!(mode.eigenvalue.re.abs() < 1e-2, "{:?}", mode.eigenvalue);
    assert!(
        mode.frequency_hz > 1.0 && mode.frequency_hz < 7.0,
        "{} Hz",
        mode.frequency_hz
    );
}

#[test]
fn a_wheelset_past_the_table_is_a_derailment_not_a_panic() {
    let car = car();
    let mut x = vec![0.0; 66];
    x[state::wheelset(3) + state::Y] = 0.0171;
    let mut dx = vec![0.0; 66];
    let err = car.rhs(60.0, &x, &mut dx).unwrap_err();
    assert!(
        matches!(err, DynamicsError::Derailment { wheelset: 3, .. }),
        "{err}"
    );
}

fn parse(text: &str) -> DynamicsError {
    RsgeoTable::parse(text, Path::new("bad/RSGEO.dat")).unwrap_err()
}

fn row(y: f64) -> String {
    format!("{y:e} 66000 0.02 6e-3 6e-3 0.756 0.425 4.1 3.5 1.3 -5e-5 7e-5 0")
}

fn table(rows: &[String]) -> String {
    let mut s = String::from(
        "#\n\"rh\" \"N\" \"d\" \"a\" \"b\" \"p\" \"r\" \"c11\" \"c22\" \"c23\" \"z\" \"q\" \"l\"\n",
    );
    for r in rows {
        s.push_str(r);
        s.push('\n');
    }
    s
}

fn good_rows() -> Vec<String> {
    (-3..=3).map(|i| row(f64::from(i) * 1e-3)).collect()
}

#[test]
fn rsgeo_errors_name_file_line_and_field() {
    // Wrong column count on line 5 (header on line 2, rows from line 3).
    let mut rows = good_rows();
    rows[2] = "-1e-3 66000 0.02".to_string();
    let e = parse(&table(&rows)).to_string();
    assert!(
        e.contains("bad/RSGEO.dat:5") && e.contains("13 columns, found 3"),
        "{e}"
    );
    // Non-increasing y on line 6.
    let mut rows = good_rows();
    rows[3] = row(-2e-3);
    let e = parse(&table(&rows)).to_string();
    assert!(
        e.contains("bad/RSGEO.dat:6")
            && e.contains("lateral_displacement")
            && e.contains("increasing"),
        "{e}"
    );
    // NaN in the contact angle of line 4.
    let mut rows = good_rows();
    rows[1] = rows[1].replacen(" 0.02 ", " NaN ", 1);
    let e = parse(&table(&rows)).to_string();
    assert!(
        e.contains("bad/RSGEO.dat:4") && e.contains("contact_angle") && e.contains("finite"),
        "{e}"
    );
    // Not a number.
    let mut rows = good_rows();
    rows[0] = rows[0].replacen("0.425", "0.4x5", 1);
    let e = parse(&table(&rows)).to_string();
    assert!(e.contains(":3") && e.contains("rolling_radius"), "{e}");
    // No table at all, and garbage: errors, never panics.
    assert!(matches!(parse(""), DynamicsError::RsgeoFormat { .. }));
    assert!(parse("hello\n").to_string().contains("bad/RSGEO.dat:1"));
    assert!(parse("#\n").to_string().contains("at least 4 rows"));
    // A missing file names the file.
    let e = RsgeoTable::from_file(Path::new("no/such/RSGEO.dat"))
        .unwrap_err()
        .to_string();
    assert!(e.contains("no/such/RSGEO.dat"), "{e}");
}

/// The product's nonlinear critical speed (`nonlinear::critical_speed`) of the Cooperrider car
/// with a design job's settings: the full multi-start search, about 52 s on one core
/// (measured with `hunting nonlinear` on this code: 18 runs, two branches, 188.0 km/h on the
/// anti-phase branch, the cross-check keeping the cycle at 190.0 and decaying at 186.0 km/h).
/// A narrower search is not much cheaper (the path following of the two branches is most of
/// it: 47 s from 1.05 Vc and 2.5 mm alone) and one from a single start misses the lower
/// branch (a 10 mm start at 1.05 Vc with a 30 km/h step: 198.1 km/h), so CI runs the real one.
/// The answer is held to the physics rather than to a number: subcritical (below Vc), on the
/// flanges, and bracketed by the cross-check's time integration at V_n ± 2 km/h.
#[test]
fn the_nonlinear_critical_speed_is_a_flange_contact_fold_below_the_linear_one() {
    use hunting_dynamics::nonlinear::{CriticalSpeedSettings, critical_speed};
    let car = car();
    let r = linear_critical_speed(&car, &LinearSettings::default()).unwrap();
    let vc = r.outcome.critical_speed().unwrap();
    let mut settings = CriticalSpeedSettings::default();
    settings.shooting.min_parameter = settings.nonlinear.min_parameter;
    let analysis = critical_speed(&car, Some(vc), &settings).unwrap();
    let (vn, method) = analysis.critical().expect("a fold");
    eprintln!(
        "Cooperrider: Vc {vc:.2} m/s, Vn {vn:.2} m/s by {}",
        method.as_str()
    );
    // Subcritical: a stable cycle survives below the linear critical speed (seed §5).
    assert!(vn < vc, "Vn {vn} m/s, Vc {vc} m/s");
    let (path, _) = analysis.adopting();
    let lowest = path.lowest_cycle().expect("a cycle on the adopted branch");
    assert!(
        lowest.flange_contact,
        "the adopted branch runs on the flanges"
    );
    let check = analysis
        .last_cross_check()
        .expect("a cross-check ran")
        .as_ref()
        .expect("the cross-check integrated");
    assert!(check.agrees, "cross-check: {check:?}");
}
