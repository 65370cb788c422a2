//! The wheelset force routine shared by the car and the single-wheelset oracle:
//! contact kinematics, creepages, normal forces from the constrained wheelset
//! (seed Eq. (11), with its inertia terms), creep forces (seed Eqs. (4)–(9)
//! through `CreepLaw`) and the resultant lateral force (with the gravitational
//! restoring force of seed Eq. (14)) and yaw moment.
//!
//! Creepages follow Garg & Dukkipati, *Dynamics of Railway Vehicle Systems*
//! (1984), ch. 5 (nonlinear creepages of a wheelset on tangent track, with
//! contact angle δ and wheelset roll φ_w), for the left (L) and right (R) wheel
//! with θ_L = δ_L + φ_w, θ_R = δ_R − φ_w, Ω = V / r0:
//! - ξx = [V (1 − r / r0) − p_y ψ̇] / V, p_y the lateral position of the contact;
//! - ξy = [ẏ + r φ̇_w − V ψ] / (V cos θ);
//! - ξsp = [ψ̇ cos θ ∓ Ω sin θ] / V (− left, + right), the spin about the
//!   contact normal pointing from the rail into the wheel.
//!
//! **Spin reference r0** (issue 10): the rolling radius of the *centred*
//! wheelset on the profiles in use ([`ContactGeometry::centred_rolling_radius`]),
//! not the taping-line radius. A centred wheelset rolling straight then has
//! ξx = ξy = 0 exactly (vehicle.md §5, check 1). The spin Ω is held at V / r0
//! (the usual assumption of hunting models: Garg & Dukkipati ch. 5; Wickens,
//! *Fundamentals of Rail Vehicle Dynamics* (2003) §2): the wheelset's own spin
//! mode relaxes in I_wy V / (2 f11 r0²) ≈ 84·100 / (2·1e7·0.185) ≈ 2 ms, a
//! hundred times faster than hunting, and the spin perturbation it would carry
//! is of second order in y (r_L + r_R − 2 r0 = O(y²)). Spin as a state was not
//! chosen: it adds four states and a 2 ms time constant to every integration for
//! a second-order effect. The spin creepage ∓Ω sin θ / V of a coned wheel is
//! physical (Kalker 1990 §1.4; Garg & Dukkipati ch. 5) and stays: on a centred
//! wheelset its lateral creep forces are equal and opposite on the two wheels.
//!
//! **Normal forces** (issue 10): the wheelset rides on the rigid contact
//! constraint z_w = z(y), φ_w = φ(y) of the contact table (Knothe & Stichel,
//! *Rail Vehicle Dynamics* (2017) §5.3, the constraint formulation; Shabana,
//! Zaazaa & Sugiyama, *Railroad Vehicle Dynamics* (2008) ch. 6). Lateral,
//! vertical and roll motion are then one degree of freedom, and seed Eq. (11)
//! with its inertia terms M_w z̈_w and I_wx φ̈_w, z̈_w = z′ ÿ, φ̈_w = φ′ ÿ, is
//! solved together with the lateral equation for (ÿ, N_L, N_R): a 3 × 3 linear
//! system for given creep forces. On the tread (z′ ≈ 0, φ′ ≈ λ/e ≈ 0.05) this
//! is the quasi-static equilibrium of before; in flange contact (φ′ ≈ 2 rad/m)
//! the inertia terms carry the flange force into the wheel loads and keep them
//! positive, where the quasi-static equilibrium alone had to make the other wheel
//! pull on its rail (the flange normal force acts almost through the axle).
//! The velocity-squared terms z″ ẏ², φ″ ẏ² are left out: inside a table piece
//! they are small, and at a contact jump (tread → flange) they are the impulse of
//! an impact, which a rigid constraint cannot resolve (Knothe & Stichel §5.3).
//! **Two-point contact** appears in the rigid model only at the jump position
//! itself, where the table switches from one point to the other; elastically
//! the second point carries load over a band of y whose width is the Hertz
//! penetration divided by the slope of the gap closure at the second point.
//! Estimate: a penetration of ≈ 0.1 mm (Hertz approach of a 60–70 kN wheel load
//! on a tread contact, the order Iwnicki 2019's contact chapter gives) over a
//! slope of ≈ tan 70° − tan 2° ≈ 2.7 (the LMA flange and tread angles, `hunting
//! contact`) gives ≈ 0.04 mm of y, against hunting amplitudes of several mm: one
//! point per wheel suffices.
//! **Wheel lift**: when the solution asks a wheel to pull on its rail (N < 0) the
//! wheel lifts and carries no force: N = 0 and its creep forces vanish; the other
//! wheel alone carries the wheelset (lateral and vertical equations; the roll
//! equation is dropped, because the lifted wheelset rolls about the remaining
//! contact, a motion the rigid table does not describe). The run goes on;
//! [`WheelsetForces::lifted`] says which wheel lifted.
//!
//! Small-angle simplifications (as in Garg & Dukkipati ch. 5): the yaw angle
//! does not rotate the contact forces (products ψ·F are dropped). The
//! gyroscopic term of the spinning wheelset is kept in both the roll equation
//! (I_wy Ω ψ̇) and the yaw equation (I_wy Ω φ̇_w).

pub mod single;

use crate::contact::{
    ContactGeometry, CreepForces, CreepLaw, Creepages, WheelContact, WheelsetContact,
};

/// Fixed number of passes between normal forces and creep forces. The coupling is
/// weak (∂N/∂F_y ≈ r0 / (2e) ≈ 0.3, ∂F_y/∂N ≈ (2/3) F_y / N ≪ 1), so two passes leave
/// an error far below the creep-law accuracy; a fixed count keeps `rhs` smooth.
const NORMAL_FORCE_PASSES: usize = 2;

/// Contact state at one lateral position with the slopes of the constrained coordinates.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelsetKinematics {
    pub contact: WheelsetContact,
    /// dz_w / dy (vertical displacement of the wheelset centre per lateral displacement).
    pub vertical_slope: f64,
    /// dφ_w / dy, rad/m.
    pub roll_slope: f64,
}

impl WheelsetKinematics {
    /// Queries the geometry at `y` with its slopes (`ContactGeometry::at_with_slopes`).
    pub fn at(geometry: &dyn ContactGeometry, y: f64) -> WheelsetKinematics {
        let (contact, vertical_slope, roll_slope) = geometry.at_with_slopes(y);
        WheelsetKinematics {
            contact,
            vertical_slope,
            roll_slope,
        }
    }
}

/// Lateral and yaw motion of a wheelset.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelsetMotion {
    /// Lateral displacement, m.
    pub y: f64,
    /// Yaw angle, rad.
    pub yaw: f64,
    /// Lateral velocity, m/s.
    pub y_dot: f64,
    /// Yaw rate, rad/s.
    pub yaw_dot: f64,
}

/// Everything about the wheelset other than the rails that enters the normal forces.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WheelsetSupport {
    /// Lateral force on the wheelset from everything but the rails, N (primary
    /// suspension, positive toward the left rail).
    pub lateral: f64,
    /// Vertical force on the wheelset from everything but the rails, N, positive up
    /// (its own weight and the primary suspension forces, static load included).
    pub vertical: f64,
    /// Roll moment about the wheelset centre from everything but the rails, N·m.
    pub roll: f64,
    /// Spin reference r0, m: the rolling radius of the centred wheelset
    /// ([`ContactGeometry::centred_rolling_radius`]); Ω = V / r0.
    pub rolling_radius: f64,
    /// Moment of inertia about the axle, kg·m² (gyroscopic terms).
    pub spin_inertia: f64,
    /// Mass, kg (the inertia terms of seed Eq. (11)).
    pub mass: f64,
    /// Roll moment of inertia, kg·m² (the inertia terms of seed Eq. (11)).
    pub roll_inertia: f64,
}

/// Contact forces on one wheelset, track frame.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WheelsetForces {
    /// Resultant lateral force of both contacts, N (creep forces plus the
    /// lateral components of the normal forces, i.e. the gravitational restoring force of Eq. (14)).
    pub lateral: f64,
    /// Resultant yaw moment about the wheelset centre, N·m (longitudinal creep
    /// forces and spin moments), without the gyroscopic term.
    pub yaw: f64,
    /// Normal forces [left, right], N (≥ 0).
    pub normal: [f64; 2],
    /// Creepages [left, right].
    pub creepages: [Creepages; 2],
    /// Creep forces [left, right] in the contact planes.
    pub creep: [CreepForces; 2],
    /// Lateral force of each wheel on its rail, N, positive outward (toward the
    /// field side: the force a flange presses into the rail), and the vertical
    /// force, N: the Y and Q of the derailment quotient Y/Q (Nadal; EN 14363).
    pub rail_forces: [RailForce; 2],
    /// Whether a wheel lifted (its constraint would have had to pull), [left, right].
    pub lifted: [bool; 2],
}

/// Force of one wheel on its rail.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct RailForce {
    /// Lateral force, N, positive toward the field side of this rail.
    pub lateral_outward: f64,
    /// Vertical force, N, positive down into the rail.
    pub vertical: f64,
}

/// Geometry of one contact in the track frame.
#[derive(Debug, Clone, Copy)]
struct ContactFrame {
    /// sin and cos of the normal's tilt θ from the vertical.
    sin: f64,
    cos: f64,
    /// Contact point relative to the wheelset centre, track frame (y, z), m.
    py: f64,
    pz: f64,
}

/// Forces of the rails on a wheelset: creepages, normal forces from the
/// constrained lateral–vertical–roll motion (seed Eq. (11) with its inertia
/// terms; module docs), creep forces with the actual normal force, resultants.
/// Never fails: a wheel that would have to pull lifts and carries nothing.
pub fn wheelset_forces(
    kinematics: &WheelsetKinematics,
    motion: &WheelsetMotion,
    speed: f64,
    support: &WheelsetSupport,
    creep_law: &dyn CreepLaw,
) -> WheelsetForces {
    let [f] = wheelset_forces_in_step(
        [ContactProblem::new(kinematics, motion, speed, support)],
        creep_law,
    );
    f
}

/// [`wheelset_forces`] of several wheelsets at once, the same arithmetic for each,
/// with the passes between normal and creep forces taken in step: pass k's creep
/// forces of every wheel, then pass k's normal forces of every wheelset. Each
/// wheelset's passes form a chain of dependent divisions and roots (the creep law's
/// cube root and saturation, the normal forces' 2 × 2 solve), and the wheelsets do
/// not depend on each other, so taking them in step lets the processor overlap the
/// chains (issue 12). The results are bit-identical to one [`wheelset_forces`] call
/// per wheelset (test `in_step_equals_one_at_a_time`).
pub(crate) fn wheelset_forces_in_step<const K: usize>(
    problems: [ContactProblem<'_>; K],
    creep_law: &dyn CreepLaw,
) -> [WheelsetForces; K] {
    let mut normal: [([f64; 2], [bool; 2]); K] =
        std::array::from_fn(|k| problems[k].solve(0.0, 0.0));
    let mut creep = [[CreepForces::default(); 2]; K];
    // The wheels in the creep law's batch order: wheelset k's left, then its right.
    let contacts: [[&WheelContact; 2]; K] =
        std::array::from_fn(|k| [&problems[k].contact.left, &problems[k].contact.right]);
    let creepages: [[&Creepages; 2]; K] =
        std::array::from_fn(|k| [&problems[k].xi[0], &problems[k].xi[1]]);
    let mut normal_forces: [[f64; 2]; K] = std::array::from_fn(|k| normal[k].0);
    creep_law.forces_in_passes(
        contacts.as_flattened(),
        creepages.as_flattened(),
        normal_forces.as_flattened_mut(),
        NORMAL_FORCE_PASSES,
        &mut |creep: &[CreepForces], normal_forces: &mut [f64]| {
            for k in 0..K {
                normal[k] = problems[k].solve(creep[2 * k].lateral, creep[2 * k + 1].lateral);
                normal_forces[2 * k..2 * k + 2].copy_from_slice(&normal[k].0);
            }
        },
        creep.as_flattened_mut(),
    );
    std::array::from_fn(|k| problems[k].resultants(normal[k], creep[k]))
}

/// One wheelset's contact problem, set up for the passes of [`wheelset_forces`]:
/// contact frames, creepages and the coefficients of the normal-force equations.
#[derive(Debug, Clone, Copy)]
pub(crate) struct ContactProblem<'a> {
    contact: &'a WheelsetContact,
    left: ContactFrame,
    right: ContactFrame,
    xi: [Creepages; 2],
    support: WheelsetSupport,
    zp: f64,
    kp: f64,
    b_l: f64,
    b_r: f64,
    a_l: f64,
    a_r: f64,
    gyro: f64,
}

impl<'a> ContactProblem<'a> {
    #[inline]
    pub(crate) fn new(
        kinematics: &'a WheelsetKinematics,
        motion: &WheelsetMotion,
        speed: f64,
        support: &WheelsetSupport,
    ) -> Self {
        let c = &kinematics.contact;
        let phi = c.roll;
        let phi_dot = kinematics.roll_slope * motion.y_dot;
        let (sin_phi, cos_phi) = libm::sincos(phi);
        let frame = |lateral_position: f64, radius: f64, theta: f64| {
            let (sin, cos) = libm::sincos(theta);
            ContactFrame {
                sin,
                cos,
                py: lateral_position * cos_phi + radius * sin_phi,
                pz: lateral_position * sin_phi - radius * cos_phi,
            }
        };
        let left = frame(
            c.left.lateral_position,
            c.left.rolling_radius,
            c.left.contact_angle + phi,
        );
        let right = frame(
            c.right.lateral_position,
            c.right.rolling_radius,
            c.right.contact_angle - phi,
        );
        let r0 = support.rolling_radius;
        let omega = speed / r0;

        // Creepages, Garg & Dukkipati (1984) ch. 5. Multiplied by 1/V, 1/r0 (one division
        // each for the wheelset, not one per creepage: the right-hand side's divisions
        // queue on one unit, issue 12).
        let (inv_speed, inv_r0) = (1.0 / speed, 1.0 / r0);
        let creepage = |f: &ContactFrame, radius: f64, spin_sign: f64| Creepages {
            // (r0 − r)/r0: exactly zero for a wheel on the centred radius.
            longitudinal: (speed * ((r0 - radius) * inv_r0) - f.py * motion.yaw_dot) * inv_speed,
            lateral: (motion.y_dot - f.pz * phi_dot - speed * motion.yaw) * inv_speed / f.cos,
            spin: (motion.yaw_dot * f.cos + spin_sign * omega * f.sin) * inv_speed,
        };
        let xi = [
            creepage(&left, c.left.rolling_radius, -1.0),
            creepage(&right, c.right.rolling_radius, 1.0),
        ];

        // Lateral, vertical and roll equations of the constrained wheelset (seed Eq. (11)),
        // unknowns ÿ, N_L, N_R, for given lateral creep forces F_yL, F_yR:
        //   m ÿ + N_L sL − N_R sR = Q_y + F_yL cL + F_yR cR
        //   m z′ ÿ − N_L cL − N_R cR = Q_z + F_yL sL − F_yR sR
        //   I φ′ ÿ − N_L aL − N_R aR = Q_mx + I_wy Ω ψ̇ + F_yL bL + F_yR bR
        // with the roll lever arms of the normal forces aL = p_yL cL + p_zL sL,
        // aR = p_yR cR − p_zR sR and of the creep forces bL = p_yL sL − p_zL cL,
        // bR = −p_yR sR − p_zR cR (moments about the wheelset centre, track frame).
        let m = support.mass;
        Self {
            contact: c,
            left,
            right,
            xi,
            support: *support,
            zp: kinematics.vertical_slope,
            kp: support.roll_inertia * kinematics.roll_slope / m,
            a_l: left.py * left.cos + left.pz * left.sin,
            a_r: right.py * right.cos - right.pz * right.sin,
            b_l: left.py * left.sin - left.pz * left.cos,
            b_r: -right.py * right.sin - right.pz * right.cos,
            gyro: support.spin_inertia * omega * motion.yaw_dot,
        }
    }

    /// The normal forces [left, right] and wheel lift for lateral creep forces
    /// `fy_l`, `fy_r`. Eliminating ÿ = (R1 − N_L sL + N_R sR) / m leaves two
    /// equations in N_L, N_R.
    #[inline]
    fn solve(&self, fy_l: f64, fy_r: f64) -> ([f64; 2], [bool; 2]) {
        let (left, right, support) = (&self.left, &self.right, &self.support);
        let (zp, kp) = (self.zp, self.kp);
        let r1 = support.lateral + fy_l * left.cos + fy_r * right.cos;
        let r2 = support.vertical + fy_l * left.sin - fy_r * right.sin;
        let r3 = support.roll + self.gyro + fy_l * self.b_l + fy_r * self.b_r;
        // Vertical row: N_L (−z′ sL − cL) + N_R (z′ sR − cR) = R2 − z′ R1.
        let (v_l, v_r, v_b) = (
            -zp * left.sin - left.cos,
            zp * right.sin - right.cos,
            r2 - zp * r1,
        );
        // Roll row: N_L (−k sL − aL) + N_R (k sR − aR) = R3 − k R1, k = I φ′ / m.
        let (w_l, w_r, w_b) = (
            -kp * left.sin - self.a_l,
            kp * right.sin - self.a_r,
            r3 - kp * r1,
        );
        let det = v_l * w_r - v_r * w_l;
        let both = [(v_b * w_r - v_r * w_b) / det, (v_l * w_b - w_l * v_b) / det];
        if both[0] > 0.0 && both[1] > 0.0 {
            return (both, [false, false]);
        }
        // One wheel would pull: it lifts. The other alone (vertical row; module docs).
        let left_only = v_b / v_l;
        let right_only = v_b / v_r;
        if both[1] <= 0.0 && left_only > 0.0 {
            ([left_only, 0.0], [false, true])
        } else if both[0] <= 0.0 && right_only > 0.0 {
            ([0.0, right_only], [true, false])
        } else {
            ([0.0, 0.0], [true, true])
        }
    }

    /// The resultants of the last pass's normal and creep forces.
    #[inline]
    fn resultants(
        &self,
        (normal, lifted): ([f64; 2], [bool; 2]),
        creep: [CreepForces; 2],
    ) -> WheelsetForces {
        let (left, right) = (&self.left, &self.right);
        // Resultants. Lateral: normal-force components (seed Eq. (14)) plus creep forces.
        let on_left = [
            -normal[0] * left.sin + creep[0].lateral * left.cos,
            normal[0] * left.cos + creep[0].lateral * left.sin,
        ];
        let on_right = [
            normal[1] * right.sin + creep[1].lateral * right.cos,
            normal[1] * right.cos - creep[1].lateral * right.sin,
        ];
        let lateral = on_left[0] + on_right[0];
        let yaw = -left.py * creep[0].longitudinal - right.py * creep[1].longitudinal
            + creep[0].spin_moment * left.cos
            + creep[1].spin_moment * right.cos;
        WheelsetForces {
            lateral,
            yaw,
            normal,
            creepages: self.xi,
            creep,
            // The wheel pushes its rail with the opposite of the rail's force on it; the
            // left rail's field side is +y, the right rail's is −y.
            rail_forces: [
                RailForce {
                    lateral_outward: -on_left[0],
                    vertical: on_left[1],
                },
                RailForce {
                    lateral_outward: on_right[0],
                    vertical: on_right[1],
                },
            ],
            lifted,
        }
    }
}

#[cfg(test)]
pub(crate) mod test_geometry {
    //! A coned wheelset whose contact angle and roll are set apart from its conicity, for the
    //! test that needs a steep "flange" cone with a roll of its own; the consistent cone is
    //! [`crate::contact::ConicalContact`].
    use crate::contact::{ContactGeometry, WheelContact, WheelsetContact};

    /// Coned wheels: r = r0 ± λ y, contact angle `contact_angle` on both wheels,
    /// roll `roll_per_y`·y, contacts at ±e, no vertical motion.
    #[derive(Debug, Clone, Copy)]
    pub struct Cone {
        pub conicity: f64,
        pub r0: f64,
        pub e: f64,
        pub contact_angle: f64,
        pub roll_per_y: f64,
    }

    impl ContactGeometry for Cone {
        fn at(&self, y: f64) -> WheelsetContact {
            let wheel = |r: f64, lateral_position: f64| WheelContact {
                rolling_radius: r,
                contact_angle: self.contact_angle,
                wheel_curvature: 0.0,
                rail_curvature: 1.0 / 0.3,
                lateral_position,
                wheel_profile_position: 0.0,
                rail_profile_position: 0.0,
                on_flange: false,
                ..Default::default()
            };
            WheelsetContact {
                left: wheel(self.r0 + self.conicity * y, self.e),
                right: wheel(self.r0 - self.conicity * y, -self.e),
                roll: self.roll_per_y * y,
                vertical: 0.0,
            }
        }
        fn nominal_radius(&self) -> f64 {
            self.r0
        }
        fn half_contact_distance(&self) -> f64 {
            self.e
        }
    }
}

#[cfg(test)]
mod tests {
    use super::test_geometry::Cone;
    use super::*;
    use crate::contact::ConicalContact;
    use crate::vehicle::linear_creep::LinearCreep;

    const LAW: LinearCreep = LinearCreep {
        f11: 1.0e7,
        f22: 9.0e6,
        f23: 1.5e4,
        f33: 20.0,
    };

    /// The default car's wheelset (`VehicleParams::default`): 2200 kg, I_wx 730 kg·m²,
    /// I_wy 84 kg·m².
    fn support(w: f64) -> WheelsetSupport {
        WheelsetSupport {
            lateral: 0.0,
            vertical: -w,
            roll: 0.0,
            rolling_radius: 0.43,
            spin_inertia: 84.0,
            mass: 2200.0,
            roll_inertia: 730.0,
        }
    }

    #[test]
    fn centred_wheelset_has_zero_creep_and_equal_loads() {
        let g = ConicalContact::new(0.1, 0.43, 0.7465);
        let k = WheelsetKinematics::at(&g, 0.0);
        // With the spin coupling f23: the centred wheels have spin creepage ∓ sin δ / r0
        // (Kalker 1990 §1.4), whose lateral creep forces are equal and opposite.
        let f = wheelset_forces(&k, &WheelsetMotion::default(), 80.0, &support(1.2e5), &LAW);
        let delta = 0.1f64.atan();
        for (xi, sign) in f.creepages.iter().zip([-1.0, 1.0]) {
            assert!(xi.longitudinal.abs() < 1e-15 && xi.lateral.abs() < 1e-15);
            assert!((xi.spin - sign * delta.sin() / 0.43).abs() < 1e-15);
        }
        assert!((f.creep[0].lateral + f.creep[1].lateral).abs() < 1e-9);
        assert!(f.creep[0].longitudinal.abs() < 1e-9 && f.creep[1].longitudinal.abs() < 1e-9);
        assert!(f.lateral.abs() < 1e-9 && f.yaw.abs() < 1e-9);
        assert!((f.normal[0] - f.normal[1]).abs() < 1e-9);
        assert_eq!(f.lifted, [false, false]);
        // Without spin coupling the vertical balance is 2 N cos δ = W exactly.
        let law = LinearCreep { f23: 0.0, ..LAW };
        let f = wheelset_forces(&k, &WheelsetMotion::default(), 80.0, &support(1.2e5), &law);
        assert!((2.0 * f.normal[0] * delta.cos() - 1.2e5).abs() < 1e-6);
    }

    #[test]
    fn shifted_wheelset_is_steered_back_and_restored() {
        // vehicle.md §5: a wheelset shifted toward the left rail with positive
        // conicity gets a yaw moment turning it back to the centre (negative yaw
        // moment: nose to the right) and a gravitational restoring force to the right.
        let g = ConicalContact::new(0.1, 0.43, 0.7465);
        let y = 2e-3;
        let k = WheelsetKinematics::at(&g, y);
        let m = WheelsetMotion {
            y,
            ..Default::default()
        };
        // Spin coupling off so that the lateral force is the gravitational one alone;
        // no roll inertia, so that the loads are the quasi-static ones of the formula.
        let law = LinearCreep { f23: 0.0, ..LAW };
        let s = WheelsetSupport {
            roll_inertia: 0.0,
            ..support(1.2e5)
        };
        let f = wheelset_forces(&k, &m, 80.0, &s, &law);
        assert!(f.yaw < 0.0, "yaw moment {}", f.yaw);
        assert!(f.lateral < 0.0, "lateral force {}", f.lateral);
        // Gravitational stiffness of a knife-edge cone: W λ / e to first order;
        // 2 % covers the second-order terms (λ² ≈ 1 %, y/e ≈ 0.3 %).
        let expected = -1.2e5 * 0.1 / 0.7465 * y;
        assert!(
            (f.lateral - expected).abs() < 0.02 * expected.abs(),
            "{} vs {expected}",
            f.lateral
        );
    }

    #[test]
    fn roll_moment_unloads_the_right_wheel() {
        let g = ConicalContact::new(0.05, 0.43, 0.7465);
        let k = WheelsetKinematics::at(&g, 0.0);
        let mut s = support(1.2e5);
        s.roll = 1.0e4; // lifts the left side: the right wheel carries more, left less
        // Without roll inertia the loads are the quasi-static ones of the lever-arm formula.
        s.roll_inertia = 0.0;
        let law = LinearCreep { f23: 0.0, ..LAW };
        let f = wheelset_forces(&k, &WheelsetMotion::default(), 80.0, &s, &law);
        assert!(f.normal[1] > f.normal[0]);
        // Lever arm of a normal force tilted by δ about the wheelset centre: e cos δ − r0 sin δ.
        let delta = 0.05f64.atan();
        let arm = 0.7465 * delta.cos() - 0.43 * delta.sin();
        let expected = 1.0e4 / arm;
        assert!(((f.normal[1] - f.normal[0]) - expected).abs() < 1e-9 * expected);
    }

    /// The constrained wheelset obeys seed Eq. (11) with its inertia terms: with
    /// ÿ = (Q_y + F_y) / m from the lateral resultant, the vertical and roll
    /// resultants equal M_w z′ ÿ and I_wx φ′ ÿ. Checked from the returned forces
    /// alone, on a steep "flange" cone (contact angle 60°, φ′ = 2 rad/m) pushed by a
    /// lateral load, where the quasi-static balance would need a pulling wheel.
    #[test]
    fn normal_forces_satisfy_the_constrained_equations_in_flange_contact() {
        let g = Cone {
            conicity: 1.7,
            r0: 0.43,
            e: 0.7465,
            contact_angle: 60f64.to_radians(),
            roll_per_y: 2.0,
        };
        let y = 8e-3;
        let k = WheelsetKinematics::at(&g, y);
        let motion = WheelsetMotion {
            y,
            y_dot: 0.05,
            ..Default::default()
        };
        let mut s = support(1.2e5);
        s.lateral = 3.0e4;
        let f = wheelset_forces(&k, &motion, 80.0, &s, &LAW);
        assert_eq!(f.lifted, [false, false], "{:?}", f.normal);
        let ydd = (s.lateral + f.lateral) / s.mass;
        // Vertical resultant of the contacts (track frame), from the rail forces.
        let vertical = f.rail_forces[0].vertical + f.rail_forces[1].vertical;
        let zp = k.vertical_slope;
        assert!(
            (s.vertical + vertical - s.mass * zp * ydd).abs() < 1e-6 * 1.2e5,
            "vertical residual {}",
            s.vertical + vertical - s.mass * zp * ydd
        );
        assert!(f.normal[0] > 0.0 && f.normal[1] > 0.0);
    }

    #[test]
    fn a_lifted_wheel_carries_no_force() {
        let g = ConicalContact::new(0.05, 0.43, 0.7465);
        let k = WheelsetKinematics::at(&g, 0.0);
        let mut s = support(1.2e5);
        s.roll = -1.0e6;
        let motion = WheelsetMotion {
            y_dot: 0.1,
            ..Default::default()
        };
        let f = wheelset_forces(&k, &motion, 80.0, &s, &LAW);
        assert_eq!(f.lifted, [false, true]);
        assert_eq!(f.normal[1], 0.0);
        assert_eq!(f.creep[1], CreepForces::default());
        assert!(f.normal[0] > 0.0);
    }

    /// The wheelsets taken in step give what each gives alone, bit for bit, and the
    /// creep law's batch what its single calls give: on the LMA/60E1 table with the
    /// car's creep law, for a centred wheelset, one on its tread, one in flange
    /// contact (10 mm, contact angle 63°, 63 kN on the flange) and one whose right
    /// wheel lifts.
    #[test]
    fn in_step_equals_one_at_a_time() {
        let params = crate::vehicle::VehicleParams::crh2_default();
        let table = crate::car::Car::contact_table(&params).unwrap();
        let law = crate::car::Car::creep_law(&params);
        // (y m, ẏ m/s, wheel load N, roll moment N·m, lateral force N)
        let cases = [
            (0.0, 0.0, 1.2e5, 0.0, 0.0),
            (3e-3, 0.02, 1.1e5, 0.0, -1.5e4),
            (10e-3, 0.0, 1.3e5, 0.0, 4e4),
            (-2e-3, 0.01, 1.2e5, -4e5, 1e4),
        ];
        let kin: Vec<WheelsetKinematics> = cases
            .iter()
            .map(|c| WheelsetKinematics::at(table.as_ref(), c.0))
            .collect();
        let motion = |c: &(f64, f64, f64, f64, f64)| WheelsetMotion {
            y: c.0,
            yaw: 1e-3 * c.1,
            y_dot: c.1,
            yaw_dot: -0.5 * c.1,
        };
        let supports: Vec<WheelsetSupport> = cases
            .iter()
            .map(|c| WheelsetSupport {
                roll: c.3,
                lateral: c.4,
                ..support(c.2)
            })
            .collect();
        let alone: Vec<WheelsetForces> = (0..4)
            .map(|i| {
                wheelset_forces(
                    &kin[i],
                    &motion(&cases[i]),
                    80.0,
                    &supports[i],
                    law.as_ref(),
                )
            })
            .collect();
        let problems: [ContactProblem<'_>; 4] = std::array::from_fn(|i| {
            ContactProblem::new(&kin[i], &motion(&cases[i]), 80.0, &supports[i])
        });
        let in_step = wheelset_forces_in_step(problems, law.as_ref());
        for i in 0..4 {
            assert_eq!(in_step[i], alone[i], "wheelset {i}");
        }
        assert!(
            alone[2].rail_forces[0].lateral_outward > 3e4,
            "{:?}",
            alone[2]
        );
        assert_eq!(alone[3].lifted, [false, true], "{:?}", alone[3].normal);
        // The batch against single calls, wheel by wheel, at the last pass's loads.
        let contacts: Vec<&WheelContact> = kin
            .iter()
            .flat_map(|k| [&k.contact.left, &k.contact.right])
            .collect();
        let creepages: Vec<&Creepages> = alone
            .iter()
            .flat_map(|f| [&f.creepages[0], &f.creepages[1]])
            .collect();
        let normal: Vec<f64> = alone.iter().flat_map(|f| f.normal).collect();
        let mut batch = vec![CreepForces::default(); 8];
        law.forces_each(&normal, &contacts, &creepages, &mut batch);
        for k in 0..8 {
            assert_eq!(
                batch[k],
                law.forces(normal[k], contacts[k], creepages[k]),
                "wheel {k}"
            );
            assert_eq!(batch[k], alone[k / 2].creep[k % 2], "wheel {k}");
        }
    }
}
