//! The car's equilibrium under the steady aerodynamic loads (seed §5: Ÿ = Ẏ = 0 in Eq. (3)),
//! found on any valid wheel/rail pair.
//!
//! Why plain Newton is not enough (issue 39, measured on the S1002 / 60E1 1:40 car in a 5.4 m/s
//! crosswind): the wind pushes the trailing wheelsets of both bogies toward +y, and at 180 m/s
//! their equilibrium reaches y = 0.2261 mm, where the S1002 contact point jumps (Δr from 0.052
//! to 0.482 mm, the left contact angle from 0.028 to 0.063 rad). Across a jump the right-hand
//! side is discontinuous, so no smooth root exists and Newton's line search stalls: "diverged
//! after 5 iterations (residual 4.9e-3)". Neither a lost bracket nor the Jacobian's step is the
//! cause; the equilibrium lies *on* the jump.
//!
//! What the physical car does there: the wheelset rests in two-point contact, each contact
//! carrying a share of the load that varies continuously. In the rigid-contact model this is
//! Filippov's convex combination of the two one-sided vector fields on the discontinuity
//! surface y_i = y_J (Filippov, *Differential Equations with Discontinuous Righthand Sides*,
//! Kluwer 1988, §2.4; di Bernardo et al., *Piecewise-smooth Dynamical Systems*, Springer 2008,
//! §2.3: a pseudo-equilibrium). So the equilibrium solver, in order:
//!
//! 1. **Newton** ([`newton`]: a line search on ‖r‖₂) from the guess (the centred state, or the
//!    previous speed's equilibrium along a speed search);
//! 2. **non-smooth Newton**: every wheelset whose offset lies near a jump (or whose Newton
//!    iterate crossed one) is pinned at the jump, its lateral unknown replaced by θ ∈ [0, 1],
//!    the share of the contact state below the jump; its two acceleration rows are
//!    θ f(y_J⁻) + (1 − θ) f(y_J⁺), every other row the mean of the two (they differ by the
//!    O(1e-9 m) offset of the evaluations only). A θ outside [0, 1] means the wheelset is off
//!    the jump on the side θ points to: it is released there and the set solved again;
//! 3. **continuation in the aerodynamic load** 0 → 1 from the windless centred state (an exact
//!    equilibrium: zero creepage, seed §5), each step by 1 and 2, the step halved on failure;
//! 4. **pseudo-transient continuation** (Kelley & Keyes, SIAM J. Numer. Anal. 35 (1998)
//!    508–523): backward-Euler steps of the damped car, x_{k+1} = x_k + Δt f(x_{k+1}), with Δt
//!    grown by switched evolution relaxation (Δt ← Δt ‖f_k‖/‖f_{k+1}‖): the physical car settling,
//!    then polished by 1 and 2.
//!
//! What remains is physical: a wheel whose load reaches zero (`WheelLift`, with the loads), or
//! the wheelset past the tabulated flange (`Derailment`); otherwise `NewtonDiverged` with the
//! residual of the best attempt.

use serde::Serialize;

use super::{Car, state};
use crate::aero::Aerodynamics;
use crate::error::DynamicsError;
use crate::numerics::{NewtonSettings, newton};

/// Offset of the one-sided evaluations either side of a jump, m: ten times the 1e-10 m to
/// which the table locates its jumps (`contact::table`), far below any contact feature.
const SIDE_OFFSET: f64 = 1e-9;

/// A wheelset is a candidate for pinning when its offset lies within this distance of a jump,
/// m: an estimate, wide enough for the Newton iterate of one speed step (0.01–0.05 mm per
/// 10 m/s in the S1002 crosswind case) and far narrower than the distance between jumps
/// (≥ 0.45 mm on the shipped pairs).
const PIN_WINDOW: f64 = 2e-4;

/// A pinned wheelset's share this far outside [0, 1] is a smooth root within the Jacobian's
/// step of the jump (module docs, stage 2): an estimate (a share is a fraction of the jump in
/// the contact forces, so 5 % of it is a residual far below the static loads; with it the six
/// S1002 L49 cases whose Newton stalled at residuals of 3e-8–8e-4 all solve).
const NEAR_SHARE: f64 = 0.05;

/// A wheel whose load has fallen below this share of its static load at the last equilibrium
/// the load continuation reached is being lifted: an estimate (the continuation's last step is
/// at most 1/256 of the load; a wheel that carries under 5 % of Q0 there loses contact within
/// it for any car whose unloading grows smoothly with the load).
const NEAR_LIFT: f64 = 0.05;

/// Within this distance of a jump the central-difference Jacobian (step 1e-7·(1 + |y|) m,
/// [`crate::numerics::finite_difference_jacobian`]) would straddle it: the linear analysis
/// then linearises on each side ([`Car::one_sided_states`]), m.
pub const NEAR_JUMP: f64 = 3e-7;

/// How the equilibrium was found (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EquilibriumMethod {
    /// Newton from the guess.
    Newton,
    /// Non-smooth Newton with wheelsets pinned at contact jumps, from the guess.
    NonSmooth,
    /// Continuation in the aerodynamic load from the windless centred state.
    LoadContinuation,
    /// Pseudo-transient continuation (the damped car settling), then polished.
    PseudoTransient,
}

impl EquilibriumMethod {
    /// The name records use.
    pub fn as_str(self) -> &'static str {
        match self {
            EquilibriumMethod::Newton => "newton",
            EquilibriumMethod::NonSmooth => "non_smooth",
            EquilibriumMethod::LoadContinuation => "load_continuation",
            EquilibriumMethod::PseudoTransient => "pseudo_transient",
        }
    }
}

/// A wheelset whose equilibrium lies on a contact jump (a two-point contact).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct PinnedWheelset {
    /// Wheelset index, 0 leading.
    pub wheelset: usize,
    /// The jump's lateral displacement, m.
    pub jump: f64,
    /// Share θ of the contact state just below the jump in the Filippov combination, -.
    pub share_below: f64,
}

/// What the equilibrium solver did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EquilibriumInfo {
    pub method: EquilibriumMethod,
    /// Newton iterations, all stages together.
    pub iterations: usize,
    /// Wheelsets resting on a contact jump.
    pub pinned: Vec<PinnedWheelset>,
}

/// A solution of the static equations: its unknowns and the wheelsets pinned on jumps.
type Solved = (Vec<f64>, Vec<PinnedWheelset>);

/// Unknowns of the static equations: the 23 positions and the 6 nodes.
const UNKNOWNS: usize = state::POSITIONS + state::NODES;

impl Car {
    /// The equilibrium at `speed` from `guess` (a full state; the centred reference when
    /// `None`), by the stages of the module docs; the full 52-state equilibrium (velocities
    /// zero) and how it was found.
    pub fn equilibrium_with_info(
        &self,
        speed: f64,
        guess: Option<&[f64]>,
    ) -> Result<(Vec<f64>, EquilibriumInfo), DynamicsError> {
        let start = unknowns_of(guess)?;
        let mut iterations = 0;
        let first = match self.solve_from(speed, &start, &mut iterations) {
            Ok((u, pinned)) => {
                let method = if pinned.is_empty() {
                    EquilibriumMethod::Newton
                } else {
                    EquilibriumMethod::NonSmooth
                };
                return self.finish(speed, u, method, iterations, pinned);
            }
            Err(err) => err,
        };
        let mut reached: Option<(f64, Vec<f64>)> = None;
        if !matches!(self.aero, Aerodynamics::None) {
            match self.by_load_continuation(speed, &mut iterations) {
                Ok((u, pinned)) => {
                    return self.finish(
                        speed,
                        u,
                        EquilibriumMethod::LoadContinuation,
                        iterations,
                        pinned,
                    );
                }
                Err(last) => reached = Some(last),
            }
        }
        if let Some((u, pinned)) = self.by_pseudo_transient(speed, &start, &mut iterations) {
            return self.finish(
                speed,
                u,
                EquilibriumMethod::PseudoTransient,
                iterations,
                pinned,
            );
        }
        // What remains: say how far the load got and what the wheels carried there. A wheel
        // nearly unloaded at the last equilibrium reached is the wind lifting it (the
        // equilibrium in contact ends there).
        if let Some((load, u)) = reached {
            let x = full_state(&u);
            let scaled = Car {
                aero_scale: load,
                ..self.clone()
            };
            if let (Ok(loads), Ok(q0)) = (
                scaled.wheel_loads(speed, &x),
                self.static_wheel_loads(speed),
            ) {
                let flat: Vec<f64> = loads.iter().flatten().copied().collect();
                let (w, s, ratio) = (0..8)
                    .map(|k| (k / 2, k % 2, loads[k / 2][k % 2] / q0[k / 2][k % 2]))
                    .min_by(|a, b| a.2.total_cmp(&b.2))
                    .unwrap_or((0, 0, 1.0));
                if ratio < NEAR_LIFT {
                    return Err(DynamicsError::WheelLift {
                        speed,
                        wheelset: w + 1,
                        side: if s == 0 { "left" } else { "right" },
                        loads: flat,
                    });
                }
                let residual = match &first {
                    DynamicsError::NewtonDiverged { residual, .. } => *residual,
                    _ => f64::NAN,
                };
                return Err(DynamicsError::NoEquilibrium {
                    speed,
                    load_fraction: load,
                    residual,
                    loads: flat,
                    cause: first.to_string(),
                });
            }
        }
        Err(first)
    }

    /// Newton, then non-smooth Newton (stages 1 and 2), from the unknowns `start`.
    fn solve_from(
        &self,
        speed: f64,
        start: &[f64],
        iterations: &mut usize,
    ) -> Result<(Vec<f64>, Vec<PinnedWheelset>), DynamicsError> {
        let mut u = start.to_vec();
        let smooth = newton(speed, &mut u, &NewtonSettings::default(), |u, r| {
            self.static_residual(speed, u, r)
        });
        let err = match smooth {
            Ok(it) => {
                *iterations += it;
                return Ok((u, Vec::new()));
            }
            Err(err) => err,
        };
        // Candidates: the jump nearest each wheelset's start offset, if near, or crossed by
        // the Newton iterate (left in `u`).
        let mut pins: Vec<(usize, f64)> = Vec::new();
        for i in 0..4 {
            let (y0, y1) = (start[i], u[i]);
            let near = self
                .nearest_jump(y0)
                .filter(|j| (j - y0).abs() < PIN_WINDOW);
            let crossed = self
                .jumps
                .iter()
                .copied()
                .filter(|j| (j - y0) * (j - y1) < 0.0)
                .min_by(|a, b| (a - y0).abs().total_cmp(&(b - y0).abs()));
            if let Some(j) = near.or(crossed) {
                pins.push((i, j));
            }
        }
        if pins.is_empty() {
            return Err(err);
        }
        let mut base = start.to_vec();
        let mut near: Option<(Vec<f64>, Vec<PinnedWheelset>)> = None;
        for _round in 0..6 {
            let mut v = base.clone();
            for &(i, _) in &pins {
                v[i] = 0.5;
            }
            let solved = newton(speed, &mut v, &NewtonSettings::default(), |v, r| {
                self.pinned_residual(speed, v, &pins, r)
            });
            let it = match solved {
                Ok(it) => it,
                Err(_) => return near.ok_or(err),
            };
            *iterations += it;
            // Release every wheelset whose share leaves [0, 1]: it rests off the jump, on
            // the side the share points to.
            let tol = 1e-9;
            let released: Vec<(usize, f64)> = pins
                .iter()
                .copied()
                .filter(|&(i, _)| !(-tol..=1.0 + tol).contains(&v[i]))
                .collect();
            // A share just outside [0, 1] puts the smooth root within the Jacobian's step of
            // the jump, where Newton's forward differences straddle it and stall; the pinned
            // state with the share clamped is kept as the answer should the release fail (its
            // residual is the overshoot times the jump in the force, its offset within
            // 10·NEAR_JUMP of the smooth root's).
            let solution = pinned_solution(&v, &pins);
            if released.is_empty() {
                return Ok(solution);
            }
            if released
                .iter()
                .all(|&(i, _)| v[i] > -NEAR_SHARE && v[i] < 1.0 + NEAR_SHARE)
            {
                near = Some(solution);
            }
            base = v.clone();
            for &(i, jump) in &pins {
                base[i] = jump;
            }
            for &(i, jump) in &released {
                base[i] = if v[i] > 1.0 {
                    jump - 10.0 * NEAR_JUMP
                } else {
                    jump + 10.0 * NEAR_JUMP
                };
            }
            pins.retain(|p| !released.contains(p));
            if pins.is_empty() {
                let mut w = base.clone();
                return match newton(speed, &mut w, &NewtonSettings::default(), |w, r| {
                    self.static_residual(speed, w, r)
                }) {
                    Ok(it) => {
                        *iterations += it;
                        Ok((w, Vec::new()))
                    }
                    Err(_) => near.ok_or(err),
                };
            }
        }
        near.ok_or(err)
    }

    /// Stage 3: from the windless centred state (an exact equilibrium) to the full load.
    /// On failure, the load fraction reached and its equilibrium's unknowns.
    fn by_load_continuation(
        &self,
        speed: f64,
        iterations: &mut usize,
    ) -> Result<Solved, (f64, Vec<f64>)> {
        let mut u = vec![0.0; UNKNOWNS];
        let mut pinned = Vec::new();
        let (mut load, mut step) = (0.0f64, 0.25f64);
        while load < 1.0 {
            let target = (load + step).min(1.0);
            let scaled = Car {
                aero_scale: target,
                ..self.clone()
            };
            match scaled.solve_from(speed, &u, iterations) {
                Ok((next, p)) => {
                    (u, pinned, load) = (next, p, target);
                    step = (2.0 * step).min(0.5);
                }
                Err(_) => {
                    step *= 0.5;
                    if step < 1.0 / 256.0 {
                        return Err((load, u));
                    }
                }
            }
        }
        Ok((u, pinned))
    }

    /// Stage 4: backward-Euler steps of the whole damped car from `start` (positions and nodes,
    /// at rest) until its rates have settled, then stages 1 and 2 from there.
    fn by_pseudo_transient(
        &self,
        speed: f64,
        start: &[f64],
        iterations: &mut usize,
    ) -> Option<(Vec<f64>, Vec<PinnedWheelset>)> {
        use state::{POSITIONS, STATES};
        let mut x = full_state(start);
        let mut f = vec![0.0; STATES];
        self.rhs(speed, &x, &mut f).ok()?;
        let norm = |v: &[f64]| v.iter().map(|a| a * a).sum::<f64>().sqrt();
        let mut f_norm = norm(&f);
        // 10 ms: below the car's fastest damped lateral modes' time constants (tens of ms),
        // so the first steps follow the physical motion; SER lets Δt grow as the rates fall.
        let mut dt = 1e-2;
        let settings = NewtonSettings {
            max_iterations: 12,
            tolerance: 1e-8,
        };
        for _ in 0..200 {
            let previous = x.clone();
            let mut next = x.clone();
            let step = newton(speed, &mut next, &settings, |y, r| {
                self.rhs(speed, y, r)?;
                for k in 0..STATES {
                    r[k] = (y[k] - previous[k]) / dt - r[k];
                }
                Ok(())
            });
            match step {
                Ok(it) => {
                    *iterations += it;
                    self.rhs(speed, &next, &mut f).ok()?;
                    let new_norm = norm(&f);
                    dt = (dt * (f_norm / new_norm.max(1e-300))).clamp(1e-4, 1e3);
                    (x, f_norm) = (next, new_norm);
                    if f_norm < 1e-6 {
                        break;
                    }
                }
                Err(_) => {
                    dt *= 0.25;
                    if dt < 1e-5 {
                        break;
                    }
                }
            }
        }
        let mut u = vec![0.0; UNKNOWNS];
        u[..POSITIONS].copy_from_slice(&x[..POSITIONS]);
        u[POSITIONS..].copy_from_slice(&x[2 * POSITIONS..]);
        self.solve_from(speed, &u, iterations).ok()
    }

    /// The equilibrium found: checked for a lifted wheel, returned as a full state.
    fn finish(
        &self,
        speed: f64,
        u: Vec<f64>,
        method: EquilibriumMethod,
        iterations: usize,
        pinned: Vec<PinnedWheelset>,
    ) -> Result<(Vec<f64>, EquilibriumInfo), DynamicsError> {
        let x = full_state(&u);
        let info = EquilibriumInfo {
            method,
            iterations,
            pinned,
        };
        for side_state in self.one_sided_states(&x) {
            let loads = self.wheel_loads(speed, &side_state)?;
            for (w, pair) in loads.iter().enumerate() {
                for (s, &q) in pair.iter().enumerate() {
                    if q <= 0.0 {
                        return Err(DynamicsError::WheelLift {
                            speed,
                            wheelset: w + 1,
                            side: if s == 0 { "left" } else { "right" },
                            loads: loads.iter().flatten().copied().collect(),
                        });
                    }
                }
            }
        }
        Ok((x, info))
    }

    /// The vertical wheel loads Q on the rails [wheelset][left, right], N, in state `x`.
    pub fn wheel_loads(&self, speed: f64, x: &[f64]) -> Result<[[f64; 2]; 4], DynamicsError> {
        Ok(self
            .wheelset_forces(speed, x)?
            .map(|f| [f.rail_forces[0].vertical, f.rail_forces[1].vertical]))
    }

    /// The wheel loads Q [wheelset][left, right], N, and each wheelset's rolling-radius
    /// difference Δr, m, at the equilibrium `x` that `info` describes: a wheelset resting on a
    /// contact jump carries Filippov's blend of its two one-sided contact states (share θ below
    /// the jump, module docs), so its loads and Δr are blended alike.
    pub fn equilibrium_contact(
        &self,
        speed: f64,
        x: &[f64],
        info: &EquilibriumInfo,
    ) -> Result<([[f64; 2]; 4], [f64; 4]), DynamicsError> {
        let side_state = |sign: f64| {
            let mut s = x.to_vec();
            for p in &info.pinned {
                s[state::wheelset_lateral(p.wheelset)] = p.jump + sign * SIDE_OFFSET;
            }
            s
        };
        let (below, above) = (side_state(-1.0), side_state(1.0));
        let (q_below, q_above) = (
            self.wheel_loads(speed, &below)?,
            self.wheel_loads(speed, &above)?,
        );
        let share = |i: usize| {
            info.pinned
                .iter()
                .find(|p| p.wheelset == i)
                .map_or(1.0, |p| p.share_below)
        };
        let loads = std::array::from_fn(|i| {
            let t = share(i);
            [0, 1].map(|s| t * q_below[i][s] + (1.0 - t) * q_above[i][s])
        });
        let delta_r = std::array::from_fn(|i| {
            let t = share(i);
            let y = state::wheelset_lateral(i);
            t * self.geometry.at(below[y]).rolling_radius_difference()
                + (1.0 - t) * self.geometry.at(above[y]).rolling_radius_difference()
        });
        Ok((loads, delta_r))
    }

    /// The static wheel load Q0 of each wheel, N: the loads of the windless centred car.
    pub fn static_wheel_loads(&self, speed: f64) -> Result<[[f64; 2]; 4], DynamicsError> {
        let windless = Car {
            aero_scale: 0.0,
            ..self.clone()
        };
        windless.wheel_loads(speed, &vec![0.0; state::STATES])
    }

    /// The jump nearest to `y`, m.
    fn nearest_jump(&self, y: f64) -> Option<f64> {
        self.jumps
            .iter()
            .copied()
            .min_by(|a, b| (a - y).abs().total_cmp(&(b - y).abs()))
    }

    /// The wheelsets of `x` that lie within [`NEAR_JUMP`] of a contact jump, with the jump.
    pub fn wheelsets_on_jumps(&self, x: &[f64]) -> Vec<(usize, f64)> {
        (0..4)
            .filter_map(|i| {
                let y = *x.get(state::wheelset_lateral(i))?;
                self.nearest_jump(y)
                    .filter(|j| (j - y).abs() <= NEAR_JUMP)
                    .map(|j| (i, j))
            })
            .collect()
    }

    /// The states in which to linearise at the equilibrium `x`: `x` itself where no wheelset
    /// lies within [`NEAR_JUMP`] of a contact jump; else two, with every such wheelset moved to
    /// 2·[`NEAR_JUMP`] below its jump, and above it, so that each central-difference Jacobian
    /// stays on one side (the linear analysis takes the less stable, `linear` module docs).
    pub fn one_sided_states(&self, x: &[f64]) -> Vec<Vec<f64>> {
        let on = self.wheelsets_on_jumps(x);
        if on.is_empty() {
            return vec![x.to_vec()];
        }
        [-1.0, 1.0]
            .map(|side| {
                let mut s = x.to_vec();
                for &(i, jump) in &on {
                    s[state::wheelset_lateral(i)] = jump + side * 2.0 * NEAR_JUMP;
                }
                s
            })
            .to_vec()
    }

    /// Residual of the static equations: accelerations and node rates at rest.
    fn static_residual(&self, speed: f64, u: &[f64], r: &mut [f64]) -> Result<(), DynamicsError> {
        use state::{POSITIONS, STATES};
        let x = full_state(u);
        let mut dx = [0.0; STATES];
        self.rhs(speed, &x, &mut dx)?;
        r[..POSITIONS].copy_from_slice(&dx[POSITIONS..2 * POSITIONS]);
        r[POSITIONS..].copy_from_slice(&dx[2 * POSITIONS..]);
        Ok(())
    }

    /// Residual with the wheelsets of `pins` at their jumps (module docs, stage 2): `v[i]` is
    /// wheelset i's share θ of the state below its jump.
    fn pinned_residual(
        &self,
        speed: f64,
        v: &[f64],
        pins: &[(usize, f64)],
        r: &mut [f64],
    ) -> Result<(), DynamicsError> {
        use state::{wheelset_lateral, wheelset_yaw};
        let mut below = v.to_vec();
        let mut above = v.to_vec();
        for &(i, jump) in pins {
            below[i] = jump - SIDE_OFFSET;
            above[i] = jump + SIDE_OFFSET;
        }
        let mut r_below = vec![0.0; UNKNOWNS];
        let mut r_above = vec![0.0; UNKNOWNS];
        self.static_residual(speed, &below, &mut r_below)?;
        self.static_residual(speed, &above, &mut r_above)?;
        for k in 0..UNKNOWNS {
            r[k] = 0.5 * (r_below[k] + r_above[k]);
        }
        for &(i, _) in pins {
            let theta = v[i];
            // Rows of the wheelset's lateral and yaw accelerations.
            for row in [wheelset_lateral(i), wheelset_yaw(i)] {
                r[row] = theta * r_below[row] + (1.0 - theta) * r_above[row];
            }
        }
        Ok(())
    }
}

/// The solution of a pinned solve `v` (shares at the pinned wheelsets' places): the unknowns
/// with each pinned wheelset at its jump, and the pinned wheelsets with their shares in [0, 1].
fn pinned_solution(v: &[f64], pins: &[(usize, f64)]) -> Solved {
    let mut u = v.to_vec();
    let pinned = pins
        .iter()
        .map(|&(i, jump)| PinnedWheelset {
            wheelset: i,
            jump,
            share_below: v[i].clamp(0.0, 1.0),
        })
        .collect();
    for &(i, jump) in pins {
        u[i] = jump;
    }
    (u, pinned)
}

/// The unknowns (positions, nodes) of a full state, or zeros.
fn unknowns_of(guess: Option<&[f64]>) -> Result<Vec<f64>, DynamicsError> {
    use state::{POSITIONS, STATES};
    let mut u = vec![0.0; UNKNOWNS];
    if let Some(g) = guess {
        if g.len() != STATES {
            return Err(DynamicsError::StateLength {
                expected: STATES,
                found: g.len(),
            });
        }
        u[..POSITIONS].copy_from_slice(&g[..POSITIONS]);
        u[POSITIONS..].copy_from_slice(&g[2 * POSITIONS..]);
    }
    Ok(u)
}

/// The full state at rest of the unknowns `u`.
fn full_state(u: &[f64]) -> Vec<f64> {
    use state::{POSITIONS, STATES};
    let mut x = vec![0.0; STATES];
    x[..POSITIONS].copy_from_slice(&u[..POSITIONS]);
    x[2 * POSITIONS..].copy_from_slice(&u[POSITIONS..]);
    x
}
