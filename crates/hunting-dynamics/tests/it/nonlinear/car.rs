//! The default car's nonlinear critical speed through the product's one path
//! (`nonlinear::critical_speed`): not above the linear one, the same from
//! different starts on the branch, converged in step and tolerance, and matched
//! by a slow ramp-down.
//!
//! One nonlinear critical speed of the default car takes about 1 s on one core
//! in the test profile (hunting-dynamics at opt-level 3; docs/performance.md).

use hunting_dynamics::linear::{eigenvalues, max_real_part};
use hunting_dynamics::nonlinear::{
    CarSystem, CriticalMethod, CriticalSpeedSettings, IntegratorSettings, MotionState,
    NonlinearAnalysis, Outcome, RampSettings, critical_speed, ramp,
};
use hunting_dynamics::{Aerodynamics, Car, LinearSettings, VehicleParams, linear_critical_speed};

const KMH: f64 = 1.0 / 3.6;

/// The default car (LMA on 60E1, Kalker + Shen–Hedrick–Elkins creep) in an aerodynamic situation.
fn default_car(aero: Aerodynamics) -> Car {
    Car::new(&VehicleParams::crh2_default(), aero).expect("default car")
}

fn linear(car: &Car) -> f64 {
    linear_critical_speed(car, &LinearSettings::default())
        .expect("linear analysis")
        .outcome
        .critical_speed()
        .expect("the default car has a linear critical speed")
}

/// The product's settings, as the runner resolves a design without `solver` settings.
fn product_settings() -> CriticalSpeedSettings {
    let mut s = CriticalSpeedSettings::default();
    s.shooting.min_parameter = s.nonlinear.min_parameter;
    s
}

fn analyse(car: &Car, vc: f64, settings: &CriticalSpeedSettings) -> NonlinearAnalysis {
    critical_speed(car, Some(vc), settings).expect("nonlinear analysis")
}

fn critical(analysis: &NonlinearAnalysis) -> (f64, CriticalMethod) {
    analysis.critical().unwrap_or_else(|| {
        panic!(
            "expected a nonlinear critical speed, got {:?}",
            analysis.path.outcome
        )
    })
}

/// How far two answers of the product may differ, m/s: the resolution of the
/// method that gave each. A shooting fold lies between the vertex of its
/// quadratic and its lowest computed orbit, and moves by less than 0.1 km/h with
/// rtol / 10 or the difference step × 10 (`shooting_car.rs`); a path-following
/// fold is the middle of a bracket of width `resolution`. Two folds of one branch
/// differ by at most the sum of the two.
fn agreement(
    a: &NonlinearAnalysis,
    b: &NonlinearAnalysis,
    settings: &CriticalSpeedSettings,
) -> f64 {
    let own = |x: &NonlinearAnalysis| -> f64 {
        match critical(x).1 {
            CriticalMethod::Shooting => {
                let Some(Ok(s)) = x.adopting().1 else {
                    panic!("shooting adopted without a refinement")
                };
                let fold = s.result.fold.as_ref().expect("a shooting fold");
                (fold.lowest_computed - fold.parameter).max(0.0) + 0.1 * KMH
            }
            CriticalMethod::PathFollowing => settings.nonlinear.resolution,
            CriticalMethod::CrossCheck => panic!("unresolved analysis"),
            // The Hopf point is the linear critical speed, bracketed to its search tolerance.
            CriticalMethod::Hopf => hunting_dynamics::linear::LinearSettings::default().tolerance,
        }
    };
    own(a) + own(b)
}

#[test]
fn nonlinear_critical_speed_is_below_the_linear_one() {
    let car = default_car(Aerodynamics::None);
    let vc = linear(&car);
    let analysis = analyse(&car, vc, &product_settings());
    let (vn, _) = critical(&analysis);
    let result = &analysis.path;
    // Seed §5/Fig. 3: the fold of the subcritical branch lies below the Hopf point.
    assert!(
        vn <= vc,
        "nonlinear {} km/h above linear {} km/h",
        vn / KMH,
        vc / KMH
    );
    // The start (above Vc) and every point down to the bracket are cycles of
    // finite amplitude (a subcritical branch: the amplitude does not shrink to
    // zero at the fold, unlike a supercritical one).
    let cycles: Vec<_> = result
        .bifurcation
        .iter()
        .filter(|p| p.state == MotionState::LimitCycle)
        .collect();
    assert!(cycles.len() >= 3);
    // Only cycles that settled by the amplitude criterion: a run the trend rule
    // decided (undecided at the time limit, `classify`) may be a slow transient
    // below the fold (measured on the default car after issue 10: 0.03 mm at
    // 372.4 km/h, below the shooting fold 377.4 km/h).
    let settled: Vec<_> = cycles.iter().filter(|p| !p.decided_by_trend).collect();
    let lowest = settled.last().expect("a settled cycle");
    assert!(lowest.amplitudes[0] > 0.3 * cycles[0].amplitudes[0]);
    // Hunting frequencies of a CRH car are ≈ 1–3 Hz (vehicle.md §5).
    let f = lowest.frequency.expect("frequency");
    assert!((0.5..5.0).contains(&f), "frequency {f} Hz");
}

#[test]
fn different_starts_on_the_branch_give_the_same_speed() {
    let car = default_car(Aerodynamics::None);
    let vc = linear(&car);
    let base = product_settings();
    let reference_result = analyse(&car, vc, &base);
    let (reference, _) = critical(&reference_result);
    // Other start amplitudes, and start speeds 10 % and 35 % above Vc: the motion
    // lands on the same cycle, so the fold is the same within the resolutions.
    let mut amplitudes = base.clone();
    amplitudes.nonlinear.search.amplitudes = vec![4e-3, 7e-3];
    let mut speeds = base.clone();
    speeds.nonlinear.search.start_factors = vec![1.1, 1.35];
    for settings in [amplitudes, speeds] {
        let variant = analyse(&car, vc, &settings);
        let (vn, _) = critical(&variant);
        let allowed = agreement(&reference_result, &variant, &base);
        assert!(
            (vn - reference).abs() <= allowed,
            "{} km/h vs {} km/h (allowed {} km/h)",
            vn / KMH,
            reference / KMH,
            allowed / KMH
        );
    }
}

#[test]
fn halving_the_step_and_tightening_the_tolerance_change_less_than_the_resolution() {
    let car = default_car(Aerodynamics::None);
    let vc = linear(&car);
    let base = product_settings();
    let reference_result = analyse(&car, vc, &base);
    let (reference, _) = critical(&reference_result);
    let mut half_step = base.clone();
    half_step.nonlinear.step *= 0.5;
    let mut tight = base.clone();
    tight.nonlinear.integrator = IntegratorSettings {
        rtol: 0.1 * base.nonlinear.integrator.rtol,
        atol: 0.1 * base.nonlinear.integrator.atol,
        ..base.nonlinear.integrator.clone()
    };
    for settings in [half_step, tight] {
        let variant = analyse(&car, vc, &settings);
        let (vn, _) = critical(&variant);
        let allowed = agreement(&reference_result, &variant, &base);
        assert!(
            (vn - reference).abs() <= allowed,
            "{} km/h vs {} km/h (allowed {} km/h)",
            vn / KMH,
            reference / KMH,
            allowed / KMH
        );
    }
}

#[test]
fn slow_ramp_down_collapses_just_below_the_fold() {
    let car = default_car(Aerodynamics::None);
    let vc = linear(&car);
    let analysis = analyse(&car, vc, &product_settings());
    let result = &analysis.path;
    let Outcome::Critical { bracket, .. } = result.outcome else {
        panic!("expected a fold, got {:?}", result.outcome);
    };
    // The ramp starts above the linear critical speed, where the equilibrium
    // is unstable, so it is on the cycle when the speed begins to fall (below
    // Vc an 8 mm disturbance may lie inside the basin of the equilibrium).
    let ramp_settings = RampSettings {
        start_parameter: 1.05 * vc,
        end_parameter: bracket[0] - 40.0 * KMH,
        ..RampSettings::default()
    };
    let r = ramp(&CarSystem::new(&car), &ramp_settings).expect("ramp");
    let collapse = r.collapse_parameter.expect("the ramp collapses");
    eprintln!(
        "ramp collapse {:.2} km/h, fold bracket [{:.2}, {:.2}] km/h, {:.0} s simulated, {:.2} s wall",
        collapse / KMH,
        bracket[0] / KMH,
        bracket[1] / KMH,
        r.stats.simulated_time,
        r.stats.wall_time
    );
    // The cycle exists down to the fold, so the ramp cannot lose it above the
    // bracket; it lags the fold by the slow passage (Haberman 1979: delay ∝
    // rate^(2/3); 20 km/h at 0.5 km/h per s, measured before issue 10 on a
    // strongly attracting branch) plus the decay to 5 % of the first window,
    // ln(20) / σ s at the equilibrium's damping σ = −max Re λ, which is smallest
    // (the decay slowest) at the highest speed of the lag, the fold itself.
    assert!(collapse <= bracket[1], "collapse {} km/h", collapse / KMH);
    let x0 = car.equilibrium(bracket[0]).unwrap();
    let values = eigenvalues(&car.jacobian(bracket[0], &x0).unwrap(), bracket[0]).unwrap();
    let sigma = -max_real_part(&values);
    assert!(sigma > 0.0, "stable below the fold: σ = {sigma}");
    let lag = 20.0 * KMH + ramp_settings.rate * 20f64.ln() / sigma;
    assert!(
        collapse >= bracket[0] - lag,
        "collapse {} km/h, bracket {:?} km/h, allowed lag {} km/h",
        collapse / KMH,
        [bracket[0] / KMH, bracket[1] / KMH],
        lag / KMH
    );
}
