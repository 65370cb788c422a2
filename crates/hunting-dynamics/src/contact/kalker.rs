//! Kalker's linear creep coefficients C11, C22, C23, C33 (Kalker 1990, Table E.3) and his ν-interpolation.

// Kalker's numbers, not approximations of π (3.14 is C22 at a/b = 0.5, ν = 0.5 and at 0.6, ν = 0.25).
#[allow(clippy::approx_constant)]
/// Rows of Kalker's table: a/b = 0.1 … 1.0, then b/a = 0.9 … 0.1 (a along the rolling direction).
/// Each entry holds C11, C22, C23, C33 for ν = 0, 0.25, 0.5 (wheel-rail.md §4; C23 at b/a = 0.9, ν = 0.25 is Kalker's 1.59).
const TABLE: [[[f64; 3]; 4]; 19] = [
    [
        [2.51, 3.31, 4.85],
        [2.51, 2.52, 2.53],
        [0.334, 0.473, 0.731],
        [6.42, 8.28, 11.7],
    ],
    [
        [2.59, 3.37, 4.81],
        [2.59, 2.63, 2.66],
        [0.483, 0.603, 0.809],
        [3.46, 4.27, 5.66],
    ],
    [
        [2.68, 3.44, 4.80],
        [2.68, 2.75, 2.81],
        [0.607, 0.715, 0.889],
        [2.49, 2.96, 3.72],
    ],
    [
        [2.78, 3.53, 4.82],
        [2.78, 2.88, 2.98],
        [0.720, 0.823, 0.977],
        [2.02, 2.32, 2.77],
    ],
    [
        [2.88, 3.62, 4.83],
        [2.88, 3.01, 3.14],
        [0.827, 0.929, 1.07],
        [1.74, 1.93, 2.22],
    ],
    [
        [2.98, 3.72, 4.91],
        [2.98, 3.14, 3.31],
        [0.930, 1.03, 1.18],
        [1.56, 1.68, 1.86],
    ],
    [
        [3.09, 3.81, 4.97],
        [3.09, 3.28, 3.48],
        [1.03, 1.14, 1.29],
        [1.43, 1.50, 1.60],
    ],
    [
        [3.19, 3.91, 5.05],
        [3.19, 3.41, 3.65],
        [1.13, 1.25, 1.40],
        [1.34, 1.37, 1.42],
    ],
    [
        [3.29, 4.01, 5.12],
        [3.29, 3.54, 3.82],
        [1.23, 1.36, 1.51],
        [1.27, 1.27, 1.27],
    ],
    [
        [3.40, 4.12, 5.20],
        [3.40, 3.67, 3.98],
        [1.33, 1.47, 1.63],
        [1.21, 1.19, 1.16],
    ],
    [
        [3.51, 4.22, 5.30],
        [3.51, 3.81, 4.16],
        [1.44, 1.59, 1.77],
        [1.16, 1.11, 1.06],
    ],
    [
        [3.65, 4.36, 5.42],
        [3.65, 3.99, 4.39],
        [1.58, 1.75, 1.94],
        [1.10, 1.04, 0.954],
    ],
    [
        [3.82, 4.54, 5.58],
        [3.82, 4.21, 4.67],
        [1.76, 1.95, 2.18],
        [1.05, 0.965, 0.852],
    ],
    [
        [4.06, 4.78, 5.80],
        [4.06, 4.50, 5.04],
        [2.01, 2.23, 2.50],
        [1.01, 0.892, 0.751],
    ],
    [
        [4.37, 5.10, 6.11],
        [4.37, 4.90, 5.56],
        [2.35, 2.62, 2.96],
        [0.958, 0.819, 0.650],
    ],
    [
        [4.84, 5.57, 6.57],
        [4.84, 5.48, 6.31],
        [2.88, 3.24, 3.70],
        [0.912, 0.747, 0.549],
    ],
    [
        [5.57, 6.34, 7.34],
        [5.57, 6.40, 7.51],
        [3.79, 4.32, 5.01],
        [0.868, 0.674, 0.446],
    ],
    [
        [6.96, 7.78, 8.82],
        [6.96, 8.14, 9.79],
        [5.72, 6.63, 7.89],
        [0.828, 0.601, 0.341],
    ],
    [
        [10.7, 11.7, 12.9],
        [10.7, 12.8, 16.0],
        [12.2, 14.6, 18.0],
        [0.795, 0.526, 0.228],
    ],
];

/// Kalker's linear creep coefficients at one ellipse shape, dimensionless.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct KalkerCoefficients {
    pub c11: f64,
    pub c22: f64,
    pub c23: f64,
    pub c33: f64,
}

/// Kalker's ν-interpolation (Kalker 1990; wheel-rail.md §4):
/// 1/C = (ν−¼)(ν−½)·8/C₀ − (ν−½)ν·16/C_¼ + ν(ν−¼)·8/C_½.
pub fn interpolate_poisson(c: [f64; 3], nu: f64) -> f64 {
    let inv = (nu - 0.25) * (nu - 0.5) * 8.0 / c[0] - (nu - 0.5) * nu * 16.0 / c[1]
        + nu * (nu - 0.25) * 8.0 / c[2];
    1.0 / inv
}

/// The table at one Poisson ratio, looked up by the ellipse shape without transcendental functions.
#[derive(Debug, Clone, PartialEq)]
pub struct KalkerTable {
    rows: [KalkerCoefficients; 19],
    poisson_ratio: f64,
}

impl KalkerTable {
    /// Kalker's table at Poisson ratio `nu` (0 ≤ ν ≤ 0.5).
    pub fn new(nu: f64) -> Self {
        let mut rows = [KalkerCoefficients::default(); 19];
        for (row, entry) in rows.iter_mut().zip(TABLE.iter()) {
            *row = KalkerCoefficients {
                c11: interpolate_poisson(entry[0], nu),
                c22: interpolate_poisson(entry[1], nu),
                c23: interpolate_poisson(entry[2], nu),
                c33: interpolate_poisson(entry[3], nu),
            };
        }
        Self {
            rows,
            poisson_ratio: nu,
        }
    }

    /// Poisson ratio of the table.
    pub fn poisson_ratio(&self) -> f64 {
        self.poisson_ratio
    }

    /// Coefficients for semi-axes `a` (rolling direction) and `b` (lateral), by linear
    /// interpolation in a/b (a ≤ b) or b/a (a > b) between Kalker's rows, as his table is
    /// meant to be read. Shapes beyond 1:10 take the end row (estimate: such ellipses
    /// occur only at the flange root, where the linear theory is itself crude).
    #[inline]
    pub fn at(&self, a: f64, b: f64) -> KalkerCoefficients {
        // Row coordinate x: a/b = 0.1 → 0, a/b = 1 → 9, b/a = 0.1 → 18.
        let x = if a <= b {
            10.0 * a / b - 1.0
        } else {
            19.0 - 10.0 * b / a
        };
        let x = x.clamp(0.0, 18.0);
        // The row below x (the last interval for x = 18), by floor and a conversion of a
        // whole number in 0..=17, which runs as vector arithmetic in the creep law's batch.
        let below = x.floor().min(17.0);
        let i = below as i64 as usize;
        let t = x - below;
        let (p, q) = (&self.rows[i], &self.rows[i + 1]);
        KalkerCoefficients {
            c11: p.c11 + t * (q.c11 - p.c11),
            c22: p.c22 + t * (q.c22 - p.c22),
            c23: p.c23 + t * (q.c23 - p.c23),
            c33: p.c33 + t * (q.c33 - p.c33),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The ν = 0.3 column of wheel-rail.md §4 (derived there by the same interpolation; printed to 3–4 digits).
    #[test]
    fn poisson_interpolation_reproduces_the_nu_03_column() {
        let expected: [[f64; 4]; 19] = [
            [3.535, 2.522, 0.512, 8.792],
            [3.585, 2.637, 0.635, 4.486],
            [3.647, 2.763, 0.743, 3.082],
            [3.730, 2.900, 0.849, 2.395],
            [3.813, 3.036, 0.953, 1.978],
            [3.911, 3.173, 1.055, 1.710],
            [3.996, 3.319, 1.166, 1.517],
            [4.095, 3.456, 1.277, 1.378],
            [4.192, 3.593, 1.388, 1.270],
            [4.300, 3.729, 1.500, 1.185],
            [4.399, 3.876, 1.623, 1.100],
            [4.537, 4.065, 1.786, 1.024],
            [4.717, 4.296, 1.992, 0.944],
            [4.955, 4.599, 2.280, 0.864],
            [5.275, 5.020, 2.682, 0.785],
            [5.744, 5.628, 3.323, 0.706],
            [6.519, 6.596, 4.443, 0.625],
            [7.968, 8.425, 6.848, 0.540],
            [11.92, 13.33, 15.18, 0.444],
        ];
        let table = KalkerTable::new(0.3);
        for (row, want) in table.rows.iter().zip(expected.iter()) {
            let got = [row.c11, row.c22, row.c23, row.c33];
            for k in 0..4 {
                // Half a unit of the last printed digit (4 significant digits → 5e-4 relative, with margin).
                assert!((got[k] / want[k] - 1.0).abs() < 8e-4, "{got:?} vs {want:?}");
            }
        }
    }

    /// At the tabulated ν the interpolation returns the table entries; lookup at a node returns the row.
    #[test]
    fn nodes_are_reproduced() {
        assert!((interpolate_poisson([2.88, 3.62, 4.83], 0.25) - 3.62).abs() < 1e-12);
        assert!((interpolate_poisson([2.88, 3.62, 4.83], 0.0) - 2.88).abs() < 1e-12);
        let t = KalkerTable::new(0.25);
        let c = t.at(0.5, 1.0);
        assert!(
            (c.c11 - 3.62).abs() < 1e-12
                && (c.c22 - 3.01).abs() < 1e-12
                && (c.c23 - 0.929).abs() < 1e-12
                && (c.c33 - 1.93).abs() < 1e-12
        );
        let c = t.at(1.0, 0.5);
        assert!((c.c11 - 5.10).abs() < 1e-12 && (c.c33 - 0.819).abs() < 1e-12);
        // Midway between a/b = 0.5 and 0.6.
        let c = t.at(0.55, 1.0);
        assert!((c.c11 - 3.67).abs() < 1e-12);
    }
}
