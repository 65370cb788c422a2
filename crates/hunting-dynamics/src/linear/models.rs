//! The crate's models as [`StabilityModel`]s: the default car ([`Car`]), DYTSI's
//! Cooperrider car ([`CooperriderCar`]) and the single-wheelset oracle
//! ([`SingleWheelset`]). The models give their right-hand sides, Jacobians and equilibria
//! themselves and know nothing of this trait (the model layer does not import the
//! analysis layer); here they are named once, with the bodies the mode identification
//! reads.

use nalgebra::DMatrix;

use super::mode::car_bodies;
use super::{KinematicCheck, ModeBody, ModeKind, StabilityModel};
use crate::car::Car;
use crate::cooperrider::{CooperriderCar, state};
use crate::error::DynamicsError;
use crate::wheelset::single::SingleWheelset;

impl StabilityModel for Car {
    fn state_count(&self) -> usize {
        Car::STATES
    }
    fn rhs(&self, speed: f64, x: &[f64], dx: &mut [f64]) -> Result<(), DynamicsError> {
        Car::rhs(self, speed, x, dx)
    }
    fn equilibrium_near(
        &self,
        speed: f64,
        guess: Option<&[f64]>,
    ) -> Result<(Vec<f64>, usize), DynamicsError> {
        Car::equilibrium_near(self, speed, guess)
    }
    fn bodies(&self) -> Vec<ModeBody> {
        car_bodies(self.params())
    }
    fn kinematic_reference(&self, speed: f64, x: &[f64]) -> Option<KinematicCheck> {
        // Seed issue 4: V / (2π sqrt(r0 e / λ (1 + a²/e²))) with λ = ½ dΔr/dy at
        // the equilibrium position of the leading wheelset (the linear conicity).
        let g = self.geometry();
        let y = x.first().copied()?;
        let h = 1e-5;
        let conicity = (g.at(y + h).rolling_radius_difference()
            - g.at(y - h).rolling_radius_difference())
            / (4.0 * h);
        if conicity.is_nan() || conicity <= 0.0 {
            return None;
        }
        let (r0, e, a) = (
            g.nominal_radius(),
            g.half_contact_distance(),
            self.params().geometry.half_wheelbase,
        );
        let wavelength =
            2.0 * std::f64::consts::PI * (r0 * e / conicity * (1.0 + a * a / (e * e))).sqrt();
        Some(KinematicCheck {
            equivalent_conicity: conicity,
            kinematic_frequency_hz: speed / wavelength,
            ratio: f64::NAN,
        })
    }
    fn linearisation_states(&self, x: &[f64]) -> Vec<Vec<f64>> {
        self.one_sided_states(x)
    }
    fn jacobian(&self, speed: f64, x: &[f64]) -> Result<DMatrix<f64>, DynamicsError> {
        Car::jacobian(self, speed, x)
    }
}

impl StabilityModel for CooperriderCar {
    fn state_count(&self) -> usize {
        Self::STATES
    }
    fn rhs(&self, speed: f64, x: &[f64], dx: &mut [f64]) -> Result<(), DynamicsError> {
        CooperriderCar::rhs(self, speed, x, dx)
    }
    fn equilibrium_near(
        &self,
        speed: f64,
        guess: Option<&[f64]>,
    ) -> Result<(Vec<f64>, usize), DynamicsError> {
        self.equilibrium_from(speed, guess)
    }
    fn bodies(&self) -> Vec<ModeBody> {
        let names = [
            "car body",
            "bogie 1",
            "bogie 2",
            "wheelset 1",
            "wheelset 2",
            "wheelset 3",
            "wheelset 4",
        ];
        (0..7)
            .map(|k| {
                let b = &self.rigid_bodies()[k];
                let (o, dofs) = if k < 3 {
                    let o = state::body(k);
                    (
                        o,
                        vec![
                            (o + state::Y_DOT, b.mass),
                            (o + state::Z_DOT, b.mass),
                            (o + state::ROLL_DOT, b.roll_inertia),
                            (o + state::PITCH_DOT, b.pitch_divisor),
                            (o + state::YAW_DOT, b.yaw_inertia),
                        ],
                    )
                } else {
                    let o = state::wheelset(k - 3);
                    (
                        o,
                        vec![
                            (o + state::Y_DOT, b.mass),
                            (o + state::Z_DOT, b.mass),
                            (o + state::ROLL_DOT, b.roll_inertia),
                            (o + state::WS_YAW_DOT, b.yaw_inertia),
                        ],
                    )
                };
                let _ = o;
                ModeBody {
                    name: names[k].to_string(),
                    group: if k == 0 {
                        ModeKind::CarBody
                    } else {
                        ModeKind::Bogie
                    },
                    dofs,
                }
            })
            .collect()
    }
    fn jacobian(&self, speed: f64, x: &[f64]) -> Result<DMatrix<f64>, DynamicsError> {
        CooperriderCar::jacobian(self, speed, x)
    }
}

impl StabilityModel for SingleWheelset {
    fn state_count(&self) -> usize {
        SingleWheelset::STATES
    }
    fn rhs(&self, speed: f64, x: &[f64], dx: &mut [f64]) -> Result<(), DynamicsError> {
        SingleWheelset::rhs(self, speed, x, dx)
    }
    fn equilibrium_near(
        &self,
        speed: f64,
        guess: Option<&[f64]>,
    ) -> Result<(Vec<f64>, usize), DynamicsError> {
        SingleWheelset::equilibrium_near(self, speed, guess)
    }
    fn bodies(&self) -> Vec<ModeBody> {
        vec![ModeBody {
            name: "wheelset".to_string(),
            group: ModeKind::Wheelset,
            dofs: vec![(2, self.mass), (3, self.yaw_inertia)],
        }]
    }
}
