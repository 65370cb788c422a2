//! Hertz contact ellipse: the exact elliptic-integral coefficients m, n (wheel-rail.md §3; Johnson, *Contact Mechanics*, §4.2).

use std::f64::consts::PI;

/// Complete elliptic integrals (K, E) of the complementary modulus `k_prime` = sqrt(1 − e²),
/// by the arithmetic-geometric mean (Abramowitz & Stegun 17.6).
pub fn elliptic_integrals(k_prime: f64) -> (f64, f64) {
    let (mut a, mut b) = (1.0f64, k_prime);
    let e2 = 1.0 - k_prime * k_prime;
    let mut sum = e2 / 2.0; // Σ 2^(n−1) c_n², c_0 = e
    let mut power = 0.5;
    for _ in 0..40 {
        let c = (a - b) / 2.0;
        let an = (a + b) / 2.0;
        b = (a * b).sqrt();
        a = an;
        power *= 2.0;
        sum += power * c * c;
        if c.abs() < 1e-16 * a {
            break;
        }
    }
    let k = PI / (2.0 * a);
    (k, k * (1.0 - sum))
}

/// Shape of a Hertz contact: the coefficients of the semi-axes along the rolling direction (x) and laterally (y),
/// so that a = `rolling` · c and b = `lateral` · c with c = [3π N (k_w + k_r) / (4 (A + B))]^(1/3).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HertzShape {
    /// Coefficient of the semi-axis along the rolling direction (m when A < B, else n).
    pub rolling: f64,
    /// Coefficient of the lateral semi-axis.
    pub lateral: f64,
    /// Minor/major axis ratio sqrt(1 − e²).
    pub axis_ratio: f64,
}

/// The real cube root, by multiplications only: an initial guess of a^(−1/3) from
/// the bits of a as an `f32` (0x54A2_3276 − bits/3, the inverse-cube-root form of
/// Kahan's "magic constant" trick; relative error < 3.5 %, fitted over the three
/// binades that repeat; `f32` because a vector unit divides 32-bit integers by 3 and
/// not 64-bit ones), two fourth-order Householder steps on the inverse root,
/// y ← y (1 + e/3 + 2e²/9 + 14e³/81) with e = 1 − a y³ (the series of (1 − e)^(−1/3),
/// cut after e³: each step takes the relative error ε to ≈ 0.144 (3ε)⁴,
/// 0.035 → 2e-5 → 1e-18), then c = a y² and one Newton step on c whose derivative
/// 1/(3c²) is y²/3, c ← c + (a − c³) y²/3, which leaves ~1 ulp.
///
/// Why not `f64::cbrt` or `powf(1/3)`: measured with `perf` on `hunting
/// nonlinear` (default car, A), the libm calls for the Hertz ellipse's cube
/// roots (24 per right-hand side) took 40–55 % of the whole run, far more
/// than the ≈ 12 ns per call they take in isolation; this version has no
/// calls and no data-dependent slow paths. Why no division (the Halley steps
/// y ← y (y³ + 2a)/(2y³ + a) used before, issue 12): each cube root lies on the chain
/// from a wheel's normal force to its creep forces, three times per right-hand side,
/// and its three divisions were a third of that chain's latency. Arguments outside
/// 1e-30..=1e30 (zero, negative, tiny, huge, non-finite) go to `f64::cbrt`. The test
/// compares with `cbrt`.
#[inline]
pub fn cube_root(a: f64) -> f64 {
    if in_fast_range(a) {
        cube_root_in_range(a)
    } else {
        a.cbrt()
    }
}

/// Whether [`cube_root`] takes `a` by arithmetic: 1e-30 ≤ a ≤ 1e30, far inside the
/// normal numbers of `f32`, whose bits give the first guess. (The Hertz bracket of a
/// wheel is ~1e-7 m³/m³.) False for NaN.
#[inline(always)]
pub(crate) fn in_fast_range(a: f64) -> bool {
    (1e-30..=1e30).contains(&a)
}

/// [`cube_root`] for `a` [`in_fast_range`], without the test (meaningless for any
/// other `a`): the creep law's batch computes it for every lane and takes the few others
/// from [`cube_root`].
#[inline(always)]
pub(crate) fn cube_root_in_range(a: f64) -> f64 {
    const C1: f64 = 1.0 / 3.0;
    const C2: f64 = 2.0 / 9.0;
    const C3: f64 = 14.0 / 81.0;
    // Wrapping: for an `a` outside the range the lane's value is meaningless, not a panic.
    let guess = f32::from_bits(0x54A2_3276_u32.wrapping_sub((a as f32).to_bits() / 3));
    let mut y = f64::from(guess);
    for _ in 0..2 {
        let e = (-a * y).mul_add(y * y, 1.0);
        let p = e.mul_add(C3, C2).mul_add(e, C1);
        y = (y * e).mul_add(p, y);
    }
    let y2 = y * y;
    let c = a * y2;
    let r = (-c * c).mul_add(c, a);
    r.mul_add(y2 * C1, c)
}

/// m, n for the angle θ with cos θ = |B − A| / (A + B) (major axis coefficient m ≥ 1 ≥ n).
pub fn hertz_mn(cos_theta: f64) -> (f64, f64, f64) {
    let cos_theta = cos_theta.clamp(0.0, 1.0 - 1e-15);
    // cos θ(e) = [(2 − e²) E − 2 (1 − e²) K] / (e² E) rises monotonically from 0 (e = 0) to 1 (e → 1);
    // bisect on ln k', k' = sqrt(1 − e²) = b/a.
    let f = |kp: f64| {
        let (k, e) = elliptic_integrals(kp);
        let e2 = 1.0 - kp * kp;
        if e2 < 1e-12 {
            // Series: cos θ ≈ 3 e²/16 near the circle.
            return 3.0 * e2 / 16.0;
        }
        ((2.0 - e2) * e - 2.0 * kp * kp * k) / (e2 * e)
    };
    let (mut lo, mut hi) = ((1e-12f64).ln(), 0.0f64); // ln k' in [ln 1e-12, 0]
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        // Larger k' → rounder ellipse → smaller cos θ.
        if f(mid.exp()) > cos_theta {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo < 1e-14 {
            break;
        }
    }
    let kp = (0.5 * (lo + hi)).exp();
    let (k, e) = elliptic_integrals(kp);
    let _ = k;
    let e2 = 1.0 - kp * kp;
    let m = cube_root(2.0 * e / (PI * (1.0 - e2)));
    let n = cube_root(2.0 * e * kp / PI);
    (m, n, kp)
}

/// Hertz shape from the relative curvatures A (rolling direction) and B (lateral), 1/m; A + B > 0.
pub fn hertz_shape(a_curv: f64, b_curv: f64) -> HertzShape {
    let cos_theta = (b_curv - a_curv).abs() / (a_curv + b_curv);
    let (m, n, kp) = hertz_mn(cos_theta);
    if a_curv <= b_curv {
        HertzShape {
            rolling: m,
            lateral: n,
            axis_ratio: kp,
        }
    } else {
        HertzShape {
            rolling: n,
            lateral: m,
            axis_ratio: kp,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cube_root_agrees_with_cbrt_to_rounding() {
        // Over 600 decades and dense within one (the magic guess's error varies
        // with the mantissa): both within 2 ulp of the exact root, 4.5e-16 relative.
        let wide = (-300..=300).map(|e| 1.7 * 10f64.powi(e));
        let dense = (0..10_000).map(|i| 1e-7 * (1.0 + i as f64 * 1e-3));
        for a in wide.chain(dense) {
            let (ours, std) = (cube_root(a), a.cbrt());
            assert!((ours - std).abs() <= 4.5e-16 * std, "{a}: {ours} vs {std}");
        }
        assert_eq!(cube_root(0.0), 0.0);
        assert_eq!(cube_root(-8.0), -2.0);
    }

    /// The m, n table of wheel-rail.md §3 (computed there from the exact forms; printed to 4 digits).
    #[test]
    fn matches_the_table() {
        let theta: [f64; 20] = [
            1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 35.0, 40.0, 45.0, 50.0, 55.0, 60.0, 65.0,
            70.0, 75.0, 80.0, 85.0, 90.0,
        ];
        let m = [
            36.93, 22.24, 11.24, 6.612, 4.808, 3.816, 3.179, 2.731, 2.396, 2.136, 1.927, 1.754,
            1.609, 1.486, 1.379, 1.285, 1.202, 1.128, 1.061, 1.0,
        ];
        let n = [
            0.1313, 0.1692, 0.2381, 0.3110, 0.3657, 0.4121, 0.4540, 0.4931, 0.5306, 0.5673, 0.6038,
            0.6407, 0.6783, 0.7171, 0.7575, 0.7999, 0.8448, 0.8927, 0.9442, 1.0,
        ];
        for i in 0..theta.len() {
            let (mi, ni, _) = hertz_mn(theta[i].to_radians().cos());
            // Tolerance: half a unit of the 4th printed digit, relative (0.05 % → 6e-4 with margin).
            assert!(
                (mi / m[i] - 1.0).abs() < 6e-4,
                "m({}) = {mi}, table {}",
                theta[i],
                m[i]
            );
            assert!(
                (ni / n[i] - 1.0).abs() < 6e-4,
                "n({}) = {ni}, table {}",
                theta[i],
                n[i]
            );
        }
    }

    /// Invariant: equal curvatures give a circle; swapping A and B swaps the axes.
    #[test]
    fn circle_and_swap() {
        let s = hertz_shape(2.0, 2.0);
        assert!((s.rolling - 1.0).abs() < 1e-6 && (s.lateral - 1.0).abs() < 1e-6);
        let p = hertz_shape(1.0, 3.0);
        let q = hertz_shape(3.0, 1.0);
        assert!(
            p.rolling > p.lateral
                && (p.rolling - q.lateral).abs() < 1e-12
                && (p.lateral - q.rolling).abs() < 1e-12
        );
    }

    /// K and E at e² = 1/2 (A&S Table 17.1: K = 1.854075, E = 1.350644).
    #[test]
    fn elliptic_integrals_known_value() {
        let (k, e) = elliptic_integrals(0.5f64.sqrt());
        assert!((k - 1.8540747).abs() < 1e-6 && (e - 1.3506439).abs() < 1e-6);
    }
}
