//! Integration failures become errors with time, parameter and state — never panics.

use hunting_dynamics::DynamicsError;
use hunting_dynamics::nonlinear::{
    InitialState, IntegratorSettings, NonlinearSettings, Observable, ParametrisedSystem,
    follow_branch, simulate,
};

use super::normal_form::{Kind, NormalForm};

/// x' = μ x², blowing up at t = 1/(μ x0).
#[derive(Debug)]
struct BlowUp {
    observables: Vec<Observable>,
}

impl ParametrisedSystem for BlowUp {
    fn dim(&self) -> usize {
        1
    }
    fn rhs(&self, mu: f64, x: &[f64], dx: &mut [f64]) -> Result<(), DynamicsError> {
        dx[0] = mu * x[0] * x[0];
        Ok(())
    }
    fn equilibrium(&self, _mu: f64) -> Result<Vec<f64>, DynamicsError> {
        Ok(vec![0.0])
    }
    fn observables(&self) -> &[Observable] {
        &self.observables
    }
}

#[test]
fn blow_up_is_an_error_near_the_singularity() {
    let system = BlowUp {
        observables: vec![Observable::new("x", 0)],
    };
    let err = simulate(
        &system,
        2.0,
        &InitialState::Disturbed { size: 1.0 },
        3.0,
        1e-3,
        &IntegratorSettings::default(),
    )
    .expect_err("x = 1/(1 − 2t) blows up at t = 0.5");
    let time = match err {
        DynamicsError::StepSizeTooSmall {
            time, parameter, ..
        }
        | DynamicsError::TooManySteps {
            time, parameter, ..
        }
        | DynamicsError::NonFinite {
            time, parameter, ..
        } => {
            assert_eq!(parameter, 2.0);
            time
        }
        other => panic!("unexpected error {other}"),
    };
    assert!((time - 0.5).abs() < 1e-2, "failed at t = {time}");
}

#[test]
fn system_error_carries_time_parameter_and_state() {
    // The subcritical cycle at μ = 0.1 has r ≈ 1.045; forbidding |u0| > 0.5
    // makes the rhs fail once the motion grows from the disturbance 0.3.
    let system = NormalForm {
        domain: 0.5,
        ..NormalForm::new(Kind::Subcritical)
    };
    let err = follow_branch(
        &system,
        0.1,
        &NonlinearSettings {
            disturbance: 0.3,
            start_margin: 0.0,
            min_parameter: -1.0,
            max_parameter: 1.0,
            step: 0.05,
            resolution: 0.01,
            ..NonlinearSettings::default()
        },
    )
    .expect_err("the state leaves the domain");
    match err {
        DynamicsError::SystemFailed {
            time,
            parameter,
            largest_value,
            source,
            ..
        } => {
            assert!(time > 0.0 && time.is_finite());
            assert_eq!(parameter, 0.1);
            assert!(largest_value.abs() > 0.4, "{largest_value}");
            assert!(matches!(
                *source,
                DynamicsError::StateOutOfDomain { index: 0, .. }
            ));
        }
        other => panic!("unexpected error {other}"),
    }
}

#[test]
fn bad_settings_are_rejected_with_the_field_name() {
    let system = NormalForm::new(Kind::Subcritical);
    let bad = NonlinearSettings {
        resolution: -1.0,
        ..NonlinearSettings::default()
    };
    match follow_branch(&system, 0.1, &bad) {
        Err(DynamicsError::InvalidSetting { field, .. }) => assert_eq!(field, "resolution"),
        other => panic!("expected InvalidSetting, got {other:?}"),
    }
}
