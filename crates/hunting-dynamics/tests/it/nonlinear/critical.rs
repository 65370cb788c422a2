//! The study-level analysis (`nonlinear::critical_speed`: search, shooting, cross-check and
//! the descents below a disagreeing cross-check, issue 33) on normal forms with known folds.
//! The answer must never lie above the exact fold by more than half the resolution (the
//! bracket's midpoint), whatever the speed of the transients.

use hunting_dynamics::DynamicsError;
use hunting_dynamics::linear::{ModeBody, StabilityModel};
use hunting_dynamics::nonlinear::{
    ClassifySettings, CriticalSpeedSettings, HuntingModel, IntegratorSettings, NonlinearSettings,
    ParametrisedSystem, Refine, Resolution, SearchSettings, critical_speed,
};

use super::normal_form::{Kind, NormalForm};

/// A normal form as a "car": its equilibrium is known, it has no bodies to name.
struct Model(NormalForm);

impl StabilityModel for Model {
    fn state_count(&self) -> usize {
        4
    }

    fn rhs(&self, speed: f64, x: &[f64], dx: &mut [f64]) -> Result<(), DynamicsError> {
        self.0.rhs(speed, x, dx)
    }

    fn equilibrium_near(
        &self,
        speed: f64,
        _guess: Option<&[f64]>,
    ) -> Result<(Vec<f64>, usize), DynamicsError> {
        Ok((self.0.equilibrium(speed)?, 0))
    }

    fn bodies(&self) -> Vec<ModeBody> {
        Vec::new()
    }
}

impl HuntingModel for Model {
    fn system(&self) -> Box<dyn ParametrisedSystem + '_> {
        Box::new(self.0.clone())
    }

    fn model_name(&self) -> &'static str {
        "normal form"
    }
}

use super::search::MU3;

/// The three-fold form with starts in the middle and the outer basin (as
/// `search::the_search_finds_the_outer_fold_and_keeps_the_inner_branch`), the cross-check
/// 2 units either side for 20 time units, no shooting: the answer is μ₃ within half the
/// resolution (1e-3), the cross-check agrees and no descent is needed.
#[test]
fn the_analysis_adopts_the_lowest_fold_and_its_cross_check_agrees() {
    let system = NormalForm::new(Kind::ThreeFolds);
    let gain = system.observable_gain(0);
    // The search test's settings (normal form's time unit, resolution 1e-3), both basins.
    let base = super::search::settings();
    let settings = CriticalSpeedSettings {
        nonlinear: NonlinearSettings {
            search: SearchSettings {
                amplitudes: vec![1.5 / gain, 3.5 / gain],
                cross_check_offset: 2.0,
                cross_check_time: 20.0,
                ..base.search.clone()
            },
            ..base
        },
        refine: Refine::Never,
        ..CriticalSpeedSettings::default()
    };
    let analysis = critical_speed(&Model(system), None, &settings).expect("analysis");
    let (vn, _) = analysis.critical().expect("a fold");
    assert!((vn - MU3).abs() <= 0.5e-3 + 1e-9, "critical {vn}");
    assert_eq!(analysis.resolution(), Resolution::Agreed);
    assert!(analysis.descents.is_empty());
    let bounds = analysis.bounds().expect("bounds");
    let (below, _) = bounds.decayed.expect("a decayed run below");
    let (above, _) = bounds.cycle.expect("a cycle above");
    assert!(below <= vn && vn <= above, "{below} ≤ {vn} ≤ {above}");
}

/// The subcritical form with every radial rate 1/200 as fast (ε = 0.005): its fold is the
/// same μ = −1/4 (r² = 1/2), but the stable cycle's radial Floquet multiplier
/// exp(ε·dr'/dr·T), with dr'/dr = 2 s (1 − 2 s) at s = r², lies within 1e-3 of 1 over
/// the 2 % of μ above the fold (s − 1/2 = sqrt(μ + 1/4) ≤ 0.071 there:
/// 1 − exp(−0.005 · 2 · 0.57 · 0.14) = 8e-4 for the period T = 1), so runs near it are slow.
/// The settings follow the slowness (windows of 20 periods, a steady tolerance of 1e-4: a
/// ghost δμ below the fold changes by ≈ 20 ε δμ per window, so rule 2 cannot take one more
/// than 1e-3 below it for a cycle; runs of up to 6000 periods). Path following alone leaves a
/// bracket the trend rule decided, below the fold by several resolutions (measured: −0.2575,
/// the safe side); shooting refines it, as the analysis does for every fold decided by trend
/// (issue 33). The reported fold lies within the resolution of −1/4 and never above it by
/// more than half the resolution.
#[test]
fn a_slow_fold_is_never_reported_above_the_exact_one() {
    let system = NormalForm {
        radial_rate: 0.005,
        ..NormalForm::new(Kind::Subcritical)
    };
    let resolution = 2e-3;
    let settings = CriticalSpeedSettings {
        nonlinear: NonlinearSettings {
            integrator: IntegratorSettings {
                rtol: 1e-7,
                atol: 1e-9,
                sample_interval: 1e-2,
                ..IntegratorSettings::default()
            },
            classify: ClassifySettings {
                settle_time: 50.0,
                window: 20.0,
                max_time: 6000.0,
                steady_tolerance: 1e-4,
                decay_fraction: 0.05,
            },
            disturbance: 0.85,
            step: 0.02,
            resolution,
            min_parameter: -0.6,
            max_parameter: 0.1,
            search: SearchSettings {
                start_parameters: vec![-0.2],
                amplitudes: vec![0.85],
                cross_check_offset: 0.01,
                cross_check_time: 3000.0,
                ..SearchSettings::default()
            },
            ..NonlinearSettings::default()
        },
        refine: Refine::ByTrend,
        ..CriticalSpeedSettings::default()
    };
    let analysis = critical_speed(&Model(system), None, &settings).expect("analysis");
    let (vn, _) = analysis.critical().expect("a fold");
    let exact = -0.25;
    assert!(
        vn <= exact + 0.5 * resolution + 1e-9,
        "reported {vn} above the exact fold {exact}; descents {}",
        analysis.descents.len()
    );
    assert!(
        vn >= exact - resolution,
        "reported {vn} more than the resolution below {exact}; descents {}, path {:?}, shooting {:?}",
        analysis.descents.len(),
        analysis.path.outcome,
        analysis
            .shooting
            .as_ref()
            .map(|s| s.as_ref().map(|r| r.result.fold))
    );
    assert_eq!(analysis.resolution(), Resolution::Agreed);
}
