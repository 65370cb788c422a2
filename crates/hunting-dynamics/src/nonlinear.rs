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
//! - [`fold_by_shooting`]: the second method — periodic orbits by single
//!   shooting (Newton on (x0, T) with a Poincaré-section phase condition and
//!   the monodromy matrix by finite differences of a smooth fixed-mesh period
//!   map), pseudo-arclength continuation through the fold, Floquet
//!   multipliers for stability; started from a cycle found by time
//!   integration ([`ShootingStart::by_simulation`]). It does not depend on
//!   slow transients near the fold, unlike path following.
//!   [`fold_from_hopf`] starts the same continuation at the Hopf point from
//!   the critical eigenvector; [`refine_by_shooting`] tries that on the car,
//!   then path following's cycles.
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
//! Integration uses an adaptive method: DOPRI5 with Hairer's PI step-size
//! control by default (our own, `dopri5`: the `differential-equations` crate's
//! DOPRI5 has an integral-only control that rejected 21 % of the car's steps),
//! or DOP853 of `differential-equations` (see [`Method`]), stepped one step at a time so
//! that every failure — step-size collapse, a NaN, the system's own error
//! such as a wheel lifting off — ends the run with a [`DynamicsError`]
//! carrying the time, the parameter and the largest state component.
//!
//! ## The car
//!
//! [`CarSystem`] wraps a [`Car`](crate::Car): the parameter is the speed in
//! m/s, the observables are the lateral displacements of the four wheelsets
//! (the leading one is primary), the two bogies and the body;
//! [`CooperriderSystem`] wraps DYTSI's Cooperrider car the same way. Both cars are a
//! [`HuntingModel`] (`model.rs`): a `linear::StabilityModel` that gives itself as a
//! [`ParametrisedSystem`], the seam the analyses and the CLI take a car through.
//! A single-start path following (`NonlinearSettings::start_parameter`) starts 5 % above the linear critical speed
//! with every wheelset displaced 8 mm. Above Vc the equilibrium is unstable,
//! so the motion has to go to the cycle. Starting below Vc with a large
//! disturbance is not reliable for this car: at 265 km/h (Vn ≈ 250 km/h) an
//! 8 mm start decayed, because it lay inside the basin of the equilibrium.
//!
//! Choice of method, measured on the default car (situation A, one nonlinear
//! critical speed, 243 s simulated): DOPRI5 at rtol 1e-6 took 77 513 steps
//! (319 per simulated second, h ≈ 3 ms) and 638 k rhs evaluations in 7.1 s;
//! at rtol 1e-7 it took 80 552 steps (+4 %); DOP853 at rtol 1e-6 took
//! 61 919 steps with 39 953 rejected and 1.37 M rhs evaluations in 17.6 s.
//! The step barely depends on the tolerance, so it is set by stability: the
//! car is mildly stiff (|λ|max ≈ 1e3 /s from the series damper nodes and the
//! creep forces). An explicit method still beats an implicit one at this
//! stiffness ratio, and DOPRI5 is the cheaper of the two explicit methods.
//! All three runs gave the same critical speed, 250.26 km/h.
//!
//! Measured again in issue 12 on today's car (default car, B, the whole search of
//! `critical_speed`, 629 s simulated): the accepted steps barely follow the tolerance
//! (82.9 k at rtol 1e-4, 105.0 k at 1e-5, 120.6 k at 1e-6, 125.4 k at 1e-7; steps ≈ 5 ms),
//! and 18–22 % of the attempted steps are rejected, yet the Jacobian's fastest eigenvalue
//! along the cycle is −245 s⁻¹ (the lateral damper's series node, k/c = 292 s⁻¹), which
//! would let DOPRI5 take ≈ 13 ms; the error of the rejected steps lies in the wheelsets'
//! yaw velocities (70 %). Neither the contact table's knot spacing (0.01, 0.05 or 0.2 mm:
//! within 9 % the same steps) nor DOP853 (fewer accepted steps, a third rejected, 1.6×
//! the rhs evaluations) changes that; what limits the step is not settled. The classified
//! runs use rtol 1e-4 ([`IntegratorSettings::classification`]).
//!
//! [`DynamicsError`]: crate::DynamicsError

pub use car::{CarShooting, CarSystem, ShootingCandidate, refine_by_shooting};
pub use classify::MotionState;
pub use continuation::{BranchEnd, Fold, ShootingResult, fold_by_shooting, fold_from_hopf};
pub use cooperrider::CooperriderSystem;
pub use critical::{
    BoundingRun, CriticalMethod, CriticalSpeedSettings, Descent, FoldBounds, MAX_DESCENTS,
    NonlinearAnalysis, Refine, Resolution, critical_speed,
};
pub use model::HuntingModel;
pub use path_following::follow_branch;
pub use ramp::{RampResult, RampSample, ramp};
pub use result::{BranchPoint, NonlinearResult, Outcome, RunStats};
pub use safety::{RunningSafety, nadal_limit, running_safety};
pub use search::{
    Attractor, AttractorKind, Branch, CheckRun, CrossCheck, SearchResult, SearchSettings,
    cross_check, search_critical,
};
pub use settings::{ClassifySettings, IntegratorSettings, Method, NonlinearSettings, RampSettings};
pub use shooting::{Multiplier, Orbit, ShootingSettings, ShootingStart};
pub use simulate::{DerailmentEvent, InitialState, TimeHistory, simulate};
pub use system::{Observable, ParametrisedSystem, StartPattern};

mod car;
mod classify;
mod continuation;
mod cooperrider;
mod critical;
mod dopri5;
mod flow_map;
mod integrator;
mod model;
mod path_following;
mod ramp;
mod result;
mod safety;
mod search;
mod settings;
mod shooting;
mod simulate;
mod system;
