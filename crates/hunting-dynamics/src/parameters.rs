//! The parameter registry: the names by which designs and vehicle files address
//! the model's parameters, with their units and validity rules.
//!
//! Names are dotted, `<subsystem>.<quantity>`, all values in SI units. The
//! eight factors of the seed's Table 1 are among them. `VehicleParams::get` /
//! `VehicleParams::set` accept exactly the names listed here.

/// What a design or a vehicle file may vary, and how it is checked.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParameterInfo {
    /// Dotted name, e.g. `primary.longitudinal_stiffness`.
    pub name: &'static str,
    /// SI unit as printed, e.g. `N/m`.
    pub unit: &'static str,
    /// One-line description, as an engineer would say it.
    pub description: &'static str,
    /// Whether the value must be strictly positive (masses, stiffnesses, dampings).
    pub positive: bool,
}

const fn p(name: &'static str, unit: &'static str, description: &'static str) -> ParameterInfo {
    ParameterInfo {
        name,
        unit,
        description,
        positive: true,
    }
}

/// Every parameter a design may vary. The first eight are the seed's Table 1 factors.
pub static REGISTRY: &[ParameterInfo] = &[
    // The seed's Table 1 factors (Zeng et al. 2015), in its order.
    p(
        "primary.longitudinal_stiffness",
        "N/m",
        "primary suspension longitudinal stiffness, per axle box",
    ),
    p(
        "primary.lateral_stiffness",
        "N/m",
        "primary suspension lateral stiffness, per axle box",
    ),
    p(
        "yaw_damper.series_stiffness",
        "N/m",
        "stiffness of the spring in series with each yaw damper",
    ),
    p("yaw_damper.damping", "N·s/m", "damping of each yaw damper"),
    p(
        "lateral_damper.series_stiffness",
        "N/m",
        "stiffness of the spring in series with each secondary lateral damper",
    ),
    p(
        "lateral_damper.damping",
        "N·s/m",
        "damping of each secondary lateral damper",
    ),
    p(
        "secondary.horizontal_stiffness",
        "N/m",
        "secondary (air spring) lateral and longitudinal stiffness, per air spring",
    ),
    p(
        "secondary.vertical_stiffness",
        "N/m",
        "secondary (air spring) vertical stiffness, per air spring",
    ),
];

/// Looks a parameter up by its exact name.
pub fn lookup(name: &str) -> Option<&'static ParameterInfo> {
    REGISTRY.iter().find(|info| info.name == name)
}
