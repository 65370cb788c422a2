//! Profile file loaders: two-column text and SIMPACK `.prw` / `.prr`, with errors naming the file and line.
//!
//! Two-column text: one point per line, `lateral height` in mm, separated by
//! spaces, tabs, commas or semicolons; `#`, `%` and `!` start comments. The
//! coordinates follow [`WheelProfile`] / [`RailProfile`] (wheel: lateral from
//! the taping line positive toward the field side, radius increase positive;
//! rail: lateral positive toward the field side, height positive up).
//!
//! SIMPACK (`.prw` wheel, `.prr` rail): the points between `point.begin` and
//! `point.end`, in the file's length unit (`units.len.f`, l[user]/l[m], default
//! 1000 = mm). SIMPACK's z points down and a wheel's y points toward the flange,
//! so a wheel is read as u = −y, z = z and a rail as u = y, z = −z.
//! This convention reproduces the analytic S1002 from `MBench_S1002_v3.prw`.

use std::path::Path;

use super::profile::{Piece, Profile, RailProfile, WheelProfile};
use super::spline::{natural_spline, non_finite_interval};
use crate::DynamicsError;

/// Fewest points accepted for a profile: a spline needs a few, and any real profile has hundreds.
const MIN_POINTS: usize = 4;

/// A point of a profile file, with the file line it came from (1-based).
#[derive(Debug, Clone, Copy)]
struct FilePoint {
    line: usize,
    u: f64,
    z: f64,
}

fn read(path: &Path) -> Result<String, DynamicsError> {
    std::fs::read_to_string(path).map_err(|source| DynamicsError::ProfileRead {
        path: path.to_path_buf(),
        source,
    })
}

fn parse_number(path: &Path, line: usize, field: &str, token: &str) -> Result<f64, DynamicsError> {
    let value: f64 = token.parse().map_err(|_| DynamicsError::ProfileLine {
        path: path.to_path_buf(),
        line,
        expected: format!("{field} must be a number, found `{token}`"),
    })?;
    if !value.is_finite() {
        return Err(DynamicsError::ProfileLine {
            path: path.to_path_buf(),
            line,
            expected: format!("{field} must be finite, found `{token}`"),
        });
    }
    Ok(value)
}

/// Parses `u z [weight]` lines; `max_columns` is 2 for text files, 3 for SIMPACK (weight ignored).
fn parse_points<'a>(
    path: &Path,
    lines: impl Iterator<Item = (usize, &'a str)>,
    max_columns: usize,
) -> Result<Vec<FilePoint>, DynamicsError> {
    let mut points = Vec::new();
    for (line, text) in lines {
        let text = text.split(['#', '%', '!']).next().unwrap_or("");
        let tokens: Vec<&str> = text
            .split([' ', '\t', ',', ';'])
            .filter(|t| !t.is_empty())
            .collect();
        if tokens.is_empty() {
            continue;
        }
        // Header lines before the first point (`y z`, `lateral;height`, a device's title), as
        // measuring devices write them: every token is a word, none a number.
        if points.is_empty() && tokens.iter().all(|t| t.parse::<f64>().is_err()) {
            continue;
        }
        if tokens.len() < 2 || tokens.len() > max_columns {
            return Err(DynamicsError::ProfileLine {
                path: path.to_path_buf(),
                line,
                expected: format!(
                    "expected 2 columns (lateral, height in mm), found {}",
                    tokens.len()
                ),
            });
        }
        let u = parse_number(path, line, "column 1 (lateral coordinate)", tokens[0])?;
        let z = parse_number(path, line, "column 2 (height)", tokens[1])?;
        points.push(FilePoint { line, u, z });
    }
    Ok(points)
}

/// Scales, sorts into increasing u (reversing a decreasing file) and checks strict monotonicity.
fn to_profile(
    path: &Path,
    mut points: Vec<FilePoint>,
    scale_to_mm: f64,
) -> Result<Profile, DynamicsError> {
    if points.len() < MIN_POINTS {
        return Err(DynamicsError::ProfileTooShort {
            path: path.to_path_buf(),
            points: points.len(),
            required: MIN_POINTS,
        });
    }
    for p in &mut points {
        p.u *= scale_to_mm;
        p.z *= scale_to_mm;
        if !(p.u.is_finite() && p.z.is_finite()) {
            return Err(DynamicsError::ProfileLine {
                path: path.to_path_buf(),
                line: p.line,
                expected: format!(
                    "a point that is finite in mm (scaled by {scale_to_mm} from units.len.f)"
                ),
            });
        }
    }
    if points[points.len() - 1].u < points[0].u {
        points.reverse();
    }
    for w in points.windows(2) {
        if w[1].u <= w[0].u {
            return Err(DynamicsError::ProfileNotMonotonic {
                path: path.to_path_buf(),
                line: w[1].line,
                lateral_mm: w[1].u,
                previous_mm: w[0].u,
            });
        }
    }
    let u: Vec<f64> = points.iter().map(|p| p.u).collect();
    let z: Vec<f64> = points.iter().map(|p| p.z).collect();
    let coefficients = natural_spline(&u, &z);
    if let Some(i) = non_finite_interval(&u, &z, &coefficients) {
        return Err(DynamicsError::ProfileLine {
            path: path.to_path_buf(),
            line: points[i + 1].line,
            expected: format!(
                "a profile whose spline is finite: from lateral {} to {} mm the height goes \
                 from {} to {} mm, too large or too steep",
                u[i],
                u[i + 1],
                z[i],
                z[i + 1]
            ),
        });
    }
    let pieces = coefficients
        .into_iter()
        .enumerate()
        .map(|(i, coefficients)| Piece::Cubic {
            start: u[i],
            end: u[i + 1],
            coefficients,
        })
        .collect();
    let name = path
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_default();
    Ok(Profile::from_pieces(name, pieces))
}

/// Points of a SIMPACK profile file and its length factor to mm.
fn simpack_points(path: &Path, text: &str) -> Result<(Vec<FilePoint>, f64), DynamicsError> {
    let mut factor = 1000.0;
    let mut begin = None;
    let mut end = None;
    for (i, line) in text.lines().enumerate() {
        let code = line.split('!').next().unwrap_or("").trim();
        if let Some(rest) = code.strip_prefix("units.len.f") {
            let value = rest.trim_start().trim_start_matches('=').trim();
            factor = parse_number(path, i + 1, "units.len.f", value)?;
            if factor <= 0.0 {
                return Err(DynamicsError::ProfileLine {
                    path: path.to_path_buf(),
                    line: i + 1,
                    expected: "units.len.f must be positive".into(),
                });
            }
        } else if code == "point.begin" {
            begin = Some(i);
        } else if code == "point.end" {
            end = Some(i);
            break;
        }
    }
    let (Some(begin), Some(end)) = (begin, end) else {
        return Err(DynamicsError::ProfileFormat {
            path: path.to_path_buf(),
            expected: "expected a `point.begin` … `point.end` block (SIMPACK profile)".into(),
        });
    };
    let lines = text
        .lines()
        .enumerate()
        .skip(begin + 1)
        .take(end - begin - 1)
        .map(|(i, l)| (i + 1, l));
    let points = parse_points(path, lines, 3)?;
    Ok((points, 1000.0 / factor))
}

impl WheelProfile {
    /// Loads a two-column text wheel profile (mm; convention in the module docs).
    /// `flange_back_offset` is the taping-line-to-flange-back distance, m.
    pub fn from_text_file(path: &Path, flange_back_offset: f64) -> Result<Self, DynamicsError> {
        Self::parse_text(&read(path)?, path, flange_back_offset)
    }

    /// Parses two-column wheel profile text as [`Self::from_text_file`]; `path` names the source in errors.
    pub fn parse_text(
        text: &str,
        path: &Path,
        flange_back_offset: f64,
    ) -> Result<Self, DynamicsError> {
        let points = parse_points(path, text.lines().enumerate().map(|(i, l)| (i + 1, l)), 2)?;
        Ok(Self {
            profile: to_profile(path, points, 1.0)?,
            flange_back_offset,
        })
    }

    /// Loads a SIMPACK `.prw` wheel profile (u = −y, z = z).
    pub fn from_simpack(path: &Path, flange_back_offset: f64) -> Result<Self, DynamicsError> {
        Self::parse_simpack(&read(path)?, path, flange_back_offset)
    }

    /// Parses SIMPACK `.prw` text as [`Self::from_simpack`]; `path` names the source in errors.
    pub fn parse_simpack(
        text: &str,
        path: &Path,
        flange_back_offset: f64,
    ) -> Result<Self, DynamicsError> {
        let (mut points, scale) = simpack_points(path, text)?;
        for p in &mut points {
            p.u = -p.u;
        }
        Ok(Self {
            profile: to_profile(path, points, scale)?,
            flange_back_offset,
        })
    }
}

impl RailProfile {
    /// Loads a two-column text rail profile (mm, height up); `built_in_cant` (rad) is the cant already in the coordinates.
    pub fn from_text_file(path: &Path, built_in_cant: f64) -> Result<Self, DynamicsError> {
        Self::parse_text(&read(path)?, path, built_in_cant)
    }

    /// Parses two-column rail profile text as [`Self::from_text_file`]; `path` names the source in errors.
    pub fn parse_text(text: &str, path: &Path, built_in_cant: f64) -> Result<Self, DynamicsError> {
        let points = parse_points(path, text.lines().enumerate().map(|(i, l)| (i + 1, l)), 2)?;
        Ok(Self {
            profile: to_profile(path, points, 1.0)?,
            built_in_cant,
        })
    }

    /// Loads a SIMPACK `.prr` rail profile (u = y, z = −z); `built_in_cant` as for text files.
    pub fn from_simpack(path: &Path, built_in_cant: f64) -> Result<Self, DynamicsError> {
        Self::parse_simpack(&read(path)?, path, built_in_cant)
    }

    /// Parses SIMPACK `.prr` text as [`Self::from_simpack`]; `path` names the source in errors.
    pub fn parse_simpack(
        text: &str,
        path: &Path,
        built_in_cant: f64,
    ) -> Result<Self, DynamicsError> {
        let (mut points, scale) = simpack_points(path, text)?;
        for p in &mut points {
            p.z = -p.z;
        }
        Ok(Self {
            profile: to_profile(path, points, scale)?,
            built_in_cant,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn write(text: &str) -> tempfile::NamedTempFile {
        use std::io::Write;
        let mut f = tempfile::NamedTempFile::new().unwrap();
        f.write_all(text.as_bytes()).unwrap();
        f
    }

    #[test]
    fn reads_text_and_reverses_decreasing_files() {
        let f = write("# u z\n3 0.3\n2, 0.2\n1\t0.1\n0 0\n");
        let w = WheelProfile::from_text_file(f.path(), 0.07).unwrap();
        assert!((w.profile.eval(0.0015).z - 0.15e-3).abs() < 1e-12);
    }

    /// Found by the fuzz tests (tests/it/fuzz.rs): a huge height loaded as a profile whose
    /// spline is infinite or NaN; so did a length unit so small that a height overflows in mm.
    #[test]
    fn overflowing_points_are_refused_with_their_line() {
        let f = write("0 0\n1 1e308\n2 0\n3 0\n");
        let shown = RailProfile::from_text_file(f.path(), 0.0)
            .unwrap_err()
            .to_string();
        assert!(
            shown.contains(":2:") && shown.contains("spline is finite"),
            "{shown}"
        );
        let f = write("units.len.f = 1e-305\npoint.begin\n0 0\n0.1 2\n0.2 0\n0.3 0\npoint.end\n");
        let shown = WheelProfile::from_simpack(f.path(), 0.07)
            .unwrap_err()
            .to_string();
        assert!(
            shown.contains(":4:") && shown.contains("finite in mm"),
            "{shown}"
        );
    }

    /// Files as measuring devices write them (issue 43): header lines, `#` comments, commas,
    /// semicolons or tabs between the columns all read as the plain two-column file.
    #[test]
    fn headers_comments_and_separators_read_as_the_plain_file() {
        let plain = "0 0\n1 0.1\n2 0.3\n3 0.6\n";
        let reference = RailProfile::from_text_file(write(plain).path(), 0.0).unwrap();
        for text in [
            "y z\n0 0\n1 0.1\n2 0.3\n3 0.6\n",
            "# measured 2026-12-25\nlateral_mm,height_mm\n0,0\n1,0.1\n2,0.3\n3,0.6\n",
            "y\tz\n0\t0\n1\t0.1 # note\n2\t0.3\n3\t0.6\n",
            "Profile MiniProf\ny;z\n0;0\n1;0.1\n2;0.3\n3;0.6\n",
        ] {
            let read = RailProfile::from_text_file(write(text).path(), 0.0)
                .unwrap_or_else(|e| panic!("{text:?}: {e}"));
            for u in [0.0005, 0.0015, 0.0025] {
                assert_eq!(
                    read.profile.eval(u).z,
                    reference.profile.eval(u).z,
                    "{text:?} at {u}"
                );
            }
        }
    }

    #[test]
    fn errors_name_the_line() {
        let cases = [
            ("0 0\n1 0.1\n1 0.2\n2 0.3\n", 3, "does not increase"),
            ("0 0\n1 x\n2 0.2\n3 0.3\n", 2, "must be a number"),
            ("0 0\n1 NaN\n2 0.2\n3 0.3\n", 2, "finite"),
            ("0 0\n1 0.1 7\n2 0.2\n3 0.3\n", 2, "2 columns"),
            // A word after the first point is not a header: the line and column are named.
            (
                "y z\n0 0\n1 0.1\ny z\n3 0.3\n",
                4,
                "column 1 (lateral coordinate) must be a number",
            ),
            ("0 0\n1 0,1\n2 x\n3 0.3\n", 2, "2 columns"),
        ];
        for (text, line, message) in cases {
            let f = write(text);
            let err = RailProfile::from_text_file(f.path(), 0.0).unwrap_err();
            let shown = err.to_string();
            assert!(
                shown.contains(&format!(":{line}:")) && shown.contains(message),
                "{shown}"
            );
            assert!(shown.contains(&f.path().display().to_string()));
        }
        let f = write("0 0\n1 1\n");
        assert!(matches!(
            WheelProfile::from_text_file(f.path(), 0.07),
            Err(DynamicsError::ProfileTooShort { points: 2, .. })
        ));
        let f = write("no points here\n");
        assert!(matches!(
            WheelProfile::from_simpack(f.path(), 0.07),
            Err(DynamicsError::ProfileFormat { .. })
        ));
        assert!(matches!(
            WheelProfile::from_text_file(Path::new("/nonexistent/p.txt"), 0.07),
            Err(DynamicsError::ProfileRead { .. })
        ));
    }
}
