//! Nonlinear hunting stability: time integration, path following to the fold
//! of limit cycles (the nonlinear critical speed), ramp simulations and time histories.
//!
//! The seed (Zeng et al. 2015, §5 and Fig. 3) finds a subcritical Hopf
//! bifurcation: between the nonlinear critical speed V_n and the linear one
//! V_c a stable equilibrium and a stable hunting cycle coexist, separated by
//! an unstable cycle. V_n, the fold where the stable and unstable cycles
//! meet, is found by *path following*: take a cycle at a higher speed, lower
//! the speed, integrate in time from the last state on the cycle, and find
//! the speed at which the motion falls back to the equilibrium x0(V) (shifted
//! from zero by aerodynamic loads).
//!
//! Everything here works on a [`ParametrisedSystem`], so it is tested on
//! systems with a known answer (the Hopf normal forms in `tests/it`):
//! - [`follow_branch`]: path following from a start parameter; the steps,
//!   classification criteria (see the `classify` docs below) and bisection
//!   are described on the function and in [`ClassifySettings`].
//! - [`ramp`]: the parameter decreasing continuously; where the envelope collapses.
//! - [`simulate`]: a time history from a disturbance.
//!
//! Classification of one run (at one parameter value): after
//! `settle_time`, windows of length `window` give the amplitude
//! A = (max − min)/2 of each observable's deviation from x0(μ). *Decayed*
//! when the primary amplitude falls below `decay_fraction` × the amplitude
//! of the cycle the run started from; *limit cycle* when it changes by less
//! than `steady_tolerance` (relative) between windows twice in a row; else
//! another window, up to `max_time`, after which the trend decides
//! (converging transient → cycle, accelerating fall → decayed).
//!
//! Integration uses the adaptive methods of the `differential-equations`
//! crate (DOPRI5 by default, or DOP853; see [`Method`] for why), stepped one step at a time so
//! that every failure — step-size collapse, a NaN, the system's own error
//! such as a wheel lifting off — ends the run with a [`DynamicsError`]
//! carrying the time, the parameter and the largest state component.
//!
//! [`DynamicsError`]: crate::DynamicsError

pub use car::{CarSystem, nonlinear_critical_speed};
pub use classify::MotionState;
pub use path_following::follow_branch;
pub use ramp::{RampResult, RampSample, ramp};
pub use result::{BranchPoint, NonlinearResult, Outcome, RunStats};
pub use settings::{ClassifySettings, IntegratorSettings, Method, NonlinearSettings, RampSettings};
pub use simulate::{InitialState, TimeHistory, simulate};
pub use system::{Observable, ParametrisedSystem};

mod car;
mod classify;
mod integrator;
mod path_following;
mod ramp;
mod result;
mod settings;
mod simulate;
mod system;
