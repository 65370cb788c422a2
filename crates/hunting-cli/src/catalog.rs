//! The dynamics crate's parameter registries as the design crate's `ParameterCatalog`.

use hunting_design::{ParameterCatalog, ParameterMeta};
use hunting_dynamics::cooperrider::params as cooperrider;
use hunting_dynamics::parameters;

/// `hunting_dynamics::parameters::REGISTRY` (the default car) and the Cooperrider car's
/// `cooperrider.*` names: a design names parameters of its `solver.vehicle`'s model, and a
/// name of the other model fails in its jobs with the model's own error.
#[derive(Debug, Clone, Copy, Default)]
pub struct Registry;

impl ParameterCatalog for Registry {
    fn lookup(&self, name: &str) -> Option<ParameterMeta> {
        parameters::lookup(name)
            .or_else(|| cooperrider::lookup(name))
            .map(|info| ParameterMeta {
                unit: info.unit.to_string(),
                positive: info.positive,
            })
    }

    fn names(&self) -> Vec<&str> {
        parameters::REGISTRY
            .iter()
            .chain(cooperrider::REGISTRY)
            .map(|info| info.name)
            .collect()
    }
}
