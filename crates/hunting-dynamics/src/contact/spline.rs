//! Cubic interpolation on arbitrary knots: natural splines (profile files) and modified Akima (contact tables).

/// Coefficients `[c0, c1, c2, c3]` of the natural cubic spline through
/// (`x[i]`, `y[i]`), one set per interval, in the local variable t = x − x[i].
///
/// `x` must increase strictly and hold at least two points (callers check).
/// The tridiagonal system is solved by the Thomas algorithm (Burden & Faires,
/// *Numerical Analysis*, Alg. 3.4). Two points give the straight line.
pub fn natural_spline(x: &[f64], y: &[f64]) -> Vec<[f64; 4]> {
    let n = x.len();
    debug_assert!(n >= 2 && y.len() == n);
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    // Second derivatives M_i with M_0 = M_{n-1} = 0.
    let mut m = vec![0.0; n];
    if n > 2 {
        let k = n - 2;
        let mut diag = vec![0.0; k];
        let mut rhs = vec![0.0; k];
        for i in 0..k {
            diag[i] = 2.0 * (h[i] + h[i + 1]);
            rhs[i] = 6.0 * ((y[i + 2] - y[i + 1]) / h[i + 1] - (y[i + 1] - y[i]) / h[i]);
        }
        // Forward elimination; the off-diagonal of row i is h[i+1] (upper) and h[i] (lower).
        for i in 1..k {
            let w = h[i] / diag[i - 1];
            diag[i] -= w * h[i];
            rhs[i] -= w * rhs[i - 1];
        }
        m[k] = rhs[k - 1] / diag[k - 1];
        for i in (0..k - 1).rev() {
            m[i + 1] = (rhs[i] - h[i + 1] * m[i + 2]) / diag[i];
        }
    }
    (0..n - 1)
        .map(|i| {
            let c0 = y[i];
            let c1 = (y[i + 1] - y[i]) / h[i] - h[i] * (2.0 * m[i] + m[i + 1]) / 6.0;
            let c2 = m[i] / 2.0;
            let c3 = (m[i + 1] - m[i]) / (6.0 * h[i]);
            [c0, c1, c2, c3]
        })
        .collect()
}

/// The interval (index into `x`'s gaps) where a spline fitted through (`x`, `y`) is not
/// finite, or `None` when it is finite with its first two derivatives everywhere on its
/// knots' range. On an interval of width h, |c0| + |c1| h + |c2| h² + |c3| h³ bounds the
/// value (and the like sums its derivatives) at every point of it, so requiring these
/// bounds to be finite with six orders of magnitude to spare (for unit conversions such as
/// the profile's mm → m) keeps every evaluation finite. The interval named is the first
/// whose divided difference is too large for the spline's sums (the cause: a huge value,
/// or two knots too close for their change in value); failing that, the first that fails
/// (the tridiagonal solve spreads an overflow to every interval).
pub fn non_finite_interval(x: &[f64], y: &[f64], coefficients: &[[f64; 4]]) -> Option<usize> {
    let bounded = |i: usize| {
        let h = x[i + 1] - x[i];
        let [c0, c1, c2, c3] = coefficients[i].map(f64::abs);
        let sums = [
            c0 + h * (c1 + h * (c2 + h * c3)),
            c1 + h * (2.0 * c2 + 3.0 * h * c3),
            2.0 * c2 + 6.0 * h * c3,
        ];
        sums.iter().all(|s| (s * 1e6).is_finite())
    };
    let bad = (0..coefficients.len()).find(|&i| !bounded(i))?;
    // 12 |δ| bounds the sums natural_spline forms from one divided difference δ.
    let cause = (0..coefficients.len())
        .find(|&i| !(12.0 * (y[i + 1] - y[i]) / (x[i + 1] - x[i])).is_finite());
    Some(cause.unwrap_or(bad))
}

/// Coefficients (as [`natural_spline`]) of the modified Akima ("makima") cubic Hermite
/// interpolant (Akima, J. ACM 17 (1970) 589; weights with the |δ_{i+1} + δ_i|/2 terms of
/// Moler's 2019 modification, which keep flat stretches flat).
///
/// The slope at each knot depends only on the four neighbouring divided differences, so a
/// kink in the data (a contact point crossing a profile joint) stays local: no ringing
/// across the table as a global spline would give. Accuracy O(h³) on smooth data.
/// End slopes use Akima's linear extrapolation of the divided differences.
pub fn akima_spline(x: &[f64], y: &[f64]) -> Vec<[f64; 4]> {
    let n = x.len();
    debug_assert!(n >= 2 && y.len() == n);
    let h: Vec<f64> = x.windows(2).map(|w| w[1] - w[0]).collect();
    if n == 2 {
        return vec![[y[0], (y[1] - y[0]) / h[0], 0.0, 0.0]];
    }
    // δ with two extrapolated values on each side: index k ↔ δ_{k−2}.
    let m = n - 1;
    let mut d = vec![0.0; m + 4];
    for i in 0..m {
        d[i + 2] = (y[i + 1] - y[i]) / h[i];
    }
    d[1] = 2.0 * d[2] - d[3];
    d[0] = 2.0 * d[1] - d[2];
    d[m + 2] = 2.0 * d[m + 1] - d[m];
    d[m + 3] = 2.0 * d[m + 2] - d[m + 1];
    let slope: Vec<f64> = (0..n)
        .map(|i| {
            // Knot i sits between δ_{i−1} (d[i+1]) and δ_i (d[i+2]).
            let (dm2, dm1, d0, dp1) = (d[i], d[i + 1], d[i + 2], d[i + 3]);
            let w1 = (dp1 - d0).abs() + 0.5 * (dp1 + d0).abs();
            let w2 = (dm1 - dm2).abs() + 0.5 * (dm1 + dm2).abs();
            if w1 + w2 > 0.0 {
                (w1 * dm1 + w2 * d0) / (w1 + w2)
            } else {
                0.5 * (dm1 + d0)
            }
        })
        .collect();
    (0..m)
        .map(|i| {
            let delta = d[i + 2];
            [
                y[i],
                slope[i],
                (3.0 * delta - 2.0 * slope[i] - slope[i + 1]) / h[i],
                (slope[i] + slope[i + 1] - 2.0 * delta) / (h[i] * h[i]),
            ]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A smooth spline is finite; one value of 1e308 (its divided differences overflow in the
    /// spline's sums) is named as the interval that ends there, though the overflow spreads.
    #[test]
    fn non_finite_interval_names_the_overflowing_knot() {
        let x = [0.0, 1.0, 2.0, 3.0, 4.0];
        let y = [0.0, 1.0, 4.0, 9.0, 16.0];
        assert_eq!(non_finite_interval(&x, &y, &natural_spline(&x, &y)), None);
        let y = [0.0, 1.0, 4.0, 1e308, 16.0];
        let c = natural_spline(&x, &y);
        assert!(c[0].iter().any(|v| !v.is_finite()), "the overflow spreads");
        assert_eq!(non_finite_interval(&x, &y, &c), Some(2));
    }

    /// Akima interpolates its knots, reproduces lines, and does not ring past a kink.
    #[test]
    fn akima_is_local() {
        let x: Vec<f64> = (0..40).map(|i| i as f64 * 0.1).collect();
        let y: Vec<f64> = x
            .iter()
            .map(|&v| if v < 2.0 { 0.0 } else { v - 2.0 })
            .collect();
        let c = akima_spline(&x, &y);
        for (i, ci) in c.iter().enumerate() {
            let t = x[i + 1] - x[i];
            assert!((ci[0] + t * (ci[1] + t * (ci[2] + t * ci[3])) - y[i + 1]).abs() < 1e-12);
            // Away from the kink (two intervals either side) the interpolant is exact.
            if i + 3 <= 20 || i >= 22 {
                let v = ci[0] + 0.5 * t * (ci[1] + 0.5 * t * (ci[2] + 0.5 * t * ci[3]));
                let xm = x[i] + 0.5 * t;
                assert!(
                    (v - if xm < 2.0 { 0.0 } else { xm - 2.0 }).abs() < 1e-12,
                    "ringing at {xm}"
                );
            }
        }
    }

    /// A natural spline reproduces any straight line exactly, and interpolates its knots.
    #[test]
    fn reproduces_lines_and_knots() {
        let x = [0.0, 0.3, 1.0, 1.1, 2.5];
        let y: Vec<f64> = x.iter().map(|v| 2.0 - 3.0 * v).collect();
        let c = natural_spline(&x, &y);
        for (i, ci) in c.iter().enumerate() {
            assert!((ci[1] + 3.0).abs() < 1e-12 && ci[2].abs() < 1e-12 && ci[3].abs() < 1e-12);
            let t = x[i + 1] - x[i];
            assert!((ci[0] + t * (ci[1] + t * (ci[2] + t * ci[3])) - y[i + 1]).abs() < 1e-12);
        }
    }

    /// On a fine grid the spline of sin converges at O(h⁴) away from the natural ends.
    #[test]
    fn converges_on_a_smooth_function() {
        let n = 201;
        let x: Vec<f64> = (0..n)
            .map(|i| i as f64 * std::f64::consts::PI / (n - 1) as f64)
            .collect();
        let y: Vec<f64> = x.iter().map(|v| v.sin()).collect();
        let c = natural_spline(&x, &y);
        let i = 100;
        let t = 0.5 * (x[i + 1] - x[i]);
        let v = c[i][0] + t * (c[i][1] + t * (c[i][2] + t * c[i][3]));
        // h = 0.0157: h⁴/384 · max|f''''| ≈ 1.6e-10.
        assert!((v - (x[i] + t).sin()).abs() < 1e-9);
    }
}
