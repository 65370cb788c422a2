//! The 23-DOF car (seed §2): four wheelsets (lateral, yaw), two bogie frames and
//! the car body (lateral, vertical, roll, yaw, pitch each), and the six massless
//! nodes of the series spring–damper elements: 52 first-order states (seed Eq. (16)).
//!
//! Layout (x forward): bogie 0 at +L_c, bogie 1 at −L_c; wheelset 0 at L_c + l_t
//! (leading), 1 at L_c − l_t, 2 at −L_c + l_t, 3 at −L_c − l_t. All coordinates are
//! deviations from the static reference (centred, at rest), in which gravity is
//! balanced by the spring preloads; preloads act at the moved attachment points
//! (see `kinematics::Load::apply_preload`), which gives the bodies' gravitational
//! roll and pitch terms.
//!
//! Elements (attachment points at their real heights, vehicle.md §2b/§3):
//! - primary, per axle box at (±l_t, ±d_p) and the wheelset-centre height:
//!   springs k_px, k_py, k_pz and a vertical damper c_pz;
//! - secondary, per air spring at (0, ±s) on the bogie and (±L_c, ±s) on the car,
//!   at the air-spring height: k_sx = k_sy (horizontal), k_sz; vertical dampers at
//!   ±s_d, same height; an anti-roll bar (torsion spring on relative roll);
//! - one lateral damper per bogie on the centre line and two yaw dampers per
//!   bogie (longitudinal, at ±s_y), each a damper c in series with a spring k
//!   through a massless node u: with end 1 on the bogie and end 2 on the car body,
//!   c (u̇ − ẋ₁) = k (x₂ − u) (seed Eq. (3), lower block rows).

pub mod equilibrium;
pub mod kinematics;
pub mod state;

use std::sync::Arc;

use nalgebra::DMatrix;

use crate::aero::{AeroLoads, Aerodynamics};
use crate::contact::{
    ContactGeometry, ContactMaterial, ContactTable, CreepLaw, KalkerShe, RailProfile,
    TrackGeometry, WheelProfile,
};
use crate::error::DynamicsError;
use crate::numerics::finite_difference_jacobian;
use crate::track::RailsUnder;
use crate::vehicle::VehicleParams;
use crate::wheelset::{
    ContactProblem, WheelsetForces, WheelsetKinematics, WheelsetMotion, WheelsetSupport,
    wheelset_forces_in_step,
};
use kinematics::{Load, Pose};

/// The rails of perfect track, for the perfect-track instance of `evaluate` (never read).
const NO_RAILS: [RailsUnder; 4] = [RailsUnder {
    lateral: [0.0; 3],
    gauge: 0.0,
    vertical: [0.0; 3],
    cross_level: [0.0; 3],
}; 4];

/// Side signs: left (+y) then right.
const SIDES: [f64; 2] = [1.0, -1.0];

/// The car: parameters, aerodynamic situation, contact geometry and creep law.
#[derive(Debug, Clone)]
pub struct Car {
    params: VehicleParams,
    aero: Aerodynamics,
    geometry: Arc<dyn ContactGeometry>,
    creep: Arc<dyn CreepLaw>,
    /// Longitudinal positions of the bogie centres, m.
    bogie_x: [f64; 2],
    /// Wheelset positions relative to their bogie centre, m (front, rear).
    axle_dx: [f64; 2],
    /// Rolling radius of the centred wheelset, m: the spin reference Ω = V / r0
    /// and the wheelset-centre height (`ContactGeometry::centred_rolling_radius`).
    rolling_radius: f64,
    /// Lateral range of the contact geometry, m; beyond it a wheel has climbed
    /// past the tabulated flange: derailment.
    lateral_range: Option<(f64, f64)>,
    /// Half the distance between the centred wheelset's contact points, m: b0 of the
    /// track's roll angle c / (2 b0) on irregular track.
    half_contact_distance: f64,
    /// Reciprocals of the masses, inertias and series dampings, taken once: the
    /// right-hand side multiplies by them (its divisions queue on one unit, issue 12).
    inverse: Inverses,
    /// Factor on the aerodynamic loads, 1 but inside the equilibrium's continuation in the
    /// load (`equilibrium`: 0 → 1).
    aero_scale: f64,
    /// The contact geometry's jump positions ([`ContactGeometry::jump_positions`]), m.
    jumps: Arc<[f64]>,
}

/// 1/m, 1/I and 1/c of [`Car`]'s bodies and series dampers (kg⁻¹, kg⁻¹·m⁻², s/(N·m)).
#[derive(Debug, Clone, Copy)]
struct Inverses {
    lateral_damping: f64,
    yaw_damping: f64,
    wheelset_mass: f64,
    wheelset_yaw_inertia: f64,
    /// Bogie and car body: 1/m, 1/I_roll, 1/I_yaw, 1/I_pitch.
    bogie: [f64; 4],
    car_body: [f64; 4],
}

impl Inverses {
    fn of(p: &VehicleParams) -> Self {
        let body = |b: &crate::vehicle::BodyParams| {
            [
                1.0 / b.mass,
                1.0 / b.roll_inertia,
                1.0 / b.yaw_inertia,
                1.0 / b.pitch_inertia,
            ]
        };
        Self {
            lateral_damping: 1.0 / p.lateral_damper.damping,
            yaw_damping: 1.0 / p.yaw_damper.damping,
            wheelset_mass: 1.0 / p.wheelset.mass,
            wheelset_yaw_inertia: 1.0 / p.wheelset.yaw_inertia,
            bogie: body(&p.bogie),
            car_body: body(&p.car_body),
        }
    }
}

/// Intermediate results of one evaluation that callers other than `rhs` want.
#[derive(Debug, Clone, Copy, Default)]
struct Extras {
    forces: [WheelsetForces; 4],
}

impl Car {
    /// Number of first-order states.
    pub const STATES: usize = state::STATES;

    /// The car with the contact table of its wheel/rail pair (`params.wheel_rail`)
    /// and the Kalker + Shen–Hedrick–Elkins creep law (seed Eqs. (4)–(9)).
    /// Building the table costs a few hundred contact solutions; callers that
    /// vary only suspension parameters should build it once with
    /// [`Car::contact_table`] and use [`Car::with_contact`].
    pub fn new(params: &VehicleParams, aero: Aerodynamics) -> Result<Car, DynamicsError> {
        params.validate()?;
        let table = Self::contact_table(params)?;
        Self::with_contact(params, aero, table, Self::creep_law(params))
    }

    /// The contact table of the wheel/rail pair of `params`.
    ///
    /// Not inlined: into `VehicleSpec::build`'s cache it made the table build and the
    /// right-hand side 11 % slower (docs/performance.md, 2026-12-22, second session).
    #[inline(never)]
    pub fn contact_table(params: &VehicleParams) -> Result<Arc<ContactTable>, DynamicsError> {
        let wr = &params.wheel_rail;
        let wheel = match wr.wheel_profile.as_str() {
            "LMA" => WheelProfile::lma(),
            "S1002" => WheelProfile::s1002(),
            other => {
                return Err(DynamicsError::UnknownProfile {
                    field: "wheel_rail.wheel_profile",
                    name: other.to_string(),
                    expected: "LMA or S1002",
                });
            }
        };
        let rail = match wr.rail_profile.as_str() {
            "60E1" | "UIC60" => RailProfile::uic60(),
            other => {
                return Err(DynamicsError::UnknownProfile {
                    field: "wheel_rail.rail_profile",
                    name: other.to_string(),
                    expected: "60E1",
                });
            }
        };
        let track = TrackGeometry {
            gauge: wr.track_gauge,
            rail_inclination: wr.rail_inclination,
            flange_back_spacing: wr.back_to_back,
            nominal_radius: wr.nominal_radius,
            ..TrackGeometry::default()
        };
        track.validate()?;
        Ok(Arc::new(ContactTable::build(&wheel, &rail, &track)?))
    }

    /// The creep law of `params`: Kalker's linear theory with Shen–Hedrick–Elkins saturation.
    pub fn creep_law(params: &VehicleParams) -> Arc<KalkerShe> {
        let wr = &params.wheel_rail;
        Arc::new(KalkerShe::new(ContactMaterial {
            young_modulus: wr.young_modulus,
            poisson_ratio: wr.poisson_ratio,
            friction: wr.friction,
        }))
    }

    /// A car with an explicit contact geometry and creep law.
    ///
    /// Not inlined, for the reason `contact_table` gives.
    #[inline(never)]
    pub fn with_contact(
        params: &VehicleParams,
        aero: Aerodynamics,
        geometry: Arc<dyn ContactGeometry>,
        creep: Arc<dyn CreepLaw>,
    ) -> Result<Car, DynamicsError> {
        params.validate()?;
        let lc = params.geometry.half_bogie_distance;
        let lt = params.geometry.half_wheelbase;
        let rolling_radius = geometry.centred_rolling_radius();
        if !(rolling_radius.is_finite() && rolling_radius > 0.0) {
            return Err(DynamicsError::InvalidParameter {
                name: "wheel_rail (centred rolling radius)".to_owned(),
                value: rolling_radius,
                expected: "a positive rolling radius of the centred wheelset, m",
            });
        }
        let lateral_range = geometry.lateral_range();
        let centred = geometry.at(0.0);
        let half_contact_distance =
            0.5 * (centred.left.lateral_position - centred.right.lateral_position).abs();
        if !(half_contact_distance.is_finite() && half_contact_distance > 0.0) {
            return Err(DynamicsError::InvalidParameter {
                name: "wheel_rail (centred contact points)".to_owned(),
                value: half_contact_distance,
                expected: "contact points on both sides of the centred wheelset",
            });
        }
        Ok(Car {
            params: params.clone(),
            aero,
            creep,
            bogie_x: [lc, -lc],
            axle_dx: [lt, -lt],
            rolling_radius,
            lateral_range,
            half_contact_distance,
            inverse: Inverses::of(params),
            aero_scale: 1.0,
            jumps: geometry.jump_positions().into(),
            geometry,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &VehicleParams {
        &self.params
    }

    /// The aerodynamic situation.
    pub fn aerodynamics(&self) -> &Aerodynamics {
        &self.aero
    }

    /// The contact geometry.
    pub fn geometry(&self) -> &Arc<dyn ContactGeometry> {
        &self.geometry
    }

    /// The same car in another aerodynamic situation.
    pub fn with_aerodynamics(&self, aero: Aerodynamics) -> Car {
        Car {
            aero,
            ..self.clone()
        }
    }

    /// Steady aerodynamic loads at the car body CG at `speed`.
    pub fn aero_loads(&self, speed: f64) -> AeroLoads {
        self.aero.loads(speed, &self.params)
    }

    /// dx = f(x) at running speed `speed` (m/s). Errors (never panics): wrong
    /// lengths, non-finite state, non-positive speed, and `Derailment` when a
    /// wheelset is past the lateral range of the contact geometry (it has climbed
    /// its flange). A lifted wheel is not an error: it carries no force
    /// (`wheelset` module docs). Does not allocate.
    pub fn rhs(&self, speed: f64, x: &[f64], dx: &mut [f64]) -> Result<(), DynamicsError> {
        self.evaluate::<false>(speed, x, dx, &NO_RAILS).map(|_| ())
    }

    /// dx = f(x) on irregular track: `rails` are the rails under each wheelset (leading
    /// first), [`crate::track::TrackInput::under`] at its position along the track. The
    /// contact geometry is taken at the wheelset's displacement relative to the track's
    /// centre line, and each wheel's at its displacement relative to its own rail (the
    /// gauge deviation); the wheelset's vertical position and roll follow the rails
    /// (Pombo & Ambrósio-type rail-following wheelsets; Iwnicki (ed.), *Handbook of Railway
    /// Vehicle Dynamics*, 2nd ed. 2019, the track-input chapter). Module docs of `track`
    /// for the sign conventions; `evaluate` for what is approximated.
    pub fn rhs_on_track(
        &self,
        speed: f64,
        x: &[f64],
        dx: &mut [f64],
        rails: &[RailsUnder; 4],
    ) -> Result<(), DynamicsError> {
        self.evaluate::<true>(speed, x, dx, rails).map(|_| ())
    }

    /// [`Self::rhs_on_track`] and the contact forces of each wheelset it computed on the way
    /// (one evaluation for both, as the assessment needs accelerations and forces per sample).
    pub fn rhs_and_forces_on_track(
        &self,
        speed: f64,
        x: &[f64],
        dx: &mut [f64],
        rails: &[RailsUnder; 4],
    ) -> Result<[WheelsetForces; 4], DynamicsError> {
        Ok(self.evaluate::<true>(speed, x, dx, rails)?.forces)
    }

    /// [`Self::rhs`] and the contact forces of each wheelset, from one evaluation.
    pub fn rhs_and_forces(
        &self,
        speed: f64,
        x: &[f64],
        dx: &mut [f64],
    ) -> Result<[WheelsetForces; 4], DynamicsError> {
        Ok(self.evaluate::<false>(speed, x, dx, &NO_RAILS)?.forces)
    }

    /// Longitudinal positions of the wheelsets from the car's centre, m (leading first,
    /// positive forward): where along the track each one runs.
    pub fn wheelset_positions(&self) -> [f64; 4] {
        [
            self.bogie_x[0] + self.axle_dx[0],
            self.bogie_x[0] + self.axle_dx[1],
            self.bogie_x[1] + self.axle_dx[0],
            self.bogie_x[1] + self.axle_dx[1],
        ]
    }

    /// Wheel/rail normal forces [wheelset][left, right], N, in state `x`.
    pub fn normal_forces(&self, speed: f64, x: &[f64]) -> Result<[[f64; 2]; 4], DynamicsError> {
        Ok(self.wheelset_forces(speed, x)?.map(|f| f.normal))
    }

    /// The contact forces of each wheelset (leading first) in state `x`: normal
    /// and creep forces, creepages, the forces on the rails (Y, Q) and wheel lift.
    pub fn wheelset_forces(
        &self,
        speed: f64,
        x: &[f64],
    ) -> Result<[WheelsetForces; 4], DynamicsError> {
        let mut dx = [0.0; state::STATES];
        Ok(self.evaluate::<false>(speed, x, &mut dx, &NO_RAILS)?.forces)
    }

    /// Rolling radius of the centred wheelset, m (the spin reference).
    pub fn rolling_radius(&self) -> f64 {
        self.rolling_radius
    }

    /// Whether any wheel touches its rail on the flange in state `x`.
    pub fn flange_contact(&self, x: &[f64]) -> bool {
        (0..4).any(|i| {
            let [left, right] = self
                .geometry
                .on_flange(x.get(state::wheelset_lateral(i)).copied().unwrap_or(0.0));
            left || right
        })
    }

    /// The 52×52 Jacobian ∂f/∂x at `x` by central differences
    /// ([`finite_difference_jacobian`]).
    pub fn jacobian(&self, speed: f64, x: &[f64]) -> Result<DMatrix<f64>, DynamicsError> {
        finite_difference_jacobian(Self::STATES, x, |x, dx| self.rhs(speed, x, dx))
    }

    /// The equilibrium under the steady aerodynamic loads at `speed` (seed §5),
    /// by Newton iteration from the centred position.
    pub fn equilibrium(&self, speed: f64) -> Result<Vec<f64>, DynamicsError> {
        Ok(self.equilibrium_near(speed, None)?.0)
    }

    /// The equilibrium at `speed` from `guess` (a full state; the centred reference when
    /// `None`); returns the full 52-state equilibrium and the Newton iterations.
    ///
    /// Newton on the static equations (seed §5: Ÿ = Ẏ = 0 in Eq. (3)): the unknowns are the
    /// positions and the series-damper nodes, the velocities are zero, and the residual is the
    /// right-hand side itself (accelerations, node rates), so a smooth equilibrium satisfies
    /// `rhs(x) = 0` to the tolerance; one on a contact jump is Filippov's, and where Newton
    /// fails the load is continued and the car settled in time ([`equilibrium`] module docs,
    /// [`Car::equilibrium_with_info`]).
    pub fn equilibrium_near(
        &self,
        speed: f64,
        guess: Option<&[f64]>,
    ) -> Result<(Vec<f64>, usize), DynamicsError> {
        self.equilibrium_with_info(speed, guess)
            .map(|(x, info)| (x, info.iterations))
    }

    /// The right-hand side and the contact forces; `TRACK`: on irregular track with `rails`
    /// ([`Self::rhs_on_track`]), else on perfect straight track (the path every analysis but
    /// the on-track assessment takes: the track terms are compiled out of it).
    ///
    /// On irregular track, with a, g, v, c the alignment, gauge deviation, vertical and cross
    /// level under a wheelset and φ_t = c / (2 b0) the track's roll (b0 the half distance of
    /// the centred contact points):
    /// - the wheelset's displacement relative to the track y_r = y − a; lateral velocity
    ///   relative to it ẏ − V a′; yaw relative to it ψ − a′ and yaw rate ψ̇ − V a″, so the
    ///   creepages are those in the track frame (the lateral one ẏ/V − ψ is unchanged, the
    ///   longitudinal one gains the curvature term ∓ b0 a″ of a curve of radius 1/a″);
    /// - the left wheel's geometry at y_r − g/2, the right wheel's at y_r + g/2, the
    ///   wheelset's roll and rise at y_r (to first order in g);
    /// - the wheelset's vertical position v + z(y_r), roll φ_t + φ(y_r), their rates with
    ///   V v′, V φ_t′, and the track's vertical and roll accelerations V² v″, V² φ_t″ in the
    ///   normal-force equations (the wheelset moves with the rails);
    /// - the rail forces' lateral component in the inertial frame: f_y − φ_t (Q_L + Q_R),
    ///   the normal reactions tilted with the track (first order in φ_t). Neglected: the
    ///   same tilt in the loads the normal-force equations see (second order in their
    ///   distribution) and the longitudinal creep forces' lateral component from a′
    ///   (≈ 1e-3 of them).
    fn evaluate<const TRACK: bool>(
        &self,
        speed: f64,
        x: &[f64],
        dx: &mut [f64],
        rails: &[RailsUnder; 4],
    ) -> Result<Extras, DynamicsError> {
        use state::*;
        if x.len() != STATES {
            return Err(DynamicsError::StateLength {
                expected: STATES,
                found: x.len(),
            });
        }
        if dx.len() != STATES {
            return Err(DynamicsError::StateLength {
                expected: STATES,
                found: dx.len(),
            });
        }
        if !(speed.is_finite() && speed > 0.0) {
            return Err(DynamicsError::InvalidSpeed { speed });
        }
        if let Some((index, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(DynamicsError::NonFiniteState { index, value });
        }
        let p = &self.params;
        let g = p.gravity;
        let r0 = self.rolling_radius;
        let (pos, rest) = x.split_at(POSITIONS);
        // Relative to the track: y_r = y − a (zero offset on perfect track).
        if let Some((lo, hi)) = self.lateral_range {
            for i in 0..4 {
                let y = if TRACK {
                    pos[wheelset_lateral(i)] - rails[i].lateral[0]
                } else {
                    pos[wheelset_lateral(i)]
                };
                if !(lo..=hi).contains(&y) {
                    return Err(DynamicsError::Derailment {
                        wheelset: i + 1,
                        lateral_displacement: y,
                        limit: if y > 0.0 { hi } else { lo },
                    });
                }
            }
        }
        let (vel, nodes) = rest.split_at(POSITIONS);

        // Poses: wheelsets (roll and vertical from the contact geometry), bogies, car body.
        let ws_kin: [WheelsetKinematics; 4] = if !TRACK {
            std::array::from_fn(|i| {
                WheelsetKinematics::at(self.geometry.as_ref(), pos[wheelset_lateral(i)])
            })
        } else {
            let r = rails;
            std::array::from_fn(|i| {
                let y_r = pos[wheelset_lateral(i)] - r[i].lateral[0];
                let g = r[i].gauge;
                let mut k = WheelsetKinematics::at(self.geometry.as_ref(), y_r);
                if g != 0.0 {
                    k.contact.left = self.geometry.at(y_r - 0.5 * g).left;
                    k.contact.right = self.geometry.at(y_r + 0.5 * g).right;
                }
                k
            })
        };
        let mut pose = [Pose::default(); 7];
        let mut rate = [Pose::default(); 7];
        for i in 0..4 {
            let (y, yd) = (pos[wheelset_lateral(i)], vel[wheelset_lateral(i)]);
            let k = &ws_kin[i];
            pose[i] = Pose {
                y,
                z: k.contact.vertical,
                roll: k.contact.roll,
                yaw: pos[wheelset_yaw(i)],
                pitch: 0.0,
            };
            rate[i] = Pose {
                y: yd,
                z: k.vertical_slope * yd,
                roll: k.roll_slope * yd,
                yaw: vel[wheelset_yaw(i)],
                pitch: 0.0,
            };
            if TRACK {
                let (t, half) = (&rails[i], self.half_contact_distance);
                let yd_r = yd - speed * t.lateral[1];
                pose[i].z += t.vertical[0];
                pose[i].roll += t.cross_level[0] / (2.0 * half);
                rate[i].z = k.vertical_slope * yd_r + speed * t.vertical[1];
                rate[i].roll = k.roll_slope * yd_r + speed * t.cross_level[1] / (2.0 * half);
            }
        }
        for b in 0..2 {
            pose[4 + b] = Pose::from_block(&pos[bogie(b)..bogie(b) + 5]);
            rate[4 + b] = Pose::from_block(&vel[bogie(b)..bogie(b) + 5]);
        }
        pose[6] = Pose::from_block(&pos[CAR_BODY..CAR_BODY + 5]);
        rate[6] = Pose::from_block(&vel[CAR_BODY..CAR_BODY + 5]);

        let mut load = [Load::default(); 7];
        let ht = p.bogie.cg_height;
        let hc = p.car_body.cg_height;

        // Primary suspension, per axle box.
        let pr = &p.primary;
        let p_box = p.primary_static_load();
        for b in 0..2 {
            for j in 0..2 {
                let w = 2 * b + j;
                for s in SIDES {
                    let r_w = [0.0, s * pr.lateral_half_spacing, 0.0];
                    let r_b = [self.axle_dx[j], s * pr.lateral_half_spacing, r0 - ht];
                    let (d_b, d_w) = (pose[4 + b].point(r_b), pose[w].point(r_w));
                    let (v_b, v_w) = (rate[4 + b].point(r_b), rate[w].point(r_w));
                    let f = [
                        pr.longitudinal_stiffness * (d_b[0] - d_w[0]),
                        pr.lateral_stiffness * (d_b[1] - d_w[1]),
                        pr.vertical_stiffness * (d_b[2] - d_w[2])
                            + pr.vertical_damping * (v_b[2] - v_w[2]),
                    ];
                    load[w].apply(r_w, f);
                    load[4 + b].apply(r_b, [-f[0], -f[1], -f[2]]);
                    load[w].apply_preload(&pose[w], r_w, -p_box);
                    load[4 + b].apply_preload(&pose[4 + b], r_b, p_box);
                }
            }
        }

        // Secondary suspension: air springs, vertical dampers, anti-roll bar.
        let se = &p.secondary;
        let p_air = p.secondary_static_load();
        for b in 0..2 {
            let (bg, xb) = (4 + b, self.bogie_x[b]);
            for s in SIDES {
                let r_b = [0.0, s * se.spring_lateral_half_spacing, se.height - ht];
                let r_c = [xb, s * se.spring_lateral_half_spacing, se.height - hc];
                let (d_c, d_b) = (pose[6].point(r_c), pose[bg].point(r_b));
                let f = [
                    se.horizontal_stiffness * (d_c[0] - d_b[0]),
                    se.horizontal_stiffness * (d_c[1] - d_b[1]),
                    se.vertical_stiffness * (d_c[2] - d_b[2]),
                ];
                load[bg].apply(r_b, f);
                load[6].apply(r_c, [-f[0], -f[1], -f[2]]);
                load[bg].apply_preload(&pose[bg], r_b, -p_air);
                load[6].apply_preload(&pose[6], r_c, p_air);

                let r_b = [0.0, s * se.damper_lateral_half_spacing, se.height - ht];
                let r_c = [xb, s * se.damper_lateral_half_spacing, se.height - hc];
                let fz = se.vertical_damping * (rate[6].point(r_c)[2] - rate[bg].point(r_b)[2]);
                load[bg].apply(r_b, [0.0, 0.0, fz]);
                load[6].apply(r_c, [0.0, 0.0, -fz]);
            }
            let m_arb = se.anti_roll_stiffness * (pose[6].roll - pose[bg].roll);
            load[bg].moment[0] += m_arb;
            load[6].moment[0] -= m_arb;
        }

        // Series dampers: end 1 on the bogie, end 2 on the car body.
        let ld = &p.lateral_damper;
        let yd = &p.yaw_damper;
        for b in 0..2 {
            let (bg, xb) = (4 + b, self.bogie_x[b]);
            let r_b = [0.0, 0.0, ld.height - ht];
            let r_c = [xb, 0.0, ld.height - hc];
            let n = lateral_damper_node(b);
            let u = nodes[n - 2 * POSITIONS];
            let f = ld.series_stiffness * (pose[6].point(r_c)[1] - u);
            load[bg].apply(r_b, [0.0, f, 0.0]);
            load[6].apply(r_c, [0.0, -f, 0.0]);
            dx[n] = rate[bg].point(r_b)[1] + f * self.inverse.lateral_damping;

            for (s, left) in [(1.0, true), (-1.0, false)] {
                let r_b = [0.0, s * yd.lateral_half_spacing, yd.height - ht];
                let r_c = [xb, s * yd.lateral_half_spacing, yd.height - hc];
                let n = yaw_damper_node(b, left);
                let u = nodes[n - 2 * POSITIONS];
                let f = yd.series_stiffness * (pose[6].point(r_c)[0] - u);
                load[bg].apply(r_b, [f, 0.0, 0.0]);
                load[6].apply(r_c, [-f, 0.0, 0.0]);
                dx[n] = rate[bg].point(r_b)[0] + f * self.inverse.yaw_damping;
            }
        }

        // Aerodynamic loads on the car body (seed Eq. (10)), already at the CG.
        let a = self.aero.loads(speed, p);
        let k = self.aero_scale;
        load[6].force[1] += k * a.lateral;
        load[6].force[2] += k * a.lift;
        load[6].moment[0] += k * a.roll;
        load[6].moment[1] += k * a.pitch;
        load[6].moment[2] += k * a.yaw;

        // Wheelsets: contact forces with the normal forces from their equilibrium.
        let mut extras = Extras::default();
        let ws = &p.wheelset;
        let omega = speed / r0;
        // The four wheelsets' contact problems are solved in step
        // (`wheelset_forces_in_step`: bit-identical to one at a time, faster).
        let problems: [ContactProblem<'_>; 4] = std::array::from_fn(|i| {
            let mut motion = WheelsetMotion {
                y: pose[i].y,
                yaw: pose[i].yaw,
                y_dot: rate[i].y,
                yaw_dot: rate[i].yaw,
            };
            let mut support = WheelsetSupport {
                lateral: load[i].force[1],
                vertical: load[i].force[2] - ws.mass * g,
                roll: load[i].moment[0],
                rolling_radius: r0,
                spin_inertia: ws.spin_inertia,
                mass: ws.mass,
                roll_inertia: ws.roll_inertia,
            };
            if TRACK {
                // Relative to the track, and the track's own vertical and roll accelerations
                // moved to the loads side.
                let t = &rails[i];
                motion.y -= t.lateral[0];
                motion.yaw -= t.lateral[1];
                motion.y_dot -= speed * t.lateral[1];
                motion.yaw_dot -= speed * t.lateral[2];
                support.vertical -= ws.mass * speed * speed * t.vertical[2];
                support.roll -= ws.roll_inertia * speed * speed * t.cross_level[2]
                    / (2.0 * self.half_contact_distance);
            }
            ContactProblem::new(&ws_kin[i], &motion, speed, &support)
        });
        extras.forces = wheelset_forces_in_step(problems, self.creep.as_ref());
        for i in 0..4 {
            let f = &extras.forces[i];
            dx[wheelset_lateral(i)] = vel[wheelset_lateral(i)];
            dx[wheelset_yaw(i)] = vel[wheelset_yaw(i)];
            dx[velocity(wheelset_lateral(i))] = if TRACK {
                // On irregular track the normal reactions tilt with the track's roll φ_t.
                let tilt = -rails[i].cross_level[0] / (2.0 * self.half_contact_distance)
                    * (f.rail_forces[0].vertical + f.rail_forces[1].vertical);
                (load[i].force[1] + f.lateral + tilt) * self.inverse.wheelset_mass
            } else {
                (load[i].force[1] + f.lateral) * self.inverse.wheelset_mass
            };
            // Yaw with the gyroscopic moment of the spinning wheelset: I_wz ψ̈ + I_wy Ω φ̇_w = M_z.
            dx[velocity(wheelset_yaw(i))] = (load[i].moment[2] + f.yaw
                - ws.spin_inertia * omega * rate[i].roll)
                * self.inverse.wheelset_yaw_inertia;
        }

        // Bogies and car body: gravity at the CG, balanced in the reference by the preloads.
        for (body, start, bp, inv) in [
            (4, bogie(0), &p.bogie, &self.inverse.bogie),
            (5, bogie(1), &p.bogie, &self.inverse.bogie),
            (6, CAR_BODY, &p.car_body, &self.inverse.car_body),
        ] {
            let l = &load[body];
            let acc = [
                l.force[1] * inv[0],
                (l.force[2] - bp.mass * g) * inv[0],
                l.moment[0] * inv[1],
                l.moment[2] * inv[2],
                l.moment[1] * inv[3],
            ];
            for k in 0..5 {
                dx[start + k] = vel[start + k];
                dx[velocity(start + k)] = acc[k];
            }
        }
        Ok(extras)
    }
}
