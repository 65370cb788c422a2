//! `ParametrisedSystem`: the dynamical-system interface that path following works on.

use serde::{Deserialize, Serialize};

use crate::DynamicsError;

/// A named state component whose oscillation amplitude goes into the
/// bifurcation diagram (for the car: the lateral displacement of a wheelset,
/// a bogie frame or the car body).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Observable {
    /// Name as printed in tables and CSV headers, e.g. `wheelset1.y`.
    pub name: String,
    /// Index of the component in the state vector.
    pub index: usize,
}

impl Observable {
    pub fn new(name: impl Into<String>, index: usize) -> Self {
        Self {
            name: name.into(),
            index,
        }
    }
}

/// A named direction of initial disturbance (state units per unit amplitude).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StartPattern {
    /// Name as recorded, e.g. `in_phase+`.
    pub name: String,
    /// Added to the equilibrium, times the start amplitude; length `dim()`.
    pub direction: Vec<f64>,
}

impl StartPattern {
    pub fn new(name: impl Into<String>, direction: Vec<f64>) -> Self {
        Self {
            name: name.into(),
            direction,
        }
    }
}

impl StartPattern {
    /// The six wheelset start shapes of a four-axle car (multi-start search):
    /// the wheelsets' lateral displacements, leading first, at `lateral` in a
    /// state of `dim` components,
    /// - `in_phase`: all four toward the same rail (lateral bogie and body motion);
    /// - `anti_phase`: the front bogie's toward one rail, the rear bogie's toward
    ///   the other (body yaw);
    /// - `bogie_yaw`: in each bogie the leading one toward one rail, the trailing
    ///   one toward the other (bogie yaw, the classic bogie hunting shape);
    ///
    /// each toward +y and −y (with crosswind the car is not symmetric).
    pub fn four_wheelset_shapes(dim: usize, lateral: [usize; 4]) -> Vec<StartPattern> {
        let shapes: [(&str, [f64; 4]); 3] = [
            ("in_phase", [1.0, 1.0, 1.0, 1.0]),
            ("anti_phase", [1.0, 1.0, -1.0, -1.0]),
            ("bogie_yaw", [1.0, -1.0, 1.0, -1.0]),
        ];
        let mut patterns = Vec::new();
        for (name, shape) in shapes {
            for (sign, suffix) in [(1.0, "+"), (-1.0, "-")] {
                let mut d = vec![0.0; dim];
                for (&index, v) in lateral.iter().zip(shape) {
                    d[index] = sign * v;
                }
                patterns.push(StartPattern::new(format!("{name}{suffix}"), d));
            }
        }
        patterns
    }
}

/// An autonomous system `dx/dt = f(μ, x)` depending on one parameter μ
/// (for the car: the running speed, m/s).
///
/// Implementations must not panic on any finite state: a state where the
/// model is not valid (a wheel lifting off, a displacement beyond the contact
/// table) is an `Err`, which the integrator turns into an error carrying the
/// time, the parameter and the state.
pub trait ParametrisedSystem: Sync {
    /// Number of state components.
    fn dim(&self) -> usize;

    /// Writes `f(μ, x)` into `dx` (both of length `dim()`).
    fn rhs(&self, mu: f64, x: &[f64], dx: &mut [f64]) -> Result<(), DynamicsError>;

    /// The equilibrium x0(μ), `f(μ, x0) = 0`. With aerodynamic loads it is
    /// shifted away from zero and depends on μ; amplitudes are measured from it.
    fn equilibrium(&self, mu: f64) -> Result<Vec<f64>, DynamicsError>;

    /// The components whose amplitudes are recorded. The first one is the
    /// *primary* observable: its amplitude decides the classification and its
    /// upward crossings of the equilibrium give the frequency.
    fn observables(&self) -> &[Observable];

    /// True when the state has a wheel in flange contact. Systems without
    /// flanges keep the default.
    fn flange_contact(&self, _x: &[f64]) -> bool {
        false
    }

    /// The mirror image M x of the state `x` when the system is mirror
    /// symmetric, f(μ, M x) = M f(μ, x) with M x_e(μ) = x_e(μ) (for the car:
    /// y → −y on a symmetric track without crosswind); `None` (the default)
    /// when it is not. The multi-start search then takes the run from a
    /// mirrored start as the mirror image of its twin's (`search_critical`).
    fn mirror(&self, _x: &[f64]) -> Option<Vec<f64>> {
        None
    }

    /// Directions of the initial disturbances of the multi-start search
    /// ([`super::search_critical`]): each is added to the equilibrium scaled by
    /// every start amplitude. The default: the primary observable, + and −.
    fn start_patterns(&self) -> Vec<StartPattern> {
        let mut plus = vec![0.0; self.dim()];
        if let Some(primary) = self.observables().first() {
            plus[primary.index] = 1.0;
        }
        let minus = plus.iter().map(|v| -v).collect();
        vec![
            StartPattern::new("primary+", plus),
            StartPattern::new("primary-", minus),
        ]
    }

    /// Adds an initial disturbance of size `size` to the state `x` (for the
    /// car: `size` metres of lateral displacement of every wheelset). The
    /// default adds `size` to the primary observable.
    fn disturb(&self, x: &mut [f64], size: f64) {
        if let Some(primary) = self.observables().first() {
            x[primary.index] += size;
        }
    }
}
