//! The dynamics crate's parameter registry as the design crate's `ParameterCatalog`.

use hunting_design::{ParameterCatalog, ParameterMeta};
use hunting_dynamics::parameters;

/// `hunting_dynamics::parameters::REGISTRY`.
#[derive(Debug, Clone, Copy, Default)]
pub struct Registry;

impl ParameterCatalog for Registry {
    fn lookup(&self, name: &str) -> Option<ParameterMeta> {
        parameters::lookup(name).map(|info| ParameterMeta {
            unit: info.unit.to_string(),
            positive: info.positive,
        })
    }

    fn names(&self) -> Vec<&str> {
        parameters::REGISTRY.iter().map(|info| info.name).collect()
    }
}
