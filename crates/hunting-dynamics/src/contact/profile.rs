//! Wheel and rail profiles: piecewise arcs, lines and polynomials, and the built-in LMA, S1002 and 60E1.
//!
//! A profile is a function `z(u)` of a lateral coordinate `u`. Pieces are
//! stored in millimetres (the unit of every profile definition) and evaluated
//! through [`Profile::eval`], which speaks SI: `u` in m, height in m, slope
//! dimensionless, second derivative in 1/m.
//!
//! Conventions:
//! - [`WheelProfile`]: `u` is the distance from the taping line, positive toward
//!   the field side (flange toward negative `u`, flange back at `u = -70 mm` for
//!   the built-in profiles); `z` is the radius increase over the nominal radius
//!   (positive = larger radius).
//! - [`RailProfile`]: `u` is lateral, positive toward the field side; `z` is
//!   height, positive up. The built-in 60E1 is upright with its origin at the
//!   crown; a profile that is already canted (e.g. the Manchester `.prr`)
//!   records that in [`RailProfile::built_in_cant`].

/// Value, slope and second derivative of a profile at one point (SI).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ProfilePoint {
    /// Height (rail) or radius increase (wheel), m.
    pub z: f64,
    /// dz/du, dimensionless.
    pub slope: f64,
    /// d²z/du², 1/m.
    pub second_derivative: f64,
}

impl ProfilePoint {
    /// Signed curvature of the graph z(u), 1/m: z'' / (1 + z'²)^(3/2) (positive when z is convex from below).
    pub fn graph_curvature(&self) -> f64 {
        self.second_derivative / (1.0 + self.slope * self.slope).powf(1.5)
    }
}

/// One piece of a profile, in millimetres.
#[derive(Debug, Clone, PartialEq)]
pub enum Piece {
    /// Circular arc about (`centre_u`, `centre_z`) of radius `radius`;
    /// `upper` selects z = c + sqrt(R² − (u − cu)²), otherwise z = c − sqrt(...).
    Arc {
        start: f64,
        end: f64,
        centre_u: f64,
        centre_z: f64,
        radius: f64,
        upper: bool,
    },
    /// Straight line through (`start`, `z_start`) with slope `slope`.
    Line {
        start: f64,
        end: f64,
        z_start: f64,
        slope: f64,
    },
    /// Polynomial Σ c_k u^k in the absolute coordinate u (mm).
    Polynomial {
        start: f64,
        end: f64,
        coefficients: Vec<f64>,
    },
    /// Cubic Σ c_k (u − start)^k (a natural-spline segment of a profile file).
    Cubic {
        start: f64,
        end: f64,
        coefficients: [f64; 4],
    },
}

impl Piece {
    fn start(&self) -> f64 {
        match *self {
            Piece::Arc { start, .. }
            | Piece::Line { start, .. }
            | Piece::Polynomial { start, .. }
            | Piece::Cubic { start, .. } => start,
        }
    }

    fn end(&self) -> f64 {
        match *self {
            Piece::Arc { end, .. }
            | Piece::Line { end, .. }
            | Piece::Polynomial { end, .. }
            | Piece::Cubic { end, .. } => end,
        }
    }

    /// Moves the piece up by `dz` mm (nothing when `dz` is 0, so a piece that already meets
    /// its neighbour keeps its bits).
    fn shift(&mut self, dz: f64) {
        if dz == 0.0 {
            return;
        }
        match self {
            Piece::Arc { centre_z, .. } => *centre_z += dz,
            Piece::Line { z_start, .. } => *z_start += dz,
            Piece::Polynomial { coefficients, .. } => coefficients[0] += dz,
            Piece::Cubic { coefficients, .. } => coefficients[0] += dz,
        }
    }

    /// (z, dz/du, d²z/du²) in mm, –, 1/mm at `u` (mm).
    fn eval_mm(&self, u: f64) -> (f64, f64, f64) {
        match self {
            Piece::Arc {
                centre_u,
                centre_z,
                radius,
                upper,
                ..
            } => {
                let d = u - centre_u;
                // Clamp so that a point a rounding error past the vertical tangent stays finite.
                let root = (radius * radius - d * d).max(1e-12).sqrt();
                let sign = if *upper { 1.0 } else { -1.0 };
                let z = centre_z + sign * root;
                let slope = -sign * d / root;
                let second = -sign * radius * radius / (root * root * root);
                (z, slope, second)
            }
            Piece::Line {
                start,
                z_start,
                slope,
                ..
            } => (z_start + slope * (u - start), *slope, 0.0),
            Piece::Polynomial { coefficients, .. } => {
                let (mut z, mut dz, mut d2z) = (0.0, 0.0, 0.0);
                for &c in coefficients.iter().rev() {
                    d2z = d2z * u + 2.0 * dz;
                    dz = dz * u + z;
                    z = z * u + c;
                }
                (z, dz, d2z)
            }
            Piece::Cubic {
                start,
                coefficients: c,
                ..
            } => {
                let t = u - start;
                let z = c[0] + t * (c[1] + t * (c[2] + t * c[3]));
                let dz = c[1] + t * (2.0 * c[2] + 3.0 * t * c[3]);
                let d2z = 2.0 * c[2] + 6.0 * t * c[3];
                (z, dz, d2z)
            }
        }
    }
}

/// A profile: contiguous pieces ordered by lateral coordinate.
#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    name: String,
    pieces: Vec<Piece>,
}

impl Profile {
    /// A profile from contiguous pieces in increasing `u` (mm). The caller guarantees order.
    ///
    /// The pieces are made to meet: each is shifted vertically by its mismatch with its
    /// neighbour, outward from the piece that holds u = 0 (the taping line of a wheel, the
    /// crown of a rail), which keeps its place. Arcs given by rounded published centres do
    /// not meet exactly (LMA: steps up to 0.22 µm, at −38.05 mm; S1002's polynomials 0.12 µm
    /// at −35 mm; 60E1 7 nm), and a step in the profile is a step in the wheel/rail gap: where
    /// two touch candidates lie within it the contact point hops between them and Δr(y) dips
    /// (1.4 µm on LMA / 60E1 1:60, gauge 1440 mm, flange back 1356 mm, at y = −7.44 mm, where
    /// the 22 nm step at LMA's R90 / R450 joint decided the touch).
    pub fn from_pieces(name: impl Into<String>, mut pieces: Vec<Piece>) -> Self {
        debug_assert!(
            pieces
                .windows(2)
                .all(|w| (w[0].end() - w[1].start()).abs() < 1e-6)
        );
        let anchor = pieces
            .iter()
            .position(|p| p.start() <= 0.0 && 0.0 <= p.end())
            .unwrap_or(0);
        for k in anchor + 1..pieces.len() {
            let u = pieces[k].start();
            let step = pieces[k - 1].eval_mm(u).0 - pieces[k].eval_mm(u).0;
            pieces[k].shift(step);
        }
        for k in (0..anchor).rev() {
            let u = pieces[k].end();
            let step = pieces[k + 1].eval_mm(u).0 - pieces[k].eval_mm(u).0;
            pieces[k].shift(step);
        }
        Self {
            name: name.into(),
            pieces,
        }
    }

    /// Name of the profile (for messages and reports).
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The pieces, in mm.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// Lateral extent (u_min, u_max), m.
    pub fn domain(&self) -> (f64, f64) {
        (
            self.pieces[0].start() * 1e-3,
            self.pieces[self.pieces.len() - 1].end() * 1e-3,
        )
    }

    /// Profile value at `u` (m); outside the domain the end piece is extended.
    pub fn eval(&self, u: f64) -> ProfilePoint {
        let u_mm = u * 1e3;
        let piece = self
            .pieces
            .iter()
            .find(|p| u_mm <= p.end())
            .unwrap_or(&self.pieces[self.pieces.len() - 1]);
        let (z, slope, second) = piece.eval_mm(u_mm);
        ProfilePoint {
            z: z * 1e-3,
            slope,
            second_derivative: second * 1e3,
        }
    }
}

/// A wheel profile (coordinates in the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct WheelProfile {
    /// The radius increase z(u) over the nominal radius, u from the taping line (field side positive).
    pub profile: Profile,
    /// Distance from the taping line to the flange back face, m (0.070 for LMA and S1002).
    pub flange_back_offset: f64,
}

/// A rail head profile (coordinates in the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct RailProfile {
    /// Height z(u), u positive toward the field side.
    pub profile: Profile,
    /// Cant already contained in the coordinates, rad (0 for an upright rail;
    /// atan(1/40) for the Manchester `.prr`). The track geometry rotates the
    /// profile by `rail_inclination − built_in_cant`.
    pub built_in_cant: f64,
}

fn arc(start: f64, end: f64, centre_u: f64, centre_z: f64, radius: f64, upper: bool) -> Piece {
    Piece::Arc {
        start,
        end,
        centre_u,
        centre_z,
        radius,
        upper,
    }
}

fn piece_end_value(piece: &Piece) -> f64 {
    piece.eval_mm(piece.end()).0
}

impl WheelProfile {
    /// The LMA wheel (TB/T 449; the seed paper's wheel), from the tangent arcs of
    /// wheel-rail.md §1a (fit of the public `LMA.txt`, 0.1 mm steps, to ~1e-7 mm).
    pub fn lma() -> Self {
        let mut pieces = vec![
            arc(-70.0, -62.307692, -45.0, 6.6192, 25.0, true),
            arc(-62.307692, -52.557372, -54.0, 16.0, 12.0, true),
            arc(-52.557372, -40.265268, -54.3607, 13.0218, 15.0, true),
        ];
        let z = piece_end_value(&pieces[2]);
        pieces.push(Piece::Line {
            start: -40.265268,
            end: -38.053345,
            z_start: z,
            slope: -2.7475,
        });
        pieces.push(arc(-38.053345, -28.4709, -24.8976, 16.8631, 14.0, false));
        pieces.push(arc(-28.4709, -10.75, -5.5, 90.3460, 90.0, false));
        pieces.push(arc(-10.75, 4.253514, 15.5, 449.7330, 450.0, false));
        let z = piece_end_value(&pieces[6]);
        pieces.push(Piece::Line {
            start: 4.253514,
            end: 30.0,
            z_start: z,
            slope: -1.0 / 40.0,
        });
        let z = piece_end_value(&pieces[7]);
        pieces.push(Piece::Line {
            start: 30.0,
            end: 60.0,
            z_start: z,
            slope: -1.0 / 15.0,
        });
        let z = piece_end_value(&pieces[8]);
        pieces.push(Piece::Line {
            start: 60.0,
            end: 65.0,
            z_start: z,
            slope: -1.0,
        });
        Self {
            profile: Profile::from_pieces("LMA", pieces),
            flange_back_offset: 0.070,
        }
    }

    /// The S1002 wheel (EN 13715), analytic form of wheel-rail.md §1b (coefficients after H. Netter, DLR).
    ///
    /// The section polynomials jump by 1.2e-4 mm and 3.7e-5 mm at S = −35 and −26
    /// mm; the pieces are used as defined (the jumps are far below any contact
    /// tolerance and lie on the flange root, which the tread contact never reaches).
    pub fn s1002() -> Self {
        let b = vec![
            0.0,
            -3.358537058e-02,
            1.565681624e-03,
            -2.810427944e-05,
            5.844240864e-08,
            -1.562379023e-08,
            5.309217349e-15,
            -5.957839843e-12,
            2.646656573e-13,
        ];
        let c = vec![
            -4.320221063e+03,
            -1.038384026e+03,
            -1.065501873e+02,
            -6.051367875,
            -2.054332446e-01,
            -4.169739389e-03,
            -4.687195829e-05,
            -2.252755540e-07,
        ];
        let pieces = vec![
            arc(-70.0, -62.764705882, -49.5, 9.519259302, 20.5, true),
            arc(-62.764705882, -49.662510381, -55.0, 16.0, 12.0, true),
            arc(
                -49.662510381,
                -39.764473993,
                -58.558326413,
                8.834924130,
                20.0,
                true,
            ),
            Piece::Line {
                start: -39.764473993,
                end: -38.426669071,
                z_start: -93.576667419 + 2.747477419 * 39.764473993,
                slope: -2.747477419,
            },
            arc(-38.426669071, -35.0, -26.210665, 16.446, 13.0, false),
            Piece::Polynomial {
                start: -35.0,
                end: -26.0,
                coefficients: c,
            },
            Piece::Polynomial {
                start: -26.0,
                end: 32.15796,
                coefficients: b,
            },
            Piece::Line {
                start: 32.15796,
                end: 60.0,
                z_start: 1.364323640 - 0.066666667 * 32.15796,
                slope: -0.066666667,
            },
        ];
        Self {
            profile: Profile::from_pieces("S1002", pieces),
            flange_back_offset: 0.070,
        }
    }
}

impl RailProfile {
    /// The 60E1 (UIC60) head, upright, origin at the crown (EN 13674-1 geometry, wheel-rail.md §2a):
    /// R300 to |u| = 10.228, R80 to 26.0265, R13 to 35.99981, then the 1:20 flank down to 30 mm below the crown.
    pub fn uic60() -> Self {
        let c80 = (7.50053, -80.12790);
        let c13 = (23.01603, -14.94915);
        let flank_end_u = 35.99981 + (30.0 - 14.29996) / 20.0;
        let pieces = vec![
            Piece::Line {
                start: -flank_end_u,
                end: -35.99981,
                z_start: -30.0,
                slope: 20.0,
            },
            arc(-35.99981, -26.0265, -c13.0, c13.1, 13.0, true),
            arc(-26.0265, -10.2280, -c80.0, c80.1, 80.0, true),
            arc(-10.2280, 10.2280, 0.0, -300.0, 300.0, true),
            arc(10.2280, 26.0265, c80.0, c80.1, 80.0, true),
            arc(26.0265, 35.99981, c13.0, c13.1, 13.0, true),
            Piece::Line {
                start: 35.99981,
                end: flank_end_u,
                z_start: -14.29996,
                slope: -20.0,
            },
        ];
        Self {
            profile: Profile::from_pieces("60E1", pieces),
            built_in_cant: 0.0,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Spot values of the LMA coordinate file (wheel-rail.md §1a), mm. The arc fit
    /// reproduces the file to ~1e-7 mm; the centres are given to 1e-4 mm, which
    /// bounds the agreement to about 1e-4 mm (2e-4 held). Toward the flange the pieces
    /// are shifted onto each other (`Profile::from_pieces`) by the steps the rounded
    /// centres leave at the joints between u and the taping line, measured before the
    /// shift: 2.2e-5 mm at −10.75, 2.4e-5 at −28.47, 2.24e-4 at −38.05, 3.7e-5 at −52.56,
    /// 3.2e-5 at −62.31 mm; so a spot at u is held to 2e-4 mm plus those steps (rounded up).
    #[test]
    fn lma_matches_spot_values() {
        let w = WheelProfile::lma();
        for (u, z, steps) in [
            (-54.0, 28.0, 3.1e-4),
            (-40.0, 17.423243, 2.8e-4),
            (-30.0, 3.8260335, 5e-5),
            (-10.0, 0.45605727, 0.0),
            (10.0, -0.2701267, 0.0),
            (30.0, -0.7701267, 0.0),
        ] {
            let got = w.profile.eval(u * 1e-3).z * 1e3;
            assert!(
                (got - z).abs() < 2e-4 + steps,
                "LMA z({u}) = {got}, reference {z}"
            );
        }
        // z(0) = 0 by definition, to the 1e-4 mm precision of the printed centres.
        assert!(w.profile.eval(0.0).z.abs() < 1e-7);
    }

    /// The LMA pieces are tangent at every joint (wheel-rail.md §1a): slopes agree to the 1e-4 mm precision of the centres.
    #[test]
    fn lma_is_continuous_and_tangent() {
        let w = WheelProfile::lma();
        for p in w.profile.pieces().windows(2) {
            let u = p[0].end();
            let (z0, s0, _) = p[0].eval_mm(u);
            let (z1, s1, _) = p[1].eval_mm(u);
            assert!((z0 - z1).abs() < 1e-3, "jump {} at {u}", z1 - z0);
            if u < 30.0 {
                assert!((s0 - s1).abs() < 2e-3, "kink {} at {u}", s1 - s0);
            }
        }
    }

    /// Every built-in profile is continuous at every joint to rounding: `from_pieces` shifts
    /// the pieces onto each other (before: LMA 2.2e-4 mm at −38.05 mm, S1002 1.2e-4 mm at
    /// −35 mm, 60E1 7e-6 mm). Tolerance 1e-9 mm: the sums of mm values below 100 round at
    /// ≈ 1e-14 mm, so this holds the shift, not the printed centres (1e-4 mm).
    #[test]
    fn built_in_profiles_meet_at_every_joint() {
        for profile in [
            WheelProfile::lma().profile,
            WheelProfile::s1002().profile,
            RailProfile::uic60().profile,
        ] {
            for p in profile.pieces().windows(2) {
                let u = p[0].end();
                let step = p[1].eval_mm(u).0 - p[0].eval_mm(u).0;
                assert!(
                    step.abs() < 1e-9,
                    "{}: step {step} mm at {u} mm",
                    profile.name()
                );
            }
        }
        // The shift starts from the piece holding u = 0, which keeps its place (the taping
        // line's z = 0 is held by `lma_matches_spot_values` and `s1002_flange_tip_and_taping_line`).
    }

    #[test]
    fn s1002_flange_tip_and_taping_line() {
        let w = WheelProfile::s1002();
        // The flange tip at 28 mm (EN 13715's polynomials, 1e-6 mm), moved by the steps the
        // standard's printed coefficients leave at the joints between it and the taping
        // line, which `Profile::from_pieces` closes: 1.18e-4 mm at −35 mm, 3.7e-5 at −26 mm
        // (measured before the shift; the others are below 1e-7 mm).
        assert!((w.profile.eval(-0.055).z * 1e3 - 28.0).abs() < 1e-6 + 1.6e-4);
        assert!(w.profile.eval(0.0).z.abs() < 1e-12);
        // Section A at S = 40: AA − BA·40, shifted by the 3.0e-10 mm step the printed
        // coefficients leave at the joint at 32.158 mm (measured before the shift).
        assert!(
            (w.profile.eval(0.040).z * 1e3 - (1.364323640 - 0.066666667 * 40.0)).abs()
                < 1e-12 + 3.1e-10
        );
    }

    /// The 60E1 arcs meet at the end points listed in wheel-rail.md §2a (to their 1e-5 mm print precision, ×10).
    #[test]
    fn uic60_end_points() {
        let r = RailProfile::uic60();
        for (u, z) in [
            (10.2280, -0.17440),
            (26.0265, -2.30252),
            (35.99981, -14.29996),
            (0.0, 0.0),
        ] {
            for s in [1.0, -1.0] {
                let got = r.profile.eval(s * u * 1e-3).z * 1e3;
                assert!(
                    (got - z).abs() < 1e-4,
                    "60E1 z({}) = {got}, reference {z}",
                    s * u
                );
            }
        }
    }
}
