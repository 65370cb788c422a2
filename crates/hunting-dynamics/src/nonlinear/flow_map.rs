//! The flow over one period as a smooth map on a fixed mesh, for shooting.
//!
//! Shooting needs the derivatives of the flow φ(T, x0; μ) with respect to
//! x0, T and μ. Finite differences of an *adaptive* integrator are noisy:
//! the perturbed run chooses other steps than the base run, so the
//! difference of the two end states carries the error-control noise
//! (≈ rtol · |x|) divided by the perturbation. Measured on the car with
//! rtol 1e-8 and relative perturbations 1e-5: the trivial Floquet multiplier,
//! exactly 1, came out anywhere in 0.92–1.18.
//!
//! Here the step sequence of one adaptive run (DOPRI5 with PI step-size
//! control, `dopri5`, [`Mesh::adapt`]) is kept as fractions
//! s_0 = 0 < s_1 < … < s_N = 1 of the period, and the map
//!
//! ```text
//! Φ(x0, T, μ) = N steps of the Dormand–Prince 5(4) formula, step i from s_(i-1)·T to s_i·T
//! ```
//!
//! is what shooting solves and differentiates. Base and perturbed runs then
//! do the same arithmetic, Φ is a smooth function of (x0, T, μ), and its
//! finite differences have only truncation and rounding error. This is
//! *internal numerical differentiation* (Bock, in *Modelling of Chemical
//! Reaction Systems*, Springer 1981; Hairer, Nørsett & Wanner, *Solving
//! Ordinary Differential Equations I*, 2nd ed., §II.6 on the sensitivity of
//! numerical solutions). Φ differs from the exact flow by the global error of
//! the adaptive run that chose the mesh (of the order of its tolerance); the
//! mesh is re-adapted at every continuation point.
//!
//! Why not the crate: `differential-equations` has no way to replay a given
//! step sequence, and its steps are never clipped at the end time; the
//! formula itself is 20 lines (Dormand & Prince, J. Comput. Appl. Math. 6,
//! 1980; coefficients as in Hairer, Nørsett & Wanner I, Table II.5.2).

use std::ops::ControlFlow;

use super::ParametrisedSystem;
use super::dopri5::{A2, A3, A4, A5, A6, B, D, dense_coefficients, dense_value};
use super::integrator::{Work, integrate_recording_steps, largest_component};
use super::settings::IntegratorSettings;
use crate::DynamicsError;

/// Step ends as fractions of the period: increasing, the last exactly 1.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Mesh {
    fractions: Vec<f64>,
}

impl Mesh {
    /// The steps an adaptive DOPRI5 run with `settings` takes over one period
    /// from `x` (steps at or past the period end the mesh at the period).
    pub(crate) fn adapt<S: ParametrisedSystem + ?Sized>(
        system: &S,
        mu: f64,
        x: &[f64],
        period: f64,
        settings: &IntegratorSettings,
        work: &mut Work,
    ) -> Result<Self, DynamicsError> {
        let local = IntegratorSettings {
            sample_interval: period,
            ..settings.clone()
        };
        let mut times = Vec::new();
        let end = integrate_recording_steps(
            system,
            &|_| mu,
            0.0,
            x,
            period,
            &local,
            |_, _| ControlFlow::Continue(()),
            |t| times.push(t),
        )?;
        work.add(&end.work);
        Ok(Self::from_times(&times, period))
    }

    /// The mesh of step-end times `times` over `[0, period]`. A step ending
    /// within 1e-9 of the period is merged into the last one.
    pub(crate) fn from_times(times: &[f64], period: f64) -> Self {
        let mut fractions: Vec<f64> = times
            .iter()
            .map(|t| t / period)
            .filter(|s| *s > 0.0 && *s < 1.0 - 1e-9)
            .collect();
        fractions.push(1.0);
        Self { fractions }
    }

    /// Number of steps.
    pub(crate) fn steps(&self) -> usize {
        self.fractions.len()
    }
}

/// The extremes of some components along Φ's trajectory: sampled at t = 0, Δ,
/// 2Δ, … and at the period (Δ = `interval`; the times at which the adaptive
/// run of `integrator::integrate` with that sample interval delivers its
/// samples), between the mesh points by each step's dense output (Hairer's
/// CONTD5 with the coefficients of `dopri5`; Hairer, Nørsett & Wanner I,
/// §II.6), which costs no right-hand-side evaluation beyond the map's own.
#[derive(Debug, Clone)]
pub(crate) struct Extremes<'a> {
    indices: &'a [usize],
    interval: f64,
    /// Smallest and largest sample of each component, in the order of `indices`.
    pub(crate) lo: Vec<f64>,
    pub(crate) hi: Vec<f64>,
    /// Per component: the step's start state, f there and Σ d_i k_i over the
    /// first six stages (saved before the step overwrites them).
    start: Vec<[f64; 3]>,
}

impl<'a> Extremes<'a> {
    pub(crate) fn new(indices: &'a [usize], interval: f64) -> Self {
        let n = indices.len();
        Self {
            indices,
            interval,
            lo: vec![f64::INFINITY; n],
            hi: vec![f64::NEG_INFINITY; n],
            start: vec![[0.0; 3]; n],
        }
    }

    fn add(&mut self, i: usize, value: f64) {
        self.lo[i] = self.lo[i].min(value);
        self.hi[i] = self.hi[i].max(value);
    }
}

/// Φ(x0, T, μ) on `mesh` (module docs). `sample` sees the state at every
/// mesh point, the start included. Returns the end state and the number of
/// right-hand-side evaluations (1 + 6 per step).
pub(crate) fn map<S, F>(
    system: &S,
    mu: f64,
    x0: &[f64],
    period: f64,
    mesh: &Mesh,
    sample: F,
) -> Result<(Vec<f64>, u64), DynamicsError>
where
    S: ParametrisedSystem + ?Sized,
    F: FnMut(&[f64]),
{
    map_inner(system, mu, x0, period, mesh, sample, None)
}

/// [`map`] that also records the [`Extremes`] of its trajectory.
pub(crate) fn map_with_extremes<S>(
    system: &S,
    mu: f64,
    x0: &[f64],
    period: f64,
    mesh: &Mesh,
    extremes: &mut Extremes<'_>,
) -> Result<(Vec<f64>, u64), DynamicsError>
where
    S: ParametrisedSystem + ?Sized,
{
    map_inner(system, mu, x0, period, mesh, |_| {}, Some(extremes))
}

fn map_inner<S, F>(
    system: &S,
    mu: f64,
    x0: &[f64],
    period: f64,
    mesh: &Mesh,
    mut sample: F,
    mut extremes: Option<&mut Extremes<'_>>,
) -> Result<(Vec<f64>, u64), DynamicsError>
where
    S: ParametrisedSystem + ?Sized,
    F: FnMut(&[f64]),
{
    let n = x0.len();
    let mut y = x0.to_vec();
    let mut k: [Vec<f64>; 6] = std::array::from_fn(|_| vec![0.0; n]);
    let mut stage = vec![0.0; n];
    let mut evaluations = 0u64;
    let mut rhs = |t: f64, x: &[f64], dx: &mut [f64]| -> Result<(), DynamicsError> {
        evaluations += 1;
        system.rhs(mu, x, dx).map_err(|source| {
            let (largest_index, largest_value) = largest_component(x);
            DynamicsError::SystemFailed {
                time: t,
                parameter: mu,
                largest_index,
                largest_value,
                source: Box::new(source),
            }
        })
    };
    sample(&y);
    // The next sample time's index (the sample at t = 0 is x0 itself).
    let mut next_sample: u64 = 1;
    if let Some(e) = extremes.as_deref_mut() {
        for (i, &m) in e.indices.iter().enumerate() {
            e.add(i, y[m]);
        }
    }
    rhs(0.0, &y, &mut k[0])?;
    let mut t = 0.0;
    for &s in &mesh.fractions {
        let t_next = s * period;
        let h = t_next - t;
        let rows: [&[f64]; 5] = [&A2, &A3, &A4, &A5, &A6];
        for (i, row) in rows.iter().enumerate() {
            for m in 0..n {
                let mut acc = 0.0;
                for (j, a) in row.iter().enumerate() {
                    acc += a * k[j][m];
                }
                stage[m] = y[m] + h * acc;
            }
            rhs(t, &stage, &mut k[i + 1])?;
        }
        if let Some(e) = extremes.as_deref_mut() {
            for (i, &m) in e.indices.iter().enumerate() {
                let partial: f64 = (0..6).map(|j| D[j] * k[j][m]).sum();
                e.start[i] = [y[m], k[0][m], partial];
            }
        }
        for m in 0..n {
            let mut acc = 0.0;
            for (j, b) in B.iter().enumerate() {
                acc += b * k[j][m];
            }
            y[m] += h * acc;
        }
        if let Some(index) = y.iter().position(|v| !v.is_finite()) {
            return Err(DynamicsError::NonFinite {
                what: "state",
                time: t_next,
                parameter: mu,
                index,
            });
        }
        sample(&y);
        let t_start = t;
        t = t_next;
        // First same as last: f at the new point starts the next step.
        rhs(t, &y, &mut k[0])?;
        if let Some(e) = extremes.as_deref_mut() {
            // The dense output of this step (`dopri5::dense_coefficients`) at the sample
            // times inside (t_start, t], the period itself at the last step.
            let last = s >= 1.0;
            let dt = e.interval;
            loop {
                let ts = next_sample as f64 * dt;
                // A sample within 1e-9 of the end counts as the end (as `integrate`).
                let at_end = (ts - period).abs() <= 1e-9 * dt.max(period.abs());
                let ts = match (at_end, last) {
                    (true, true) => period,
                    (true, false) => break,
                    (false, _) if ts > t => break,
                    (false, _) => ts,
                };
                let theta = (ts - t_start) / h;
                let theta1 = 1.0 - theta;
                for i in 0..e.indices.len() {
                    let m = e.indices[i];
                    let [y0, f0, partial] = e.start[i];
                    let f1 = k[0][m];
                    let c = dense_coefficients(h, y0, y[m], f0, f1, partial + D[6] * f1);
                    e.add(i, dense_value(&c, theta, theta1));
                }
                next_sample += 1;
                if at_end {
                    break;
                }
            }
            if last {
                // The period itself (between two sample times): the end state.
                for (i, &m) in e.indices.iter().enumerate() {
                    e.add(i, y[m]);
                }
            }
        }
    }
    Ok((y, evaluations))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::nonlinear::Observable;

    /// x'' = −ω² x as a first-order system: the flow is a rotation.
    struct Oscillator {
        observables: Vec<Observable>,
    }

    impl ParametrisedSystem for Oscillator {
        fn dim(&self) -> usize {
            2
        }
        fn rhs(&self, omega: f64, x: &[f64], dx: &mut [f64]) -> Result<(), DynamicsError> {
            dx[0] = x[1];
            dx[1] = -omega * omega * x[0];
            Ok(())
        }
        fn equilibrium(&self, _: f64) -> Result<Vec<f64>, DynamicsError> {
            Ok(vec![0.0; 2])
        }
        fn observables(&self) -> &[Observable] {
            &self.observables
        }
    }

    #[test]
    fn the_fixed_mesh_map_is_fifth_order_on_the_harmonic_oscillator() {
        // Exact: x(t) = cos(ω t) for x(0) = 1, v(0) = 0. A fifth-order method
        // on N equal steps has global error ∝ N⁻⁵: doubling N divides it by
        // 2⁵ = 32 (to within the next-order term, hence the 25–40 window).
        let system = Oscillator {
            observables: vec![Observable::new("x", 0)],
        };
        let (omega, period) = (2.0 * std::f64::consts::PI, 1.3);
        let error = |steps: usize| {
            let times: Vec<f64> = (1..=steps)
                .map(|i| period * i as f64 / steps as f64)
                .collect();
            let mesh = Mesh::from_times(&times, period);
            assert_eq!(mesh.steps(), steps);
            let (end, evaluations) =
                map(&system, omega, &[1.0, 0.0], period, &mesh, |_| {}).unwrap();
            assert_eq!(evaluations, 1 + 6 * steps as u64);
            let phase = omega * period;
            (end[0] - phase.cos()).hypot(end[1] / omega + phase.sin())
        };
        let (e20, e40) = (error(20), error(40));
        assert!(e40 < 1e-6, "{e40}");
        let ratio = e20 / e40;
        assert!((25.0..40.0).contains(&ratio), "order ratio {ratio}");
    }

    #[test]
    fn the_adapted_mesh_ends_at_the_period_and_meets_the_tolerance() {
        let system = Oscillator {
            observables: vec![Observable::new("x", 0)],
        };
        let (omega, period) = (2.0 * std::f64::consts::PI, 2.0);
        let settings = IntegratorSettings {
            rtol: 1e-9,
            atol: 1e-12,
            ..IntegratorSettings::default()
        };
        let mut work = Work::default();
        let mesh = Mesh::adapt(&system, omega, &[1.0, 0.0], period, &settings, &mut work).unwrap();
        assert_eq!(*mesh.fractions.last().unwrap(), 1.0);
        assert!(mesh.fractions.windows(2).all(|w| w[0] < w[1]));
        let (end, _) = map(&system, omega, &[1.0, 0.0], period, &mesh, |_| {}).unwrap();
        // Two periods: the exact end is the start. The global error of an
        // adaptive run at rtol 1e-9 over two periods is of that order; 1e-7
        // allows the usual factor of the local-to-global error growth.
        assert!(
            (end[0] - 1.0).abs() < 1e-7 && end[1].abs() < 1e-7 * omega,
            "{end:?}"
        );
    }

    /// The extremes from the dense output on the fixed mesh: on x = cos ωt, v =
    /// −ω sin ωt (ω = 2π, the period 1.3 s, samples every 0.01 s: t = 0.5 s and 1 s
    /// are sample times, where x = −1 and v has its extremes ∓ω at 0.25 and 0.75 s)
    /// the exact ±1 and ±ω, to the map's error; on a mesh of 80 equal steps, whose
    /// points alone miss the extremes by far more.
    #[test]
    fn the_extremes_come_from_the_dense_output_between_the_mesh_points() {
        let system = Oscillator {
            observables: vec![Observable::new("x", 0), Observable::new("v", 1)],
        };
        let (omega, period) = (2.0 * std::f64::consts::PI, 1.3);
        let steps = 80;
        let times: Vec<f64> = (1..=steps)
            .map(|i| period * i as f64 / steps as f64)
            .collect();
        let mesh = Mesh::from_times(&times, period);
        let indices = [0, 1];
        let mut extremes = Extremes::new(&indices, 0.01);
        let (end, evaluations) =
            map_with_extremes(&system, omega, &[1.0, 0.0], period, &mesh, &mut extremes).unwrap();
        // The same map: the same end state and cost as without the extremes.
        let (plain, plain_evaluations) =
            map(&system, omega, &[1.0, 0.0], period, &mesh, |_| {}).unwrap();
        assert_eq!((end, evaluations), (plain, plain_evaluations));
        // The extremes carry the map's own global error, not more (measured: 1.4e-8 on
        // 80 steps, 9.2e-6 on 20, the ratio 4⁵ of the fifth-order map; CONTD5's own
        // error is of order (ωh)⁵ per step with a small constant, Hairer, Nørsett &
        // Wanner I, §II.6). The map's error on 80 steps is below e40 / 2⁵ < 3e-8 (the
        // fifth-order test above), hence 1e-7.
        let tolerance = 1e-7;
        assert!(
            (extremes.hi[0] - 1.0).abs() < tolerance,
            "{:?}",
            extremes.hi
        );
        assert!(
            (extremes.lo[0] + 1.0).abs() < tolerance,
            "{:?}",
            extremes.lo
        );
        assert!(
            (extremes.hi[1] - omega).abs() < tolerance * omega,
            "{:?}",
            extremes.hi
        );
        assert!(
            (extremes.lo[1] + omega).abs() < tolerance * omega,
            "{:?}",
            extremes.lo
        );
        // The mesh points alone, 16.25 ms apart, miss x's minimum at 0.5 s by 3.75 ms:
        // 1 − cos(2π · 3.75e-3) = 2.8e-4.
        let mut lowest = f64::INFINITY;
        map(&system, omega, &[1.0, 0.0], period, &mesh, |y| {
            lowest = lowest.min(y[0])
        })
        .unwrap();
        assert!(lowest + 1.0 > 1e-4, "{lowest}");
    }
}
