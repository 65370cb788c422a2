//! One wheelset of the Cooperrider car on its RSGEO table: normal forces with DYTSI's
//! penetration correction, creepages, the Shen–Hedrick–Elkins creep law and the contact
//! forces and torques, as `WheelSetComponent.cpp` of DYTSI has them (straight track).

use super::rsgeo::{MIN_NORMAL_FORCE, RsgeoPoint, RsgeoTable};

/// The wheelset's state (DYTSI's wheelset DOFs), SI.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WheelsetState {
    pub y: f64,
    pub y_dot: f64,
    pub z: f64,
    pub z_dot: f64,
    /// Roll φ, rad.
    pub roll: f64,
    pub roll_dot: f64,
    /// Perturbation β of the spin speed from V / r0, rad/s.
    pub beta: f64,
    /// Yaw ψ, rad.
    pub yaw: f64,
    pub yaw_dot: f64,
}

/// Constants of the contact model.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactConstants {
    /// Rolling radius of the table at y = 0, m: DYTSI's wheelset `r0` (Ω0 = V / r0).
    pub centred_rolling_radius: f64,
    /// Shear modulus G as DYTSI computes it, Pa.
    pub shear_modulus: f64,
    /// Coefficient of friction μ, -.
    pub friction_coefficient: f64,
}

/// Creepages of one wheel, -.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Creepages {
    pub longitudinal: f64,
    pub lateral: f64,
    /// Spin creepage, 1/m.
    pub spin: f64,
}

/// One wheel's contact.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WheelContact {
    /// Normal force after the penetration correction, N.
    pub normal_force: f64,
    /// Contact angle of the table, rad.
    pub contact_angle: f64,
    pub creepages: Creepages,
    /// Creep forces in the contact plane after saturation (x, y), N.
    pub creep_force: [f64; 2],
}

/// What the contact does to the wheelset: forces (N) in the track frame and the
/// torques (N·m) about the wheelset's roll, spin and yaw axes.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct WheelsetContact {
    pub force_y: f64,
    pub force_z: f64,
    pub torque_roll: f64,
    pub torque_spin: f64,
    pub torque_yaw: f64,
    /// Left, right.
    pub wheels: [WheelContact; 2],
}

/// Normal force after the penetration correction (DYTSI `dynamic_aux`): the table's N0 at
/// penetration q0 becomes N0 (1 + Δq/q0)^{3/2} (Hertz, N ∝ q^{3/2}), zero when the wheel
/// lifts (DYTSI: the NaN of a negative base is set to 0); returns (N, (N/N0)^{1/3}), the
/// factor scaling the semi-axes (Hertz: a, b ∝ N^{1/3}).
fn corrected_normal(p: &RsgeoPoint, dq: f64) -> (f64, f64) {
    let base = 1.0 + dq / p.penetration;
    if base > 0.0 {
        let n = p.normal_force * base.powf(1.5);
        (n, base.sqrt())
    } else {
        (0.0, 0.0)
    }
}

/// Shen, Hedrick & Elkins (1983) saturation as DYTSI writes it (`SHE`): with the linear
/// Kalker force F and u = |F| / (μN), the force is scaled by ε = 1 − u/3 + u²/27 for u < 3
/// and by 1/u above (|F_sat| = μN).
pub fn she_factor(force: f64, normal: f64, mu: f64) -> f64 {
    let u = force / (mu * normal);
    if u < 3.0 {
        1.0 - u / 3.0 + u * u / 27.0
    } else {
        1.0 / u
    }
}

/// The contact of one wheelset at `speed` (m/s > 0), `None` when |y| leaves the table.
pub fn wheelset_contact(
    table: &RsgeoTable,
    c: &ContactConstants,
    s: &WheelsetState,
    speed: f64,
) -> Option<WheelsetContact> {
    let v = speed;
    let omega = v / c.centred_rolling_radius + s.beta;
    let (phi, psi) = (s.roll, s.yaw);
    let mut out = WheelsetContact::default();
    // side = +1: left wheel (table at y, roll φ); −1: right (table at −y, roll −φ).
    for (k, side) in [1.0f64, -1.0].into_iter().enumerate() {
        let p = table.at(side * s.y)?;
        if p.normal_force <= MIN_NORMAL_FORCE {
            continue;
        }
        let (r, aw, delta) = (p.rolling_radius, p.contact_position, p.contact_angle);
        // Lateral rail-side contact position (DYTSI `find_rsgeodata`, `Kry`) and the change
        // of penetration from the wheelset's vertical motion and roll (`dynamic_aux`).
        let roll = side * phi;
        let lat = side * s.y;
        let at = (r - roll.tan() * aw) * roll.sin() + aw / roll.cos() + lat;
        let dq = if side > 0.0 {
            -(at - s.y - aw - phi * r) * (delta + phi).sin()
                + (-s.z - phi * aw) * (delta + phi).cos()
        } else {
            (-at - s.y + aw - phi * r) * (delta - phi).sin()
                + (-s.z + phi * aw) * (delta - phi).cos()
        };
        let (normal, scale) = corrected_normal(&p, dq);
        let (a, b) = (p.semi_axis_a * scale, p.semi_axis_b * scale);
        // Creepages (DYTSI `xi_flx` … `xi_frs`, straight track: b/R = a/R = 0).
        let creep = if side > 0.0 {
            Creepages {
                longitudinal: (v + psi * s.y_dot + r * (psi * s.roll_dot - omega) - aw * s.yaw_dot)
                    / v,
                lateral: ((-v * psi + phi * s.z_dot + s.y_dot + s.roll_dot * r) * delta.cos()
                    + (-phi * s.y_dot + s.z_dot + aw * s.roll_dot) * delta.sin())
                    / v,
                spin: (-(omega - psi * s.roll_dot) * delta.sin() + s.yaw_dot * delta.cos()) / v,
            }
        } else {
            Creepages {
                longitudinal: (v + psi * s.y_dot + r * (psi * s.roll_dot - omega) + aw * s.yaw_dot)
                    / v,
                lateral: ((-v * psi + phi * s.z_dot + s.y_dot + s.roll_dot * r) * delta.cos()
                    - (-phi * s.y_dot + s.z_dot - aw * s.roll_dot) * delta.sin())
                    / v,
                spin: ((omega - psi * s.roll_dot) * delta.sin() + s.yaw_dot * delta.cos()) / v,
            }
        };
        // Linear Kalker forces (DYTSI `Fx`, `Fy`) and SHE saturation.
        let (fx, fy) = if normal > 0.0 {
            let gab = a * b * c.shear_modulus;
            let fx = -gab * p.c11 * creep.longitudinal;
            let fy = -gab * (p.c22 * creep.lateral + (a * b).sqrt() * p.c23 * creep.spin);
            let eps = she_factor(fx.hypot(fy), normal, c.friction_coefficient);
            (eps * fx, eps * fy)
        } else {
            (0.0, 0.0)
        };
        // Forces in the track frame and torques (DYTSI `find_contact_forces`).
        let (fcx, fcy) = (fx, fy);
        let (flx, fly, flz, nly, nlz);
        if side > 0.0 {
            flx = fcx - fcy * psi * delta.cos();
            fly = fcx * psi + fcy * (delta + phi).cos();
            flz = fcy * (delta + phi).sin();
            nly = -normal * (delta + phi).sin();
            nlz = normal * (delta + phi).cos();
            out.torque_roll += aw * (flz + nlz - (fly + nly) * phi);
            out.torque_yaw += -aw * (flx + (fly + nly) * psi);
        } else {
            flx = fcx - fcy * psi * delta.cos();
            fly = fcx * psi + fcy * (delta - phi).cos();
            flz = -fcy * (delta - phi).sin();
            nly = normal * (delta - phi).sin();
            nlz = normal * (delta - phi).cos();
            out.torque_roll += -aw * (flz + nlz - (fly + nly) * phi);
            out.torque_yaw += aw * (flx + (fly + nly) * psi);
        }
        out.torque_spin += -r * (flx + (fly + nly) * psi);
        out.force_y += fly + nly;
        out.force_z += flz + nlz;
        out.wheels[k] = WheelContact {
            normal_force: normal,
            contact_angle: delta,
            creepages: creep,
            creep_force: [fx, fy],
        };
    }
    Some(out)
}
