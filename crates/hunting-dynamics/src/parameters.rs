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

/// A parameter that may also be zero or negative (positions).
const fn p0(name: &'static str, unit: &'static str, description: &'static str) -> ParameterInfo {
    ParameterInfo {
        name,
        unit,
        description,
        positive: false,
    }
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
/// Per-element conventions: primary values are per axle box (8 per car), secondary
/// springs and vertical dampers per air spring / per damper (2 per bogie), the
/// lateral damper per bogie (one, central), yaw dampers per damper (2 per bogie).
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
    // Masses and inertias.
    p("car_body.mass", "kg", "car body mass"),
    p(
        "car_body.roll_inertia",
        "kg·m²",
        "car body roll moment of inertia about its centre of gravity",
    ),
    p(
        "car_body.pitch_inertia",
        "kg·m²",
        "car body pitch moment of inertia about its centre of gravity",
    ),
    p(
        "car_body.yaw_inertia",
        "kg·m²",
        "car body yaw moment of inertia about its centre of gravity",
    ),
    p(
        "car_body.cg_height",
        "m",
        "car body centre of gravity height above the rail top",
    ),
    p("bogie.mass", "kg", "bogie frame mass"),
    p(
        "bogie.roll_inertia",
        "kg·m²",
        "bogie frame roll moment of inertia",
    ),
    p(
        "bogie.pitch_inertia",
        "kg·m²",
        "bogie frame pitch moment of inertia",
    ),
    p(
        "bogie.yaw_inertia",
        "kg·m²",
        "bogie frame yaw moment of inertia",
    ),
    p(
        "bogie.cg_height",
        "m",
        "bogie frame centre of gravity height above the rail top",
    ),
    p("wheelset.mass", "kg", "wheelset mass (with axle boxes)"),
    p(
        "wheelset.roll_inertia",
        "kg·m²",
        "wheelset roll moment of inertia",
    ),
    p(
        "wheelset.spin_inertia",
        "kg·m²",
        "wheelset moment of inertia about its axle (gyroscopic terms)",
    ),
    p(
        "wheelset.yaw_inertia",
        "kg·m²",
        "wheelset yaw moment of inertia",
    ),
    // Geometry.
    p(
        "geometry.half_bogie_distance",
        "m",
        "half the distance between the bogie centres",
    ),
    p("geometry.half_wheelbase", "m", "half the bogie wheelbase"),
    // Primary suspension (per axle box).
    p(
        "primary.vertical_stiffness",
        "N/m",
        "primary suspension vertical stiffness, per axle box",
    ),
    p(
        "primary.vertical_damping",
        "N·s/m",
        "primary vertical damper, per axle box",
    ),
    p(
        "primary.lateral_half_spacing",
        "m",
        "half the lateral distance between the primary springs of one wheelset",
    ),
    // Secondary suspension.
    p(
        "secondary.vertical_damping",
        "N·s/m",
        "secondary vertical damper, per damper (2 per bogie)",
    ),
    p(
        "secondary.spring_lateral_half_spacing",
        "m",
        "half the lateral distance between the two air springs of a bogie",
    ),
    p(
        "secondary.damper_lateral_half_spacing",
        "m",
        "half the lateral distance between the two secondary vertical dampers",
    ),
    p(
        "secondary.height",
        "m",
        "height of the air-spring plane above the rail top",
    ),
    p(
        "secondary.anti_roll_stiffness",
        "N·m/rad",
        "anti-roll bar torsional stiffness, per bogie",
    ),
    // Series dampers.
    p(
        "lateral_damper.height",
        "m",
        "height of the secondary lateral damper above the rail top",
    ),
    p(
        "yaw_damper.lateral_half_spacing",
        "m",
        "half the lateral distance between the two yaw dampers of a bogie",
    ),
    p(
        "yaw_damper.height",
        "m",
        "height of the yaw dampers above the rail top",
    ),
    // Wheel/rail.
    p(
        "wheel_rail.nominal_radius",
        "m",
        "nominal rolling radius of the centred wheel",
    ),
    p(
        "wheel_rail.track_gauge",
        "m",
        "track gauge (14 mm below the rail top)",
    ),
    p(
        "wheel_rail.back_to_back",
        "m",
        "wheelset back-to-back distance",
    ),
    p(
        "wheel_rail.rail_inclination",
        "rad",
        "rail cant toward the track centre (1:40 = 0.025 rad)",
    ),
    p(
        "wheel_rail.young_modulus",
        "Pa",
        "Young's modulus of wheel and rail steel",
    ),
    p(
        "wheel_rail.poisson_ratio",
        "-",
        "Poisson's ratio of wheel and rail steel",
    ),
    p(
        "wheel_rail.friction",
        "-",
        "wheel/rail friction coefficient (creep-force saturation)",
    ),
    // Aerodynamic reference values (seed Eq. (10)).
    p("aero.air_density", "kg/m³", "air density"),
    p(
        "aero.reference_area",
        "m²",
        "reference area A of the aerodynamic coefficients",
    ),
    p(
        "aero.reference_length",
        "m",
        "reference length L of the aerodynamic moment coefficients",
    ),
    p0(
        "aero.moment_reference_height",
        "m",
        "height above the rail top of the point about which the moment coefficients are given",
    ),
    p0(
        "aero.moment_reference_x",
        "m",
        "longitudinal position (forward of the car centre) of the moment reference point",
    ),
    p("gravity", "m/s²", "gravitational acceleration"),
];

/// Looks a parameter up by its exact name.
pub fn lookup(name: &str) -> Option<&'static ParameterInfo> {
    REGISTRY.iter().find(|info| info.name == name)
}
