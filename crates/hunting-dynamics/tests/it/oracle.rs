//! The analytic oracle (a sprung single wheelset, Routh–Hurwitz, on the decoupled cone and
//! on `ConicalContact`) and the Klingel checks of a free wheelset and of a rigid two-axle
//! bogie, all through the same wheelset force routine and the same linear-stability code as
//! the car.
//!
//! Oracle derivation. A wheelset (mass m, yaw inertia I, no spin inertia) on a
//! lateral spring k_y and a yaw spring k_ψ to the ground, load W, wheels with
//! rolling radii r0 ± λ y, zero contact angle, a roll φ_w = σ y imposed by the
//! geometry, contacts at ±e, and linear creep (f11, f22, f23 = f33 = 0). To
//! first order the routine's creepages are ξx = ∓λ y / r0 ∓ e ψ̇ / V and
//! ξy = ((1 + r0 σ) ẏ − V ψ) / V on both wheels, the normal forces are W/2, and
//! their lateral components add to −W σ y (seed Eq. (14)). So
//!   m ÿ + (α / V) ẏ + K_y y − 2 f22 ψ = 0,   α = 2 f22 (1 + r0 σ),  K_y = k_y + W σ,
//!   I ψ̈ + (γ / V) ψ̇ + k_ψ ψ + K_ψy y = 0,    γ = 2 f11 e²,         K_ψy = 2 f11 e λ / r0,
//! with characteristic polynomial a4 s⁴ + a3 s³ + a2 s² + a1 s + a0:
//!   a4 = m I, a3 = b3 / V with b3 = m γ + I α, a2 = p + q / V² with p = m k_ψ + I K_y, q = α γ,
//!   a1 = b1 / V with b1 = α k_ψ + γ K_y, a0 = K_y k_ψ + 2 f22 K_ψy.
//! All a_i > 0, so by Routh–Hurwitz the system is stable iff a3 a2 a1 > a4 a1² + a3² a0,
//! i.e. (times V²) b3 b1 q / V² > D with D = a4 b1² + b3² a0 − b3 b1 p. For D > 0
//! the critical speed is V_c = sqrt(b3 b1 q / D); for D ≤ 0 it is stable at every speed.
//!
//! With a contact angle (the consistent cone `ConicalContact`: δ0 = atan λ on both
//! wheels, roll φ_w = σ y with σ = λ / e, no vertical motion). Linearising the same
//! routine about the centred wheelset (θ_L = δ0 + φ_w, θ_R = δ0 − φ_w; contact points at
//! p_y = ±e, p_z = −r0 when centred):
//! - the lateral creepages divide by V cos θ (Garg & Dukkipati 1984 ch. 5), so
//!   ΣF_y = −(2 f22 / cos δ0) ((1 + r0 σ) ẏ / V − ψ);
//! - the centred normal forces are N0 = W / (2 cos δ0) (vertical row of seed Eq. (11));
//! - the quasi-static roll row (no roll inertia) N_L a_L + N_R a_R = −(F_yL b_L + F_yR b_R),
//!   with the lever arms a_L = −a_R = a = e cos δ0 − r0 sin δ0, b_L = b_R = e sin δ0 + r0 cos δ0,
//!   and their first-order change δa_L = δa_R = −λ y sin δ0 (the contact points move with
//!   the radii r0 ± λ y), gives the load transfer
//!   N_L − N_R = (2 N0 λ y sin δ0 − b ΣF_y) / a;
//! - the lateral resultant ΣF_y cos δ0 − W φ_w − (N_L − N_R) sin δ0 is then
//!   (e / a) ΣF_y − (W σ + W λ sin² δ0 / (a cos δ0)) y, since cos δ0 + b sin δ0 / a = e / a.
//!
//! So the lateral equation becomes m ÿ + (α / V) ẏ + K_y y − c ψ = 0 with
//!   c = 2 f22 e / (a cos δ0),  α = c (1 + r0 σ),  K_y = k_y + W σ + W λ sin² δ0 / (a cos δ0),
//! the yaw equation is unchanged (the yaw arms are e to first order), and
//! a0 = K_y k_ψ + c K_ψy; the rest of the Routh–Hurwitz condition is as above. At
//! δ0 = 0 it is the zero-angle oracle (a = e, c = 2 f22). The contact-angle terms are
//! not small: at λ = 0.2, e / (a cos δ0) = 1.175 (r0 = 0.43 m, e = 0.7465 m).

use std::sync::Arc;

use hunting_dynamics::contact::ConicalContact;
use hunting_dynamics::linear::{
    LinearSettings, StabilityModel, eigenvalues, linear_critical_speed,
};
use hunting_dynamics::wheelset::single::SingleWheelset;
use hunting_dynamics::{LinearCreep, LinearOutcome};

use crate::common::Cone;

struct Oracle {
    m: f64,
    i: f64,
    ky: f64,
    kpsi: f64,
    w: f64,
    f11: f64,
    f22: f64,
    e: f64,
    r0: f64,
    lambda: f64,
    sigma: f64,
    /// Contact angle δ0 of both wheels, rad: 0 for the decoupled `Cone`, atan λ for
    /// `ConicalContact` (module docs).
    delta: f64,
}

impl Oracle {
    fn critical_speed(&self) -> Option<f64> {
        let (sin_d, cos_d) = self.delta.sin_cos();
        let arm = self.e * cos_d - self.r0 * sin_d;
        let c = 2.0 * self.f22 * self.e / (arm * cos_d);
        let alpha = c * (1.0 + self.r0 * self.sigma);
        let gamma = 2.0 * self.f11 * self.e * self.e;
        let k_y =
            self.ky + self.w * self.sigma + self.w * self.lambda * sin_d * sin_d / (arm * cos_d);
        let k_psiy = 2.0 * self.f11 * self.e * self.lambda / self.r0;
        let b3 = self.m * gamma + self.i * alpha;
        let p = self.m * self.kpsi + self.i * k_y;
        let q = alpha * gamma;
        let b1 = alpha * self.kpsi + gamma * k_y;
        let a0 = k_y * self.kpsi + c * k_psiy;
        let d = self.m * self.i * b1 * b1 + b3 * b3 * a0 - b3 * b1 * p;
        (d > 0.0).then(|| (b3 * b1 * q / d).sqrt())
    }

    /// The wheelset on the decoupled `Cone` (zero contact angle, roll σ of its own).
    fn model(&self) -> SingleWheelset {
        assert_eq!(self.delta, 0.0, "the decoupled cone has no contact angle");
        self.on(Arc::new(Cone {
            conicity: self.lambda,
            r0: self.r0,
            e: self.e,
            contact_angle: 0.0,
            roll_per_y: self.sigma,
        }))
    }

    /// The wheelset on the consistent cone `ConicalContact` (δ0 = atan λ, σ = λ / e).
    fn conical_model(&self) -> SingleWheelset {
        assert_eq!(self.delta, self.lambda.atan());
        assert_eq!(self.sigma, self.lambda / self.e);
        self.on(Arc::new(ConicalContact::new(self.lambda, self.r0, self.e)))
    }

    fn on(&self, geometry: Arc<dyn hunting_dynamics::contact::ContactGeometry>) -> SingleWheelset {
        SingleWheelset {
            mass: self.m,
            yaw_inertia: self.i,
            spin_inertia: 0.0,
            lateral_stiffness: self.ky,
            yaw_stiffness: self.kpsi,
            vertical_load: self.w,
            geometry,
            creep: Arc::new(LinearCreep {
                f11: self.f11,
                f22: self.f22,
                f23: 0.0,
                f33: 0.0,
            }),
        }
    }
}

fn oracle(ky: f64, kpsi: f64, sigma: f64) -> Oracle {
    Oracle {
        m: 2200.0,
        i: 990.0,
        ky,
        kpsi,
        w: 1.2e5,
        f11: 1.0e7,
        f22: 9.0e6,
        e: 0.7465,
        r0: 0.43,
        lambda: 0.15,
        sigma,
        delta: 0.0,
    }
}

/// The same wheelset on `ConicalContact` of conicity `lambda`.
fn conical_oracle(ky: f64, kpsi: f64, lambda: f64) -> Oracle {
    Oracle {
        lambda,
        sigma: lambda / 0.7465,
        delta: lambda.atan(),
        ..oracle(ky, kpsi, 0.0)
    }
}

/// The linear critical speed of `model` by the product's search, bracketed to 1e-3 m/s
/// (well inside the 0.1 % asked of the match: ≥ 0.03 m/s at these speeds).
fn searched_critical_speed(model: &SingleWheelset, what: &str) -> f64 {
    let settings = LinearSettings {
        speed_min: 5.0,
        speed_max: 300.0,
        speed_step: 5.0,
        tolerance: 1e-3,
        ..Default::default()
    };
    let result = linear_critical_speed(model, &settings).unwrap();
    let LinearOutcome::Critical { speed, .. } = result.outcome else {
        panic!("expected a crossing for {what}, got {:?}", result.outcome);
    };
    speed
}

#[test]
fn sprung_wheelset_matches_the_routh_hurwitz_critical_speed() {
    for (ky, kpsi, sigma) in [
        (2.0e6, 5.0e6, 0.1),
        (1.0e6, 2.0e6, 0.2),
        (5.0e5, 1.0e6, 0.0),
    ] {
        let o = oracle(ky, kpsi, sigma);
        let exact = o
            .critical_speed()
            .expect("these springs give a finite critical speed");
        let speed = searched_critical_speed(&o.model(), &format!("k_y = {ky}"));
        // Issue 4: match the closed form to 0.1 %.
        assert!(
            (speed - exact).abs() < 1e-3 * exact,
            "k_y {ky}: {speed} m/s vs exact {exact} m/s"
        );
    }
}

#[test]
fn wheelset_on_conical_contact_matches_the_routh_hurwitz_critical_speed() {
    // Issue 29: the oracle with the contact-angle terms (module docs) at conicities 0.05,
    // 0.1 and 0.2, each with a soft and a stiff spring pair, on the product's
    // `ConicalContact`. Matched to 0.1 % as the zero-angle oracle (issue 4); the angle
    // terms move the speed by far more than that at 0.2 (checked below), so the match
    // holds the angle terms, not only the leading order.
    for lambda in [0.05, 0.1, 0.2] {
        for (ky, kpsi) in [(1.0e6, 2.0e6), (2.0e6, 5.0e6)] {
            let o = conical_oracle(ky, kpsi, lambda);
            let exact = o
                .critical_speed()
                .expect("these springs give a finite critical speed");
            let what = format!("λ = {lambda}, k_y = {ky}");
            let speed = searched_critical_speed(&o.conical_model(), &what);
            assert!(
                (speed - exact).abs() < 1e-3 * exact,
                "{what}: {speed} m/s vs exact {exact} m/s"
            );
            if lambda == 0.2 {
                // The same oracle without the angle terms misses by more than the tolerance.
                let leading = Oracle { delta: 0.0, ..o }.critical_speed().unwrap();
                assert!(
                    (leading - exact).abs() > 1e-2 * exact,
                    "{what}: angle terms move V_c only {leading} → {exact} m/s"
                );
            }
        }
    }
}

#[test]
fn stiff_yaw_spring_is_stable_to_the_limit_as_routh_hurwitz_says() {
    let o = oracle(5.0e6, 2.7e7, 0.1);
    assert!(o.critical_speed().is_none());
    let settings = LinearSettings {
        speed_min: 5.0,
        speed_max: 300.0,
        speed_step: 10.0,
        ..Default::default()
    };
    let result = linear_critical_speed(&o.model(), &settings).unwrap();
    assert!(
        matches!(result.outcome, LinearOutcome::StableToLimit { .. }),
        "{:?}",
        result.outcome
    );
}

#[test]
fn free_wheelset_oscillates_at_the_klingel_wavelength() {
    // vehicle.md §5: a free wheelset with large creep coefficients has the
    // kinematic wavelength 2π sqrt(r0 e / λ) at every speed. With f = 1e10 N the
    // creep "springs" are ~1e3× stiffer than the inertial terms at 60 m/s
    // (m ω² ≈ 2200·(60·0.68)² ≈ 4e6 vs f λ / r0 ≈ 3e9), so the frequency agrees to
    // a few 1e-4: test to 1e-3.
    let (r0, e, lambda) = (0.43, 0.7465, 0.15);
    let cone = Cone {
        conicity: lambda,
        r0,
        e,
        contact_angle: 0.0,
        roll_per_y: 0.0,
    };
    let free = SingleWheelset {
        mass: 2200.0,
        yaw_inertia: 990.0,
        spin_inertia: 0.0,
        lateral_stiffness: 0.0,
        yaw_stiffness: 0.0,
        vertical_load: 1.2e5,
        geometry: Arc::new(cone),
        creep: Arc::new(LinearCreep {
            f11: 1e10,
            f22: 1e10,
            f23: 0.0,
            f33: 0.0,
        }),
    };
    let wavelength = 2.0 * std::f64::consts::PI * (r0 * e / lambda).sqrt();
    for v in [10.0, 30.0, 60.0] {
        let x = [0.0; 4];
        let jac = free.jacobian(v, &x).unwrap();
        let values = eigenvalues(&jac, v).unwrap();
        let kinematic = values
            .iter()
            .filter(|l| l.im > 0.0)
            .map(|l| l.frequency_hz())
            .next()
            .unwrap();
        let expected = v / wavelength;
        assert!(
            (kinematic - expected).abs() < 1e-3 * expected,
            "{v} m/s: {kinematic} Hz vs {expected} Hz"
        );
    }
}

/// A rigid two-axle bogie: two wheelsets at ±a along a rigid frame, states [y, ψ, ẏ, ψ̇] of
/// the frame, each wheelset's forces from the product's `wheelset_forces`.
struct RigidBogie {
    mass: f64,
    yaw_inertia: f64,
    half_wheelbase: f64,
    load_per_wheelset: f64,
    geometry: Cone,
    creep: LinearCreep,
}

impl StabilityModel for RigidBogie {
    fn state_count(&self) -> usize {
        4
    }

    fn rhs(
        &self,
        speed: f64,
        x: &[f64],
        dx: &mut [f64],
    ) -> Result<(), hunting_dynamics::DynamicsError> {
        use hunting_dynamics::wheelset::{
            WheelsetKinematics, WheelsetMotion, WheelsetSupport, wheelset_forces,
        };
        let (mut lateral, mut yaw) = (0.0, 0.0);
        for side in [1.0, -1.0] {
            let arm = side * self.half_wheelbase;
            let motion = WheelsetMotion {
                y: x[0] + arm * x[1],
                yaw: x[1],
                y_dot: x[2] + arm * x[3],
                yaw_dot: x[3],
            };
            let kin = WheelsetKinematics::at(&self.geometry, motion.y);
            let support = WheelsetSupport {
                lateral: 0.0,
                vertical: -self.load_per_wheelset,
                roll: 0.0,
                rolling_radius: self.geometry.r0,
                spin_inertia: 0.0,
                mass: self.mass / 2.0,
                roll_inertia: 0.0,
            };
            let f = wheelset_forces(&kin, &motion, speed, &support, &self.creep);
            lateral += f.lateral;
            yaw += f.yaw + arm * f.lateral;
        }
        dx[0] = x[2];
        dx[1] = x[3];
        dx[2] = lateral / self.mass;
        dx[3] = yaw / self.yaw_inertia;
        Ok(())
    }

    fn equilibrium_near(
        &self,
        _speed: f64,
        _guess: Option<&[f64]>,
    ) -> Result<(Vec<f64>, usize), hunting_dynamics::DynamicsError> {
        Ok((vec![0.0; 4], 0))
    }

    fn bodies(&self) -> Vec<hunting_dynamics::linear::ModeBody> {
        Vec::new()
    }
}

#[test]
fn rigid_bogie_oscillates_at_the_klingel_bogie_wavelength() {
    // vehicle.md §5: a rigid two-axle bogie (half wheelbase a) with large, equal creep
    // coefficients moves kinematically with wavelength 2π sqrt((r0 e / λ)(1 + a²/e²)).
    // Derivation (Wickens, *Fundamentals of Rail Vehicle Dynamics* §2): with the creep forces
    // alone, the lateral balance Σ f22 (ẏ_i / V − ψ) = 0 gives ψ = ẏ / V, and the yaw balance
    // −4 f11 e (λ y / r0 + e ψ̇ / V) − 4 f22 a² ψ̇ / V = 0 then gives
    // ω² = V² λ / (r0 e (1 + (f22 / f11) a² / e²)). Zero contact angle and no roll (the
    // decoupled cone), so no gravitational stiffness enters. With f = 1e11 N the creep
    // "springs" are ~1e4× stiffer than the inertia terms at 60 m/s (m ω² ≈ 7900·21² ≈ 3.5e6
    // N/m against f λ / r0 ≈ 3.5e10); the inertia moves the kinematic frequency at second
    // order in that ratio, ~1e-8 (measured: ≤ 1.1e-9 at 10, 30, 60 m/s): test to 1e-6.
    let (r0, e, lambda, a) = (0.43, 0.7465, 0.15, 1.25);
    let bogie = RigidBogie {
        // CRH-type bogie frame and two wheelsets (vehicle.md §3), yaw inertia with the
        // wheelsets' m a² (estimate; the kinematic frequency does not depend on it).
        mass: 3500.0 + 2.0 * 2200.0,
        yaw_inertia: 3100.0 + 2.0 * (990.0 + 2200.0 * a * a),
        half_wheelbase: a,
        load_per_wheelset: 1.2e5,
        geometry: Cone {
            conicity: lambda,
            r0,
            e,
            contact_angle: 0.0,
            roll_per_y: 0.0,
        },
        creep: LinearCreep {
            f11: 1e11,
            f22: 1e11,
            f23: 0.0,
            f33: 0.0,
        },
    };
    let wavelength =
        2.0 * std::f64::consts::PI * ((r0 * e / lambda) * (1.0 + a * a / (e * e))).sqrt();
    // The single wheelset's wavelength, to show the bogie's is the one measured.
    let single = 2.0 * std::f64::consts::PI * (r0 * e / lambda).sqrt();
    assert!(wavelength > 1.9 * single);
    for v in [10.0, 30.0, 60.0] {
        let jac = bogie.jacobian(v, &[0.0; 4]).unwrap();
        let values = eigenvalues(&jac, v).unwrap();
        // The kinematic mode: the oscillatory eigenvalue of smallest modulus (the others are
        // the fast creep modes, |λ| ~ f / (m V)).
        let kinematic = values
            .iter()
            .filter(|l| l.im > 0.0)
            .min_by(|p, q| p.re.hypot(p.im).total_cmp(&q.re.hypot(q.im)))
            .map(|l| l.frequency_hz())
            .expect("an oscillatory mode");
        let expected = v / wavelength;
        assert!(
            (kinematic - expected).abs() < 1e-6 * expected,
            "{v} m/s: {kinematic} Hz vs {expected} Hz (single wheelset {} Hz)",
            v / single
        );
    }
}
