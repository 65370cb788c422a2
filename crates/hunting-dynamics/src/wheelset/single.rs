//! A single wheelset held by lateral and yaw springs to the ground: the
//! analytic oracle of the linear analysis and the free-wheelset (Klingel) check.
//! It uses the same force routine (`wheelset_forces`) as the car.

use std::sync::Arc;

use crate::contact::{ContactGeometry, CreepLaw};
use crate::error::DynamicsError;
use crate::numerics::newton;
use crate::wheelset::{WheelsetKinematics, WheelsetMotion, WheelsetSupport, wheelset_forces};

/// A wheelset on springs to the ground. States: [y, ψ, ẏ, ψ̇].
#[derive(Debug, Clone)]
pub struct SingleWheelset {
    /// Mass, kg.
    pub mass: f64,
    /// Yaw moment of inertia, kg·m².
    pub yaw_inertia: f64,
    /// Moment of inertia about the axle, kg·m².
    pub spin_inertia: f64,
    /// Lateral spring to the ground, N/m.
    pub lateral_stiffness: f64,
    /// Yaw (torsional) spring to the ground, N·m/rad.
    pub yaw_stiffness: f64,
    /// Vertical load on the rails, N (the wheelset's weight included).
    pub vertical_load: f64,
    pub geometry: Arc<dyn ContactGeometry>,
    pub creep: Arc<dyn CreepLaw>,
}

impl SingleWheelset {
    /// Number of first-order states: [y, ψ, ẏ, ψ̇].
    pub const STATES: usize = 4;

    /// dx = f(x) at running speed `speed` (m/s).
    pub fn rhs(&self, speed: f64, x: &[f64], dx: &mut [f64]) -> Result<(), DynamicsError> {
        if x.len() != 4 || dx.len() != 4 {
            return Err(DynamicsError::StateLength {
                expected: 4,
                found: x.len().min(dx.len()),
            });
        }
        if !(speed.is_finite() && speed > 0.0) {
            return Err(DynamicsError::InvalidSpeed { speed });
        }
        if let Some((index, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(DynamicsError::NonFiniteState { index, value });
        }
        let kin = WheelsetKinematics::at(self.geometry.as_ref(), x[0]);
        let motion = WheelsetMotion {
            y: x[0],
            yaw: x[1],
            y_dot: x[2],
            yaw_dot: x[3],
        };
        let r0 = self.geometry.centred_rolling_radius();
        // No roll inertia: the closed-form oracle is the quasi-static wheelset (its
        // geometries have no vertical slope, so the mass enters the loads only through
        // the roll row, which this removes).
        let support = WheelsetSupport {
            lateral: -self.lateral_stiffness * x[0],
            vertical: -self.vertical_load,
            roll: 0.0,
            rolling_radius: r0,
            spin_inertia: self.spin_inertia,
            mass: self.mass,
            roll_inertia: 0.0,
        };
        let f = wheelset_forces(&kin, &motion, speed, &support, self.creep.as_ref());
        let phi_dot = kin.roll_slope * x[2];
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = (f.lateral - self.lateral_stiffness * x[0]) / self.mass;
        dx[3] = (f.yaw - self.yaw_stiffness * x[1] - self.spin_inertia * speed / r0 * phi_dot)
            / self.yaw_inertia;
        Ok(())
    }

    /// The equilibrium at `speed` by Newton on the accelerations, from the position of
    /// `guess` (centred when `None`); returns it and the iterations.
    pub fn equilibrium_near(
        &self,
        speed: f64,
        guess: Option<&[f64]>,
    ) -> Result<(Vec<f64>, usize), DynamicsError> {
        let mut u = [0.0; 2];
        if let Some(g) = guess {
            u.copy_from_slice(&g[..2]);
        }
        let mut x = [0.0; 4];
        let mut dx = [0.0; 4];
        let it = newton(speed, &mut u, &Default::default(), |u, r| {
            x[0] = u[0];
            x[1] = u[1];
            self.rhs(speed, &x, &mut dx)?;
            r.copy_from_slice(&dx[2..]);
            Ok(())
        })?;
        Ok((vec![u[0], u[1], 0.0, 0.0], it))
    }
}
