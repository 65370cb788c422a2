//! Rigid wheelset contact search at zero yaw: roll and drop that keep both wheels on their rails.
//!
//! Method (the classical "minimum vertical distance" search, e.g. Shabana, Zaazaa &
//! Sugiyama, *Railroad Vehicle Dynamics*, §5): for a lateral displacement y and a trial
//! roll φ, each wheel's first point of contact under a vertical translation is the
//! point of minimum vertical gap between the (rolled) wheel and its rail, found on
//! a 0.1 mm grid of wheel points and refined by Newton on the gap's derivative.
//! The roll is the root of d_L(φ) − d_R(φ) = 0 (both gaps equal, so one vertical
//! translation closes both); d_L − d_R rises with φ at ≈ 2e, so a safeguarded
//! secant iteration converges in a few steps.
//!
//! Frames: track y left, z up, origin at the track centre on the top-of-rail line.
//! The right side is the mirror image of the left (symmetric track and wheelset):
//! the right wheel at (y, φ) is the left wheel at (−y, −φ), mirrored.

use super::hertz::hertz_shape;
use super::profile::{Profile, RailProfile, WheelProfile};
use super::track::TrackGeometry;
use crate::DynamicsError;
use crate::contact::{WheelContact, WheelsetContact};

/// Spacing of the wheel search grid, m (0.1 mm: the discrete minimum's height error
/// is h²κ/8 ≈ 1e-7 m at the 12 mm flange arcs, below the 1e-6 m refinement window).
const WHEEL_GRID: f64 = 1e-4;
/// Spacing of the rail height table in the track frame, m.
const RAIL_GRID: f64 = 1e-5;
/// Smallest dY/du (track-lateral per profile coordinate) at which the rotated rail is sampled by
/// inverting Y(u): 1/200, a face 0.29° from vertical, whose height slope dZ/dY = 200 is still
/// well inside the Hermite table's reach. 60E1's steepest face, its 1:20 flank, stays above it
/// at every inclination flatter than about 1:21 (at 1:30 dY/du = 0.017, at 1:40 0.025).
const MIN_GRAPH_DY_DU: f64 = 5e-3;
/// Profile-coordinate step of the polyline from which a folded rail's envelope is taken, m
/// (1 µm: the chord's height error h²κ/8 is 1e-11 m at 60E1's R13 gauge corner).
const ENVELOPE_STEP: f64 = 1e-6;
/// Largest height slope |dZ/dY| kept in a folded rail's envelope table (the face at the fold
/// is vertical, its slope unbounded); the limit of `MIN_GRAPH_DY_DU`, so both tables reach the
/// same steepness.
const MAX_ENVELOPE_SLOPE: f64 = 1.0 / MIN_GRAPH_DY_DU;

/// The left rail as a function of track lateral coordinate: uniform samples for cubic Hermite lookup.
#[derive(Debug, Clone)]
struct RailInTrack {
    y0: f64,
    /// (height, slope, u) at y0 + i·RAIL_GRID.
    samples: Vec<(f64, f64, f64)>,
    /// Track lateral coordinate of the rail's highest point, m.
    top_y: f64,
}

impl RailInTrack {
    fn new(rail: &RailProfile, track: &TrackGeometry) -> Result<Self, DynamicsError> {
        let rot = rotated(rail, track.rail_inclination - rail.built_in_cant);
        let (u_min, u_max) = rail.profile.domain();
        // Highest point: dZ/du = 0, scanned then bisected.
        let n = ((u_max - u_min) / 1e-5) as usize;
        let mut best = (f64::NEG_INFINITY, 0.0);
        for i in 0..=n {
            let u = u_min + (u_max - u_min) * i as f64 / n as f64;
            let z = rot(u).1;
            if z > best.0 {
                best = (z, u);
            }
        }
        let (z_top, u_top) = best;
        let (y_top_rot, _, _, _) = rot(u_top);
        // Gauge point: on the gauge side, Z = Z_top − depth (bisection in u; Z rises toward the top).
        let target = z_top - track.gauge_measuring_depth;
        if rot(u_min).1 > target {
            return Err(DynamicsError::InvalidGeometry {
                field: "rail profile",
                value: (z_top - rot(u_min).1),
                expected: "a rail profile reaching at least the gauge measuring depth on the gauge side",
            });
        }
        let (mut lo, mut hi) = (u_min, u_top);
        for _ in 0..100 {
            let mid = 0.5 * (lo + hi);
            if rot(mid).1 < target {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        // EN 13848-1 measures the gauge at the innermost point of the head within the gauge
        // measuring depth. Where the gauge face leans outward (every upright rail, and 60E1 at
        // inclinations flatter than its own 1:20 flank) that is the point at the depth; where
        // the face is vertical or overhangs (60E1 at 1:20 or steeper) it lies above it.
        let mut y_gauge_rot = rot(0.5 * (lo + hi)).0;
        let scan = ((u_top - u_min) / 1e-5).ceil() as usize;
        for i in 0..=scan {
            let u = u_min + (u_top - u_min) * i as f64 / scan.max(1) as f64;
            let (yy, zz, _, _) = rot(u);
            if zz >= target && yy < y_gauge_rot - 1e-9 {
                y_gauge_rot = yy;
            }
        }
        let shift_y = 0.5 * track.gauge - y_gauge_rot;
        let shift_z = -z_top;
        // The wheel sees the rail from above: its height in the track frame is the upper
        // envelope of the rotated profile. Where that profile is a graph over Y (dY/du > 0
        // throughout), the envelope is the profile, sampled by inverting Y(u); where a face is
        // vertical or overhangs, Y(u) folds back and the envelope is taken over every branch.
        let is_graph = (0..=n).all(|i| {
            let u = u_min + (u_max - u_min) * i as f64 / n as f64;
            rot(u).2 >= MIN_GRAPH_DY_DU
        });
        let (y_start, samples) = if is_graph {
            let y_start = rot(u_min).0 + shift_y;
            let y_end = rot(u_max).0 + shift_y;
            let count = ((y_end - y_start) / RAIL_GRID) as usize;
            let mut samples = Vec::with_capacity(count + 1);
            let mut u = u_min;
            for i in 0..=count {
                let y = y_start + i as f64 * RAIL_GRID - shift_y;
                for _ in 0..30 {
                    let (yy, _, dy, _) = rot(u);
                    let step = (yy - y) / dy;
                    u = (u - step).clamp(u_min, u_max);
                    if step.abs() < 1e-14 {
                        break;
                    }
                }
                let (_, z, dy, dz) = rot(u);
                samples.push((z + shift_z, dz / dy, u));
            }
            (y_start, samples)
        } else {
            let (y_lo, mut samples) = upper_envelope(&rot, u_min, u_max);
            for sample in &mut samples {
                sample.0 += shift_z;
            }
            (y_lo + shift_y, samples)
        };
        Ok(Self {
            y0: y_start,
            samples,
            top_y: y_top_rot + shift_y,
        })
    }

    /// Height, slope dZ/dY and curvature d²Z/dY² of the rail at track lateral `y` (cubic Hermite).
    #[inline]
    fn at(&self, y: f64) -> (f64, f64, f64) {
        let x = (y - self.y0) / RAIL_GRID;
        if x <= 0.0 || x >= (self.samples.len() - 1) as f64 {
            // Off the rail: far below, so that no contact is found there.
            return (-1.0, 0.0, 0.0);
        }
        let i = x as usize;
        let t = x - i as f64;
        let (z0, s0, _) = self.samples[i];
        let (z1, s1, _) = self.samples[i + 1];
        let h = RAIL_GRID;
        let (m0, m1) = (s0 * h, s1 * h);
        let t2 = t * t;
        let t3 = t2 * t;
        let z = (2.0 * t3 - 3.0 * t2 + 1.0) * z0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * z1
            + (t3 - t2) * m1;
        let dz = ((6.0 * t2 - 6.0 * t) * z0
            + (3.0 * t2 - 4.0 * t + 1.0) * m0
            + (-6.0 * t2 + 6.0 * t) * z1
            + (3.0 * t2 - 2.0 * t) * m1)
            / h;
        let d2z = ((12.0 * t - 6.0) * z0
            + (6.0 * t - 4.0) * m0
            + (-12.0 * t + 6.0) * z1
            + (6.0 * t - 2.0) * m1)
            / (h * h);
        (z, dz, d2z)
    }

    /// Profile coordinate u of the rail at track lateral `y` (linear between samples).
    fn u_at(&self, y: f64) -> f64 {
        let x = ((y - self.y0) / RAIL_GRID).clamp(0.0, (self.samples.len() - 2) as f64);
        let i = x as usize;
        let t = x - i as f64;
        self.samples[i].2 + t * (self.samples[i + 1].2 - self.samples[i].2)
    }
}

/// The rail profile rotated by `alpha` (its inclination less its built-in cant): for a
/// profile coordinate u, (Y, Z, dY/du, dZ/du) with (Y, Z) = R(α)(u, z(u)); the left rail tilts
/// its top toward the track centre (−y).
fn rotated(rail: &RailProfile, alpha: f64) -> impl Fn(f64) -> (f64, f64, f64, f64) + '_ {
    let (ca, sa) = (alpha.cos(), alpha.sin());
    move |u: f64| {
        let q = rail.profile.eval(u);
        (
            u * ca - q.z * sa,
            u * sa + q.z * ca,
            ca - q.slope * sa,
            sa + q.slope * ca,
        )
    }
}

/// The upper envelope of a rotated rail profile `rot(u) = (Y, Z, dY/du, dZ/du)` on the uniform
/// grid Y = y_lo + i·RAIL_GRID: at each node the highest of the profile's points over it, with
/// its height slope and profile coordinate. Returns y_lo (the profile's smallest Y) and the
/// samples (Z, dZ/dY, u).
///
/// A 1 µm polyline gives each node its highest branch; Newton on Y(u) = Y within that chord
/// makes the point exact where the face is not vertical. Slopes are limited to
/// ±`MAX_ENVELOPE_SLOPE`, and in a monotone cell whose end slopes are much steeper than its
/// chord (the foot of a vertical face) the cubic Hermite slopes are limited as Fritsch &
/// Carlson (SIAM J. Numer. Anal. 17, 1980) prescribe, α² + β² ≤ 9, so that the table does
/// not overshoot.
fn upper_envelope(
    rot: &dyn Fn(f64) -> (f64, f64, f64, f64),
    u_min: f64,
    u_max: f64,
) -> (f64, Vec<(f64, f64, f64)>) {
    let m = ((u_max - u_min) / ENVELOPE_STEP).ceil() as usize;
    let points: Vec<(f64, f64, f64)> = (0..=m)
        .map(|i| {
            let u = u_min + (u_max - u_min) * i as f64 / m as f64;
            let (y, z, _, _) = rot(u);
            (y, z, u)
        })
        .collect();
    let y_lo = points.iter().map(|p| p.0).fold(f64::INFINITY, f64::min);
    let y_hi = points.iter().map(|p| p.0).fold(f64::NEG_INFINITY, f64::max);
    let count = ((y_hi - y_lo) / RAIL_GRID) as usize;
    // (height, u, chord's u at its ends) of the highest branch over each node.
    let mut best: Vec<Option<(f64, f64, f64, f64)>> = vec![None; count + 1];
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let (lo, hi) = (a.0.min(b.0), a.0.max(b.0));
        let first = ((lo - y_lo) / RAIL_GRID).ceil().max(0.0) as usize;
        let last = (((hi - y_lo) / RAIL_GRID).floor() as usize).min(count);
        for i in first..=last {
            let y = y_lo + i as f64 * RAIL_GRID;
            let t = if b.0 != a.0 {
                ((y - a.0) / (b.0 - a.0)).clamp(0.0, 1.0)
            } else {
                0.5
            };
            let z = a.1 + t * (b.1 - a.1);
            if best[i].is_none_or(|(bz, ..)| z > bz) {
                best[i] = Some((z, a.2 + t * (b.2 - a.2), a.2, b.2));
            }
        }
    }
    // A node that no chord reached (only the last, by rounding) takes its neighbour's branch.
    for i in 1..=count {
        if best[i].is_none() {
            best[i] = best[i - 1];
        }
    }
    let mut samples: Vec<(f64, f64, f64)> = best
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let y = y_lo + i as f64 * RAIL_GRID;
            let (z_chord, mut u, ua, ub) = b.unwrap_or((rot(u_min).1, u_min, u_min, u_min));
            let (u_lo, u_hi) = (ua.min(ub), ua.max(ub));
            for _ in 0..30 {
                let (yy, _, dy, _) = rot(u);
                if dy.abs() < MIN_GRAPH_DY_DU {
                    break;
                }
                let step = (yy - y) / dy;
                u = (u - step).clamp(u_lo, u_hi);
                if step.abs() < 1e-14 {
                    break;
                }
            }
            let (_, z, dy, dz) = rot(u);
            let slope = if dy.abs() >= MIN_GRAPH_DY_DU {
                (dz / dy).clamp(-MAX_ENVELOPE_SLOPE, MAX_ENVELOPE_SLOPE)
            } else {
                MAX_ENVELOPE_SLOPE.copysign(dz * dy.signum())
            };
            // At a vertical face Newton stops; the chord's height is the envelope's there.
            let z = if dy.abs() >= MIN_GRAPH_DY_DU {
                z
            } else {
                z_chord
            };
            (z, slope, u)
        })
        .collect();
    for i in 0..count {
        let chord = (samples[i + 1].0 - samples[i].0) / RAIL_GRID;
        let (s0, s1) = (samples[i].1, samples[i + 1].1);
        if chord == 0.0 {
            continue;
        }
        let (alpha, beta) = (s0 / chord, s1 / chord);
        let norm = alpha * alpha + beta * beta;
        // Only a monotone cell can overshoot its ends; a crest (slopes of opposite sign) is
        // a true maximum of the envelope, kept as the profile gives it.
        if alpha > 0.0 && beta > 0.0 && norm > 9.0 {
            let tau = 3.0 / norm.sqrt();
            samples[i].1 = tau * alpha * chord;
            samples[i + 1].1 = tau * beta * chord;
        }
    }
    (y_lo, samples)
}

/// The first touching point of one (left) wheel at a trial pose.
#[derive(Debug, Clone, Copy)]
struct Touch {
    /// Vertical gap, m (the drop that closes it).
    gap: f64,
    /// Wheel profile coordinate of the contact, m.
    s: f64,
    /// Track lateral coordinate of the contact, m.
    y: f64,
}

/// Direct (untabulated) rigid contact geometry of one wheel/rail pair.
#[derive(Debug, Clone)]
pub struct ContactSolver {
    wheel: Profile,
    rail: RailInTrack,
    rail_profile: Profile,
    track: TrackGeometry,
    /// Wheelset-frame lateral coordinate of the left taping line, m.
    taping_line: f64,
    /// Wheel grid: (s, z, z', z'').
    grid: Vec<(f64, f64, f64, f64)>,
    /// Axle height drop at y = 0 (reference for `vertical`), m.
    centred_gap: f64,
}

impl ContactSolver {
    /// Prepares the search for `wheel` on `rail` with `track`.
    pub fn new(
        wheel: &WheelProfile,
        rail: &RailProfile,
        track: &TrackGeometry,
    ) -> Result<Self, DynamicsError> {
        track.validate()?;
        let rail_in_track = RailInTrack::new(rail, track)?;
        let (s_min, s_max) = wheel.profile.domain();
        // Stay 1 mm off the flange back's vertical tangent and 0.5 mm off the outer end.
        let (s_lo, s_hi) = (s_min + 1e-3, s_max - 5e-4);
        let n = ((s_hi - s_lo) / WHEEL_GRID) as usize;
        let grid = (0..=n)
            .map(|i| {
                let s = s_lo + (s_hi - s_lo) * i as f64 / n as f64;
                let p = wheel.profile.eval(s);
                (s, p.z, p.slope, p.second_derivative)
            })
            .collect();
        let mut solver = Self {
            wheel: wheel.profile.clone(),
            rail: rail_in_track,
            rail_profile: rail.profile.clone(),
            track: *track,
            taping_line: 0.5 * track.flange_back_spacing + wheel.flange_back_offset,
            grid,
            centred_gap: 0.0,
        };
        let (_, gap, _, _) = solver.solve_roll(0.0, 0.0)?;
        solver.centred_gap = gap;
        Ok(solver)
    }

    /// The track geometry the solver was built for.
    pub fn track(&self) -> &TrackGeometry {
        &self.track
    }

    /// Track-frame point and derivatives of the left wheel at profile coordinate s for pose (y, φ), axle at r0.
    #[inline]
    fn wheel_point(
        &self,
        y: f64,
        cphi: f64,
        sphi: f64,
        s: f64,
        z: f64,
        dz: f64,
    ) -> (f64, f64, f64, f64) {
        let r0 = self.track.nominal_radius;
        let yw = self.taping_line + s;
        let zw = -(r0 + z);
        let ty = y + yw * cphi - zw * sphi;
        let tz = r0 + yw * sphi + zw * cphi;
        // d/ds: dyw = 1, dzw = −z'.
        let dty = cphi + dz * sphi;
        let dtz = sphi - dz * cphi;
        (ty, tz, dty, dtz)
    }

    /// Left wheel's minimum vertical gap at pose (y, φ).
    fn touch(&self, y: f64, roll: f64) -> Option<Touch> {
        let (sphi, cphi) = roll.sin_cos();
        let gaps: Vec<f64> = self
            .grid
            .iter()
            .map(|&(s, z, dz, _)| {
                let (ty, tz, _, _) = self.wheel_point(y, cphi, sphi, s, z, dz);
                tz - self.rail.at(ty).0
            })
            .collect();
        let best = gaps.iter().cloned().fold(f64::INFINITY, f64::min);
        if !best.is_finite() || best > 0.5 {
            return None;
        }
        let mut result: Option<Touch> = None;
        for i in 0..gaps.len() {
            let local_min = (i == 0 || gaps[i] <= gaps[i - 1])
                && (i + 1 == gaps.len() || gaps[i] <= gaps[i + 1]);
            if !local_min || gaps[i] > best + 1e-6 {
                continue;
            }
            let t = self.refine(y, cphi, sphi, self.grid[i].0);
            if result.is_none_or(|r| t.gap < r.gap) {
                result = Some(t);
            }
        }
        result
    }

    /// Newton on d(gap)/ds = 0 from grid point s, kept within two grid steps.
    fn refine(&self, y: f64, cphi: f64, sphi: f64, s_start: f64) -> Touch {
        let eval = |s: f64| {
            let p = self.wheel.eval(s);
            let (ty, tz, dty, dtz) = self.wheel_point(y, cphi, sphi, s, p.z, p.slope);
            let (rz, rdz, rd2z) = self.rail.at(ty);
            let d2ty = p.second_derivative * sphi;
            let d2tz = -p.second_derivative * cphi;
            let g = tz - rz;
            let dg = dtz - rdz * dty;
            let d2g = d2tz - rd2z * dty * dty - rdz * d2ty;
            (g, dg, d2g, ty)
        };
        let mut s = s_start;
        let (lo, hi) = (s_start - 2.0 * WHEEL_GRID, s_start + 2.0 * WHEEL_GRID);
        let mut best = eval(s);
        let mut best_s = s;
        for _ in 0..20 {
            let (_, dg, d2g, _) = eval(s);
            if d2g <= 0.0 {
                break;
            }
            let next = (s - dg / d2g).clamp(lo, hi);
            let v = eval(next);
            if v.0 < best.0 {
                best = v;
                best_s = next;
            }
            if (next - s).abs() < 1e-13 {
                break;
            }
            s = next;
        }
        Touch {
            gap: best.0,
            s: best_s,
            y: best.3,
        }
    }

    fn touch_or_err(
        &self,
        y: f64,
        roll: f64,
        wheel: &'static str,
        y_report: f64,
    ) -> Result<Touch, DynamicsError> {
        self.touch(y, roll).ok_or(DynamicsError::NoContact {
            wheel,
            lateral_displacement: y_report,
        })
    }

    /// Roll φ with equal gaps on both wheels: returns (roll, gap, left touch, right touch in left-mirrored form).
    fn solve_roll(&self, y: f64, guess: f64) -> Result<(f64, f64, Touch, Touch), DynamicsError> {
        let residual = |phi: f64| -> Result<(f64, Touch, Touch), DynamicsError> {
            let l = self.touch_or_err(y, phi, "left", y)?;
            let r = self.touch_or_err(-y, -phi, "right", y)?;
            Ok((l.gap - r.gap, l, r))
        };
        // d(residual)/dφ ≈ 2e: bracket the root by stepping from the guess.
        let slope = 2.0 * self.taping_line;
        let (mut a, mut fa) = (guess, residual(guess)?.0);
        if fa == 0.0 {
            let (_, l, r) = residual(a)?;
            return Ok((a, l.gap, l, r));
        }
        let mut step = -fa / slope;
        let (mut b, mut fb);
        let mut tries = 0;
        loop {
            b = a + 1.5 * step;
            fb = residual(b)?.0;
            if fa * fb <= 0.0 {
                break;
            }
            a = b;
            fa = fb;
            step *= 2.0;
            tries += 1;
            if tries > 40 {
                return Err(DynamicsError::RollSearchDiverged {
                    lateral_displacement: y,
                    iterations: tries,
                    residual: fa,
                });
            }
        }
        // Illinois (modified regula falsi) on [a, b].
        let mut side = 0;
        for iteration in 0..100 {
            let c = (a * fb - b * fa) / (fb - fa);
            let (fc, l, r) = residual(c)?;
            if fc.abs() < 1e-13 || (b - a).abs() < 1e-15 {
                return Ok((c, 0.5 * (l.gap + r.gap), l, r));
            }
            if fc * fb < 0.0 {
                a = b;
                fa = fb;
                side = 0;
            } else if side == 1 {
                fa *= 0.5;
            } else {
                side = 1;
            }
            b = c;
            fb = fc;
            if iteration == 99 {
                return Err(DynamicsError::RollSearchDiverged {
                    lateral_displacement: y,
                    iterations: 100,
                    residual: fc,
                });
            }
        }
        unreachable!("the loop returns")
    }

    /// Vertical gap (m) between the left wheel at profile coordinate `s` (m) and its rail,
    /// for the wheelset at (y, roll) in its equilibrium drop: 0 at the contact point, > 0 elsewhere.
    pub fn left_gap(&self, y: f64, roll: f64, s: f64, equilibrium_gap: f64) -> f64 {
        let (sphi, cphi) = roll.sin_cos();
        let p = self.wheel.eval(s);
        let (ty, tz, _, _) = self.wheel_point(y, cphi, sphi, s, p.z, p.slope);
        tz - self.rail.at(ty).0 - equilibrium_gap
    }

    /// Drop of the wheelset at (y, roll): the left wheel's minimum gap before closing it, m.
    pub fn left_minimum_gap(&self, y: f64, roll: f64) -> Option<f64> {
        self.touch(y, roll).map(|t| t.gap)
    }

    /// Full contact state at lateral displacement `y` (m), starting the roll search at `roll_guess`.
    pub fn solve(&self, y: f64, roll_guess: f64) -> Result<WheelsetContact, DynamicsError> {
        let (roll, gap, left, right) = self.solve_roll(y, roll_guess)?;
        Ok(WheelsetContact {
            left: self.wheel_contact(left, 1.0, roll),
            right: self.wheel_contact(right, -1.0, -roll),
            roll,
            vertical: -(gap - self.centred_gap),
        })
    }

    /// Contact quantities at a touch; `side` = +1 left, −1 right (mirrored touch, found at roll `roll`).
    fn wheel_contact(&self, t: Touch, side: f64, roll: f64) -> WheelContact {
        let p = self.wheel.eval(t.s);
        let r = self.track.nominal_radius + p.z;
        // The contact normal is the rail's (track frame), expressed in the wheelset frame. Where the
        // wheel surface is smooth this equals atan(−z'(s)); at a corner of the wheel profile (LMA's
        // 1:40/1:15 joint) the wheel slope is undefined and the rail's is the right one.
        let contact_angle = self.rail.at(t.y).1.atan() - roll;
        let u_rail = self.rail.u_at(t.y);
        let q = self.rail_profile.eval(u_rail);
        // Convex positive: the wheel's material lies toward smaller radius (z decreasing), so κ_w = −z''/(1+z'²)^1.5;
        // the rail's below its surface, κ_r = −z''/(1+z'²)^1.5 of the height profile.
        let wheel_curvature = -p.graph_curvature();
        let rail_curvature = -q.graph_curvature();
        // Relative curvatures (Hertz): A along the rolling direction (wheel cos δ / r by
        // Meusnier's theorem, straight rail), B lateral.
        let a_curv = 0.5 * contact_angle.cos() / r;
        let b_curv = (0.5 * (wheel_curvature + rail_curvature)).max(1e-3 * a_curv);
        let shape = hertz_shape(a_curv, b_curv);
        WheelContact {
            rolling_radius: r,
            contact_angle,
            wheel_curvature,
            rail_curvature,
            lateral_position: side * (self.taping_line + t.s),
            wheel_profile_position: t.s,
            rail_profile_position: t.y - self.rail.top_y,
            on_flange: contact_angle > std::f64::consts::FRAC_PI_4,
            hertz_rolling: shape.rolling,
            hertz_lateral: shape.lateral,
            curvature_sum: a_curv + b_curv,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Two methods on the same rail: where the rotated 60E1 is a graph over Y (1:30, 1:40,
    /// 1:80), the envelope of the 1 µm polyline refined by Newton gives the same heights
    /// and slopes, node by node, as the inversion of Y(u) that the table uses there. Bounds:
    /// both solve Y(u) = Y to 1e-14 m in u, so heights agree to rounding (1e-12 m); slopes
    /// to 1e-9 (dZ/dY of a ≤ 60 slope at the same u); only the Fritsch–Carlson limiter could
    /// differ, and on a smooth graph sampled every 10 µm it never acts.
    #[test]
    fn envelope_equals_inversion_where_the_rail_is_a_graph() {
        let rail = RailProfile::uic60();
        for n in [30.0, 40.0, 80.0] {
            let track = TrackGeometry {
                rail_inclination: (1.0f64 / n).atan(),
                ..TrackGeometry::default()
            };
            let graph = RailInTrack::new(&rail, &track).unwrap();
            let rot = rotated(&rail, track.rail_inclination - rail.built_in_cant);
            let (u_min, u_max) = rail.profile.domain();
            let (_, envelope) = upper_envelope(&rot, u_min, u_max);
            let shift_z = graph.samples[0].0 - envelope[0].0;
            let common = graph.samples.len().min(envelope.len());
            assert!(
                graph.samples.len().abs_diff(envelope.len()) <= 1,
                "1:{n}: {} and {} nodes",
                graph.samples.len(),
                envelope.len()
            );
            for i in 0..common {
                let (g, e) = (graph.samples[i], envelope[i]);
                assert!(
                    (g.0 - (e.0 + shift_z)).abs() < 1e-12,
                    "1:{n} node {i}: height"
                );
                assert!(
                    (g.1 - e.1).abs() < 1e-9,
                    "1:{n} node {i}: slope {} {}",
                    g.1,
                    e.1
                );
            }
        }
    }
}
