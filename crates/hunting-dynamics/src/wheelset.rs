//! The wheelset force routine shared by the car and the single-wheelset oracle:
//! contact kinematics, creepages, quasi-static normal forces (seed Eq. (11)),
//! creep forces (seed Eqs. (4)–(9) through `CreepLaw`) and the resultant lateral
//! force (with the gravitational restoring force of seed Eq. (14)) and yaw moment.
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
//! Small-angle simplifications (as in that chapter): the yaw angle does not
//! rotate the contact forces (products ψ·F are dropped), and the normal
//! forces come from the wheelset's vertical and roll equilibrium **without**
//! the inertia terms M_w z̈_w and I_wx φ̈_w of seed Eq. (11) (they need the
//! accelerations; z_w, φ_w are geometric functions of y whose second
//! derivatives are negligible at hunting amplitudes away from the flange).
//! The gyroscopic term of the spinning wheelset is kept in both the roll
//! equilibrium (I_wy Ω ψ̇) and the yaw equation (I_wy Ω φ̇_w).

pub mod single;

use crate::contact::{ContactGeometry, CreepForces, CreepLaw, Creepages, WheelsetContact};
use crate::error::{DynamicsError, Wheel};

/// Step of the central difference for dz_w/dy and dφ_w/dy, m. The contact
/// functions vary on the scale of a profile feature (≥ 0.1 mm), so a 1 µm step has
/// a truncation error below 1e-4 relative while rounding stays ~1e-10 m / 1e-6 m.
const GEOMETRY_STEP: f64 = 1e-6;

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
    /// Queries the geometry at `y` and at y ± GEOMETRY_STEP.
    pub fn at(geometry: &dyn ContactGeometry, y: f64) -> WheelsetKinematics {
        let contact = geometry.at(y);
        let plus = geometry.at(y + GEOMETRY_STEP);
        let minus = geometry.at(y - GEOMETRY_STEP);
        WheelsetKinematics {
            contact,
            vertical_slope: (plus.vertical - minus.vertical) / (2.0 * GEOMETRY_STEP),
            roll_slope: (plus.roll - minus.roll) / (2.0 * GEOMETRY_STEP),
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
    /// Vertical force on the wheelset from everything but the rails, N, positive up
    /// (its own weight and the primary suspension forces, static load included).
    pub vertical: f64,
    /// Roll moment about the wheelset centre from everything but the rails, N·m.
    pub roll: f64,
    /// Nominal rolling radius r0, m.
    pub nominal_radius: f64,
    /// Moment of inertia about the axle, kg·m² (gyroscopic terms).
    pub spin_inertia: f64,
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
    /// Normal forces [left, right], N.
    pub normal: [f64; 2],
    /// Creepages [left, right].
    pub creepages: [Creepages; 2],
    /// Creep forces [left, right] in the contact planes.
    pub creep: [CreepForces; 2],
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

/// Forces of the rails on a wheelset: creepages, normal forces by the quasi-static
/// vertical and roll equilibrium (seed Eq. (11) without inertia terms, see module
/// docs), creep forces with the actual normal force, resultants.
/// `wheelset` (1-based) only labels a wheel-lift error.
pub fn wheelset_forces(
    kinematics: &WheelsetKinematics,
    motion: &WheelsetMotion,
    speed: f64,
    support: &WheelsetSupport,
    creep_law: &dyn CreepLaw,
    wheelset: usize,
) -> Result<WheelsetForces, DynamicsError> {
    let c = &kinematics.contact;
    let phi = c.roll;
    let phi_dot = kinematics.roll_slope * motion.y_dot;
    let (sin_phi, cos_phi) = phi.sin_cos();
    let frame = |lateral_position: f64, radius: f64, theta: f64| {
        let (sin, cos) = theta.sin_cos();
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
    let r0 = support.nominal_radius;
    let omega = speed / r0;

    // Creepages, Garg & Dukkipati (1984) ch. 5.
    let creepage = |f: &ContactFrame, radius: f64, spin_sign: f64| Creepages {
        longitudinal: (speed * (1.0 - radius / r0) - f.py * motion.yaw_dot) / speed,
        lateral: (motion.y_dot - f.pz * phi_dot - speed * motion.yaw) / (speed * f.cos),
        spin: (motion.yaw_dot * f.cos + spin_sign * omega * f.sin) / speed,
    };
    let xi = [
        creepage(&left, c.left.rolling_radius, -1.0),
        creepage(&right, c.right.rolling_radius, 1.0),
    ];

    // Vertical and roll equilibrium of the wheelset, linear in N for given creep forces:
    //   N_L cL + N_R cR = −Q_z − F_yL sL + F_yR sR
    //   N_L (p_yL cL + p_zL sL) + N_R (p_yR cR − p_zR sR)
    //       = −Q_mx − I_wy Ω ψ̇ − F_yL (p_yL sL − p_zL cL) − F_yR (−p_yR sR − p_zR cR)
    let a11 = left.cos;
    let a12 = right.cos;
    let a21 = left.py * left.cos + left.pz * left.sin;
    let a22 = right.py * right.cos - right.pz * right.sin;
    let det = a11 * a22 - a12 * a21;
    let gyro = support.spin_inertia * omega * motion.yaw_dot;
    let solve = |fy_l: f64, fy_r: f64| {
        let b1 = -support.vertical - fy_l * left.sin + fy_r * right.sin;
        let b2 = -support.roll
            - gyro
            - fy_l * (left.py * left.sin - left.pz * left.cos)
            - fy_r * (-right.py * right.sin - right.pz * right.cos);
        [(b1 * a22 - a12 * b2) / det, (a11 * b2 - a21 * b1) / det]
    };
    let mut normal = solve(0.0, 0.0);
    let mut creep = [CreepForces::default(); 2];
    for pass in 0..=NORMAL_FORCE_PASSES {
        creep = [
            creep_law.forces(normal[0], &c.left, &xi[0]),
            creep_law.forces(normal[1], &c.right, &xi[1]),
        ];
        if pass < NORMAL_FORCE_PASSES {
            normal = solve(creep[0].lateral, creep[1].lateral);
        }
    }
    for (n, wheel) in normal.iter().zip([Wheel::Left, Wheel::Right]) {
        if n.is_nan() || *n <= 0.0 {
            return Err(DynamicsError::WheelLift {
                wheelset,
                wheel,
                normal_force: *n,
            });
        }
    }

    // Resultants. Lateral: normal-force components (seed Eq. (14)) plus creep forces.
    let lateral = -normal[0] * left.sin
        + creep[0].lateral * left.cos
        + normal[1] * right.sin
        + creep[1].lateral * right.cos;
    let yaw = -left.py * creep[0].longitudinal - right.py * creep[1].longitudinal
        + creep[0].spin_moment * left.cos
        + creep[1].spin_moment * right.cos;
    Ok(WheelsetForces {
        lateral,
        yaw,
        normal,
        creepages: xi,
        creep,
    })
}

#[cfg(test)]
pub(crate) mod test_geometry {
    //! A coned wheelset on knife-edge rails for tests.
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

    impl Cone {
        /// The consistent knife-edge cone: contact angle = cone angle, roll = λ y / e.
        pub fn knife_edge(conicity: f64, r0: f64, e: f64) -> Cone {
            Cone {
                conicity,
                r0,
                e,
                contact_angle: conicity.atan(),
                roll_per_y: conicity / e,
            }
        }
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
    use crate::vehicle::linear_creep::LinearCreep;

    const LAW: LinearCreep = LinearCreep {
        f11: 1.0e7,
        f22: 9.0e6,
        f23: 1.5e4,
        f33: 20.0,
    };

    fn support(w: f64) -> WheelsetSupport {
        WheelsetSupport {
            vertical: -w,
            roll: 0.0,
            nominal_radius: 0.43,
            spin_inertia: 84.0,
        }
    }

    #[test]
    fn centred_wheelset_has_zero_creep_and_equal_loads() {
        let g = Cone::knife_edge(0.1, 0.43, 0.7465);
        let k = WheelsetKinematics::at(&g, 0.0);
        // Without the spin coupling f23: at a contact angle δ the centred wheels have
        // spin creepage ∓ sin δ / r0, whose lateral forces cancel but load the rails.
        let law = LinearCreep { f23: 0.0, ..LAW };
        let f = wheelset_forces(
            &k,
            &WheelsetMotion::default(),
            80.0,
            &support(1.2e5),
            &law,
            1,
        )
        .unwrap();
        for xi in f.creepages {
            assert!(xi.longitudinal.abs() < 1e-15 && xi.lateral.abs() < 1e-15);
        }
        assert!(f.lateral.abs() < 1e-9 && f.yaw.abs() < 1e-9);
        assert!((f.normal[0] - f.normal[1]).abs() < 1e-9);
        // Vertical balance: 2 N cos δ = W.
        assert!((2.0 * f.normal[0] * 0.1f64.atan().cos() - 1.2e5).abs() < 1e-6);
    }

    #[test]
    fn shifted_wheelset_is_steered_back_and_restored() {
        // vehicle.md §5: a wheelset shifted toward the left rail with positive
        // conicity gets a yaw moment turning it back to the centre (negative yaw
        // moment: nose to the right) and a gravitational restoring force to the right.
        let g = Cone::knife_edge(0.1, 0.43, 0.7465);
        let y = 2e-3;
        let k = WheelsetKinematics::at(&g, y);
        let m = WheelsetMotion {
            y,
            ..Default::default()
        };
        // Spin coupling off so that the lateral force is the gravitational one alone.
        let law = LinearCreep { f23: 0.0, ..LAW };
        let f = wheelset_forces(&k, &m, 80.0, &support(1.2e5), &law, 1).unwrap();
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
        let g = Cone::knife_edge(0.05, 0.43, 0.7465);
        let k = WheelsetKinematics::at(&g, 0.0);
        let mut s = support(1.2e5);
        s.roll = 1.0e4; // lifts the left side: the right wheel carries more, left less
        let law = LinearCreep { f23: 0.0, ..LAW };
        let f = wheelset_forces(&k, &WheelsetMotion::default(), 80.0, &s, &law, 1).unwrap();
        assert!(f.normal[1] > f.normal[0]);
        // Lever arm of a normal force tilted by δ about the wheelset centre: e cos δ − r0 sin δ.
        let delta = 0.05f64.atan();
        let arm = 0.7465 * delta.cos() - 0.43 * delta.sin();
        let expected = 1.0e4 / arm;
        assert!(((f.normal[1] - f.normal[0]) - expected).abs() < 1e-9 * expected);
    }

    #[test]
    fn wheel_lift_is_an_error_naming_the_wheel() {
        let g = Cone::knife_edge(0.05, 0.43, 0.7465);
        let k = WheelsetKinematics::at(&g, 0.0);
        let mut s = support(1.2e5);
        s.roll = -1.0e6;
        let err = wheelset_forces(&k, &WheelsetMotion::default(), 80.0, &s, &LAW, 3).unwrap_err();
        assert!(
            matches!(
                err,
                DynamicsError::WheelLift {
                    wheelset: 3,
                    wheel: Wheel::Right,
                    ..
                }
            ),
            "{err}"
        );
    }
}
