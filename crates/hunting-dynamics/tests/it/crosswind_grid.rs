//! The equilibrium under wind on any wheel/rail pair (issue 39): over LMA and S1002 on 60E1 at
//! 1:20, 1:40 and 1:80 × gauges 1430, 1435 and 1440 mm × crosswinds 0, 5.4, 10.7 and 15 m/s,
//! the linear analysis never fails for want of an equilibrium (a wheel lift is an outcome, not
//! a failure), and each equilibrium is the mirror image of the one under the mirrored wind: the
//! car and the contact table are mirror-symmetric (the table reads y < 0 as the mirror of −y),
//! so the solver must find the same equilibrium either way, contact jumps included, and the
//! same eigenvalues and critical speed (vehicle.md §5, "Mirror symmetry").

use hunting_dynamics::car::state;
use hunting_dynamics::{
    Aerodynamics, Car, DynamicsError, LinearOutcome, LinearSettings, VehicleParams,
    linear_critical_speed,
};
use rayon::prelude::*;

/// How far an equilibrium may lie from the mirror image of the mirrored wind's, in any
/// position (m, rad) or node (m). Newton stops at a residual of 1e-8 m/s² (`NewtonSettings`);
/// the softest static stiffness per unit mass the wheelsets see (gravitational, ≈ 1e3 N/m per
/// kg on a near-cylindrical tread) turns that into ≈ 1e-11 m; the car body's roll on its air
/// springs (≈ 10 s⁻² per rad) into ≈ 1e-9 rad. Measured: below 2e-10 over the grid. 1e-8 is
/// that bound with a margin of ten.
const MIRROR: f64 = 1e-8;

fn car(wheel: &str, inclination: f64, gauge: f64, wind: Option<f64>) -> Car {
    let mut p = VehicleParams::crh2_default();
    p.wheel_rail.wheel_profile = wheel.to_owned();
    // The S1002 wheelset's flange-back spacing (designs/vehicles/crh2-s1002.json).
    if wheel == "S1002" {
        p.wheel_rail.back_to_back = 1.360;
    }
    p.wheel_rail.rail_inclination = inclination;
    p.wheel_rail.track_gauge = gauge;
    let aero = wind.map_or(Aerodynamics::None, Aerodynamics::crosswind);
    Car::new(&p, aero).unwrap_or_else(|e| panic!("{wheel} 1/{inclination} {gauge}: {e}"))
}

#[test]
fn every_pair_has_an_equilibrium_under_wind_and_its_mirror_image() {
    let mut cases = Vec::new();
    for wheel in ["LMA", "S1002"] {
        for ratio in [20.0f64, 40.0, 80.0] {
            for gauge in [1.430, 1.435, 1.440] {
                cases.push((wheel, (1.0 / ratio).atan(), gauge, ratio));
            }
        }
    }
    let failures: Vec<String> = cases
        .par_iter()
        .flat_map_iter(|&(wheel, inclination, gauge, ratio)| {
            let what = format!("{wheel} on 60E1 1:{ratio:.0}, gauge {:.0} mm", gauge * 1e3);
            let base = car(wheel, inclination, gauge, None);
            let mut problems = Vec::new();
            for wind in [0.0, 5.4, 10.7, 15.0] {
                let plus = base.with_aerodynamics(Aerodynamics::crosswind(wind));
                let minus = base.with_aerodynamics(Aerodynamics::crosswind(-wind));
                // The linear analysis, as a job runs it.
                let result = linear_critical_speed(&plus, &LinearSettings::default());
                let top = match &result {
                    Ok(r) => match &r.outcome {
                        LinearOutcome::Critical { speed, .. } => *speed,
                        LinearOutcome::StableToLimit { speed_max, .. } => *speed_max,
                        LinearOutcome::WheelLift { stable_to, .. } => stable_to.unwrap_or(0.0),
                        LinearOutcome::UnstableAtMinimum { .. } => 50.0 / 3.6,
                    },
                    Err(e) => {
                        problems.push(format!("{what}, wind {wind} m/s: linear analysis: {e}"));
                        continue;
                    }
                };
                // vehicle.md §5: mirroring the crosswind leaves the eigenvalues unchanged, so the
                // mirrored wind's analysis gives the same outcome and, at the scan's first
                // speed (the same 50 km/h for both), the same eigenvalues, to the
                // central-difference Jacobian's relative accuracy (1e-6, `numerics`).
                if let (Ok(a), Ok(b)) = (&result, linear_critical_speed(&minus, &LinearSettings::default())) {
                    let (sa, sb) = (a.outcome.critical_speed(), b.outcome.critical_speed());
                    let same_speed = match (sa, sb) {
                        (Some(x), Some(y)) => (x - y).abs() < 1e-3 / 3.6,
                        (None, None) => true,
                        _ => false,
                    };
                    if !same_speed {
                        problems.push(format!("{what}, wind ±{wind} m/s: critical speeds {sa:?} / {sb:?}"));
                    }
                    if let (Some(ea), Some(eb)) = (a.root_locus.eigenvalues.first(), b.root_locus.eigenvalues.first()) {
                        let gap = ea
                            .iter()
                            .map(|p| {
                                eb.iter()
                                    .map(|q| (p.re - q.re).hypot(p.im - q.im) / (1.0 + p.re.hypot(p.im)))
                                    .fold(f64::INFINITY, f64::min)
                            })
                            .fold(0.0f64, f64::max);
                        if gap.is_nan() || gap > 1e-6 || ea.len() != eb.len() {
                            problems.push(format!("{what}, wind ±{wind} m/s: eigenvalues {gap:.2e} apart"));
                        }
                    }
                }
                // The equilibria either way at five speeds up to the linearisation speed.
                for k in 1..=5 {
                    let v = top * f64::from(k) / 5.0;
                    if v <= 0.0 {
                        continue;
                    }
                    let (a, b) = match (plus.equilibrium(v), minus.equilibrium(v)) {
                        (Ok(a), Ok(b)) => (a, b),
                        (Err(DynamicsError::WheelLift { .. }), Err(DynamicsError::WheelLift { .. })) => continue,
                        (a, b) => {
                            problems.push(format!(
                                "{what}, wind ±{wind} m/s at {:.1} km/h: {:?} / {:?}",
                                v * 3.6,
                                a.err().map(|e| e.to_string()),
                                b.err().map(|e| e.to_string())
                            ));
                            continue;
                        }
                    };
                    let mirrored = state::mirror(&b);
                    let gap = a
                        .iter()
                        .zip(&mirrored)
                        .map(|(p, q)| (p - q).abs())
                        .fold(0.0f64, f64::max);
                    if gap.is_nan() || gap > MIRROR {
                        problems.push(format!(
                            "{what}, wind ±{wind} m/s at {:.1} km/h: the equilibria are {gap:.2e} \
                             from mirror images",
                            v * 3.6
                        ));
                    }
                    if wind == 0.0 && a.iter().any(|p| p.abs() > MIRROR) {
                        problems.push(format!(
                            "{what}: the windless equilibrium is not the centred state at {:.1} km/h",
                            v * 3.6
                        ));
                    }
                }
            }
            problems
        })
        .collect();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}

/// A case built to sit on a contact jump (issue 39): the S1002 / 60E1 1:40 car at 700 km/h in a
/// 5.4 m/s crosswind, whose trailing wheelsets' equilibrium lies on the jump at +0.2261 mm
/// (`hunting contact --wheel s1002`). The equilibrium says so (both trailing wheelsets pinned,
/// each with a share θ in [0, 1]); it is Filippov's: the blend θ f(y_J⁻) + (1 − θ) f(y_J⁺) of
/// the pinned wheelsets' accelerations vanishes, while neither one-sided value does; and the
/// linear analysis gets two one-sided states there, each beyond the Jacobian's step.
#[test]
fn an_equilibrium_on_a_contact_jump_is_filippovs_and_said() {
    use hunting_dynamics::car::equilibrium::{EquilibriumMethod, NEAR_JUMP};
    let base = car("S1002", (1.0f64 / 40.0).atan(), 1.435, None);
    let windy = base.with_aerodynamics(Aerodynamics::crosswind(5.4));
    let speed = 700.0 / 3.6;
    let (x, info) = windy.equilibrium_with_info(speed, None).unwrap();
    assert_ne!(info.method, EquilibriumMethod::Newton, "{info:?}");
    let pinned: Vec<usize> = info.pinned.iter().map(|p| p.wheelset).collect();
    assert_eq!(pinned, vec![1, 3], "{info:?}");
    let mut dx = vec![0.0; Car::STATES];
    for p in &info.pinned {
        assert!((0.0..=1.0).contains(&p.share_below), "{p:?}");
        assert_eq!(x[state::wheelset_lateral(p.wheelset)], p.jump);
        // The one-sided lateral accelerations at the jump, 1e-9 m either side.
        let mut side = |offset: f64| {
            let mut s = x.clone();
            for q in &info.pinned {
                s[state::wheelset_lateral(q.wheelset)] = q.jump + offset;
            }
            windy.rhs(speed, &s, &mut dx).unwrap();
            dx[state::velocity(state::wheelset_lateral(p.wheelset))]
        };
        let (below, above) = (side(-1e-9), side(1e-9));
        let blend = p.share_below * below + (1.0 - p.share_below) * above;
        // Newton's tolerance on the residual (NewtonSettings: 1e-8 m/s²), against one-sided
        // values of the size of the jump in the contact forces over the wheelset mass.
        assert!(blend.abs() < 1e-8, "blend {blend}");
        assert!(below.abs() > 1e-3 && above.abs() > 1e-3, "{below} {above}");
        assert!(
            below * above < 0.0,
            "the jump must change the sign: {below} {above}"
        );
    }
    let sides = windy.one_sided_states(&x);
    assert_eq!(sides.len(), 2);
    for p in &info.pinned {
        let i = state::wheelset_lateral(p.wheelset);
        assert!(sides[0][i] < p.jump - NEAR_JUMP && sides[1][i] > p.jump + NEAR_JUMP);
    }
}
