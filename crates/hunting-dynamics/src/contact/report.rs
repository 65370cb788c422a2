//! The data behind `hunting contact`: Δr(y), contact angles and positions, and the equivalent-conicity curve.

use super::conicity::{ConicityCurve, conicity_curve};
use super::table::ContactTable;
use crate::DynamicsError;
use crate::contact::ContactGeometry;

/// Contact-geometry characteristics of one wheel/rail pair, sampled for printing or plotting (SI).
#[derive(Debug, Clone, PartialEq)]
pub struct ContactReport {
    /// "wheel on rail".
    pub name: String,
    /// Lateral displacements y, m.
    pub lateral_displacement: Vec<f64>,
    /// Rolling radius difference Δr = r_L − r_R, m.
    pub rolling_radius_difference: Vec<f64>,
    /// Contact angles (left, right), rad.
    pub contact_angle_left: Vec<f64>,
    pub contact_angle_right: Vec<f64>,
    /// Contact positions on the wheel profiles (from the taping line, field side positive), m.
    pub wheel_position_left: Vec<f64>,
    pub wheel_position_right: Vec<f64>,
    /// Contact positions on the rails (from the rail top, field side positive), m.
    pub rail_position_left: Vec<f64>,
    pub rail_position_right: Vec<f64>,
    /// Wheelset roll, rad.
    pub roll: Vec<f64>,
    /// Lateral displacements at which the contact point jumps, m.
    pub jumps: Vec<f64>,
    /// EN 15302 equivalent conicity versus amplitude.
    pub conicity: ConicityCurve,
}

/// Samples `table` every `step` (m) over its range and computes tan γe at `amplitudes` (m).
pub fn contact_report(
    table: &ContactTable,
    step: f64,
    amplitudes: &[f64],
) -> Result<ContactReport, DynamicsError> {
    let (lo, hi) = table.range();
    if step.is_nan() || step <= 0.0 || (hi - lo) / step > 1e6 {
        return Err(DynamicsError::InvalidTableGrid {
            half_range: 0.5 * (hi - lo),
            step,
        });
    }
    let n = ((hi - lo) / step).floor() as usize;
    let mut r = ContactReport {
        name: table.name().to_string(),
        lateral_displacement: Vec::with_capacity(n + 1),
        rolling_radius_difference: Vec::with_capacity(n + 1),
        contact_angle_left: Vec::with_capacity(n + 1),
        contact_angle_right: Vec::with_capacity(n + 1),
        wheel_position_left: Vec::with_capacity(n + 1),
        wheel_position_right: Vec::with_capacity(n + 1),
        rail_position_left: Vec::with_capacity(n + 1),
        rail_position_right: Vec::with_capacity(n + 1),
        roll: Vec::with_capacity(n + 1),
        jumps: table
            .jumps()
            .iter()
            .map(|j| j.lateral_displacement)
            .collect(),
        conicity: ConicityCurve {
            amplitude: vec![],
            conicity: vec![],
        },
    };
    for i in 0..=n {
        let y = lo + i as f64 * step;
        let c = table.at(y);
        r.lateral_displacement.push(y);
        r.rolling_radius_difference
            .push(c.rolling_radius_difference());
        r.contact_angle_left.push(c.left.contact_angle);
        r.contact_angle_right.push(c.right.contact_angle);
        r.wheel_position_left.push(c.left.wheel_profile_position);
        r.wheel_position_right.push(c.right.wheel_profile_position);
        r.rail_position_left.push(c.left.rail_profile_position);
        r.rail_position_right.push(c.right.rail_profile_position);
        r.roll.push(c.roll);
    }
    r.conicity = conicity_curve(
        &r.lateral_displacement,
        &r.rolling_radius_difference,
        amplitudes,
    )?;
    Ok(r)
}
