//! The Cooperrider car of DYTSI (D. Bigoni, DTU; LGPL-3.0): a peer case computed by
//! another open code, behind the same linear and nonlinear analyses as our own car.
//!
//! The equations follow DYTSI's `src/Models/CooperriderOrthogonalModel.cpp` (bodies,
//! masses, suspension layout) and `src/GeneralModel/` (`WheelSetComponent.cpp`: contact,
//! creepages, creep law; `CarBodyComponent.cpp`, `BogieFrameComponent.cpp`: the bodies'
//! equations; `Link.cpp`, `LinkSpring.cpp`, `LinkDamper.cpp`, `LateralSpring.cpp`,
//! `VerticalSpring.cpp`, `LongitudinalDamper.cpp`, `VectorDamper.cpp`: the suspension
//! elements; `GeneralModel.cpp`: static loads), read and rewritten; no code is copied.
//!
//! This module is the model (states, right-hand side, Jacobian, equilibrium); the analyses
//! see it through `linear::models` (`StabilityModel`) and `nonlinear::CooperriderSystem`
//! (`ParametrisedSystem`, `HuntingModel`), as they see the default car.
//!
//! ## The model
//! - **Bodies and DOFs** (66 states): car body and two bogie frames with lateral y,
//!   vertical z, roll φ, pitch χ and yaw ψ (10 states each); four wheelsets with y, z, φ,
//!   ψ (8 states) and β, the perturbation of the spin speed from V/r0 (1 state, first
//!   order). No longitudinal DOF. Rotations are small: each body's rotation matrix is
//!   I + [ψ]ₓ-type skew terms (DYTSI `updateTransformationMatrix`).
//! - **Suspension**: "orthogonal" springs and dampers, each acting in one track axis only on
//!   the difference of its two attachment points' positions (springs) or velocities
//!   (dampers) from the rest geometry; primary dampers act along the element
//!   (`VectorDamper`). Secondary vertical and primary vertical springs carry the static
//!   loads as preloads (DYTSI `setupStaticLoads`: body weight over the 4 secondary
//!   springs, body + frames over the 8 primary ones). The yaw spring k6 and damper D6 act
//!   in parallel. Moments are p × (Tᵀ F) about each body's centre of mass.
//! - **Contact** ([`wheelset`]): the RSGEO table ([`rsgeo`]) by natural cubic splines gives
//!   N0, δ, a, b, the contact position, rolling radius, c11 c22 c23 and q0 at the left wheel's
//!   y (the right wheel at −y); the normal force is corrected for the wheelset's vertical
//!   motion and roll by Hertz, N = N0 (1 + Δq/q0)^{3/2}, semi-axes scaled by (N/N0)^{1/3}.
//!   The flange is in the table (contact angle up to 1.2 rad beyond 8.8 mm); there is no
//!   separate flange spring. A wheelset past the table (|y| > 17 mm) has derailed.
//! - **Creep**: linear Kalker F = −abG(c11 ξx, c22 ξy + √(ab) c23 ξs), saturated by
//!   Shen–Hedrick–Elkins as DYTSI writes it ([`wheelset::she_factor`]); μ = 0.15, and the
//!   shear modulus **G = E / (2 (1 − ν))** = 1.438e11 Pa with E = 2.1e11 Pa, ν = 0.27:
//!   DYTSI's formula, not the usual E / (2 (1 + ν)) = 8.27e10 Pa. We keep DYTSI's so that
//!   the comparison is of methods, not of modelling choices.
//! - **Inertia quirks kept from DYTSI**: the pitch equations of the car body and the
//!   bogie frames divide the pitch moment by the *roll* inertia Ix (for the body
//!   2.8e5 against Iy = 5e5 kg·m²; for the frames Ix = Iy); the wheelset's gyroscopic
//!   terms are (Iy − Iz) Ω ψ̇ in roll and (Ix − Iy) Ω φ̇ in yaw with Ω = V/r0 + β.
//!
//! ## Where we differ from DYTSI, and why
//! 1. **Straight track only**: DYTSI's curve terms (b/R, a/R, cant Φ_se, centrifugal
//!    loads) vanish at its R = 1e99 m input and are left out.
//! 2. **Static preloads are exact**: DYTSI finds each spring's static compression by a
//!    Brent root search to 1e-6 m (≤ 3.6 N of preload error on k3); we set the preload
//!    to the load share directly.
//! 3. **The equilibrium** is found by Newton (every analysis starts from it); DYTSI
//!    integrates from the nominal (zero) state, which lies about 1e-7 m from it vertically.
//! 4. **Integration**: our DOPRI5 (adaptive, explicit) and shooting/continuation instead of
//!    DYTSI's 10 s BDF run per speed stepping 1 m/s; the speed grid and criteria are ours.
//! 5. **Jacobian**: our central differences of the whole right-hand side (step
//!    1e-7·(1 + |x|)); DYTSI uses per-component central differences with step 1e-7 for its
//!    implicit solver only: the model is the same.
//! 6. **One contact table** (one contact point per wheel): DYTSI can sum several tables;
//!    the Cooperrider input has one.
//! 7. **Derailment** is an error of the right-hand side (`DynamicsError::Derailment`) that
//!    ends a simulation as an outcome; DYTSI stops its run the same way (GSL_EDOM).
//! 8. **`v3`** is read but unused, as in DYTSI.
//! 9. **Flange contact** is flagged by us (a wheel's table contact angle above
//!    [`FLANGE_CONTACT_ANGLE`]) for the bifurcation diagram and the search; DYTSI has no such
//!    flag, and the flag does not enter the equations.
//! 10. **The crossing mode** of the linear analysis is the one unstable just above the
//!     critical speed (`linear_critical_speed`'s crossing mode): DYTSI's input has no primary vertical
//!     damping (D4 = 0), so the two bogie pitch modes at 7.93 Hz are undamped
//!     (Re λ ≈ −1e-7 /s) and would otherwise be reported as the largest real part there.

pub mod params;
pub mod rsgeo;
pub mod wheelset;

use std::sync::Arc;

use nalgebra::DMatrix;

pub use params::CooperriderParams;
pub use rsgeo::{RsgeoPoint, RsgeoTable};
pub use wheelset::{ContactConstants, Creepages, WheelsetContact, WheelsetState};

use crate::error::DynamicsError;
use crate::numerics::{NewtonSettings, finite_difference_jacobian, newton};

/// State layout: body 0 (car body), 1 (leading bogie), 2 (trailing bogie): 10 states each
/// from `10·b`: y, ẏ, z, ż, φ, φ̇, χ, χ̇, ψ, ψ̇. Wheelsets 0..4 (leading bogie's leading and
/// trailing, trailing bogie's leading and trailing; DYTSI's order) from `30 + 9·w`:
/// y, ẏ, z, ż, φ, φ̇, β, ψ, ψ̇.
pub mod state {
    pub const STATES: usize = 66;
    pub const Y: usize = 0;
    pub const Y_DOT: usize = 1;
    pub const Z: usize = 2;
    pub const Z_DOT: usize = 3;
    pub const ROLL: usize = 4;
    pub const ROLL_DOT: usize = 5;
    /// Pitch of a frame or the body.
    pub const PITCH: usize = 6;
    pub const PITCH_DOT: usize = 7;
    pub const YAW: usize = 8;
    pub const YAW_DOT: usize = 9;
    /// Spin-speed perturbation of a wheelset.
    pub const BETA: usize = 6;
    pub const WS_YAW: usize = 7;
    pub const WS_YAW_DOT: usize = 8;
    /// First state of body `b` (0 car body, 1, 2 bogie frames).
    pub const fn body(b: usize) -> usize {
        10 * b
    }
    /// First state of wheelset `w` (0..4).
    pub const fn wheelset(w: usize) -> usize {
        30 + 9 * w
    }
}

/// Contact angle above which a wheel is on its flange, rad (0.25 rad = 14°). Estimate from
/// the table: the tread angles of S1002 on UIC60 1:40 stay below 0.134 rad up to 7.36 mm,
/// where the contact jumps toward the flange (0.158 rad at 7.37 mm, 0.32 at 8 mm, above
/// 1 rad from 8.85 mm); 0.25 rad lies between the tread and the flange flank.
pub const FLANGE_CONTACT_ANGLE: f64 = 0.25;

/// A rigid body of the car: nominal centre of mass, mass and inertias.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Body {
    centre: [f64; 3],
    pub(crate) mass: f64,
    pub(crate) roll_inertia: f64,
    /// Divisor of the pitch moment (DYTSI: the roll inertia, see the header).
    pub(crate) pitch_divisor: f64,
    pub(crate) yaw_inertia: f64,
}

/// How a suspension element acts.
#[derive(Debug, Clone, Copy)]
enum Action {
    /// Spring along track axis `axis`: k (Δ of the point distance from rest) + preload on the lower body.
    Spring { axis: usize, k: f64, preload: f64 },
    /// Damper along track axis `axis`: c (relative point velocity).
    Damper { axis: usize, c: f64 },
    /// Damper along the element (DYTSI `VectorDamper`).
    AlongDamper { c: f64 },
}

/// A suspension element between an upper and a lower body (indices 0..7: body, bogies, wheelsets).
#[derive(Debug, Clone, Copy)]
struct Link {
    upper: usize,
    lower: usize,
    /// Attachment points from each body's centre, m.
    p_up: [f64; 3],
    p_down: [f64; 3],
    /// Rest vector from the lower to the upper attachment point, m.
    rest: [f64; 3],
    action: Action,
}

/// Pose of one body: displacement, rotation matrix and their rates.
#[derive(Debug, Clone, Copy, Default)]
struct Pose {
    d: [f64; 3],
    d_dot: [f64; 3],
    t: [[f64; 3]; 3],
    t_dot: [[f64; 3]; 3],
}

fn mat_vec(m: &[[f64; 3]; 3], v: &[f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[0][1] * v[1] + m[0][2] * v[2],
        m[1][0] * v[0] + m[1][1] * v[1] + m[1][2] * v[2],
        m[2][0] * v[0] + m[2][1] * v[1] + m[2][2] * v[2],
    ]
}

fn mat_t_vec(m: &[[f64; 3]; 3], v: &[f64; 3]) -> [f64; 3] {
    [
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    ]
}

fn cross(p: &[f64; 3], f: &[f64; 3]) -> [f64; 3] {
    [
        p[1] * f[2] - p[2] * f[1],
        p[2] * f[0] - p[0] * f[2],
        p[0] * f[1] - p[1] * f[0],
    ]
}

/// Small-angle rotation matrix of DYTSI (`updateTransformationMatrix`) and its rate.
fn rotation(roll: f64, pitch: f64, yaw: f64) -> [[f64; 3]; 3] {
    [[1.0, -yaw, pitch], [yaw, 1.0, -roll], [-pitch, roll, 1.0]]
}

fn rotation_rate(roll: f64, pitch: f64, yaw: f64) -> [[f64; 3]; 3] {
    [[0.0, -yaw, pitch], [yaw, 0.0, -roll], [-pitch, roll, 0.0]]
}

/// DYTSI's Cooperrider car, ready to evaluate.
#[derive(Debug, Clone)]
pub struct CooperriderCar {
    params: CooperriderParams,
    table: Arc<RsgeoTable>,
    contact: ContactConstants,
    bodies: [Body; 7],
    links: Vec<Link>,
    gravity: f64,
}

impl CooperriderCar {
    pub const STATES: usize = state::STATES;

    /// Builds the car, reading its RSGEO table.
    pub fn new(params: &CooperriderParams) -> Result<CooperriderCar, DynamicsError> {
        let table = Arc::new(RsgeoTable::from_file(&params.rsgeo_table)?);
        Self::with_table(params, table)
    }

    /// Builds the car on an already read table (the design runner reads it once).
    pub fn with_table(
        params: &CooperriderParams,
        table: Arc<RsgeoTable>,
    ) -> Result<CooperriderCar, DynamicsError> {
        params.validate()?;
        let p = params;
        let centred = table.at(0.0).ok_or_else(|| DynamicsError::RsgeoFormat {
            path: table.path().to_path_buf(),
            expected: "a row range containing y = 0".into(),
        })?;
        // DYTSI CooperriderOrthogonalModel::setupModel: G = E / (2 (1 − ν)) (sic).
        let shear_modulus = p.young_modulus / (2.0 * (1.0 - p.poisson_ratio));
        let contact = ContactConstants {
            centred_rolling_radius: centred.rolling_radius,
            shear_modulus,
            friction_coefficient: p.friction_coefficient,
        };
        let frame = |x: f64| Body {
            centre: [x, 0.0, p.r0 + p.h1],
            mass: p.bogie_mass,
            roll_inertia: p.bogie_roll_inertia,
            pitch_divisor: p.bogie_roll_inertia,
            yaw_inertia: p.bogie_yaw_inertia,
        };
        let ws = |x: f64| Body {
            centre: [x, 0.0, p.r0],
            mass: p.wheelset_mass,
            roll_inertia: p.wheelset_roll_inertia,
            pitch_divisor: p.wheelset_pitch_inertia,
            yaw_inertia: p.wheelset_yaw_inertia,
        };
        let bodies = [
            Body {
                centre: [0.0, 0.0, p.r0 + p.h1 + p.h2],
                mass: p.car_body_mass,
                roll_inertia: p.car_body_roll_inertia,
                pitch_divisor: p.car_body_roll_inertia,
                yaw_inertia: p.car_body_yaw_inertia,
            },
            frame(p.u1),
            frame(-p.u1),
            ws(p.u1 + p.u2),
            ws(p.u1 - p.u2),
            ws(-p.u1 + p.u2),
            ws(-p.u1 - p.u2),
        ];
        let g = p.gravity;
        let mut links = Vec::new();
        let mut add = |upper: usize, lower: usize, p_up: [f64; 3], p_down: [f64; 3], action| {
            let skip = match action {
                Action::Spring { k, preload, .. } => k == 0.0 && preload == 0.0,
                Action::Damper { c, .. } | Action::AlongDamper { c } => c == 0.0,
            };
            if skip {
                return;
            }
            let (cu, cl): ([f64; 3], [f64; 3]) = (bodies[upper].centre, bodies[lower].centre);
            let rest = [
                cu[0] + p_up[0] - cl[0] - p_down[0],
                cu[1] + p_up[1] - cl[1] - p_down[1],
                cu[2] + p_up[2] - cl[2] - p_down[2],
            ];
            links.push(Link {
                upper,
                lower,
                p_up,
                p_down,
                rest,
                action,
            });
        };
        const X: usize = 0;
        const Y: usize = 1;
        const Z: usize = 2;
        // Secondary suspension: body (0) over each frame (1 leading, 2 trailing).
        let secondary_preload = -p.car_body_mass * g / 4.0;
        for (frame_index, sx) in [(1usize, 1.0), (2, -1.0)] {
            let x = sx * p.u1;
            for s in [1.0, -1.0] {
                let lat_up = [x, s * (p.a + p.l1 + p.l2 + p.l3), -(p.h2 - p.s2)];
                let lat_down = [0.0, s * (p.a + p.l1 + p.l2), p.s2];
                add(
                    0,
                    frame_index,
                    lat_up,
                    lat_down,
                    Action::Spring {
                        axis: Y,
                        k: p.k4,
                        preload: 0.0,
                    },
                );
                add(
                    0,
                    frame_index,
                    lat_up,
                    lat_down,
                    Action::Damper { axis: Y, c: p.d2 },
                );
                let ver_up = [x, s * p.s3, -p.v4];
                let ver_down = [0.0, s * p.s3, p.v1 + p.v2];
                add(
                    0,
                    frame_index,
                    ver_up,
                    ver_down,
                    Action::Spring {
                        axis: Z,
                        k: p.k5,
                        preload: secondary_preload,
                    },
                );
                add(
                    0,
                    frame_index,
                    ver_up,
                    ver_down,
                    Action::Damper { axis: Z, c: p.d1 },
                );
                let arm = s * (p.a + p.l1 + p.l2 + p.l3 / 2.0);
                let yaw_up = [sx * (p.u1 + p.s4), arm, -p.h2];
                let yaw_down = [0.0, arm, 0.0];
                add(
                    0,
                    frame_index,
                    yaw_up,
                    yaw_down,
                    Action::Damper { axis: X, c: p.d6 },
                );
                add(
                    0,
                    frame_index,
                    yaw_up,
                    yaw_down,
                    Action::Spring {
                        axis: X,
                        k: p.k6,
                        preload: 0.0,
                    },
                );
            }
        }
        // Primary suspension: each frame over its leading (+u2) and trailing (−u2) wheelset.
        let primary_preload = -(p.car_body_mass + 2.0 * p.bogie_mass) * g / 8.0;
        for (frame_index, wheelsets) in [(1usize, [3usize, 4]), (2, [5, 6])] {
            for (w, sp) in wheelsets.into_iter().zip([1.0, -1.0]) {
                for s in [1.0, -1.0] {
                    let lat_up = [sp * p.u2, s * (p.a + p.l1), -p.h1];
                    let lat_down = [0.0, s * p.a, 0.0];
                    add(
                        frame_index,
                        w,
                        lat_up,
                        lat_down,
                        Action::Spring {
                            axis: Y,
                            k: p.k1,
                            preload: 0.0,
                        },
                    );
                    add(
                        frame_index,
                        w,
                        lat_up,
                        lat_down,
                        Action::AlongDamper { c: p.d5 },
                    );
                    let ver_up = [sp * p.u2, s * p.s1, p.v1];
                    let ver_down = [0.0, s * p.s1, 0.0];
                    add(
                        frame_index,
                        w,
                        ver_up,
                        ver_down,
                        Action::Spring {
                            axis: Z,
                            k: p.k3,
                            preload: primary_preload,
                        },
                    );
                    add(
                        frame_index,
                        w,
                        ver_up,
                        ver_down,
                        Action::AlongDamper { c: p.d4 },
                    );
                    let lon_up = [sp * p.x1, s * p.s1, -p.h1];
                    let lon_down = [0.0, s * p.s1, 0.0];
                    add(
                        frame_index,
                        w,
                        lon_up,
                        lon_down,
                        Action::Spring {
                            axis: X,
                            k: p.k2,
                            preload: 0.0,
                        },
                    );
                    add(
                        frame_index,
                        w,
                        lon_up,
                        lon_down,
                        Action::AlongDamper { c: p.d3 },
                    );
                }
            }
        }
        Ok(CooperriderCar {
            params: params.clone(),
            table,
            contact,
            bodies,
            links,
            gravity: g,
        })
    }

    pub fn params(&self) -> &CooperriderParams {
        &self.params
    }

    pub fn table(&self) -> &Arc<RsgeoTable> {
        &self.table
    }

    /// Contact constants (centred rolling radius, DYTSI's shear modulus, μ).
    pub fn contact_constants(&self) -> &ContactConstants {
        &self.contact
    }

    fn pose(&self, x: &[f64], k: usize) -> Pose {
        if k < 3 {
            let o = state::body(k);
            let (roll, pitch, yaw) = (x[o + state::ROLL], x[o + state::PITCH], x[o + state::YAW]);
            let (rd, pd, yd) = (
                x[o + state::ROLL_DOT],
                x[o + state::PITCH_DOT],
                x[o + state::YAW_DOT],
            );
            Pose {
                d: [0.0, x[o + state::Y], x[o + state::Z]],
                d_dot: [0.0, x[o + state::Y_DOT], x[o + state::Z_DOT]],
                t: rotation(roll, pitch, yaw),
                t_dot: rotation_rate(rd, pd, yd),
            }
        } else {
            let o = state::wheelset(k - 3);
            Pose {
                d: [0.0, x[o + state::Y], x[o + state::Z]],
                d_dot: [0.0, x[o + state::Y_DOT], x[o + state::Z_DOT]],
                t: rotation(x[o + state::ROLL], 0.0, x[o + state::WS_YAW]),
                t_dot: rotation_rate(x[o + state::ROLL_DOT], 0.0, x[o + state::WS_YAW_DOT]),
            }
        }
    }

    /// The wheelset `w`'s state.
    pub fn wheelset_state(x: &[f64], w: usize) -> WheelsetState {
        let o = state::wheelset(w);
        WheelsetState {
            y: x[o + state::Y],
            y_dot: x[o + state::Y_DOT],
            z: x[o + state::Z],
            z_dot: x[o + state::Z_DOT],
            roll: x[o + state::ROLL],
            roll_dot: x[o + state::ROLL_DOT],
            beta: x[o + state::BETA],
            yaw: x[o + state::WS_YAW],
            yaw_dot: x[o + state::WS_YAW_DOT],
        }
    }

    /// The contact of wheelset `w` at `x`, or a derailment error past the table.
    pub fn wheelset_contact(
        &self,
        speed: f64,
        x: &[f64],
        w: usize,
    ) -> Result<WheelsetContact, DynamicsError> {
        let s = Self::wheelset_state(x, w);
        let limit = self.table.max_displacement();
        if s.y.is_nan() || s.y.abs() > limit {
            return Err(DynamicsError::Derailment {
                wheelset: w,
                lateral_displacement: s.y,
                limit,
            });
        }
        wheelset::wheelset_contact(&self.table, &self.contact, &s, speed).ok_or(
            DynamicsError::Derailment {
                wheelset: w,
                lateral_displacement: s.y,
                limit,
            },
        )
    }

    /// dx/dt at `speed` (m/s).
    pub fn rhs(&self, speed: f64, x: &[f64], dx: &mut [f64]) -> Result<(), DynamicsError> {
        if !(speed.is_finite() && speed > 0.0) {
            return Err(DynamicsError::InvalidSpeed { speed });
        }
        if x.len() != Self::STATES || dx.len() != Self::STATES {
            return Err(DynamicsError::StateLength {
                expected: Self::STATES,
                found: x.len().min(dx.len()),
            });
        }
        if let Some((index, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(DynamicsError::NonFiniteState { index, value });
        }
        let poses: [Pose; 7] = std::array::from_fn(|k| self.pose(x, k));
        let mut force = [[0.0f64; 3]; 7];
        let mut moment = [[0.0f64; 3]; 7];
        for link in &self.links {
            let (pu, pl) = (&poses[link.upper], &poses[link.lower]);
            let (cu, cl) = (
                self.bodies[link.upper].centre,
                self.bodies[link.lower].centre,
            );
            let tu = mat_vec(&pu.t, &link.p_up);
            let tl = mat_vec(&pl.t, &link.p_down);
            let length: [f64; 3] =
                std::array::from_fn(|i| cu[i] + pu.d[i] + tu[i] - cl[i] - pl.d[i] - tl[i]);
            let vu = mat_vec(&pu.t_dot, &link.p_up);
            let vl = mat_vec(&pl.t_dot, &link.p_down);
            let velocity: [f64; 3] =
                std::array::from_fn(|i| pu.d_dot[i] + vu[i] - pl.d_dot[i] - vl[i]);
            // Force on the lower body (DYTSI computes it per body; the two are opposite).
            let mut f = [0.0; 3];
            match link.action {
                Action::Spring { axis, k, preload } => {
                    f[axis] = k * (length[axis] - link.rest[axis]) + preload;
                }
                Action::Damper { axis, c } => f[axis] = c * velocity[axis],
                Action::AlongDamper { c } => {
                    let l = (length[0].powi(2) + length[1].powi(2) + length[2].powi(2)).sqrt();
                    if l > 0.0 {
                        let vn = (velocity[0] * length[0]
                            + velocity[1] * length[1]
                            + velocity[2] * length[2])
                            / l;
                        f = std::array::from_fn(|i| c * vn * length[i] / l);
                    }
                }
            }
            let m_low = cross(&link.p_down, &mat_t_vec(&pl.t, &f));
            let neg = [-f[0], -f[1], -f[2]];
            let m_up = cross(&link.p_up, &mat_t_vec(&pu.t, &neg));
            for i in 0..3 {
                force[link.lower][i] += f[i];
                moment[link.lower][i] += m_low[i];
                force[link.upper][i] -= f[i];
                moment[link.upper][i] += m_up[i];
            }
        }
        let g = self.gravity;
        for b in 0..3 {
            let o = state::body(b);
            let body = &self.bodies[b];
            dx[o + state::Y] = x[o + state::Y_DOT];
            dx[o + state::Y_DOT] = force[b][1] / body.mass;
            dx[o + state::Z] = x[o + state::Z_DOT];
            dx[o + state::Z_DOT] = (force[b][2] - body.mass * g) / body.mass;
            dx[o + state::ROLL] = x[o + state::ROLL_DOT];
            dx[o + state::ROLL_DOT] = moment[b][0] / body.roll_inertia;
            dx[o + state::PITCH] = x[o + state::PITCH_DOT];
            dx[o + state::PITCH_DOT] = moment[b][1] / body.pitch_divisor;
            dx[o + state::YAW] = x[o + state::YAW_DOT];
            dx[o + state::YAW_DOT] = moment[b][2] / body.yaw_inertia;
        }
        for w in 0..4 {
            let k = w + 3;
            let o = state::wheelset(w);
            let body = &self.bodies[k];
            let c = self.wheelset_contact(speed, x, w)?;
            let s = Self::wheelset_state(x, w);
            let omega = speed / self.contact.centred_rolling_radius + s.beta;
            let (ix, iy, iz) = (body.roll_inertia, body.pitch_divisor, body.yaw_inertia);
            dx[o + state::Y] = s.y_dot;
            dx[o + state::Y_DOT] = (force[k][1] + c.force_y) / body.mass;
            dx[o + state::Z] = s.z_dot;
            dx[o + state::Z_DOT] = (force[k][2] + c.force_z - body.mass * g) / body.mass;
            dx[o + state::ROLL] = s.roll_dot;
            dx[o + state::ROLL_DOT] =
                (moment[k][0] + c.torque_roll + (iy - iz) * omega * s.yaw_dot) / ix;
            dx[o + state::BETA] = c.torque_spin / iy;
            dx[o + state::WS_YAW] = s.yaw_dot;
            dx[o + state::WS_YAW_DOT] =
                (moment[k][2] + c.torque_yaw + (ix - iy) * s.roll_dot * omega) / iz;
        }
        if let Some((index, &value)) = dx.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(DynamicsError::NonFiniteState { index, value });
        }
        Ok(())
    }

    /// The equilibrium at `speed` by Newton on rhs(x) = 0 from `guess` (default: the
    /// nominal, zero state); returns it and the iterations.
    pub fn equilibrium_from(
        &self,
        speed: f64,
        guess: Option<&[f64]>,
    ) -> Result<(Vec<f64>, usize), DynamicsError> {
        let mut x = match guess {
            Some(g) if g.len() == Self::STATES => g.to_vec(),
            _ => vec![0.0; Self::STATES],
        };
        let iterations = newton(speed, &mut x, &NewtonSettings::default(), |u, r| {
            self.rhs(speed, u, r)
        })?;
        Ok((x, iterations))
    }

    /// The rigid bodies: car body, bogie frames 1 and 2, wheelsets 1 to 4 (for the mode
    /// identification of the linear analysis, `linear::models`).
    pub(crate) fn rigid_bodies(&self) -> &[Body; 7] {
        &self.bodies
    }

    /// True when a wheel's contact angle exceeds [`FLANGE_CONTACT_ANGLE`].
    pub fn flange_contact(&self, x: &[f64]) -> bool {
        (0..4).any(|w| {
            let y = x.get(state::wheelset(w)).copied().unwrap_or(0.0);
            [y, -y].into_iter().any(|v| {
                self.table
                    .at(v)
                    .is_some_and(|p| p.contact_angle > FLANGE_CONTACT_ANGLE)
            })
        })
    }

    /// The 66×66 Jacobian by central differences.
    pub fn jacobian(&self, speed: f64, x: &[f64]) -> Result<DMatrix<f64>, DynamicsError> {
        finite_difference_jacobian(Self::STATES, x, |x, dx| self.rhs(speed, x, dx))
    }

    /// The mirror image y → −y of a state: lateral displacements, rolls and yaws (and their
    /// rates) change sign; vertical motion, pitch and spin do not.
    pub fn mirror(x: &[f64]) -> Vec<f64> {
        let mut m = x.to_vec();
        for b in 0..3 {
            let o = state::body(b);
            for i in [
                state::Y,
                state::Y_DOT,
                state::ROLL,
                state::ROLL_DOT,
                state::YAW,
                state::YAW_DOT,
            ] {
                m[o + i] = -m[o + i];
            }
        }
        for w in 0..4 {
            let o = state::wheelset(w);
            for i in [
                state::Y,
                state::Y_DOT,
                state::ROLL,
                state::ROLL_DOT,
                state::WS_YAW,
                state::WS_YAW_DOT,
            ] {
                m[o + i] = -m[o + i];
            }
        }
        m
    }
}
