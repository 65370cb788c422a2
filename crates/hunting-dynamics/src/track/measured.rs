//! Measured track irregularities from a text file.
//!
//! Format: one sample per line, columns separated by whitespace or commas; `#` starts a
//! comment. The first column is the distance along the track in m, increasing in equal steps
//! (within 1 % of the first step); the other four are in mm, either
//! - the four quantities (the default): `distance_m alignment_mm vertical_mm cross_level_mm
//!   gauge_mm`, or
//! - the two rails, when a header line names them: `distance_m left_lateral_mm
//!   right_lateral_mm left_vertical_mm right_vertical_mm` (converted by the composition of
//!   the `track` module docs).
//!
//! A header line (its first field not a number) may name the columns in either form.
//! Errors name the file, the line and the column.

use std::path::Path;

use super::TrackIrregularity;
use crate::DynamicsError;

/// The header of the two-rail form.
const RAILS_HEADER: [&str; 5] = [
    "distance_m",
    "left_lateral_mm",
    "right_lateral_mm",
    "left_vertical_mm",
    "right_vertical_mm",
];
/// The header of the four-quantity form.
const QUANTITIES_HEADER: [&str; 5] = [
    "distance_m",
    "alignment_mm",
    "vertical_mm",
    "cross_level_mm",
    "gauge_mm",
];

impl TrackIrregularity {
    /// Reads a measured irregularity file (module docs).
    pub fn from_file(path: &Path) -> Result<TrackIrregularity, DynamicsError> {
        let text = std::fs::read_to_string(path).map_err(|source| DynamicsError::Io {
            path: path.to_path_buf(),
            source,
        })?;
        Self::parse(&text, path)
    }

    /// Parses the text of a measured file; `path` names it in errors.
    pub fn parse(text: &str, path: &Path) -> Result<TrackIrregularity, DynamicsError> {
        let line_error = |line: usize, column: usize, expected: String| DynamicsError::TrackLine {
            path: path.to_path_buf(),
            line,
            column,
            expected,
        };
        let mut rails = false;
        let mut distance = Vec::new();
        let mut values: [Vec<f64>; 4] = Default::default();
        let mut lines_of_samples = Vec::new();
        for (index, raw) in text.lines().enumerate() {
            let line = index + 1;
            let content = raw.split('#').next().unwrap_or("").trim();
            if content.is_empty() {
                continue;
            }
            let fields: Vec<&str> = content
                .split(|c: char| c.is_whitespace() || c == ',')
                .filter(|f| !f.is_empty())
                .collect();
            if distance.is_empty() && fields[0].parse::<f64>().is_err() {
                // A header line.
                let names: Vec<String> = fields.iter().map(|f| f.to_lowercase()).collect();
                if names == RAILS_HEADER {
                    rails = true;
                } else if names == QUANTITIES_HEADER {
                    rails = false;
                } else {
                    return Err(line_error(
                        line,
                        1,
                        format!(
                            "a header `{}` or `{}`, or a number",
                            QUANTITIES_HEADER.join(" "),
                            RAILS_HEADER.join(" ")
                        ),
                    ));
                }
                continue;
            }
            if fields.len() != 5 {
                return Err(line_error(
                    line,
                    fields.len().min(5) + 1,
                    format!(
                        "5 columns (distance in m and four values in mm), found {}",
                        fields.len()
                    ),
                ));
            }
            let mut row = [0.0; 5];
            for (column, field) in fields.iter().enumerate() {
                let v: f64 = field.parse().map_err(|_| {
                    line_error(line, column + 1, format!("a number, found `{field}`"))
                })?;
                if !v.is_finite() {
                    return Err(line_error(
                        line,
                        column + 1,
                        format!("a finite number, found `{field}`"),
                    ));
                }
                row[column] = v;
            }
            distance.push(row[0]);
            lines_of_samples.push(line);
            let mm = [row[1] * 1e-3, row[2] * 1e-3, row[3] * 1e-3, row[4] * 1e-3];
            let q = if rails {
                // y_L, y_R, z_L, z_R → a, v, c, g.
                let [yl, yr, zl, zr] = mm;
                [0.5 * (yl + yr), 0.5 * (zl + zr), zl - zr, yl - yr]
            } else {
                mm
            };
            for k in 0..4 {
                values[k].push(q[k]);
            }
        }
        if distance.len() < 2 {
            return Err(DynamicsError::TrackFormat {
                path: path.to_path_buf(),
                expected: format!("at least 2 samples, found {}", distance.len()),
            });
        }
        let dx = distance[1] - distance[0];
        if dx.is_nan() || dx <= 0.0 {
            return Err(line_error(
                lines_of_samples[1],
                1,
                format!(
                    "a distance above the previous one ({} m), found {} m",
                    distance[0], distance[1]
                ),
            ));
        }
        for k in 1..distance.len() {
            let step = distance[k] - distance[k - 1];
            if (step - dx).abs() > 0.01 * dx {
                return Err(line_error(
                    lines_of_samples[k],
                    1,
                    format!(
                        "equal distance steps of {dx} m (within 1 %), found a step of {step} m"
                    ),
                ));
            }
        }
        Ok(TrackIrregularity {
            dx,
            values,
            source: format!("measured, {}", path.display()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<TrackIrregularity, DynamicsError> {
        TrackIrregularity::parse(text, Path::new("track.txt"))
    }

    #[test]
    fn reads_both_forms_and_they_agree() {
        // a = 1, v = 2, c = 0.5, g = 0.2 mm ⇔ y_L = 1.1, y_R = 0.9, z_L = 2.25, z_R = 1.75 mm.
        let q = parse("# measured\n0 1 2 0.5 0.2\n0.5, 1, 2, 0.5, 0.2\n").unwrap();
        let r = parse(
            "distance_m left_lateral_mm right_lateral_mm left_vertical_mm right_vertical_mm\n\
             0 1.1 0.9 2.25 1.75\n0.5 1.1 0.9 2.25 1.75\n",
        )
        .unwrap();
        assert_eq!(q.dx, 0.5);
        for k in 0..4 {
            for (a, b) in q.values[k].iter().zip(&r.values[k]) {
                assert!((a - b).abs() < 1e-15, "component {k}: {a} vs {b}");
            }
        }
    }

    #[test]
    fn errors_name_the_line_and_column() {
        let e = parse("0 1 2 3 4\n0.5 1 x 3 4\n").unwrap_err().to_string();
        assert_eq!(e, "track.txt:2: column 3: a number, found `x`");
        let e = parse("0 1 2 3 4\n0.5 1 2 3\n").unwrap_err().to_string();
        assert!(e.starts_with("track.txt:2: column 5: 5 columns"), "{e}");
        let e = parse("0 1 2 3 4\n0.5 1 2 3 4\n1.5 1 2 3 4\n")
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("track.txt:3: column 1: equal distance steps"),
            "{e}"
        );
        let e = parse("km y\n").unwrap_err().to_string();
        assert!(e.starts_with("track.txt:1: column 1: a header"), "{e}");
        let e = parse("0 1 2 3 NaN\n").unwrap_err().to_string();
        assert!(e.contains("column 5: a finite number"), "{e}");
    }
}
