//! The dominant invariant subspace of the monodromy matrix and its spectral
//! projector: the Newton–Picard builds (module docs of `shooting`,
//! "Subspace builds").

use super::*;

/// The dominant invariant subspace of a monodromy matrix M built column by
/// column, and its spectral projector P = V L (module docs, "Subspace
/// builds"): V holds the real and imaginary parts of the eigenvectors of the
/// largest multipliers (unit columns), L the matching rows of the inverse of
/// the whole real eigenvector basis, so that L V = I and L vanishes on the
/// other eigenvectors. Then M P = (MV) L is M with the small multipliers set
/// to 0.
#[derive(Debug, Clone)]
pub(crate) struct Subspace {
    /// V, n × q.
    pub(super) directions: DMatrix<f64>,
    /// L, q × n.
    pub(super) coefficients: DMatrix<f64>,
    /// Subspace builds made on it so far.
    pub(super) uses: usize,
}

impl Subspace {
    /// The subspace of `m`'s multipliers above the threshold, with the guard
    /// (a complex pair is taken whole). `None` (build column by column
    /// again) when the threshold is 0, the eigenvectors fail or are
    /// singular, or the subspace would span more than half the state (no
    /// saving worth the approximation).
    pub(super) fn dominant(m: &DMatrix<f64>, settings: &ShootingSettings, mu: f64) -> Option<Self> {
        if settings.subspace_threshold == 0.0 {
            return None;
        }
        let n = m.nrows();
        let (values, vectors) = crate::linear::eigen(m, mu).ok()?;
        let modulus = |k: usize| values[k].re.hypot(values[k].im);
        let wanted = dominant_count((0..n).map(modulus), settings);
        if 2 * wanted > n {
            return None;
        }
        let mut order: Vec<usize> = (0..n).collect();
        order.sort_by(|&a, &b| modulus(b).total_cmp(&modulus(a)));
        // The real eigenvector basis, largest multipliers first; one of each
        // conjugate pair gives its real and imaginary parts.
        let mut columns: Vec<DVector<f64>> = Vec::with_capacity(n);
        let mut q = 0;
        for k in order {
            if values[k].im < 0.0 {
                continue;
            }
            columns.push(DVector::from_iterator(n, vectors[k].iter().map(|c| c.0)));
            if values[k].im > 0.0 {
                columns.push(DVector::from_iterator(n, vectors[k].iter().map(|c| c.1)));
            }
            if q == 0 && columns.len() >= wanted {
                q = columns.len();
            }
        }
        if columns.len() != n || q == 0 {
            return None;
        }
        for c in &mut columns {
            let norm = c.norm();
            if !(norm > 0.0 && norm.is_finite()) {
                return None;
            }
            *c /= norm;
        }
        let basis = DMatrix::from_columns(&columns);
        let inverse = basis.clone().try_inverse()?;
        if !inverse.iter().all(|v| v.is_finite()) {
            return None;
        }
        Some(Self {
            directions: basis.columns(0, q).into_owned(),
            coefficients: inverse.rows(0, q).into_owned(),
            uses: 0,
        })
    }
}

/// M ≈ W L from W = MV on `subspace`, whether the subspace still serves the
/// next build (the dominant eigenvalues of LW with the guard fit in it), and
/// the invariance residual ‖W − V LW‖_F / ‖W‖_F.
pub(super) fn subspace_monodromy(
    w: DMatrix<f64>,
    subspace: &Subspace,
    settings: &ShootingSettings,
    mu: f64,
) -> (DMatrix<f64>, Option<Subspace>, f64) {
    let (v, l) = (&subspace.directions, &subspace.coefficients);
    let reduced = l * &w;
    let residual = (&w - v * &reduced).norm() / w.norm();
    let invariance = if residual.is_finite() {
        residual
    } else {
        f64::INFINITY
    };
    let next = crate::linear::eigenvalues(&reduced, mu)
        .ok()
        .filter(|values| {
            invariance <= settings.subspace_residual
                && subspace.uses + 1 < settings.subspace_reuse
                && dominant_count(values.iter().map(|e| e.re.hypot(e.im)), settings) <= v.ncols()
        })
        .map(|_| Subspace {
            uses: subspace.uses + 1,
            ..subspace.clone()
        });
    (&w * l, next, invariance)
}
