//! Eigenvalues only of a real upper Hessenberg matrix by the Francis double-shift QR
//! iteration, with no Schur vectors.
//!
//! Method: the implicit double-shift QR step with deflation on negligible subdiagonal
//! entries and Wilkinson's exceptional shifts (Golub & Van Loan, *Matrix Computations*, 4th ed., Algorithm 7.5.1 and §7.5.6;
//! Wilkinson & Reinsch, *Handbook for Automatic Computation* II, contribution II/14, the
//! procedure `hqr`; Press et al., *Numerical Recipes*, 3rd ed., §11.6.3). `hqr` shifts
//! exceptionally after 10 and 20 iterations and gives up at 30; here, as in LAPACK's
//! `dlahqr`, every 10 iterations, up to `dlahqr`'s limit (`EXCEPTIONAL_EVERY`). Only the
//! rows and columns of the active block are updated, as the eigenvalues need no more.
//!
//! Why our own: the linear scan needs the eigenvalues of one 52×52 Jacobian per speed,
//! about 15 per job. nalgebra's `Schur::try_new` always accumulates the orthogonal factor Q
//! (twice the work), and its Q-free `complex_eigenvalues` iterates without a limit (it
//! never returns on a matrix where QR does not converge, as on the Cooperrider car's
//! Jacobians, see [`super::eigenvalues`]); faer's eigenvalues take 1.5× nalgebra's time
//! (criterion `benches/linear.rs`). The Hessenberg reduction is nalgebra's.

use nalgebra::DMatrix;

/// Iterations between exceptional shifts, and the most iterations on one eigenvalue (or
/// pair) as a multiple of max(10, n) before the iteration counts as failed: LAPACK's
/// `dlahqr` (KEXSH = 10, ITMAX = 30·max(10, n)). Francis QR needs about 2 per eigenvalue
/// (Golub & Van Loan §7.5.6); on the car's 52×52 Jacobians some need more than the 30 of
/// `hqr` (measured: 3 of 10 Jacobians of the default car at 100–500 km/h in A and C),
/// where the exceptional shifts every 10 iterations end the stall.
const EXCEPTIONAL_EVERY: usize = 10;
const MAX_ITERATIONS_PER_ORDER: usize = 30;

/// The eigenvalues (re, im) of the upper Hessenberg matrix `h` (entries below the first
/// subdiagonal are ignored), complex pairs with the positive imaginary part second;
/// `None` when an eigenvalue needs more than `MAX_ITERATIONS_PER_ORDER`·max(10, n)
/// iterations.
pub(crate) fn hessenberg_eigenvalues(mut h: DMatrix<f64>) -> Option<Vec<(f64, f64)>> {
    let n = h.nrows();
    assert_eq!(n, h.ncols(), "a square matrix");
    let mut values = vec![(0.0, 0.0); n];
    if n == 0 {
        return Some(values);
    }
    // Norm for the deflation test where both neighbouring diagonal entries vanish.
    let mut norm = 0.0;
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            norm += h[(i, j)].abs();
        }
    }
    let max_iterations = MAX_ITERATIONS_PER_ORDER * n.max(10);
    // Accumulated exceptional shifts.
    let mut shift = 0.0;
    // The active block is rows/columns l..=last; eigenvalues past `last` are found.
    let mut last = n as isize - 1;
    while last >= 0 {
        let nn = last as usize;
        let mut iterations = 0;
        loop {
            // A negligible subdiagonal entry h[l][l−1] splits the block.
            let mut l = nn;
            while l >= 1 {
                let mut s = h[(l - 1, l - 1)].abs() + h[(l, l)].abs();
                if s == 0.0 {
                    s = norm;
                }
                if h[(l, l - 1)].abs() + s == s {
                    h[(l, l - 1)] = 0.0;
                    break;
                }
                l -= 1;
            }
            let x = h[(nn, nn)];
            if l == nn {
                // One real eigenvalue.
                values[nn] = (x + shift, 0.0);
                last -= 1;
                break;
            }
            let y = h[(nn - 1, nn - 1)];
            let w = h[(nn, nn - 1)] * h[(nn - 1, nn)];
            if l == nn - 1 {
                // The trailing 2×2 block: two real eigenvalues or a complex pair.
                let p = 0.5 * (y - x);
                let q = p * p + w;
                let z = q.abs().sqrt();
                let x = x + shift;
                if q >= 0.0 {
                    let z = p + z.copysign(p);
                    let lower = if z != 0.0 { x - w / z } else { x + z };
                    values[nn - 1] = (x + z, 0.0);
                    values[nn] = (lower, 0.0);
                } else {
                    values[nn - 1] = (x + p, -z);
                    values[nn] = (x + p, z);
                }
                last -= 2;
                break;
            }
            if iterations == max_iterations {
                return None;
            }
            let (mut x, mut y, mut w) = (x, y, w);
            if iterations > 0 && iterations % EXCEPTIONAL_EVERY == 0 {
                // Exceptional shift (Wilkinson & Reinsch II/14).
                shift += x;
                for i in 0..=nn {
                    h[(i, i)] -= x;
                }
                let s = h[(nn, nn - 1)].abs() + h[(nn - 1, nn - 2)].abs();
                x = 0.75 * s;
                y = x;
                w = -0.4375 * s * s;
            }
            iterations += 1;
            // The first column of (H − σ₁)(H − σ₂) at the top of the part to be swept, from
            // the lowest m ≥ l where two consecutive subdiagonal entries are small enough.
            let mut m = nn - 2;
            let (mut p, mut q, mut r);
            loop {
                let z = h[(m, m)];
                let rr = x - z;
                let ss = y - z;
                p = (rr * ss - w) / h[(m + 1, m)] + h[(m, m + 1)];
                q = h[(m + 1, m + 1)] - z - rr - ss;
                r = h[(m + 2, m + 1)];
                let s = p.abs() + q.abs() + r.abs();
                p /= s;
                q /= s;
                r /= s;
                if m == l {
                    break;
                }
                let u = h[(m, m - 1)].abs() * (q.abs() + r.abs());
                let v = p.abs() * (h[(m - 1, m - 1)].abs() + z.abs() + h[(m + 1, m + 1)].abs());
                if u + v == v {
                    break;
                }
                m -= 1;
            }
            for i in m + 2..=nn {
                h[(i, i - 2)] = 0.0;
                if i != m + 2 {
                    h[(i, i - 3)] = 0.0;
                }
            }
            // The double QR step: Householder reflections chasing the bulge down rows and
            // columns m..=nn of the active block.
            for k in m..nn {
                let mut scale = 0.0;
                if k != m {
                    p = h[(k, k - 1)];
                    q = h[(k + 1, k - 1)];
                    r = if k != nn - 1 { h[(k + 2, k - 1)] } else { 0.0 };
                    scale = p.abs() + q.abs() + r.abs();
                    if scale != 0.0 {
                        p /= scale;
                        q /= scale;
                        r /= scale;
                    }
                }
                let s = (p * p + q * q + r * r).sqrt().copysign(p);
                if s == 0.0 {
                    continue;
                }
                if k == m {
                    if l != m {
                        h[(k, k - 1)] = -h[(k, k - 1)];
                    }
                } else {
                    h[(k, k - 1)] = -s * scale;
                }
                p += s;
                let (xk, yk, zk) = (p / s, q / s, r / s);
                let (qk, rk) = (q / p, r / p);
                for j in k..=nn {
                    let mut t = h[(k, j)] + qk * h[(k + 1, j)];
                    if k != nn - 1 {
                        t += rk * h[(k + 2, j)];
                        h[(k + 2, j)] -= t * zk;
                    }
                    h[(k + 1, j)] -= t * yk;
                    h[(k, j)] -= t * xk;
                }
                for i in l..=nn.min(k + 3) {
                    let mut t = xk * h[(i, k)] + yk * h[(i, k + 1)];
                    if k != nn - 1 {
                        t += zk * h[(i, k + 2)];
                        h[(i, k + 2)] -= t * rk;
                    }
                    h[(i, k + 1)] -= t * qk;
                    h[(i, k)] -= t;
                }
            }
        }
    }
    Some(values)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sorted(mut v: Vec<(f64, f64)>) -> Vec<(f64, f64)> {
        v.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        v
    }

    /// A matrix with known eigenvalues: block diagonal (1×1 reals and 2×2 rotation-scalings
    /// [[a, b], [−b, a]] with eigenvalues a ± ib), turned by a fixed well-conditioned
    /// similarity S = I + 0.3·(a pseudo-random matrix), reduced to Hessenberg form.
    #[test]
    fn known_spectra_are_found_to_rounding() {
        let reals = [-245.0, -3.0, 0.0, 2.5, 1e-3];
        let pairs = [(-0.5, 10.0), (0.02, 15.1), (-40.0, 2.0), (1e-6, 1.0)];
        let n = reals.len() + 2 * pairs.len();
        let mut d = DMatrix::<f64>::zeros(n, n);
        let mut expected = Vec::new();
        for (i, &r) in reals.iter().enumerate() {
            d[(i, i)] = r;
            expected.push((r, 0.0));
        }
        for (k, &(a, b)) in pairs.iter().enumerate() {
            let i = reals.len() + 2 * k;
            d[(i, i)] = a;
            d[(i + 1, i + 1)] = a;
            d[(i, i + 1)] = b;
            d[(i + 1, i)] = -b;
            expected.push((a, -b));
            expected.push((a, b));
        }
        let mut seed = 12345u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        let s = DMatrix::from_fn(n, n, |i, j| f64::from(u8::from(i == j)) + 0.3 * next());
        let a = &s * &d * s.clone().try_inverse().expect("invertible");
        let h = nalgebra::linalg::Hessenberg::new(a.clone()).h();
        let got = sorted(hessenberg_eigenvalues(h).expect("converges"));
        let expected = sorted(expected);
        // Rounding: eigenvalue errors ~ ε·‖A‖·κ(S)² ≈ 1e-16 · 250 · 10 ≈ 1e-12; 1e-9 allows for
        // the conditioning of the close pairs.
        for (g, e) in got.iter().zip(&expected) {
            assert!(
                (g.0 - e.0).abs() < 1e-9 && (g.1 - e.1).abs() < 1e-9,
                "{got:?}\nvs {expected:?}"
            );
        }
    }

    /// Against nalgebra's Schur decomposition on dense pseudo-random matrices of the size
    /// of the car's Jacobian: the same spectra to 1e-9 relative to the matrix norm.
    #[test]
    fn agrees_with_nalgebras_schur_on_random_matrices() {
        let mut seed = 99u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((seed >> 11) as f64 / (1u64 << 53) as f64) - 0.5
        };
        for n in [3, 4, 7, 52, 66] {
            let a = DMatrix::from_fn(n, n, |_, _| 100.0 * next());
            let h = nalgebra::linalg::Hessenberg::new(a.clone()).h();
            let got = sorted(hessenberg_eigenvalues(h).expect("converges"));
            let reference = nalgebra::linalg::Schur::try_new(a.clone(), f64::EPSILON, 1000)
                .expect("nalgebra converges")
                .complex_eigenvalues();
            let reference = sorted(reference.iter().map(|c| (c.re, c.im)).collect());
            let scale = a.norm();
            for (g, r) in got.iter().zip(&reference) {
                assert!(
                    (g.0 - r.0).abs() < 1e-9 * scale && (g.1 - r.1).abs() < 1e-9 * scale,
                    "n = {n}: {g:?} vs {r:?}"
                );
            }
        }
    }

    /// The car's Jacobians at its equilibria, 100–500 km/h, without and with a 10.7 m/s
    /// crosswind: the iteration converges on each (30 iterations per eigenvalue, `hqr`'s
    /// limit, did not on 3 of these 10) and gives nalgebra's Schur spectrum: measured within
    /// 1.1e-11 relative (|Δλ| / (1 + |λ|)), bound 1e-9 (the rounding of both, ε·‖J‖·κ with
    /// ‖J‖ ≈ 1.6e5, leaves two orders of margin).
    #[test]
    fn the_cars_jacobians_converge_and_agree_with_nalgebra() {
        use crate::{Aerodynamics, Car, VehicleParams};
        let p = VehicleParams::crh2_default();
        for aero in [Aerodynamics::None, Aerodynamics::crosswind(10.7)] {
            let car = Car::new(&p, aero).unwrap();
            for kmh in [100.0, 200.0, 300.0, 376.0, 500.0] {
                let v = kmh / 3.6;
                let j = car.jacobian(v, &car.equilibrium(v).unwrap()).unwrap();
                let h = nalgebra::linalg::Hessenberg::new(j.clone()).h();
                let got = sorted(hessenberg_eigenvalues(h).expect("converges"));
                let reference = nalgebra::linalg::Schur::try_new(j.clone(), f64::EPSILON, 1000)
                    .expect("nalgebra converges")
                    .complex_eigenvalues();
                let reference = sorted(reference.iter().map(|c| (c.re, c.im)).collect());
                let scale = j.norm();
                let worst = got
                    .iter()
                    .zip(&reference)
                    .map(|(g, r)| (g.0 - r.0).hypot(g.1 - r.1) / (1.0 + r.0.hypot(r.1)))
                    .fold(0.0, f64::max);
                eprintln!("{kmh} km/h: norm {scale:.2e}, worst relative difference {worst:.2e}");
                assert!(worst < 1e-9, "{kmh} km/h: {got:?}\nvs {reference:?}");
            }
        }
    }

    /// Degenerate inputs: empty, 1×1, the zero matrix, a matrix already triangular.
    #[test]
    fn small_and_degenerate_matrices() {
        assert_eq!(hessenberg_eigenvalues(DMatrix::zeros(0, 0)), Some(vec![]));
        assert_eq!(
            hessenberg_eigenvalues(DMatrix::from_element(1, 1, -2.0)),
            Some(vec![(-2.0, 0.0)])
        );
        assert_eq!(
            hessenberg_eigenvalues(DMatrix::zeros(5, 5)),
            Some(vec![(0.0, 0.0); 5])
        );
        let t = DMatrix::from_row_slice(3, 3, &[1.0, 2.0, 3.0, 0.0, 4.0, 5.0, 0.0, 0.0, 6.0]);
        assert_eq!(
            sorted(hessenberg_eigenvalues(t).unwrap()),
            vec![(1.0, 0.0), (4.0, 0.0), (6.0, 0.0)]
        );
    }
}
