//! Floquet multipliers of a solved orbit: the trivial multiplier split off,
//! the stability (Seydel §7.4; Kuznetsov §1.5).

use super::*;

/// Multipliers farther than this from 1 are never taken as the trivial one.
/// Measured on the default car with the fixed-mesh map (`flow_map`): the
/// trivial multiplier lies within 3e-4 of 1 on cycles clear of the flange and
/// within 0.04 on cycles over the contact table's kinks; 0.25 keeps the
/// factor of 6 above the worst that the window had with the earlier adaptive
/// differences (0.92–1.18), where it was set.
pub(super) const TRIVIAL_WINDOW: f64 = 0.25;

/// The trivial multiplier's index: among the multipliers within
/// `TRIVIAL_WINDOW` of 1, the one whose eigenvector is most nearly parallel
/// to the flow direction f(x0) (Seydel §7.4); the one nearest 1 if none is
/// that close. (Near a fold the radial multiplier approaches 1 too, so
/// "nearest 1" alone is ambiguous there; the eigenvector alone picked wrong
/// ones on the car, where f(x0) mixes components of different units.)
pub(super) fn trivial_index(
    multipliers: &[crate::linear::Eigenvalue],
    vectors: &[crate::linear::Eigenvector],
    velocity: &[f64],
) -> usize {
    let distance = |e: &crate::linear::Eigenvalue| (e.re - 1.0).hypot(e.im);
    let f_norm = velocity.iter().map(|v| v * v).sum::<f64>().sqrt();
    let alignment = |v: &crate::linear::Eigenvector| {
        let (re, im) = v
            .iter()
            .zip(velocity)
            .fold((0.0, 0.0), |(r, i), (c, f)| (r + c.0 * f, i + c.1 * f));
        let v_norm = v.iter().map(|c| c.0 * c.0 + c.1 * c.1).sum::<f64>().sqrt();
        re.hypot(im) / (v_norm * f_norm)
    };
    let nearest = (0..multipliers.len())
        .min_by(|&a, &b| distance(&multipliers[a]).total_cmp(&distance(&multipliers[b])))
        .unwrap_or(0);
    (0..multipliers.len())
        .filter(|&k| distance(&multipliers[k]) < TRIVIAL_WINDOW)
        .max_by(|&a, &b| alignment(&vectors[a]).total_cmp(&alignment(&vectors[b])))
        .unwrap_or(nearest)
}

/// Sets the multipliers of `orbit` from the monodromy matrix `m` built at it:
/// the trivial one (`trivial_index`) split off, the largest of the others and
/// the stability.
pub(super) fn set_multipliers<S: ParametrisedSystem + ?Sized>(
    system: &S,
    orbit: &mut Orbit,
    m: &DMatrix<f64>,
) -> Result<(), DynamicsError> {
    let (multipliers, vectors) = crate::linear::eigen(m, orbit.parameter)?;
    let mut velocity = vec![0.0; orbit.state.len()];
    system.rhs(orbit.parameter, &orbit.state, &mut velocity)?;
    let trivial = trivial_index(&multipliers, &vectors, &velocity);
    let max_multiplier = multipliers
        .iter()
        .enumerate()
        .filter(|(k, _)| *k != trivial)
        .map(|(_, e)| e.re.hypot(e.im))
        .fold(0.0, f64::max);
    let t = multipliers.get(trivial);
    orbit.trivial_multiplier = Multiplier {
        re: t.map_or(f64::NAN, |e| e.re),
        im: t.map_or(f64::NAN, |e| e.im),
    };
    orbit.max_multiplier = max_multiplier;
    orbit.stable = max_multiplier < 1.0;
    orbit.multipliers_computed = true;
    Ok(())
}

/// Computes the multipliers of an orbit solved earlier (without them): the
/// mesh adapted at it, then the finite-difference monodromy matrix of the
/// fixed-mesh map, as at the end of `correct`. Returns the subspace the next
/// build may use (as [`Jacobian::basis`]: the same one used once more, or the
/// dominant subspace of a matrix built column by column, `None` when spent).
pub(crate) fn compute_multipliers<S: ParametrisedSystem + ?Sized>(
    system: &S,
    orbit: &mut Orbit,
    scales: &Scales,
    settings: &ShootingSettings,
    basis: Option<&Subspace>,
    work: &mut Work,
) -> Result<Option<Subspace>, DynamicsError> {
    let (mu, period) = (orbit.parameter, orbit.period);
    let mesh = Mesh::adapt(system, mu, &orbit.state, period, &settings.integrator, work)?;
    let end = run_map(system, mu, &orbit.state, period, &mesh, work)?;
    let j = floquet_matrix(
        system,
        (&orbit.state, period, mu),
        &end,
        &mesh,
        &Closure::FixedParameter,
        scales,
        settings,
        basis,
        work,
    )?;
    set_multipliers(system, orbit, &j.monodromy)?;
    Ok(j.basis)
}

/// Newton's matrix at the orbit (x, T, μ) for its Floquet multipliers: on `basis` when
/// the build there meets `subspace_residual`, else column by column.
#[allow(clippy::too_many_arguments)]
pub(super) fn floquet_matrix<S: ParametrisedSystem + ?Sized>(
    system: &S,
    (x, period, mu): (&[f64], f64, f64),
    end: &[f64],
    mesh: &Mesh,
    closure: &Closure<'_>,
    scales: &Scales,
    settings: &ShootingSettings,
    basis: Option<&Subspace>,
    work: &mut Work,
) -> Result<Jacobian, DynamicsError> {
    let build = |basis: Option<&Subspace>, work: &mut Work| {
        newton_matrix(
            system, x, period, mu, end, mesh, closure, scales, settings, basis, work,
        )
    };
    let j = build(basis, work)?;
    if j.floquet_ready(settings) {
        Ok(j)
    } else {
        build(None, work)
    }
}
