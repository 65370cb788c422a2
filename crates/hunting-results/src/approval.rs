//! The conditions a vehicle is approved for, as the stability chart shows them: its admissible
//! speed and the range of equivalent conicity its running behaviour must be shown stable over.

use serde::{Deserialize, Serialize};

/// The approval a design's stability chart is drawn against (`design.resolved.json`
/// `approval`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Approval {
    /// Admissible speed v_adm of the vehicle, km/h. The chart marks the test speed
    /// 1.1·v_adm ([`TEST_SPEED_FACTOR`]).
    pub max_speed_kmh: f64,
    /// The equivalent-conicity range of the approval, `[low, high]` (−, at 3 mm amplitude,
    /// EN 15302). Resolved from [`max_design_conicity`] as `[0, that]` when the design does not
    /// give it; `conicity_source` says which.
    pub conicity: [f64; 2],
    /// Where `conicity` comes from: `"design"` or the default's source and status.
    pub conicity_source: String,
}

/// EN 14363's stability test speed as a multiple of the admissible speed: v_test = 1.1·v_adm.
/// From memory (`../shared/reference/stability-assessment.md` 1(c), [MEM]); not read in the
/// standard.
pub const TEST_SPEED_FACTOR: f64 = 1.1;

/// The maximum design equivalent conicity of TSI LOC&PAS (Reg. (EU) 1302/2014, §4.2.3.4.3)
/// by maximum speed: `(v_max up to, km/h, tan γe)`, the last row for every higher speed.
/// **From memory** (`../shared/reference/stability-assessment.md` 1(c) [MEM]: the TSI entry was
/// found but its table was not readable), so the chart labels the band it gives with that
/// status; a design that knows its approval range gives `approval.conicity` instead.
pub const TSI_MAX_DESIGN_CONICITY_FROM_MEMORY: [(f64, f64); 5] = [
    (190.0, 0.30),
    (230.0, 0.25),
    (280.0, 0.20),
    (300.0, 0.10),
    (f64::INFINITY, 0.10),
];

/// How the default conicity range is described in the resolved design and on the chart.
pub const TSI_CONICITY_SOURCE: &str =
    "TSI LOC&PAS 4.2.3.4.3 maximum design conicity by v_max (from memory, not read)";

/// The TSI maximum design equivalent conicity for a maximum speed `v_max_kmh`
/// ([`TSI_MAX_DESIGN_CONICITY_FROM_MEMORY`]).
pub fn max_design_conicity(v_max_kmh: f64) -> f64 {
    TSI_MAX_DESIGN_CONICITY_FROM_MEMORY
        .iter()
        .find(|(v, _)| v_max_kmh <= *v)
        .map_or(0.10, |(_, c)| *c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_is_read_at_its_steps() {
        assert_eq!(max_design_conicity(160.0), 0.30);
        assert_eq!(max_design_conicity(190.0), 0.30);
        assert_eq!(max_design_conicity(190.1), 0.25);
        assert_eq!(max_design_conicity(250.0), 0.20);
        assert_eq!(max_design_conicity(350.0), 0.10);
        // The table never rises with speed.
        for w in TSI_MAX_DESIGN_CONICITY_FROM_MEMORY.windows(2) {
            assert!(w[1].0 > w[0].0 && w[1].1 <= w[0].1);
        }
    }
}
