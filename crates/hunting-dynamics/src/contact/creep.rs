//! Creep forces: Kalker's linear theory (seed Eqs. (4)–(5)) saturated by Shen–Hedrick–Elkins (seed Eqs. (6)–(9)).

use super::kalker::{KalkerCoefficients, KalkerTable};
use super::track::ContactMaterial;
use crate::contact::{CreepForces, CreepLaw, Creepages, WheelContact};

/// Kalker's linear creep theory with the Shen–Hedrick–Elkins saturation.
///
/// Semi-axes from Hertz (wheel-rail.md §3): a = m c, b = n c with
/// c = [3π N (k_w + k_r) / (4 (A + B))]^(1/3) and k_w + k_r = 2(1 − ν²)/(πE),
/// i.e. c = [3 N (1 − ν²) / (2 E (A + B))]^(1/3). (The seed's Eq. (4) prints an
/// extra π inside this bracket; the classical Hertz form is used here.)
/// m, n and A + B come precomputed with the contact geometry ([`WheelContact`]),
/// so no elliptic integral is evaluated here.
///
/// Linear forces (seed Eq. (5)): Fx = −f11 ξx, Fy = −f22 ξy − f23 φ,
/// Mz = f23 ξy − f33 φ with f11 = G ab C11, f22 = G ab C22, f23 = G (ab)^1.5 C23,
/// f33 = G (ab)² C33 (seed Eq. (4)). Saturation (seed Eqs. (6)–(9)): with
/// F = |(Fx, Fy)| and u = F/(fN), F' = fN (u − u²/3 + u³/27) for u ≤ 3, fN
/// beyond; all three components (the spin moment too, as in the seed) are scaled by F'/F.
#[derive(Debug, Clone, PartialEq)]
pub struct KalkerShe {
    material: ContactMaterial,
    kalker: KalkerTable,
    shear_modulus: f64,
    /// 3 (1 − ν²) / (2 E), 1/Pa: the Hertz bracket without N/(A+B).
    hertz_factor: f64,
}

/// Semi-axes of a Hertz contact, m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactEllipse {
    /// Along the rolling direction, m.
    pub a: f64,
    /// Lateral, m.
    pub b: f64,
}

impl KalkerShe {
    pub fn new(material: ContactMaterial) -> Self {
        let nu = material.poisson_ratio;
        Self {
            material,
            kalker: KalkerTable::new(nu),
            shear_modulus: material.shear_modulus(),
            hertz_factor: 3.0 * (1.0 - nu * nu) / (2.0 * material.young_modulus),
        }
    }

    /// The material the law was built for.
    pub fn material(&self) -> &ContactMaterial {
        &self.material
    }

    /// Hertz semi-axes for normal force `normal_force` (N > 0) at `contact`.
    #[inline]
    pub fn ellipse(&self, normal_force: f64, contact: &WheelContact) -> ContactEllipse {
        let c = super::hertz::cube_root(self.hertz_factor * normal_force / contact.curvature_sum);
        ContactEllipse {
            a: contact.hertz_rolling * c,
            b: contact.hertz_lateral * c,
        }
    }

    /// Saturated creep forces for a given ellipse (N > 0); used by [`CreepLaw::forces`] and by tests
    /// that prescribe the ellipse (e.g. the CONTACT reference of wheel-rail.md §5).
    #[inline]
    pub fn forces_on_ellipse(
        &self,
        normal_force: f64,
        ellipse: ContactEllipse,
        creepages: &Creepages,
    ) -> CreepForces {
        let c = self.kalker.at(ellipse.a, ellipse.b);
        let ab = ellipse.a * ellipse.b;
        let g = self.shear_modulus;
        let f11 = g * ab * c.c11;
        let f22 = g * ab * c.c22;
        let f23 = g * ab * ab.sqrt() * c.c23;
        let f33 = g * ab * ab * c.c33;
        let fx = -f11 * creepages.longitudinal;
        let fy = -f22 * creepages.lateral - f23 * creepages.spin;
        let mz = f23 * creepages.lateral - f33 * creepages.spin;
        let limit = self.material.friction * normal_force;
        saturate(fx, fy, mz, limit, 1.0 / limit)
    }

    /// Linear (unsaturated) Kalker forces, for comparison and for linear stability analysis.
    pub fn linear_forces(
        &self,
        normal_force: f64,
        contact: &WheelContact,
        creepages: &Creepages,
    ) -> CreepForces {
        if normal_force <= 0.0 {
            return CreepForces::default();
        }
        let e = self.ellipse(normal_force, contact);
        let c = self.kalker.at(e.a, e.b);
        let ab = e.a * e.b;
        let g = self.shear_modulus;
        let f23 = g * ab * ab.sqrt() * c.c23;
        CreepForces {
            longitudinal: -g * ab * c.c11 * creepages.longitudinal,
            lateral: -g * ab * c.c22 * creepages.lateral - f23 * creepages.spin,
            spin_moment: f23 * creepages.lateral - g * ab * ab * c.c33 * creepages.spin,
        }
    }
}

/// Most contacts that one pass of [`KalkerShe::forces_each`] evaluates side by side: the
/// car's eight wheels.
const LANES: usize = 8;

impl KalkerShe {
    /// The creep forces of [`CreepLaw::forces`] from the contact's Hertz coefficients
    /// `m`, `n`, Kalker's coefficients `k` at m/n and the cube root `c` of the Hertz
    /// bracket, for N > 0: without branches, so that [`CreepLaw::forces_each`]'s loop
    /// over the wheels runs as vector arithmetic, each lane with the operations of the
    /// scalar call (bit-identical, test `a_batch_equals_one_call_per_contact`).
    #[inline(always)]
    fn forces_from_root(
        &self,
        normal_force: f64,
        (m, n): (f64, f64),
        k: KalkerCoefficients,
        c: f64,
        creepages: &Creepages,
    ) -> CreepForces {
        // The formulas of `forces_on_ellipse`, re-associated so that little waits on the
        // cube root (the longest chain of the right-hand side, issue 12): a/b = m/n and
        // √(ab) = √(mn)·c do not depend on c = ∛(…), so the table lookup and the square
        // root run beside it; ab = mn·c². Equal to `forces_on_ellipse` to rounding (test
        // `the_short_chain_equals_the_ellipse_form`).
        let mn = m * n;
        let root_mn = mn.sqrt();
        let limit = self.material.friction * normal_force;
        // 1/(fN) does not wait on anything: only multiplications are left on the chain
        // from N through the cube root to the saturation.
        let inv_limit = 1.0 / limit;
        let gab = self.shear_modulus * mn * (c * c);
        let f11 = gab * k.c11;
        let f22 = gab * k.c22;
        let f23 = gab * (root_mn * c) * k.c23;
        let f33 = gab * (mn * (c * c)) * k.c33;
        let fx = -f11 * creepages.longitudinal;
        let fy = -f22 * creepages.lateral - f23 * creepages.spin;
        let mz = f23 * creepages.lateral - f33 * creepages.spin;
        saturate(fx, fy, mz, limit, inv_limit)
    }

    /// The Hertz bracket 3 N (1 − ν²) / (2 E (A + B)), m³/m³ (c³ of the ellipse's
    /// semi-axes a = m c, b = n c); the division by A + B does not wait on N.
    #[inline(always)]
    fn hertz_bracket(&self, normal_force: f64, contact: &WheelContact) -> f64 {
        normal_force * (self.hertz_factor / contact.curvature_sum)
    }

    /// The part of the law that does not depend on the normal forces, for at most
    /// [`LANES`] contacts, one array per quantity; unused lanes hold a harmless contact.
    #[inline(always)]
    fn shapes(&self, contacts: &[&WheelContact], creepages: &[&Creepages]) -> Shapes {
        let mut shapes = Shapes {
            len: contacts.len(),
            m: [1.0; LANES],
            n: [1.0; LANES],
            bracket_per_load: [1e-12; LANES],
            kalker: [KalkerCoefficients::default(); LANES],
            xi: [Creepages::default(); LANES],
        };
        debug_assert!(shapes.len <= LANES);
        for k in 0..shapes.len {
            shapes.m[k] = contacts[k].hertz_rolling;
            shapes.n[k] = contacts[k].hertz_lateral;
            shapes.bracket_per_load[k] = self.hertz_factor / contacts[k].curvature_sum;
            shapes.xi[k] = *creepages[k];
        }
        for k in 0..LANES {
            shapes.kalker[k] = self.kalker.at(shapes.m[k], shapes.n[k]);
        }
        shapes
    }

    /// The forces of [`CreepLaw::forces`] for the contacts of `shapes` at `normal_forces`:
    /// every lane computed without branches, then the lanes that the scalar call treats
    /// apart (no load, no curvature, a Hertz bracket outside the cube root's fast range)
    /// taken from it.
    #[inline(always)]
    fn forces_of_shapes(
        &self,
        shapes: &Shapes,
        normal_forces: &[f64],
        contacts: &[&WheelContact],
        creepages: &[&Creepages],
        out: &mut [CreepForces],
    ) {
        let len = shapes.len;
        let mut load = [1.0; LANES];
        load[..len].copy_from_slice(&normal_forces[..len]);
        let mut bracket = [0.0; LANES];
        let mut root = [0.0; LANES];
        let mut forces = [CreepForces::default(); LANES];
        for k in 0..LANES {
            // `hertz_bracket`'s arithmetic.
            bracket[k] = load[k] * shapes.bracket_per_load[k];
            root[k] = super::hertz::cube_root_in_range(bracket[k]);
            forces[k] = self.forces_from_root(
                load[k],
                (shapes.m[k], shapes.n[k]),
                shapes.kalker[k],
                root[k],
                &shapes.xi[k],
            );
        }
        for k in 0..len {
            let usual = load[k] > 0.0
                && contacts[k].curvature_sum > 0.0
                && super::hertz::in_fast_range(bracket[k]);
            out[k] = if usual {
                forces[k]
            } else {
                self.forces(normal_forces[k], contacts[k], creepages[k])
            };
        }
    }
}

/// What [`KalkerShe::forces_of_shapes`] needs of at most [`LANES`] contacts besides the
/// normal forces: Hertz coefficients, 3 (1 − ν²) / (2 E (A + B)), Kalker's coefficients
/// at m/n, creepages.
struct Shapes {
    len: usize,
    m: [f64; LANES],
    n: [f64; LANES],
    bracket_per_load: [f64; LANES],
    kalker: [KalkerCoefficients; LANES],
    xi: [Creepages; LANES],
}

impl CreepLaw for KalkerShe {
    #[inline(always)]
    fn forces(
        &self,
        normal_force: f64,
        contact: &WheelContact,
        creepages: &Creepages,
    ) -> CreepForces {
        if normal_force <= 0.0 || contact.curvature_sum <= 0.0 {
            return CreepForces::default();
        }
        let (m, n) = (contact.hertz_rolling, contact.hertz_lateral);
        let k = self.kalker.at(m, n); // scale-free: at(m c, n c) = at(m, n)
        let c = super::hertz::cube_root(self.hertz_bracket(normal_force, contact));
        self.forces_from_root(normal_force, (m, n), k, c, creepages)
    }

    /// The contacts side by side, [`LANES`] at a time, as vector arithmetic (issue 12:
    /// each wheel's chain from its normal force through the cube root to the saturation
    /// is long, and one wheel after the other the processor waited on it). The same
    /// values as one `forces` call each.
    fn forces_each(
        &self,
        normal_forces: &[f64],
        contacts: &[&WheelContact],
        creepages: &[&Creepages],
        out: &mut [CreepForces],
    ) {
        let len = out.len();
        let mut start = 0;
        while start < len {
            let end = (start + LANES).min(len);
            let shapes = self.shapes(&contacts[start..end], &creepages[start..end]);
            self.forces_of_shapes(
                &shapes,
                &normal_forces[start..end],
                &contacts[start..end],
                &creepages[start..end],
                &mut out[start..end],
            );
            start = end;
        }
    }

    /// [`forces_each`](CreepLaw::forces_each)'s lanes, with what does not depend on the
    /// normal forces (Kalker's coefficients, the Hertz bracket's 1/(A + B)) taken once
    /// for all passes.
    fn forces_in_passes(
        &self,
        contacts: &[&WheelContact],
        creepages: &[&Creepages],
        normal_forces: &mut [f64],
        passes: usize,
        update: &mut dyn FnMut(&[CreepForces], &mut [f64]),
        out: &mut [CreepForces],
    ) {
        if out.len() > LANES {
            return super::in_passes(normal_forces, passes, update, out, |n, out| {
                self.forces_each(n, contacts, creepages, out)
            });
        }
        // The rounds of `in_passes`, written out: through its closure the lanes ran 5–10 %
        // slower (a probe timing the rhs on hunting-cycle states, the two binaries in turn).
        let shapes = self.shapes(contacts, creepages);
        for pass in 0..=passes {
            self.forces_of_shapes(&shapes, normal_forces, contacts, creepages, out);
            if pass < passes {
                update(out, normal_forces);
            }
        }
    }
}

/// The Shen–Hedrick–Elkins saturation (seed Eqs. (6)–(9)) of the linear forces (fx, fy) and
/// spin moment mz, limit = f N: with F = |(fx, fy)| and u = F/(fN), F' = fN (u − u²/3 + u³/27)
/// for u ≤ 3, fN beyond; all three scaled by F'/F. For u ≤ 3, F'/F = 1 − u/3 + u²/27
/// (F = fN u), which needs no division by F. `inv_limit` is 1/limit, computed by the
/// caller where it does not wait on the creep forces (u = F · (1/fN) and the polynomial's
/// two fused multiply-adds: no division on the chain; equal to the divided form to a few
/// ulp, test `the_short_chain_equals_the_ellipse_form`).
#[inline]
fn saturate(fx: f64, fy: f64, mz: f64, limit: f64, inv_limit: f64) -> CreepForces {
    const THIRD: f64 = 1.0 / 3.0;
    const TWENTY_SEVENTH: f64 = 1.0 / 27.0;
    let resultant = (fx * fx + fy * fy).sqrt();
    let u = resultant * inv_limit;
    // Both sides computed and one selected, so that a batch of contacts runs without
    // branches (`KalkerShe::forces_of_shapes`).
    let polynomial = u.mul_add(u.mul_add(TWENTY_SEVENTH, -THIRD), 1.0);
    let coulomb = if resultant > 0.0 {
        limit / resultant
    } else {
        1.0 // no friction (limit 0) and no creep force
    };
    let scale = if u <= 3.0 { polynomial } else { coulomb };
    CreepForces {
        longitudinal: scale * fx,
        lateral: scale * fy,
        spin_moment: scale * mz,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::hertz::hertz_shape;

    fn tread_contact() -> WheelContact {
        // A tread contact: wheel r = 0.43 m, rail crown R300, wheel tread R450 (concave).
        let a_curv = 0.5 / 0.43;
        let b_curv = 0.5 * (1.0 / 0.3 - 1.0 / 0.45);
        let shape = hertz_shape(a_curv, b_curv);
        WheelContact {
            rolling_radius: 0.43,
            hertz_rolling: shape.rolling,
            hertz_lateral: shape.lateral,
            curvature_sum: a_curv + b_curv,
            ..WheelContact::default()
        }
    }

    /// The batches (`forces_each`, `forces_in_passes`: every lane computed without
    /// branches, the unusual lanes from `forces`) give exactly the values of one `forces`
    /// call per contact and of the passes one by one, for batches of 1 to 19 contacts
    /// (one, two and three chunks of lanes) that mix tread and flange-root shapes, no
    /// curvature, no load, a pull, a load too small for the cube root's fast range, and
    /// creep far below and far above saturation.
    #[test]
    fn a_batch_equals_one_call_per_contact() {
        let law = KalkerShe::new(ContactMaterial::default());
        let tread = tread_contact();
        // Flange root: wheel r = 0.45 m, rail gauge corner R13, wheel flange root R15 (concave).
        let (a_curv, b_curv) = (0.5 / 0.45, 0.5 * (1.0 / 0.013 - 1.0 / 0.015));
        let shape = hertz_shape(a_curv, b_curv);
        let root = WheelContact {
            rolling_radius: 0.45,
            hertz_rolling: shape.rolling,
            hertz_lateral: shape.lateral,
            curvature_sum: a_curv + b_curv,
            ..WheelContact::default()
        };
        let flat = WheelContact {
            curvature_sum: 0.0,
            ..tread
        };
        let shapes = [tread, root, tread, flat, root];
        let loads = [60e3, 1e3, 0.0, 150e3, -5.0, 1e-25, 80e3];
        let slips = [
            (1e-5, -2e-5, 1e-4),
            (2e-2, 1e-2, -0.5),
            (0.0, 0.0, 0.0),
            (-1e-3, 3e-3, 0.05),
        ];
        let contacts: Vec<WheelContact> = (0..19).map(|k| shapes[k % shapes.len()]).collect();
        let creepages: Vec<Creepages> = (0..19)
            .map(|k| {
                let (x, y, phi) = slips[k % slips.len()];
                Creepages {
                    longitudinal: x,
                    lateral: y,
                    spin: phi,
                }
            })
            .collect();
        let loads: Vec<f64> = (0..19).map(|k| loads[k % loads.len()]).collect();
        for len in 1..=19 {
            let c: Vec<&WheelContact> = contacts[..len].iter().collect();
            let xi: Vec<&Creepages> = creepages[..len].iter().collect();
            let mut batch = vec![CreepForces::default(); len];
            law.forces_each(&loads[..len], &c, &xi, &mut batch);
            for k in 0..len {
                assert_eq!(
                    batch[k],
                    law.forces(loads[k], c[k], xi[k]),
                    "{len} contacts, contact {k}"
                );
            }
            // Passes: the normal forces follow the lateral creep forces.
            let mut update = |f: &[CreepForces], n: &mut [f64]| {
                for k in 0..f.len() {
                    n[k] = loads[k] + 0.5 * (k as f64 + 1.0) * f[k].lateral;
                }
            };
            let (mut n_batch, mut n_each) = (loads[..len].to_vec(), loads[..len].to_vec());
            law.forces_in_passes(&c, &xi, &mut n_batch, 2, &mut update, &mut batch);
            // The same three rounds, one `forces` call per contact.
            let mut each = vec![CreepForces::default(); len];
            for pass in 0..=2 {
                for k in 0..len {
                    each[k] = law.forces(n_each[k], c[k], xi[k]);
                }
                if pass < 2 {
                    update(&each, &mut n_each);
                }
            }
            assert_eq!(batch, each, "{len} contacts, passes");
            assert_eq!(n_batch, n_each, "{len} contacts, passes");
        }
        // The inputs reach both sides of the saturation and the cube root's slow path.
        let f = |k: usize| law.forces(loads[k], &contacts[k], &creepages[k]);
        let u = |k: usize| f(k).longitudinal.hypot(f(k).lateral) / (0.3 * loads[k]);
        assert!(u(0) < 0.1 && (u(1) - 1.0).abs() < 1e-9, "{} {}", u(0), u(1));
        assert!(!super::super::hertz::in_fast_range(
            law.hertz_bracket(loads[5], &contacts[5])
        ));
        assert!(f(5).longitudinal != 0.0);
    }

    /// In the small-creepage limit the saturated law equals Kalker's linear theory (u − u²/3 + … → u).
    #[test]
    fn small_creepage_limit_is_linear() {
        let law = KalkerShe::new(ContactMaterial::default());
        let c = tread_contact();
        let s = Creepages {
            longitudinal: 1e-7,
            lateral: -2e-7,
            spin: 1e-6,
        };
        let lin = law.linear_forces(60e3, &c, &s);
        let sat = law.forces(60e3, &c, &s);
        for (l, n) in [
            (lin.longitudinal, sat.longitudinal),
            (lin.lateral, sat.lateral),
            (lin.spin_moment, sat.spin_moment),
        ] {
            // Relative deviation ≈ u/3 with u ~ 1e-4 here.
            assert!((n / l - 1.0).abs() < 1e-3, "{n} vs {l}");
        }
        // Kalker's signs: positive creepage gives negative force.
        assert!(lin.longitudinal < 0.0 && lin.lateral > 0.0);
    }

    /// |F| ≤ f N for any creepage, and it approaches f N at large creepage.
    #[test]
    fn never_exceeds_coulomb() {
        let law = KalkerShe::new(ContactMaterial::default());
        let c = tread_contact();
        let n = 70e3;
        for &x in &[0.0, 1e-4, 1e-3, 3e-3, 1e-2, 0.1, -0.5] {
            for &y in &[0.0, 2e-3, -1e-2, 0.3] {
                for &phi in &[0.0, 0.1, -1.0] {
                    let f = law.forces(
                        n,
                        &c,
                        &Creepages {
                            longitudinal: x,
                            lateral: y,
                            spin: phi,
                        },
                    );
                    let r = f.longitudinal.hypot(f.lateral);
                    assert!(r <= 0.3 * n * (1.0 + 1e-12), "{r} > fN at {x} {y} {phi}");
                }
            }
        }
        let f = law.forces(
            n,
            &c,
            &Creepages {
                longitudinal: 0.5,
                lateral: 0.0,
                spin: 0.0,
            },
        );
        assert!((f.longitudinal.abs() / (0.3 * n) - 1.0).abs() < 1e-12);
        assert_eq!(
            law.forces(
                0.0,
                &c,
                &Creepages {
                    longitudinal: 0.1,
                    lateral: 0.0,
                    spin: 0.0
                }
            ),
            CreepForces::default()
        );
    }

    /// `forces` (the short dependency chain) and `forces_on_ellipse` at the Hertz ellipse
    /// are one formula, re-associated: equal to a few ulp (1e-14 relative: ~10 roundings),
    /// from creep far below to far above saturation.
    #[test]
    fn the_short_chain_equals_the_ellipse_form() {
        let law = KalkerShe::new(ContactMaterial::default());
        let c = tread_contact();
        for n in [1e3, 60e3, 150e3] {
            for (x, y, phi) in [
                (1e-5, -2e-5, 1e-4),
                (1e-3, 2e-3, -0.05),
                (0.2, -0.1, 1.0),
                (0.0, 0.0, 0.0),
            ] {
                let s = Creepages {
                    longitudinal: x,
                    lateral: y,
                    spin: phi,
                };
                let short = law.forces(n, &c, &s);
                let long = law.forces_on_ellipse(n, law.ellipse(n, &c), &s);
                for (a, b) in [
                    (short.longitudinal, long.longitudinal),
                    (short.lateral, long.lateral),
                    (short.spin_moment, long.spin_moment),
                ] {
                    assert!(
                        (a - b).abs() <= 1e-14 * b.abs().max(1e-300),
                        "{n} {x} {y} {phi}: {a} vs {b}"
                    );
                }
            }
        }
    }

    /// The creep curve of wheel-rail.md §5 (a = 6.304 mm, b = 12.61 mm, N = 106.7 kN, G = 82 GPa, ν = 0.28, μ = 0.33).
    #[test]
    fn creep_curve_against_exact_theory() {
        let nu = 0.28;
        let material = ContactMaterial {
            young_modulus: 82e9 * 2.0 * (1.0 + nu),
            poisson_ratio: nu,
            friction: 0.33,
        };
        let law = KalkerShe::new(material);
        let ellipse = ContactEllipse {
            a: 6.304e-3,
            b: 12.61e-3,
        };
        let n = 106.7e3;
        let xi = [
            1e-5, 4e-4, 8e-4, 1.2e-3, 1.6e-3, 2.0e-3, 2.4e-3, 2.8e-3, 3.2e-3, 4e-3,
        ];
        // The table's exact-theory row (0.00702, 0.2588, … 0.9993) differs from its SHE row
        // by up to 0.039 at the knee: that is SHE's own error against exact theory, and a law
        // within 1.5e-3 of the SHE row carries it, so it is not asserted a second time (it
        // would follow from the check below). The chain against CONTACT is `manchester.rs`.
        let she = [
            0.0069, 0.2518, 0.4573, 0.6212, 0.7483, 0.8432, 0.9106, 0.9553, 0.9819, 0.9995,
        ];
        for i in 0..xi.len() {
            let f = law.forces_on_ellipse(
                n,
                ellipse,
                &Creepages {
                    longitudinal: xi[i],
                    lateral: 0.0,
                    spin: 0.0,
                },
            );
            let ratio = -f.longitudinal / (0.33 * n);
            // Against the reference's own linear+SHE row: print precision (4 digits; C11 = 3.733 derived).
            assert!(
                (ratio - she[i]).abs() < 1.5e-3,
                "SHE row at {}: {ratio} vs {}",
                xi[i],
                she[i]
            );
        }
    }
}
