//! The adaptive Dormand–Prince 5(4) method with Hairer's PI step-size control and dense
//! output, as in Hairer's DOPRI5 (Hairer, Nørsett & Wanner, *Solving Ordinary Differential
//! Equations I*, 2nd ed., Springer 1993: the method §II.5, Table 5.2; the step-size control
//! with the stabilising β term §IV.2, "PI control", eq. (2.43c) with β = 0.04 and the
//! exponent 1/5 − 0.75 β of their code; the continuous extension §II.6, the coefficients
//! d_i of their CONTD5; the starting step §II.4, Hairer's HINIT).
//!
//! Why not `differential-equations`' DOPRI5 (0.7.0), which the driver used before:
//! - its step-size control is the elementary integral one, h_new = h · 0.9 · err^(−1/5),
//!   which oscillates between accepted and rejected steps on the car: 18.1 % of the L49
//!   search's attempted steps were rejected (2.57 of 14.2 million), 10.1 % with the PI
//!   control here;
//! - it evaluates f at the new point twice per accepted step (as the seventh stage and again
//!   as the next step's first), 7 evaluations where 6 do;
//! - it allocates vectors for every stage, every step and every dense-output sample.
//!
//! Measured on the whole L49 run (same simulated time, 90.6 k s, and the same classified
//! runs): the search's right-hand-side evaluations 96.8 → 79.7 million (−18 %). The formula
//! is the one `flow_map` already uses on a fixed mesh; this adds the error estimate, the
//! controller and the dense output. β = 0.08 (tried with the crate's steps) rejected 4 % of
//! the steps but took 19 % more accepted ones: Hairer's 0.04 is kept.
//!
//! Stiffness is not detected here (Hairer's test, hλ > 3.25 at fifteen tests): a run that
//! is stiff shows as `TooManySteps`, a step-size collapse as `StepSizeTooSmall`.

/// Nodes c_i of the stages 2–5 (stages 6 and 7 are at c = 1).
const C: [f64; 4] = [1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0];
/// Coefficients a_ij of stages 2–6, rows by stage (also the fixed-mesh map's, `flow_map`).
pub(crate) const A2: [f64; 1] = [1.0 / 5.0];
pub(crate) const A3: [f64; 2] = [3.0 / 40.0, 9.0 / 40.0];
pub(crate) const A4: [f64; 3] = [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0];
pub(crate) const A5: [f64; 4] = [
    19372.0 / 6561.0,
    -25360.0 / 2187.0,
    64448.0 / 6561.0,
    -212.0 / 729.0,
];
pub(crate) const A6: [f64; 5] = [
    9017.0 / 3168.0,
    -355.0 / 33.0,
    46732.0 / 5247.0,
    49.0 / 176.0,
    -5103.0 / 18656.0,
];
/// Fifth-order weights b_i (stage 7, f at the new point, has weight 0).
pub(crate) const B: [f64; 6] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
];
/// Error coefficients e_i = b_i − b̂_i of stages 1–7.
const E: [f64; 7] = [
    71.0 / 57600.0,
    0.0,
    -71.0 / 16695.0,
    71.0 / 1920.0,
    -17253.0 / 339200.0,
    22.0 / 525.0,
    -1.0 / 40.0,
];
/// Dense-output coefficients d_i of stages 1–7 (Hairer's CONTD5).
pub(crate) const D: [f64; 7] = [
    -12715105075.0 / 11282082432.0,
    0.0,
    87487479700.0 / 32700410799.0,
    -10690763975.0 / 1880347072.0,
    701980252875.0 / 199316789632.0,
    -1453857185.0 / 822651844.0,
    69997945.0 / 29380423.0,
];
/// β of the PI control and the exponent of the error, 1/5 − 0.75 β (Hairer's DOPRI5).
const BETA: f64 = 0.04;
const EXPONENT: f64 = 0.2 - 0.75 * BETA;
/// Safety factor and the bounds of the step-size ratio, h_new / h ∈ [1/5, 10] (Hairer's
/// defaults; after a rejection the step does not grow).
const SAFETY: f64 = 0.9;
const SHRINK_LIMIT: f64 = 0.2;
const GROWTH_LIMIT: f64 = 10.0;

/// Why a step could not be taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum StepFailure {
    /// The step fell below the rounding of t (Hairer: 0.1 |h| ≤ |t| ε).
    StepSize { time: f64 },
}

/// The state of an adaptive DOPRI5 run.
pub(crate) struct Dopri5 {
    rtol: f64,
    atol: f64,
    max_step: f64,
    t: f64,
    h: f64,
    y: Vec<f64>,
    /// Stages k1 … k7 (k1 = f(t, y), first same as last).
    k: [Vec<f64>; 7],
    stage: Vec<f64>,
    y_new: Vec<f64>,
    /// Dense output of the last accepted step over [t_old, t_old + h_old].
    cont: [Vec<f64>; 5],
    t_old: f64,
    h_old: f64,
    /// Error of the last accepted step (≥ 1e-4), for the PI control.
    facold: f64,
    rejected: bool,
}

impl Dopri5 {
    /// Starts at (t0, y0) with Hairer's starting step (one explicit Euler step, two
    /// evaluations of f in all).
    pub(crate) fn new<F>(
        f: &mut F,
        t0: f64,
        y0: &[f64],
        rtol: f64,
        atol: f64,
        max_step: f64,
    ) -> Self
    where
        F: FnMut(f64, &[f64], &mut [f64]),
    {
        let n = y0.len();
        let mut s = Self {
            rtol,
            atol,
            max_step,
            t: t0,
            h: 0.0,
            y: y0.to_vec(),
            k: std::array::from_fn(|_| vec![0.0; n]),
            stage: vec![0.0; n],
            y_new: vec![0.0; n],
            cont: std::array::from_fn(|_| vec![0.0; n]),
            t_old: t0,
            h_old: 0.0,
            facold: 1e-4,
            rejected: false,
        };
        f(t0, &s.y, &mut s.k[0]);
        s.h = s.initial_step(f);
        s
    }

    /// Hairer's HINIT for order 5: h from ‖y0‖/‖f0‖, then from the second derivative
    /// estimated by one Euler step. One difference: the norms here are root-mean-square
    /// (divided by n, as the step's error norm is), where HINIT sums; for the car's 52
    /// states the second guess is then n^(1/10) ≈ 1.5 times HINIT's. It is only the first
    /// step's size: the controller sets the next ones.
    fn initial_step<F: FnMut(f64, &[f64], &mut [f64])>(&mut self, f: &mut F) -> f64 {
        let n = self.y.len() as f64;
        let scale = |y: f64| self.atol + self.rtol * y.abs();
        let (mut dnf, mut dny) = (0.0, 0.0);
        for (y, f0) in self.y.iter().zip(&self.k[0]) {
            dnf += (f0 / scale(*y)).powi(2);
            dny += (y / scale(*y)).powi(2);
        }
        let (dnf, dny) = (dnf / n, dny / n);
        let mut h = if dnf <= 1e-10 || dny <= 1e-10 {
            1e-6
        } else {
            0.01 * (dny / dnf).sqrt()
        };
        h = h.min(self.max_step);
        for i in 0..self.y.len() {
            self.stage[i] = self.y[i] + h * self.k[0][i];
        }
        f(self.t + h, &self.stage, &mut self.k[1]);
        let mut der2 = 0.0;
        for i in 0..self.y.len() {
            der2 += ((self.k[1][i] - self.k[0][i]) / scale(self.y[i])).powi(2);
        }
        let der2 = (der2 / n).sqrt() / h;
        let der12 = der2.max(dnf.sqrt());
        let h1 = if der12 <= 1e-15 {
            (h * 1e-3).max(1e-6)
        } else {
            (0.01 / der12).powf(0.2)
        };
        (100.0 * h).min(h1).min(self.max_step)
    }

    /// Time of the current state.
    pub(crate) fn t(&self) -> f64 {
        self.t
    }

    /// The current state.
    pub(crate) fn y(&self) -> &[f64] {
        &self.y
    }

    /// One attempted step: `Ok(true)` when it was accepted (t and y advanced, the dense
    /// output set for it), `Ok(false)` when it was rejected (a smaller step is next).
    pub(crate) fn step<F>(&mut self, f: &mut F) -> Result<bool, StepFailure>
    where
        F: FnMut(f64, &[f64], &mut [f64]),
    {
        let h = self.h;
        if 0.1 * h.abs() <= self.t.abs() * f64::EPSILON || h <= 0.0 {
            return Err(StepFailure::StepSize { time: self.t });
        }
        let n = self.y.len();
        let rows: [&[f64]; 5] = [&A2, &A3, &A4, &A5, &A6];
        for (i, row) in rows.iter().enumerate() {
            for m in 0..n {
                let mut acc = 0.0;
                for (j, a) in row.iter().enumerate() {
                    acc += a * self.k[j][m];
                }
                self.stage[m] = self.y[m] + h * acc;
            }
            let c = if i < 4 { C[i] } else { 1.0 };
            f(self.t + c * h, &self.stage, &mut self.k[i + 1]);
        }
        for m in 0..n {
            let mut acc = 0.0;
            for (j, b) in B.iter().enumerate() {
                acc += b * self.k[j][m];
            }
            self.y_new[m] = self.y[m] + h * acc;
        }
        f(self.t + h, &self.y_new, &mut self.k[6]);
        let mut sum = 0.0;
        for m in 0..n {
            let mut acc = 0.0;
            for (j, e) in E.iter().enumerate() {
                acc += e * self.k[j][m];
            }
            let sk = self.atol + self.rtol * self.y[m].abs().max(self.y_new[m].abs());
            sum += (h * acc / sk).powi(2);
        }
        let err = (sum / n as f64).sqrt();
        // PI control (module docs); NaN errors (a non-finite stage) reject and shrink.
        let fac11 = err.powf(EXPONENT);
        if err <= 1.0 {
            let fac = (fac11 / self.facold.powf(BETA) / SAFETY)
                .clamp(1.0 / GROWTH_LIMIT, 1.0 / SHRINK_LIMIT);
            let mut h_new = (h / fac).min(self.max_step);
            if self.rejected {
                h_new = h_new.min(h);
            }
            self.facold = err.max(1e-4);
            self.rejected = false;
            // Dense output over this step (Hairer's CONTD5 form).
            for m in 0..n {
                let mut acc = 0.0;
                for (j, d) in D.iter().enumerate() {
                    acc += d * self.k[j][m];
                }
                let c = dense_coefficients(
                    h,
                    self.y[m],
                    self.y_new[m],
                    self.k[0][m],
                    self.k[6][m],
                    acc,
                );
                for (r, cr) in c.into_iter().enumerate() {
                    self.cont[r][m] = cr;
                }
            }
            self.t_old = self.t;
            self.h_old = h;
            self.t += h;
            std::mem::swap(&mut self.y, &mut self.y_new);
            self.k.swap(0, 6);
            self.h = h_new;
            Ok(true)
        } else {
            let shrink = if fac11.is_finite() {
                (fac11 / SAFETY).min(1.0 / SHRINK_LIMIT)
            } else {
                1.0 / SHRINK_LIMIT
            };
            self.h = h / shrink;
            self.rejected = true;
            Ok(false)
        }
    }

    /// The dense output of the last accepted step at `t` (within that step), into `out`.
    pub(crate) fn interpolate(&self, t: f64, out: &mut [f64]) {
        let s = (t - self.t_old) / self.h_old;
        let s1 = 1.0 - s;
        for (m, o) in out.iter_mut().enumerate() {
            let c = std::array::from_fn(|r| self.cont[r][m]);
            *o = dense_value(&c, s, s1);
        }
    }

    /// Start and end of the last accepted step.
    #[cfg(test)]
    pub(crate) fn last_step(&self) -> (f64, f64) {
        (self.t_old, self.t)
    }
}

/// The coefficients of one component's dense output over a step of size `h` (Hairer's
/// CONTD5 form): from its values `y0`, `y1` at the step's ends, f there (`f0`, `f1`: the
/// first and seventh stages) and `d_sum` = Σ d_i k_i over the seven stages.
#[inline]
pub(crate) fn dense_coefficients(
    h: f64,
    y0: f64,
    y1: f64,
    f0: f64,
    f1: f64,
    d_sum: f64,
) -> [f64; 5] {
    let ydiff = y1 - y0;
    let bspl = h * f0 - ydiff;
    [y0, ydiff, bspl, ydiff - h * f1 - bspl, h * d_sum]
}

/// The dense output at the fraction `s` of the step (`s1` = 1 − s) from
/// [`dense_coefficients`].
#[inline]
pub(crate) fn dense_value(c: &[f64; 5], s: f64, s1: f64) -> f64 {
    c[0] + s * (c[1] + s1 * (c[2] + s * (c[3] + s1 * c[4])))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x'' = −ω² x: the exact solution cos(ωt), −ω sin(ωt) from (1, 0).
    fn oscillator(omega: f64) -> impl FnMut(f64, &[f64], &mut [f64]) {
        move |_, x, dx| {
            dx[0] = x[1];
            dx[1] = -omega * omega * x[0];
        }
    }

    fn run(rtol: f64, end: f64) -> (Dopri5, usize, usize, f64) {
        let omega = 2.0 * std::f64::consts::PI;
        let mut f = oscillator(omega);
        let mut m = Dopri5::new(&mut f, 0.0, &[1.0, 0.0], rtol, rtol, f64::INFINITY);
        let (mut accepted, mut rejected) = (0, 0);
        // Largest dense-output error at 10 points inside every step.
        let mut dense_error: f64 = 0.0;
        let mut out = [0.0; 2];
        while m.t() < end {
            if m.step(&mut f).unwrap() {
                accepted += 1;
                let (a, b) = m.last_step();
                for i in 1..10 {
                    let t = a + (b - a) * i as f64 / 10.0;
                    m.interpolate(t, &mut out);
                    dense_error = dense_error.max((out[0] - (omega * t).cos()).abs());
                }
            } else {
                rejected += 1;
            }
        }
        (m, accepted, rejected, dense_error)
    }

    /// Against the exact solution: the global error follows the tolerance (a tenfold
    /// tighter rtol divides it by ≈ 10, the proportionality of tolerance and global error
    /// that Hairer et al. §II.4 show for this control), the dense output is as accurate
    /// as the steps, and the steps at the end land where the solution is.
    #[test]
    fn the_global_error_is_proportional_to_the_tolerance_on_the_harmonic_oscillator() {
        let omega = 2.0 * std::f64::consts::PI;
        let error = |rtol: f64| {
            let (m, accepted, _, dense) = run(rtol, 5.0);
            let t = m.t();
            let e =
                (m.y()[0] - (omega * t).cos()).abs() + (m.y()[1] / omega + (omega * t).sin()).abs();
            (e, accepted, dense)
        };
        let (e6, n6, d6) = error(1e-6);
        let (e7, n7, d7) = error(1e-7);
        // 5 periods at rtol 1e-6: the global error is a few times the tolerance per
        // period (local errors add up); 1e-4 leaves a factor 20 above that.
        assert!(e6 < 1e-4 && e7 < 1e-5, "{e6} {e7}");
        // A fifth-order method needs 10^(1/5) ≈ 1.58 times the steps for a tenfold
        // tighter tolerance; 1.3–1.9 allows the controller's discreteness.
        let ratio = n7 as f64 / n6 as f64;
        assert!((1.3..1.9).contains(&ratio), "steps {n6} → {n7}");
        // The dense output is fourth order: between the steps its error is of the
        // order of the local error, here bounded by the global one's scale.
        assert!(d6 < 1e-4 && d7 < 1e-5, "{d6} {d7}");
    }

    /// The PI control on a smooth problem rejects almost no step (Hairer et al. §IV.2:
    /// rejections happen at the start and where the solution changes character). The
    /// error is weighted by atol + rtol |y| with atol = rtol here, so the weights stay
    /// smooth; with atol ≪ rtol every zero crossing of a component tightens its weight
    /// a hundredfold within a few steps, which rejects steps under any controller.
    #[test]
    fn a_smooth_run_rejects_few_steps() {
        let (_, accepted, rejected, _) = run(1e-6, 20.0);
        assert!(accepted > 100, "{accepted}");
        assert!(
            (rejected as f64) < 0.02 * accepted as f64,
            "{rejected} of {accepted}"
        );
    }

    /// A step that would overflow (NaN error) is rejected and shrunk, not accepted.
    #[test]
    fn a_non_finite_stage_rejects_the_step() {
        let mut f = |_: f64, x: &[f64], dx: &mut [f64]| {
            dx[0] = if x[0] > 1.5 { f64::NAN } else { 1.0 };
        };
        let mut m = Dopri5::new(&mut f, 0.0, &[1.0], 1e-6, 1e-9, 10.0);
        m.h = 5.0;
        assert!(!m.step(&mut f).unwrap());
        assert!(m.h < 5.0 && m.t() == 0.0);
    }
}
