//! The RSGEO contact table of DYTSI (one wheel's contact quantities against the wheelset's
//! lateral displacement) and its cubic-spline interpolant.
//!
//! Format, as DYTSI's `RSGEOTableReader.cpp` reads it: a line starting with `#` opens a
//! table; the next line is the header (13 quoted column names); then one row per lateral
//! displacement, whitespace-separated, until the next `#` line or the end. Columns (DYTSI's
//! `RSGEOTable::rsgeo_values`): lateral displacement y (m), normal force N (N), contact
//! angle δ (rad), Hertz semi-axes a and b (m), lateral contact position (m, `Kwy`),
//! rolling radius (m, `Kwz`), Kalker coefficients c11 c22 c23 (-), a vertical contact
//! position (m, `Krz`, unused by the model), penetration q (m, `qN`), and a last column
//! (`Kry`) that the model overwrites. Values are those of the *left* wheel at displacement
//! y; the right wheel at y reads the row at −y (DYTSI `WheelSetComponent::find_rsgeodata`).
//!
//! DYTSI interpolates every column with GSL's natural cubic spline (`Interp="cspline"`,
//! `gsl_interp_cspline`); [`natural_spline`] is the same spline (Burden & Faires, Alg. 3.4).
//! DYTSI reads several tables (one per contact point) from one file; the Cooperrider input
//! has one, and so do we: a second table is an error here.

use std::path::{Path, PathBuf};

use crate::contact::spline::{natural_spline, non_finite_interval};
use crate::error::DynamicsError;

/// Column names, in file order, as errors name them.
pub const COLUMNS: [&str; 13] = [
    "lateral_displacement",
    "normal_force",
    "contact_angle",
    "semi_axis_a",
    "semi_axis_b",
    "contact_position",
    "rolling_radius",
    "c11",
    "c22",
    "c23",
    "vertical_position",
    "penetration",
    "rail_contact_position",
];

/// Interpolated columns (file index) in the order of [`RsgeoPoint`]'s fields.
const USED: [usize; 10] = [1, 2, 3, 4, 5, 6, 7, 8, 9, 11];

/// One wheel's contact quantities at a lateral displacement, from the table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RsgeoPoint {
    /// Normal force of the table (static load at this displacement), N.
    pub normal_force: f64,
    /// Contact angle δ, rad.
    pub contact_angle: f64,
    /// Hertz semi-axis a (longitudinal), m.
    pub semi_axis_a: f64,
    /// Hertz semi-axis b (lateral), m.
    pub semi_axis_b: f64,
    /// Lateral position of the contact point from the wheelset centre, m (DYTSI `Kwy`).
    pub contact_position: f64,
    /// Rolling radius, m (DYTSI `Kwz`).
    pub rolling_radius: f64,
    /// Kalker coefficient c11, -.
    pub c11: f64,
    /// Kalker coefficient c22, -.
    pub c22: f64,
    /// Kalker coefficient c23, -.
    pub c23: f64,
    /// Penetration at the table's normal force, m (DYTSI `qN`).
    pub penetration: f64,
}

/// The RSGEO table with a natural cubic spline through every used column.
#[derive(Debug, Clone)]
pub struct RsgeoTable {
    path: PathBuf,
    y: Vec<f64>,
    /// Per used column, per interval: `[c0, c1, c2, c3]` in t = y − y[i].
    splines: Vec<Vec<[f64; 4]>>,
    max_displacement: f64,
}

impl RsgeoTable {
    /// Reads and checks the table at `path`: 13 finite numbers a row, y strictly
    /// increasing, at least four rows, positive semi-axes, radius and penetration, a
    /// non-negative normal force, y = 0 inside the range, and a finite spline through every
    /// column (no value or step so large that it overflows).
    pub fn from_file(path: &Path) -> Result<RsgeoTable, DynamicsError> {
        let text = std::fs::read_to_string(path).map_err(|source| DynamicsError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses table text; `path` names the source in errors.
    pub fn parse(text: &str, path: &Path) -> Result<RsgeoTable, DynamicsError> {
        let line_error = |line: usize, field: &str, expected: String| DynamicsError::RsgeoLine {
            path: path.to_path_buf(),
            line,
            field: field.to_string(),
            expected,
        };
        let mut rows: Vec<[f64; 13]> = Vec::new();
        // The file line of each row.
        let mut row_lines: Vec<usize> = Vec::new();
        let mut tables = 0;
        let mut header_pending = false;
        for (index, line) in text.lines().enumerate() {
            let number = index + 1;
            let trimmed = line.trim();
            if trimmed.starts_with('#') {
                tables += 1;
                if tables > 1 {
                    return Err(line_error(
                        number,
                        "#",
                        "one table (one contact point): a second table is not supported"
                            .to_string(),
                    ));
                }
                header_pending = true;
                continue;
            }
            if trimmed.is_empty() {
                continue;
            }
            if tables == 0 {
                return Err(line_error(
                    number,
                    "#",
                    "a line starting with `#` before the table".to_string(),
                ));
            }
            if header_pending {
                let count = trimmed.split_whitespace().count();
                if count != COLUMNS.len() {
                    return Err(line_error(
                        number,
                        "header",
                        format!("{} column names, found {count}", COLUMNS.len()),
                    ));
                }
                header_pending = false;
                continue;
            }
            let fields: Vec<&str> = trimmed.split_whitespace().collect();
            if fields.len() != COLUMNS.len() {
                return Err(line_error(
                    number,
                    "row",
                    format!("{} columns, found {}", COLUMNS.len(), fields.len()),
                ));
            }
            let mut row = [0.0; 13];
            for (j, (field, text)) in COLUMNS.iter().zip(&fields).enumerate() {
                let value: f64 = text
                    .parse()
                    .map_err(|_| line_error(number, field, format!("a number, found `{text}`")))?;
                if !value.is_finite() {
                    return Err(line_error(
                        number,
                        field,
                        format!("a finite number, found {value}"),
                    ));
                }
                row[j] = value;
            }
            let positive = [3, 4, 6];
            for j in positive {
                if row[j] <= 0.0 {
                    return Err(line_error(
                        number,
                        COLUMNS[j],
                        format!("a positive value, found {}", row[j]),
                    ));
                }
            }
            if row[1] < 0.0 {
                return Err(line_error(
                    number,
                    COLUMNS[1],
                    format!("a non-negative force, found {}", row[1]),
                ));
            }
            if row[1] > MIN_NORMAL_FORCE && row[11] <= 0.0 {
                return Err(line_error(
                    number,
                    COLUMNS[11],
                    format!(
                        "a positive penetration where the normal force is {}",
                        row[1]
                    ),
                ));
            }
            if let Some(last) = rows.last()
                && row[0] <= last[0]
            {
                return Err(line_error(
                    number,
                    COLUMNS[0],
                    format!(
                        "a value above the previous row's {} (increasing), found {}",
                        last[0], row[0]
                    ),
                ));
            }
            rows.push(row);
            row_lines.push(number);
        }
        if tables == 0 {
            return Err(DynamicsError::RsgeoFormat {
                path: path.to_path_buf(),
                expected: "a table opened by a line starting with `#`".to_string(),
            });
        }
        if rows.len() < 4 {
            return Err(DynamicsError::RsgeoFormat {
                path: path.to_path_buf(),
                expected: format!("at least 4 rows, found {}", rows.len()),
            });
        }
        let (first, last) = (rows[0][0], rows[rows.len() - 1][0]);
        if !(first < 0.0 && last > 0.0) {
            return Err(DynamicsError::RsgeoFormat {
                path: path.to_path_buf(),
                expected: format!(
                    "lateral displacements on both sides of zero, found {first} … {last} m"
                ),
            });
        }
        // DYTSI: MAX_DISPL = |first displacement|; beyond it the wheelset has derailed.
        let max_displacement = first.abs().min(last);
        let y: Vec<f64> = rows.iter().map(|r| r[0]).collect();
        let mut splines = Vec::with_capacity(USED.len());
        for &j in &USED {
            let column: Vec<f64> = rows.iter().map(|r| r[j]).collect();
            let spline = natural_spline(&y, &column);
            if let Some(i) = non_finite_interval(&y, &column, &spline) {
                return Err(line_error(
                    row_lines[i + 1],
                    COLUMNS[j],
                    format!(
                        "values whose spline is finite: from y = {} to {} m it goes from {} to \
                         {}, too large or too steep",
                        y[i],
                        y[i + 1],
                        column[i],
                        column[i + 1]
                    ),
                ));
            }
            splines.push(spline);
        }
        Ok(RsgeoTable {
            path: path.to_path_buf(),
            y,
            splines,
            max_displacement,
        })
    }

    /// The file the table came from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Largest |y| the table covers for both wheels, m (DYTSI's derailment limit `MAX_DISPL`).
    pub fn max_displacement(&self) -> f64 {
        self.max_displacement
    }

    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.y.len()
    }

    /// The interpolated quantities at lateral displacement `y` (m), or `None` outside the
    /// table (GSL's `gsl_interp_eval` refuses extrapolation too).
    pub fn at(&self, y: f64) -> Option<RsgeoPoint> {
        let n = self.y.len();
        if !(y >= self.y[0] && y <= self.y[n - 1]) {
            return None;
        }
        let i = self.y.partition_point(|&v| v <= y).clamp(1, n - 1) - 1;
        let t = y - self.y[i];
        let v = |k: usize| {
            let [c0, c1, c2, c3] = self.splines[k][i];
            c0 + t * (c1 + t * (c2 + t * c3))
        };
        Some(RsgeoPoint {
            normal_force: v(0),
            contact_angle: v(1),
            semi_axis_a: v(2),
            semi_axis_b: v(3),
            contact_position: v(4),
            rolling_radius: v(5),
            c11: v(6),
            c22: v(7),
            c23: v(8),
            penetration: v(9),
        })
    }
}

/// Normal force below which DYTSI treats a table row as "no contact", N
/// (`MIN_RSGEO_NORMAL` in `WheelSetComponent.cpp`).
pub const MIN_NORMAL_FORCE: f64 = 1.0;

#[cfg(test)]
mod tests {
    use super::*;

    fn table(rows: &[&str]) -> String {
        let mut s = String::from(
            "#\n\"a\" \"b\" \"c\" \"d\" \"e\" \"f\" \"g\" \"h\" \"i\" \"j\" \"k\" \"l\" \"m\"\n",
        );
        for r in rows {
            s.push_str(r);
            s.push('\n');
        }
        s
    }

    fn row(y: f64) -> String {
        format!("{y:e} 66000 0.02 6e-3 6e-3 0.756 0.425 4.1 3.5 1.3 -5e-5 7e-5 0")
    }

    #[test]
    fn a_linear_column_is_interpolated_exactly_and_knots_are_hit() {
        // The rolling radius rises linearly, r = 0.425 + 0.1 y: a natural cubic spline
        // through linear data is that line (its second derivatives, all zero, satisfy the
        // spline's equations and the natural end conditions), so it is exact between the
        // knots and at them, to rounding. The other columns are constants.
        let radius = |y: f64| 0.425 + 0.1 * y;
        let knots: Vec<f64> = (-5..=5).map(|i| f64::from(i) * 1e-3).collect();
        let rows: Vec<String> = knots
            .iter()
            .map(|&y| {
                format!(
                    "{y:e} 66000 0.02 6e-3 6e-3 0.756 {:e} 4.1 3.5 1.3 -5e-5 7e-5 0",
                    radius(y)
                )
            })
            .collect();
        let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
        let t = RsgeoTable::parse(&table(&refs), Path::new("t.dat")).unwrap();
        for &y in knots.iter().chain(&[1.234e-3, -4.321e-3]) {
            let p = t.at(y).unwrap();
            assert!(
                (p.rolling_radius - radius(y)).abs() < 1e-15,
                "at {y}: {p:?}"
            );
            assert!((p.semi_axis_a - 6e-3).abs() < 1e-18, "at {y}: {p:?}");
        }
        assert!(t.at(6e-3).is_none());
        assert_eq!(t.max_displacement(), 5e-3);
    }

    /// Found by the fuzz tests (tests/it/fuzz.rs): a normal force of 1e308 in one row was
    /// accepted, and its spline gave NaN at the table's ends.
    #[test]
    fn an_overflowing_column_is_refused_with_its_row() {
        let mut rows: Vec<String> = (-3..=3).map(|i| row(f64::from(i) * 1e-3)).collect();
        rows[2] = rows[2].replace("66000", "1e308");
        let refs: Vec<&str> = rows.iter().map(String::as_str).collect();
        let shown = RsgeoTable::parse(&table(&refs), Path::new("t.dat"))
            .unwrap_err()
            .to_string();
        // Header on lines 1-2, the edited row on line 5: the first interval that overflows
        // ends there.
        assert!(
            shown.contains("t.dat:5: field `normal_force`") && shown.contains("finite"),
            "{shown}"
        );
    }
}
