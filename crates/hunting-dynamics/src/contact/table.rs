//! `ContactTable`: the contact geometry computed once per wheel/rail pair and interpolated by splines between jumps.
//!
//! Nodes every `step` (0.05 mm by default) over ±`half_range` (20 mm) are solved
//! with [`ContactSolver`]. Where the wheel contact point moves by more than 0.2 mm
//! between neighbouring nodes the interval is bisected to 1e-10 m; if the point
//! still moves by more than 0.05 mm across that width the contact **jumps** (tread
//! to flange root, root to flange, …) and the jump position is recorded with the
//! states on both sides. A jump is the rigid-body image of a two-point contact:
//! exactly at the jump both points touch; the table switches from one to the
//! other there, with no blending (so no spurious intermediate states).
//! Between jumps each quantity is a modified-Akima cubic through the nodes and
//! the exact jump-side states (local, so the kinks where a contact point crosses
//! a profile joint do not ring through the table as a global spline would); the pieces are re-indexed per uniform
//! cell so that [`ContactTable::at`] is an index computation, a short scan
//! (one piece per cell, two where a jump lies inside) and 22 cubic polynomials,
//! with no allocation. Beyond ±`half_range` the end states are held (the table
//! should be built wide enough that a simulation never leaves it).

use super::geometry::ContactSolver;
use super::profile::{RailProfile, WheelProfile};
use super::spline::akima_spline;
use super::track::TrackGeometry;
use crate::DynamicsError;
use crate::contact::{ContactGeometry, WheelContact, WheelsetContact};
use rayon::prelude::*;

/// Number of interpolated quantities: 10 per wheel, roll, vertical.
const Q: usize = 22;
/// Wheel-point movement between nodes above which an interval is examined for a jump, m.
const JUMP_SUSPECT: f64 = 2e-4;
/// Movement across a 1e-10 m interval above which it is a jump, m.
const JUMP_CONFIRM: f64 = 5e-5;
/// Largest wheel-point movement between neighbouring knots, m: where the contact sweeps fast
/// (e.g. across the flange root, ~25 mm per mm of displacement) knots are added by bisection.
const KNOT_MOVEMENT: f64 = 1e-4;

/// Grid of a contact table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TableGrid {
    /// Half-width of the tabulated lateral range, m (±20 mm by default).
    pub half_range: f64,
    /// Node spacing, m (0.05 mm by default).
    pub step: f64,
}

impl Default for TableGrid {
    fn default() -> Self {
        Self {
            half_range: 0.020,
            step: 5e-5,
        }
    }
}

/// A jump of the contact point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactJump {
    /// Lateral displacement of the wheelset at the jump, m.
    pub lateral_displacement: f64,
    /// State just below the jump.
    pub before: WheelsetContact,
    /// State just above the jump.
    pub after: WheelsetContact,
}

#[derive(Debug, Clone)]
struct CellPiece {
    /// Where this piece starts to apply, m.
    from: f64,
    /// Origin of the local polynomial variable, m.
    origin: f64,
    /// The cubics' coefficients by power: `coefficients[p][i]` multiplies tᵖ in quantity
    /// i (the layout that lets `evaluate` run the 22 cubics as vector arithmetic).
    coefficients: [[f64; Q]; 4],
}

impl CellPiece {
    /// The four coefficients of quantity `i`, constant term first.
    #[inline]
    fn cubic(&self, i: usize) -> [f64; 4] {
        [0, 1, 2, 3].map(|p| self.coefficients[p][i])
    }
}

/// Tabulated rigid contact geometry of a wheel/rail pair (implements [`ContactGeometry`]).
#[derive(Debug, Clone)]
pub struct ContactTable {
    y0: f64,
    step: f64,
    cells: usize,
    cell_first: Vec<u32>,
    pieces: Vec<CellPiece>,
    jumps: Vec<ContactJump>,
    nominal_radius: f64,
    half_contact_distance: f64,
    solver: ContactSolver,
    name: String,
}

fn pack(c: &WheelsetContact) -> [f64; Q] {
    let mut q = [0.0; Q];
    for (k, w) in [&c.left, &c.right].into_iter().enumerate() {
        let o = 10 * k;
        q[o] = w.rolling_radius;
        q[o + 1] = w.contact_angle;
        q[o + 2] = w.wheel_curvature;
        q[o + 3] = w.rail_curvature;
        q[o + 4] = w.lateral_position;
        q[o + 5] = w.wheel_profile_position;
        q[o + 6] = w.rail_profile_position;
        q[o + 7] = w.hertz_rolling;
        q[o + 8] = w.hertz_lateral;
        q[o + 9] = w.curvature_sum;
    }
    q[20] = c.roll;
    q[21] = c.vertical;
    q
}

#[inline]
fn unpack_wheel(q: &[f64; Q], o: usize) -> WheelContact {
    WheelContact {
        rolling_radius: q[o],
        contact_angle: q[o + 1],
        wheel_curvature: q[o + 2],
        rail_curvature: q[o + 3],
        lateral_position: q[o + 4],
        wheel_profile_position: q[o + 5],
        rail_profile_position: q[o + 6],
        on_flange: q[o + 1] > std::f64::consts::FRAC_PI_4,
        hertz_rolling: q[o + 7],
        hertz_lateral: q[o + 8],
        curvature_sum: q[o + 9],
    }
}

fn movement(a: &WheelsetContact, b: &WheelsetContact) -> f64 {
    (a.left.wheel_profile_position - b.left.wheel_profile_position)
        .abs()
        .max((a.right.wheel_profile_position - b.right.wheel_profile_position).abs())
}

impl ContactTable {
    /// Builds the table of `wheel` on `rail` with `track` on the default grid (±20 mm, 0.05 mm).
    pub fn build(
        wheel: &WheelProfile,
        rail: &RailProfile,
        track: &TrackGeometry,
    ) -> Result<Self, DynamicsError> {
        Self::build_with(wheel, rail, track, TableGrid::default())
    }

    /// LMA wheel on 60E1 rail (the seed's pair) with `track` (CRH defaults: 1353 mm, r0 0.43 m, 1:40).
    pub fn lma_60e1(track: &TrackGeometry) -> Result<Self, DynamicsError> {
        Self::build(&WheelProfile::lma(), &RailProfile::uic60(), track)
    }

    /// S1002 wheel on 60E1 rail with `track` (use [`TrackGeometry::european`] for 1360 mm, r0 0.46 m).
    pub fn s1002_60e1(track: &TrackGeometry) -> Result<Self, DynamicsError> {
        Self::build(&WheelProfile::s1002(), &RailProfile::uic60(), track)
    }

    /// Builds the table on an explicit grid.
    pub fn build_with(
        wheel: &WheelProfile,
        rail: &RailProfile,
        track: &TrackGeometry,
        grid: TableGrid,
    ) -> Result<Self, DynamicsError> {
        if !(grid.step > 0.0
            && grid.half_range > 0.0
            && grid.half_range / grid.step <= 1e5
            && grid.half_range < 0.05)
        {
            return Err(DynamicsError::InvalidTableGrid {
                half_range: grid.half_range,
                step: grid.step,
            });
        }
        let solver = ContactSolver::new(wheel, rail, track)?;
        let half_cells = (grid.half_range / grid.step).round() as usize;
        let cells = 2 * half_cells;
        let y0 = -(half_cells as f64) * grid.step;
        let node_y = |i: usize| y0 + i as f64 * grid.step;
        // Solve outward from the centre so that each roll search starts from its
        // neighbour; the two sides are independent and run in parallel (rayon), each
        // in the same order as serially, so the table does not depend on the threads.
        let centre = solver.solve(0.0, 0.0)?;
        let side = |indices: Vec<usize>| -> Result<Vec<WheelsetContact>, DynamicsError> {
            let mut previous = centre;
            indices
                .into_iter()
                .map(|i| {
                    previous = solver.solve(node_y(i), previous.roll)?;
                    Ok(previous)
                })
                .collect()
        };
        let (right, left) = rayon::join(
            || side((half_cells + 1..=cells).collect()),
            || side((0..half_cells).rev().collect()),
        );
        let mut nodes: Vec<WheelsetContact> = left?.into_iter().rev().collect();
        nodes.push(centre);
        nodes.extend(right?);
        // Jumps, cell by cell in parallel, gathered in cell order.
        let per_cell: Vec<Result<Vec<ContactJump>, DynamicsError>> = (0..cells)
            .into_par_iter()
            .map(|i| {
                let mut found = Vec::new();
                Self::find_jumps(
                    &solver,
                    node_y(i),
                    nodes[i],
                    node_y(i + 1),
                    nodes[i + 1],
                    &mut found,
                )?;
                Ok(found)
            })
            .collect();
        let mut jumps = Vec::new();
        for found in per_cell {
            jumps.extend(found?);
        }
        jumps.sort_by(|a, b| a.lateral_displacement.total_cmp(&b.lateral_displacement));
        // Segments between jumps: knots = segment ends (exact jump-side states) + interior nodes.
        let mut intervals: Vec<(f64, f64, [[f64; 4]; Q])> = Vec::new();
        let mut bounds: Vec<(f64, WheelsetContact)> = vec![(node_y(0), nodes[0])];
        let mut ends: Vec<(f64, WheelsetContact)> = Vec::new();
        for j in &jumps {
            ends.push((j.lateral_displacement, j.before));
            bounds.push((j.lateral_displacement, j.after));
        }
        ends.push((node_y(cells), nodes[cells]));
        for ((start, s_state), (end, e_state)) in bounds.into_iter().zip(ends) {
            let mut x = vec![start];
            let mut v = vec![pack(&s_state)];
            for i in 0..=cells {
                let y = node_y(i);
                if y > start + 1e-9 && y < end - 1e-9 {
                    x.push(y);
                    v.push(pack(&nodes[i]));
                }
            }
            x.push(end);
            v.push(pack(&e_state));
            if x.len() < 2 || end - start < 1e-12 {
                continue;
            }
            let (x, v) = Self::refine_knots(
                &solver,
                x,
                v,
                s_state,
                e_state,
                &nodes,
                node_y(0),
                grid.step,
            )?;
            let mut coeffs = vec![[[0.0; 4]; Q]; x.len() - 1];
            for q in 0..Q {
                let column: Vec<f64> = v.iter().map(|row| row[q]).collect();
                for (k, c) in akima_spline(&x, &column).into_iter().enumerate() {
                    coeffs[k][q] = c;
                }
            }
            for k in 0..x.len() - 1 {
                intervals.push((x[k], x[k + 1], coeffs[k]));
            }
        }
        // Re-index per uniform cell.
        let mut cell_first = Vec::with_capacity(cells + 1);
        let mut pieces = Vec::new();
        let mut first_interval = 0;
        for i in 0..cells {
            cell_first.push(pieces.len() as u32);
            let (lo, hi) = (node_y(i), node_y(i + 1));
            while first_interval + 1 < intervals.len() && intervals[first_interval].1 <= lo {
                first_interval += 1;
            }
            let mut k = first_interval;
            while k < intervals.len() && intervals[k].0 < hi {
                let (start, end, c) = &intervals[k];
                if *end > lo {
                    pieces.push(CellPiece {
                        from: start.max(lo),
                        origin: *start,
                        coefficients: [0, 1, 2, 3].map(|p| c.map(|q| q[p])),
                    });
                }
                k += 1;
            }
        }
        cell_first.push(pieces.len() as u32);
        let centre = &nodes[half_cells];
        Ok(Self {
            y0,
            step: grid.step,
            cells,
            cell_first,
            pieces,
            jumps,
            nominal_radius: track.nominal_radius,
            half_contact_distance: 0.5
                * (centre.left.lateral_position - centre.right.lateral_position),
            solver,
            name: format!("{} on {}", wheel.profile.name(), rail.profile.name()),
        })
    }

    /// Adds knots by bisection wherever the contact point moves by more than [`KNOT_MOVEMENT`] between knots.
    #[allow(clippy::type_complexity)]
    fn refine_knots(
        solver: &ContactSolver,
        x: Vec<f64>,
        v: Vec<[f64; Q]>,
        first: WheelsetContact,
        last: WheelsetContact,
        nodes: &[WheelsetContact],
        y0: f64,
        step: f64,
    ) -> Result<(Vec<f64>, Vec<[f64; Q]>), DynamicsError> {
        let state = |k: usize| -> WheelsetContact {
            if k == 0 {
                first
            } else if k + 1 == x.len() {
                last
            } else {
                nodes[((x[k] - y0) / step).round() as usize]
            }
        };
        // The intervals are independent: bisected in parallel (rayon), gathered in interval
        // order, so the knots do not depend on the threads. Serial, this took about 115 ms of
        // one thread at the start of every run while the other worker idled (issue 12,
        // `perf` timeline of the L49 linear half).
        let extras: Vec<Result<Vec<(f64, WheelsetContact)>, DynamicsError>> = (0..x.len() - 1)
            .into_par_iter()
            .map(|k| Self::bisect_fast(solver, x[k], state(k), x[k + 1], state(k + 1)))
            .collect();
        let mut out_x = vec![x[0]];
        let mut out_v = vec![v[0]];
        for (k, extra) in extras.into_iter().enumerate() {
            for (y, s) in extra? {
                out_x.push(y);
                out_v.push(pack(&s));
            }
            out_x.push(x[k + 1]);
            out_v.push(v[k + 1]);
        }
        Ok((out_x, out_v))
    }

    /// The knots that bisection adds inside (ya, yb), in increasing y, until the contact
    /// moves by at most `KNOT_MOVEMENT` between neighbours. The two halves are independent
    /// and run in parallel (`rayon::join`), gathered in order, so the knots do not depend
    /// on the threads; an error is the one serial bisection would meet first.
    fn bisect_fast(
        solver: &ContactSolver,
        ya: f64,
        a: WheelsetContact,
        yb: f64,
        b: WheelsetContact,
    ) -> Result<Vec<(f64, WheelsetContact)>, DynamicsError> {
        if movement(&a, &b) <= KNOT_MOVEMENT || yb - ya < 1e-8 {
            return Ok(Vec::new());
        }
        let ym = 0.5 * (ya + yb);
        let m = solver.solve(ym, 0.5 * (a.roll + b.roll))?;
        let (below, above) = rayon::join(
            || Self::bisect_fast(solver, ya, a, ym, m),
            || Self::bisect_fast(solver, ym, m, yb, b),
        );
        let mut out = below?;
        out.push((ym, m));
        out.extend(above?);
        Ok(out)
    }

    /// Bisects [ya, yb] for jumps of the contact point (recursively, for several in one interval).
    fn find_jumps(
        solver: &ContactSolver,
        ya: f64,
        a: WheelsetContact,
        yb: f64,
        b: WheelsetContact,
        jumps: &mut Vec<ContactJump>,
    ) -> Result<(), DynamicsError> {
        if movement(&a, &b) < JUMP_SUSPECT {
            return Ok(());
        }
        let (mut lo, mut lo_s, mut hi, mut hi_s) = (ya, a, yb, b);
        while hi - lo > 1e-10 {
            let mid = 0.5 * (lo + hi);
            let m = solver.solve(mid, 0.5 * (lo_s.roll + hi_s.roll))?;
            if movement(&lo_s, &m) >= movement(&m, &hi_s) {
                hi = mid;
                hi_s = m;
            } else {
                lo = mid;
                lo_s = m;
            }
        }
        if movement(&lo_s, &hi_s) < JUMP_CONFIRM {
            return Ok(()); // fast but continuous motion
        }
        jumps.push(ContactJump {
            lateral_displacement: 0.5 * (lo + hi),
            before: lo_s,
            after: hi_s,
        });
        Self::find_jumps(solver, ya, a, lo, lo_s, jumps)?;
        Self::find_jumps(solver, hi, hi_s, yb, b, jumps)
    }

    /// The jumps of the contact point, in increasing lateral displacement.
    pub fn jumps(&self) -> &[ContactJump] {
        &self.jumps
    }

    /// The direct solver behind the table (for checks against the untabulated geometry).
    pub fn solver(&self) -> &ContactSolver {
        &self.solver
    }

    /// Tabulated range (y_min, y_max), m.
    pub fn range(&self) -> (f64, f64) {
        (self.y0, self.y0 + self.cells as f64 * self.step)
    }

    /// "wheel on rail" name of the pair.
    pub fn name(&self) -> &str {
        &self.name
    }
}

/// The 22 cubics of `piece` at local variable `t`.
#[inline]
fn evaluate(piece: &CellPiece, t: f64) -> WheelsetContact {
    let [c0, c1, c2, c3] = &piece.coefficients;
    let mut q = [0.0; Q];
    for i in 0..Q {
        q[i] = c0[i] + t * (c1[i] + t * (c2[i] + t * c3[i]));
    }
    WheelsetContact {
        left: unpack_wheel(&q, 0),
        right: unpack_wheel(&q, 10),
        roll: q[20],
        vertical: q[21],
    }
}

impl ContactTable {
    /// The piece that applies at `y` (clamped to the range) and the local variable.
    #[inline]
    fn piece(&self, y: f64) -> (&CellPiece, f64, bool) {
        let (lo, hi) = self.range();
        let inside = (lo..=hi).contains(&y);
        let y = y.clamp(lo, hi);
        let cell = (((y - self.y0) / self.step) as usize).min(self.cells - 1);
        let mut k = self.cell_first[cell] as usize;
        let end = self.cell_first[cell + 1] as usize;
        while k + 1 < end && self.pieces[k + 1].from <= y {
            k += 1;
        }
        let piece = &self.pieces[k];
        (piece, y - piece.origin, inside)
    }
}

/// The state at −y from the state at y: the wheels swap sides (each keeps its own rolling
/// radius, contact angle, profile positions and Hertz shape; the contact's lateral position
/// changes sign), the roll changes sign and the vertical displacement does not.
#[inline]
fn mirrored(c: WheelsetContact) -> WheelsetContact {
    let flip = |w: WheelContact| WheelContact {
        lateral_position: -w.lateral_position,
        ..w
    };
    WheelsetContact {
        left: flip(c.right),
        right: flip(c.left),
        roll: -c.roll,
        vertical: c.vertical,
    }
}

/// The table holds one wheel profile on one rail profile, mirrored to the other side, so
/// the geometry is mirror-symmetric: the state at y < 0 is the mirror image of the state at
/// −y ([`mirrored`]). The table reads it so, from its half y ≥ 0: the nodes and knots of the
/// other half are solved and refined on their own and agree with the mirror image only to
/// the touch point's resolution at the nodes and the interpolation error between them
/// (≈ 5e-7 m), which made the car's f(Mx) = M f(x) hold only to 4e-9 of |f| in flange
/// contact (`car_invariants.rs`); by construction it now holds to rounding.
impl ContactGeometry for ContactTable {
    /// The interpolant's own derivative for the slopes (one lookup instead of three);
    /// beyond the range the held end state has zero slope. For y < 0 from the mirror image
    /// (module docs): dz/dy changes sign, dφ/dy does not.
    #[inline]
    fn at_with_slopes(&self, y: f64) -> (WheelsetContact, f64, f64) {
        if y < 0.0 {
            let (c, vertical, roll) = self.at_with_slopes(-y);
            return (mirrored(c), -vertical, roll);
        }
        let (piece, t, inside) = self.piece(y);
        let slope = |c: &[f64; 4]| {
            if inside {
                c[1] + t * (2.0 * c[2] + 3.0 * t * c[3])
            } else {
                0.0
            }
        };
        let vertical = slope(&piece.cubic(21));
        let roll = slope(&piece.cubic(20));
        (evaluate(piece, t), vertical, roll)
    }

    #[inline]
    fn at(&self, y: f64) -> WheelsetContact {
        if y < 0.0 {
            return mirrored(self.at(-y));
        }
        let (piece, t, _) = self.piece(y);
        evaluate(piece, t)
    }

    /// The contact angles' cubics only (indices 1 and 11 of `pack`), as `evaluate` computes them.
    #[inline]
    fn on_flange(&self, y: f64) -> [bool; 2] {
        if y < 0.0 {
            let [left, right] = self.on_flange(-y);
            return [right, left];
        }
        let (piece, t, _) = self.piece(y);
        [1, 11].map(|i| {
            let c = piece.cubic(i);
            c[0] + t * (c[1] + t * (c[2] + t * c[3])) > std::f64::consts::FRAC_PI_4
        })
    }

    fn nominal_radius(&self) -> f64 {
        self.nominal_radius
    }

    fn half_contact_distance(&self) -> f64 {
        self.half_contact_distance
    }

    fn lateral_range(&self) -> Option<(f64, f64)> {
        Some(self.range())
    }

    fn jump_positions(&self) -> Vec<f64> {
        self.jumps.iter().map(|j| j.lateral_displacement).collect()
    }
}
