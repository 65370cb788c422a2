//! Where the car sits at the speed an analysis linearised or adopted: the equilibrium under
//! the steady aerodynamic loads, its wheel loads and unloading, and how it was found
//! (docs/results-format.md, "equilibrium").

use serde::{Deserialize, Serialize};

/// The wheel-unloading limit ΔQ/Q0 of EN 14067-6's characteristic wind (the mean over the
/// windward wheels of one running gear): 0.9, **from memory**
/// (crosswind-and-robust-design.md §1, tagged [MEM]; to be confirmed before it is called a
/// limit), as `assessment/limits.rs` marks its figures.
pub const UNLOADING_LIMIT: f64 = 0.9;
/// How sure [`UNLOADING_LIMIT`] is.
pub const UNLOADING_LIMIT_SOURCE: &str =
    "EN 14067-6 characteristic wind, running-gear mean of the windward wheels: 0.9 (from memory)";

/// A wheelset resting on a contact jump (a two-point contact).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct JumpContact {
    /// The jump's lateral displacement, mm.
    pub jump_mm: f64,
    /// Share of the contact state just below the jump (Filippov's θ), -.
    pub share_below: f64,
}

/// One wheelset at the equilibrium.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct WheelsetEquilibrium {
    /// Lateral displacement, mm (positive to the left, toward +y).
    pub lateral_mm: f64,
    /// Yaw angle, mrad.
    pub yaw_mrad: f64,
    /// Vertical wheel loads Q [left, right], kN.
    pub loads_kn: [f64; 2],
    /// Unloading ΔQ/Q0 = (Q0 − Q)/Q0 [left, right], - (negative: the wheel is loaded more).
    pub unloading: [f64; 2],
    /// Local conicity Δr/(2y) at the offset, - (absent where |y| < 1 µm: undefined there).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub local_conicity: Option<f64>,
    /// The contact jump it rests on, if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub on_jump: Option<JumpContact>,
}

/// The equilibrium of a job.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EquilibriumRecord {
    /// Running speed of this equilibrium, km/h.
    pub speed_kmh: f64,
    /// How it was found: `newton`, `non_smooth`, `load_continuation`, `pseudo_transient`.
    pub method: String,
    /// The four wheelsets, leading first.
    pub wheelsets: Vec<WheelsetEquilibrium>,
    /// Car body lateral displacement, mm.
    pub car_body_lateral_mm: f64,
    /// Car body roll, mrad (positive lifts the left side).
    pub car_body_roll_mrad: f64,
    /// Largest unloading ΔQ/Q0 of any single wheel, -.
    pub max_wheel_unloading: f64,
    /// Largest running-gear mean of ΔQ/Q0 over one side's wheels of one bogie, -: the
    /// quantity EN 14067-6 compares with [`UNLOADING_LIMIT`].
    pub max_bogie_unloading: f64,
    /// Whether `max_bogie_unloading` reaches the limit.
    pub unloading_exceeded: bool,
}
