//! Named offsets into the car's 52-entry state vector, ordered as the seed's
//! Eqs. (1)–(2): 23 positions, the 23 matching velocities, 6 series-damper nodes.
//!
//! Positions: `y_w1..y_w4`, `ψ_w1..ψ_w4`, then for bogie 1, bogie 2 and the car
//! body `y z φ ψ β` each. Nodes: lateral dampers of bogie 1 and 2 (the seed's
//! `y_hL`, `y_hR`), then the yaw dampers `y_sL1 y_sR1 y_sL2 y_sR2` (left and
//! right of bogie 1, then of bogie 2). Indices are 0-based; wheelsets and bogies
//! are numbered from 0 here (wheelset 0 leads).

/// Number of positions (the seed's 23 DOFs).
pub const POSITIONS: usize = 23;
/// Number of massless series nodes.
pub const NODES: usize = 6;
/// Total number of first-order states.
pub const STATES: usize = 2 * POSITIONS + NODES;

/// Lateral displacement of wheelset `i` (0..4), m.
pub const fn wheelset_lateral(i: usize) -> usize {
    i
}
/// Yaw angle of wheelset `i` (0..4), rad.
pub const fn wheelset_yaw(i: usize) -> usize {
    4 + i
}
/// First of the five positions `y z φ ψ β` of bogie `b` (0, 1).
pub const fn bogie(b: usize) -> usize {
    8 + 5 * b
}
/// First of the five positions `y z φ ψ β` of the car body.
pub const CAR_BODY: usize = 18;
/// Offsets within a five-DOF body block.
pub const LATERAL: usize = 0;
pub const VERTICAL: usize = 1;
pub const ROLL: usize = 2;
pub const YAW: usize = 3;
pub const PITCH: usize = 4;
/// Velocity index of position index `p`.
pub const fn velocity(p: usize) -> usize {
    POSITIONS + p
}
/// Node of the lateral damper of bogie `b` (0, 1): the seed's `y_hL`, `y_hR`.
pub const fn lateral_damper_node(b: usize) -> usize {
    2 * POSITIONS + b
}
/// Node of the yaw damper of bogie `b` on side `left` (true) or right: `y_sL1 y_sR1 y_sL2 y_sR2`.
pub const fn yaw_damper_node(b: usize, left: bool) -> usize {
    2 * POSITIONS + 2 + 2 * b + if left { 0 } else { 1 }
}

/// Whether position index `p` is lateral, roll or yaw (antisymmetric under the
/// mirror y → −y) rather than vertical or pitch.
pub const fn is_antisymmetric_position(p: usize) -> bool {
    if p < 8 {
        return true;
    }
    let k = (p - 8) % 5;
    k == LATERAL || k == ROLL || k == YAW
}

/// The mirror image y → −y of a state: lateral displacements, rolls and yaws
/// and their velocities change sign, vertical and pitch ones stay; the lateral
/// dampers' nodes change sign, and the left and right yaw dampers' nodes of
/// each bogie swap (each is a longitudinal displacement, which the mirror
/// keeps, of the damper on the other side).
pub fn mirror(x: &[f64]) -> Vec<f64> {
    let mut m = x.to_vec();
    for p in 0..POSITIONS {
        if is_antisymmetric_position(p) {
            m[p] = -x[p];
            m[velocity(p)] = -x[velocity(p)];
        }
    }
    for b in 0..2 {
        m[lateral_damper_node(b)] = -x[lateral_damper_node(b)];
        m[yaw_damper_node(b, true)] = x[yaw_damper_node(b, false)];
        m[yaw_damper_node(b, false)] = x[yaw_damper_node(b, true)];
    }
    m
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn layout_matches_the_seed() {
        assert_eq!(STATES, 52);
        assert_eq!(wheelset_yaw(3), 7);
        assert_eq!(bogie(1) + PITCH, 17);
        assert_eq!(CAR_BODY + PITCH, 22);
        assert_eq!(velocity(CAR_BODY + PITCH), 45);
        assert_eq!(lateral_damper_node(0), 46);
        assert_eq!(yaw_damper_node(0, true), 48);
        assert_eq!(yaw_damper_node(1, false), 51);
    }
}
