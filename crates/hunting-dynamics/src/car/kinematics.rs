//! Small-angle rigid-body kinematics of the car's bodies: displacement of an
//! attachment point, and the generalised load of a force applied at a point.

/// Position or velocity of a body: lateral y, vertical z, roll φ, yaw ψ, pitch β
/// (m, rad, or their rates), track frame, at the CG.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Pose {
    pub y: f64,
    pub z: f64,
    pub roll: f64,
    pub yaw: f64,
    pub pitch: f64,
}

impl Pose {
    /// Reads a `y z φ ψ β` block.
    pub fn from_block(b: &[f64]) -> Pose {
        Pose {
            y: b[0],
            z: b[1],
            roll: b[2],
            yaw: b[3],
            pitch: b[4],
        }
    }

    /// Displacement of the point at `r` (from the CG, m) due to the rotation only:
    /// θ × r with θ = (φ, β, ψ), small angles.
    pub fn rotation_of(&self, r: [f64; 3]) -> [f64; 3] {
        [
            self.pitch * r[2] - self.yaw * r[1],
            self.yaw * r[0] - self.roll * r[2],
            self.roll * r[1] - self.pitch * r[0],
        ]
    }

    /// Displacement (or velocity, for a velocity pose) of the point at `r`.
    pub fn point(&self, r: [f64; 3]) -> [f64; 3] {
        let d = self.rotation_of(r);
        [d[0], self.y + d[1], self.z + d[2]]
    }
}

/// Generalised load on a body: force (x, y, z) and moment about the CG (x, y, z).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Load {
    pub force: [f64; 3],
    pub moment: [f64; 3],
}

impl Load {
    /// Adds force `f` applied at `r` (from the CG): moment r × f.
    pub fn apply(&mut self, r: [f64; 3], f: [f64; 3]) {
        for k in 0..3 {
            self.force[k] += f[k];
        }
        self.moment[0] += r[1] * f[2] - r[2] * f[1];
        self.moment[1] += r[2] * f[0] - r[0] * f[2];
        self.moment[2] += r[0] * f[1] - r[1] * f[0];
    }

    /// Adds a vertical preload `fz` at the nominal point `r` displaced by the body's
    /// rotation: keeping the moved lever arm gives the gravitational (pendulum)
    /// stiffness of a body carried on, or carrying, a preloaded spring.
    pub fn apply_preload(&mut self, pose: &Pose, r: [f64; 3], fz: f64) {
        let d = pose.rotation_of(r);
        self.apply([r[0] + d[0], r[1] + d[1], r[2] + d[2]], [0.0, 0.0, fz]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn positive_rotations_follow_the_crate_conventions() {
        // Roll φ > 0 lifts the left side (y > 0).
        let p = Pose {
            roll: 0.01,
            ..Default::default()
        };
        assert!(p.point([0.0, 1.0, 0.0])[2] > 0.0);
        // Yaw ψ > 0 turns the nose (x > 0) to the left.
        let p = Pose {
            yaw: 0.01,
            ..Default::default()
        };
        assert!(p.point([1.0, 0.0, 0.0])[1] > 0.0);
        // Pitch β > 0 lowers the nose.
        let p = Pose {
            pitch: 0.01,
            ..Default::default()
        };
        assert!(p.point([1.0, 0.0, 0.0])[2] < 0.0);
    }

    #[test]
    fn preload_on_a_rolled_body_gives_the_pendulum_moment() {
        // Two springs 1 m either side, 0.5 m below the CG, each carrying P:
        // a roll φ moves both contact points by +0.5 φ laterally → moment 2·P·0.5·φ.
        let pose = Pose {
            roll: 0.01,
            ..Default::default()
        };
        let mut load = Load::default();
        load.apply_preload(&pose, [0.0, 1.0, -0.5], 1000.0);
        load.apply_preload(&pose, [0.0, -1.0, -0.5], 1000.0);
        assert!((load.moment[0] - 2.0 * 1000.0 * 0.5 * 0.01).abs() < 1e-9);
    }
}
