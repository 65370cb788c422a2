//! Wheel/rail contact: the interface the vehicle model uses, and its implementations.
//!
//! The types in this file are the contract between the contact module and the
//! vehicle model. Sign conventions (see the crate docs for the frame):
//! - a wheelset displaced by `y > 0` (toward the left rail) rolls on a larger
//!   radius on the left wheel for a positive-conicity profile, so
//!   `left.rolling_radius - right.rolling_radius > 0`;
//! - `contact_angle` of each wheel is the angle between the contact normal and
//!   the wheelset's own vertical (the normal to the axle), measured in the plane
//!   of the wheelset, so that the track-frame angles are `δ_L + roll` and
//!   `δ_R − roll` (a rotation of the wheelset frame by the roll), **positive when
//!   the normal force on the wheel pushes the wheelset toward the track centre**
//!   (so both are positive, ≈ the cone angle, for a centred coned wheelset, and
//!   the left one grows toward the flange angle as `y` grows);
//! - the lateral component of the normal force N on the wheelset is then
//!   `-N sin(contact_angle_left + roll)` on the left wheel and
//!   `+N sin(contact_angle_right - roll)` on the right wheel (seed Eq. (14)),
//!   where `roll` is the wheelset roll angle, positive lifting the left side.

pub use conical::ConicalContact;
pub use conicity::{
    ConicityCurve, PAIR_CONICITY_AMPLITUDE, PAIR_CONICITY_STEP, conicity_curve,
    equivalent_conicity, pair_conicity,
};
pub use creep::{ContactEllipse, KalkerShe};
pub use geometry::ContactSolver;
pub use hertz::{HertzShape, hertz_shape};
pub use kalker::{KalkerCoefficients, KalkerTable};
pub use profile::{Piece, Profile, ProfilePoint, RailProfile, WheelProfile};
pub use report::{ContactReport, contact_report};
pub use table::{ContactJump, ContactTable, TableGrid};
pub use track::{ContactMaterial, TrackGeometry};

mod conical;
mod conicity;
mod creep;
mod geometry;
mod hertz;
mod kalker;
mod profile;
mod profile_file;
mod report;
pub(crate) mod spline;
mod table;
mod track;

/// Contact quantities of one wheel at one lateral displacement of the wheelset.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelContact {
    /// Rolling radius at the contact point, m.
    pub rolling_radius: f64,
    /// Contact angle, rad (sign convention in the module docs).
    pub contact_angle: f64,
    /// Transverse curvature of the wheel profile at the contact, 1/m
    /// (positive when convex, i.e. the centre of curvature is inside the wheel;
    /// a concave throat gives a negative value).
    pub wheel_curvature: f64,
    /// Transverse curvature of the rail head at the contact, 1/m (positive convex).
    pub rail_curvature: f64,
    /// Lateral position of the contact point from the wheelset centre line, m,
    /// in the wheelset frame (positive left: > 0 for the left wheel).
    pub lateral_position: f64,
    /// Lateral position of the contact point on the wheel profile, m, measured
    /// from the taping line, positive toward the field side.
    pub wheel_profile_position: f64,
    /// Lateral position of the contact point on the rail profile, m, measured
    /// from the rail's highest point, positive toward the field side.
    pub rail_profile_position: f64,
    /// True when the contact lies on the flange (contact angle above 45°).
    pub on_flange: bool,
    /// Hertz coefficient of the semi-axis along the rolling direction (m or n of
    /// wheel-rail.md §3, already assigned to this axis), dimensionless:
    /// a = `hertz_rolling` · [3 N (1 − ν²) / (2 E (A + B))]^(1/3).
    pub hertz_rolling: f64,
    /// Hertz coefficient of the lateral semi-axis, dimensionless (as `hertz_rolling`).
    pub hertz_lateral: f64,
    /// Sum A + B of the relative principal curvatures at the contact, 1/m
    /// (A = cos δ / (2 r) along the rolling direction, B = (κ_wheel + κ_rail) / 2).
    pub curvature_sum: f64,
}

/// The rigid-wheelset contact state at one lateral displacement (zero yaw).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelsetContact {
    pub left: WheelContact,
    pub right: WheelContact,
    /// Wheelset roll angle that keeps both wheels in contact, rad (positive lifts the left side).
    pub roll: f64,
    /// Vertical displacement of the wheelset centre from the centred position, m (positive up).
    pub vertical: f64,
}

impl WheelsetContact {
    /// Rolling radius difference Δr = r_left − r_right, m.
    pub fn rolling_radius_difference(&self) -> f64 {
        self.left.rolling_radius - self.right.rolling_radius
    }
}

/// Contact geometry of a wheelset on straight track as a function of its
/// lateral displacement: what the equations of motion query at every step.
pub trait ContactGeometry: Send + Sync + std::fmt::Debug {
    /// Contact state at lateral displacement `y`, m (positive toward the left rail).
    fn at(&self, y: f64) -> WheelsetContact;
    /// Nominal wheel radius at the taping line, m (the profile's reference radius,
    /// e.g. 0.430 m for CRH wheels). Not the radius the centred wheelset rolls on:
    /// see [`ContactGeometry::centred_rolling_radius`].
    fn nominal_radius(&self) -> f64;
    /// Rolling radius of the centred wheelset, m: the mean of the left and right
    /// rolling radii at y = 0. This is the reference of the spin Ω = V / r0 and of
    /// the longitudinal creepage, so that a centred wheelset rolling straight carries
    /// no longitudinal creepage (vehicle.md §5, check 1). On LMA / 60E1 at 1:40 the
    /// centred contact lies ≈ 6.5 mm field-side of the taping line, at r ≈ 0.42982 m,
    /// not at the taping-line radius 0.430 m (issue 10).
    fn centred_rolling_radius(&self) -> f64 {
        let c = self.at(0.0);
        0.5 * (c.left.rolling_radius + c.right.rolling_radius)
    }
    /// The contact state at `y` with the slopes dz_w/dy and dφ_w/dy of the
    /// wheelset's vertical displacement and roll (m/m, rad/m). The default takes
    /// central differences over ±1 µm (the contact functions vary on the scale of a
    /// profile feature, ≥ 0.1 mm, so the truncation error is below 1e-4 relative);
    /// a table returns the exact derivative of its interpolant.
    fn at_with_slopes(&self, y: f64) -> (WheelsetContact, f64, f64) {
        const H: f64 = 1e-6;
        let (plus, minus) = (self.at(y + H), self.at(y - H));
        (
            self.at(y),
            (plus.vertical - minus.vertical) / (2.0 * H),
            (plus.roll - minus.roll) / (2.0 * H),
        )
    }
    /// Whether the left and the right wheel touch on the flange at `y`
    /// ([`WheelContact::on_flange`] of [`ContactGeometry::at`]). The classifier asks this at
    /// every sample of every run; a table answers from the two contact-angle cubics
    /// alone, the same numbers as `at`.
    fn on_flange(&self, y: f64) -> [bool; 2] {
        let c = self.at(y);
        [c.left.on_flange, c.right.on_flange]
    }
    /// Range of lateral displacement (y_min, y_max), m, over which the geometry is
    /// defined: a wheelset beyond it has climbed past the tabulated flange (a
    /// derailment criterion, `car::Derailment`). `None`: defined for every y.
    fn lateral_range(&self) -> Option<(f64, f64)> {
        None
    }
    /// The lateral displacements at which the contact point jumps (a two-point contact of the
    /// rigid wheelset: Δr, the contact angles and the creep forces are discontinuous there), m,
    /// increasing. Default: none (a smooth geometry such as a cone).
    fn jump_positions(&self) -> Vec<f64> {
        Vec::new()
    }
    /// Half the lateral distance between the two contact points of the
    /// centred wheelset, m (often written e or b; ≈ 0.7465 m for CRH wheelsets).
    fn half_contact_distance(&self) -> f64;
}

/// Creepages at one contact, dimensionless (spin in 1/m), in the contact-plane
/// frame: longitudinal along the rolling direction, lateral in the contact
/// plane perpendicular to it, spin about the contact normal. Defined as
/// (velocity of the wheel material point − velocity of the rail) / V, so a
/// wheel that slides left has positive lateral creepage and receives a negative
/// (rightward) lateral creep force (Kalker's sign convention, seed Eq. (5)).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Creepages {
    pub longitudinal: f64,
    pub lateral: f64,
    /// Spin creepage, 1/m.
    pub spin: f64,
}

/// Creep forces on the wheel at one contact, in the contact-plane frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct CreepForces {
    /// Longitudinal creep force, N.
    pub longitudinal: f64,
    /// Lateral creep force (in the contact plane), N.
    pub lateral: f64,
    /// Spin creep moment about the contact normal, N·m.
    pub spin_moment: f64,
}

/// A creep-force law: forces from the normal force, the local geometry and the creepages.
pub trait CreepLaw: Send + Sync + std::fmt::Debug {
    /// Creep forces on the wheel for normal force `normal_force` (N, ≥ 0) at a
    /// contact with geometry `contact`. A zero or negative normal force gives zero forces.
    fn forces(
        &self,
        normal_force: f64,
        contact: &WheelContact,
        creepages: &Creepages,
    ) -> CreepForces;

    /// [`forces`](Self::forces) at several contacts in one call: `out[k]` for
    /// `normal_forces[k]`, `contacts[k]` and `creepages[k]` (all of `out`'s length).
    /// The same values as one `forces` call each; one call per batch lets a law
    /// evaluate the independent contacts side by side (the car's wheels, issue 12).
    fn forces_each(
        &self,
        normal_forces: &[f64],
        contacts: &[&WheelContact],
        creepages: &[&Creepages],
        out: &mut [CreepForces],
    ) {
        for (k, f) in out.iter_mut().enumerate() {
            *f = self.forces(normal_forces[k], contacts[k], creepages[k]);
        }
    }

    /// Creep forces at contacts whose normal forces depend on them, by `passes` rounds:
    /// the forces at `normal_forces` ([`forces_each`](Self::forces_each)), then
    /// `update(forces, normal_forces)` sets the normal forces for those forces, and so on;
    /// `out` ends with the forces at the last normal forces. A law may take what does
    /// not depend on the normal forces once for all rounds (the car's passes between
    /// normal and creep forces, issue 12); the values are those of the rounds one by one.
    fn forces_in_passes(
        &self,
        contacts: &[&WheelContact],
        creepages: &[&Creepages],
        normal_forces: &mut [f64],
        passes: usize,
        update: &mut dyn FnMut(&[CreepForces], &mut [f64]),
        out: &mut [CreepForces],
    ) {
        in_passes(normal_forces, passes, update, out, |n, out| {
            self.forces_each(n, contacts, creepages, out)
        });
    }
}

/// The rounds of [`CreepLaw::forces_in_passes`]: `forces(normal_forces, out)`, then
/// `update(out, normal_forces)`, `passes` times, and the forces once more.
pub(crate) fn in_passes(
    normal_forces: &mut [f64],
    passes: usize,
    update: &mut dyn FnMut(&[CreepForces], &mut [f64]),
    out: &mut [CreepForces],
    mut forces: impl FnMut(&[f64], &mut [CreepForces]),
) {
    for pass in 0..=passes {
        forces(normal_forces, out);
        if pass < passes {
            update(out, normal_forces);
        }
    }
}
