//! The parameter names a design may set, supplied by the caller (the CLI implements it for the
//! dynamics crate's registry) so that this crate does not depend on the dynamics.

/// What validation needs to know about one parameter.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ParameterMeta {
    /// SI unit as printed, e.g. `N/m`; a factor's `unit` must equal it.
    pub unit: String,
    /// Whether the value must be strictly positive.
    pub positive: bool,
}

/// The model's parameter registry as seen by design validation.
pub trait ParameterCatalog {
    /// The parameter with exactly this name.
    fn lookup(&self, name: &str) -> Option<ParameterMeta>;
    /// Every valid name (used to suggest the nearest ones to an unknown name).
    fn names(&self) -> Vec<&str>;
}

/// Up to three valid names nearest to `name` (normalised Damerau–Levenshtein similarity).
pub fn nearest_names(catalog: &dyn ParameterCatalog, name: &str) -> Vec<String> {
    let mut scored: Vec<(f64, &str)> = catalog
        .names()
        .into_iter()
        .map(|n| (strsim::normalized_damerau_levenshtein(name, n), n))
        .collect();
    scored.sort_by(|a, b| b.0.total_cmp(&a.0).then(a.1.cmp(b.1)));
    scored
        .into_iter()
        .take(3)
        .map(|(_, n)| n.to_string())
        .collect()
}
