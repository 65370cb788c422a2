//! Standard strength-2 orthogonal arrays built over Galois fields, their lookup by name,
//! the choice of the smallest array for a factor–level specification, and factor → column
//! assignment.
//!
//! Constructions (Hedayat, Sloane & Stufken, *Orthogonal Arrays*, Springer 1999, "HSS"):
//! - Rao–Hamming (HSS Theorem 3.20): the q^n runs are the vectors x ∈ GF(q)^n, the
//!   (q^n − 1)/(q − 1) columns are one representative c of each projective point, entry c·x.
//!   Gives L4(2^3), L8(2^7), L16(2^15), L32(2^31), L9(3^4), L27(3^13), and with n = 2 (Bose,
//!   HSS Theorem 3.1) L16(4^5), L25(5^6), L64(8^9), L81(9^10). Columns are ordered as in
//!   Taguchi's tables: e₁; e₂, e₂+e₁, e₂+2e₁, …; e₃, e₃ + λ·(each earlier column), …, and the
//!   first coordinate is the slowest-changing digit of the run number. For q = 2 this is
//!   Taguchi's L8/L16/L32 exactly; for L9 it is Taguchi's L9.
//! - L49(7^8) in the seed's arrangement (Zeng et al. 2015, Table 2): run (a, b), a, b ∈ GF(7)
//!   (a = factor-1 level − 1, the slow digit), column m = 1…7 is a + (m − 1)(b − a) and
//!   column 8 is b − a. Columns 1…7 are the lines through (a, b) = (a, a + t) in "slope"
//!   parametrisation; column 8 is the remaining point of the projective line, which does not
//!   follow the same pattern. Together they are the Bose array with its columns reordered.
//! - L18(2^1 3^7) and L50(2^1 5^11): the two-block Addelman–Kempthorne array OA(2q², 2q + 1, q, 2)
//!   for odd q (Addelman & Kempthorne 1961, Ann. Math. Stat. 32, 1167–1176; HSS Theorem 3.16)
//!   with the block number as the two-level first column (every q-level column is balanced in
//!   each block, so the two-level column is orthogonal to them).
//!
//! Every array is checked for strength 2 when it is built: for every pair of columns with s_i
//! and s_j levels, every pair of levels appears N/(s_i·s_j) times.
//!
//! The `taguchi` crate (0.2) was evaluated and is not used: its L18 and L50 are the pure
//! 3- and 5-level Addelman–Kempthorne arrays without the two-level column of the standard
//! mixed L18(2^1 3^7) and L50(2^1 5^11); its L49 is Bose's column order, not the seed's Table 2
//! arrangement that the study must reproduce; and it brings `ndarray` and 11 000 lines to
//! review for what is here about 300 lines checked by the same strength-2 test.

use crate::error::DesignError;
use crate::galois::GaloisField;

/// The standard arrays offered, smallest first (the order `smallest_for` searches).
pub const STANDARD_ARRAYS: &[&str] = &[
    "L4(2^3)",
    "L8(2^7)",
    "L9(3^4)",
    "L16(2^15)",
    "L16(4^5)",
    "L18(2^1 3^7)",
    "L25(5^6)",
    "L27(3^13)",
    "L32(2^31)",
    "L49(7^8)",
    "L50(2^1 5^11)",
    "L64(8^9)",
    "L81(9^10)",
];

/// A strength-2 orthogonal array: `runs` rows, one level (0-based) per column.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct OrthogonalArray {
    name: String,
    column_levels: Vec<usize>,
    rows: Vec<Vec<usize>>,
}

impl OrthogonalArray {
    /// Builds an array from its rows and checks it for strength 2.
    pub fn new(
        name: impl Into<String>,
        column_levels: Vec<usize>,
        rows: Vec<Vec<usize>>,
    ) -> Result<Self, DesignError> {
        let array = Self {
            name: name.into(),
            column_levels,
            rows,
        };
        array.check_strength_two()?;
        Ok(array)
    }

    /// The standard name, e.g. `L18(2^1 3^7)`.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Number of runs N.
    pub fn runs(&self) -> usize {
        self.rows.len()
    }

    /// Number of columns.
    pub fn columns(&self) -> usize {
        self.column_levels.len()
    }

    /// The number of levels of each column.
    pub fn column_levels(&self) -> &[usize] {
        &self.column_levels
    }

    /// The rows, levels 0-based.
    pub fn rows(&self) -> &[Vec<usize>] {
        &self.rows
    }

    /// Checks strength 2: every level pair of every column pair appears N/(s_i·s_j) times.
    pub fn check_strength_two(&self) -> Result<(), DesignError> {
        let n = self.runs();
        for (r, row) in self.rows.iter().enumerate() {
            if row.len() != self.columns() {
                return Err(DesignError::RaggedArray {
                    array: self.name.clone(),
                    run: r + 1,
                });
            }
            for (c, &level) in row.iter().enumerate() {
                if level >= self.column_levels[c] {
                    return Err(DesignError::RaggedArray {
                        array: self.name.clone(),
                        run: r + 1,
                    });
                }
            }
        }
        for i in 0..self.columns() {
            for j in i + 1..self.columns() {
                let (si, sj) = (self.column_levels[i], self.column_levels[j]);
                let expected = n / (si * sj);
                let mut counts = vec![0usize; si * sj];
                for row in &self.rows {
                    counts[row[i] * sj + row[j]] += 1;
                }
                if let Some(bad) = counts.iter().position(|&c| c * si * sj != n) {
                    return Err(DesignError::NotOrthogonal {
                        array: self.name.clone(),
                        columns: (i + 1, j + 1),
                        levels: (bad / sj + 1, bad % sj + 1),
                        count: counts[bad],
                        expected,
                    });
                }
            }
        }
        Ok(())
    }

    /// Assigns factors (given by their level counts) to columns, 0-based. `requested[f]` is
    /// the 1-based column factor `f` asks for, if any; the others take the first free column
    /// with their level count, in column order.
    pub fn assign_columns(
        &self,
        factors: &[(String, usize)],
        requested: &[Option<usize>],
    ) -> Result<Vec<usize>, DesignError> {
        if factors.len() > self.columns() {
            return Err(DesignError::TooManyFactors {
                array: self.name.clone(),
                factors: factors.len(),
                columns: self.columns(),
            });
        }
        let mut taken = vec![None::<usize>; self.columns()];
        let mut assigned = vec![usize::MAX; factors.len()];
        for (f, ((name, levels), req)) in factors.iter().zip(requested).enumerate() {
            let Some(col1) = *req else { continue };
            if col1 == 0 || col1 > self.columns() {
                return Err(DesignError::ColumnOutOfRange {
                    factor: name.clone(),
                    column: col1,
                    array: self.name.clone(),
                    columns: self.columns(),
                });
            }
            let col = col1 - 1;
            if let Some(other) = taken[col] {
                return Err(DesignError::ColumnTaken {
                    factor: name.clone(),
                    other: factors[other].0.clone(),
                    column: col1,
                });
            }
            if self.column_levels[col] != *levels {
                return Err(DesignError::LevelCount {
                    factor: name.clone(),
                    found: *levels,
                    array: self.name.clone(),
                    expected: vec![self.column_levels[col]],
                });
            }
            taken[col] = Some(f);
            assigned[f] = col;
        }
        for (f, ((name, levels), req)) in factors.iter().zip(requested).enumerate() {
            if req.is_some() {
                continue;
            }
            let free = (0..self.columns())
                .find(|&c| taken[c].is_none() && self.column_levels[c] == *levels);
            let Some(col) = free else {
                let mut expected: Vec<usize> = self.column_levels.clone();
                expected.sort_unstable();
                expected.dedup();
                return Err(DesignError::LevelCount {
                    factor: name.clone(),
                    found: *levels,
                    array: self.name.clone(),
                    expected,
                });
            };
            taken[col] = Some(f);
            assigned[f] = col;
        }
        Ok(assigned)
    }

    /// The 0-based columns not in `assigned`.
    pub fn unused_columns(&self, assigned: &[usize]) -> Vec<usize> {
        (0..self.columns())
            .filter(|c| !assigned.contains(c))
            .collect()
    }
}

/// Builds a standard array by name: the full name (`L16(4^5)`) or, where unique, the short one
/// (`L49`); case and spaces are ignored.
pub fn standard(name: &str) -> Result<OrthogonalArray, DesignError> {
    let key = normalise(name);
    let matches: Vec<&str> = STANDARD_ARRAYS
        .iter()
        .copied()
        .filter(|full| normalise(full) == key || normalise(short(full)) == key)
        .collect();
    match matches.as_slice() {
        [one] => build(one),
        [] => Err(DesignError::UnknownArray {
            name: name.to_string(),
            known: STANDARD_ARRAYS.join(", "),
        }),
        several => Err(DesignError::AmbiguousArray {
            name: name.to_string(),
            candidates: several.join(", "),
        }),
    }
}

/// Every standard array, built and checked, smallest first.
pub fn all_standard() -> Result<Vec<OrthogonalArray>, DesignError> {
    STANDARD_ARRAYS.iter().map(|n| build(n)).collect()
}

/// The smallest standard array that holds factors with these level counts.
pub fn smallest_for(factors: &[(String, usize)]) -> Result<OrthogonalArray, DesignError> {
    let none = vec![None; factors.len()];
    for name in STANDARD_ARRAYS {
        let array = build(name)?;
        if array.assign_columns(factors, &none).is_ok() {
            return Ok(array);
        }
    }
    Err(DesignError::NoArrayFits {
        levels: factors
            .iter()
            .map(|(_, l)| l.to_string())
            .collect::<Vec<_>>()
            .join(", "),
    })
}

fn short(full: &str) -> &str {
    full.split('(').next().unwrap_or(full)
}

fn normalise(name: &str) -> String {
    name.chars()
        .filter(|c| !c.is_whitespace())
        .flat_map(char::to_lowercase)
        .collect()
}

fn build(name: &str) -> Result<OrthogonalArray, DesignError> {
    match name {
        "L4(2^3)" => rao_hamming(name, 2, 2),
        "L8(2^7)" => rao_hamming(name, 2, 3),
        "L9(3^4)" => rao_hamming(name, 3, 2),
        "L16(2^15)" => rao_hamming(name, 2, 4),
        "L16(4^5)" => rao_hamming(name, 4, 2),
        "L18(2^1 3^7)" => addelman_kempthorne_mixed(name, 3),
        "L25(5^6)" => rao_hamming(name, 5, 2),
        "L27(3^13)" => rao_hamming(name, 3, 3),
        "L32(2^31)" => rao_hamming(name, 2, 5),
        "L49(7^8)" => seed_l49(name),
        "L50(2^1 5^11)" => addelman_kempthorne_mixed(name, 5),
        "L64(8^9)" => rao_hamming(name, 8, 2),
        "L81(9^10)" => rao_hamming(name, 9, 2),
        other => Err(DesignError::UnknownArray {
            name: other.to_string(),
            known: STANDARD_ARRAYS.join(", "),
        }),
    }
}

/// The run's coordinates in GF(q)^n, first coordinate the slowest digit.
fn coordinates(mut run: usize, q: usize, n: usize) -> Vec<usize> {
    let mut x = vec![0; n];
    for slot in x.iter_mut().rev() {
        *slot = run % q;
        run /= q;
    }
    x
}

/// Rao–Hamming array over GF(q) with q^n runs (HSS Theorem 3.20), Taguchi column order.
fn rao_hamming(name: &str, q: usize, n: usize) -> Result<OrthogonalArray, DesignError> {
    let f = GaloisField::new(q)?;
    let mut cols: Vec<Vec<usize>> = Vec::new();
    for k in 0..n {
        let mut e = vec![0; n];
        e[k] = 1;
        let earlier = cols.clone();
        cols.push(e.clone());
        for v in &earlier {
            for lambda in 1..q {
                cols.push((0..n).map(|i| f.add(e[i], f.mul(lambda, v[i]))).collect());
            }
        }
    }
    let rows = (0..q.pow(n as u32))
        .map(|run| {
            let x = coordinates(run, q, n);
            cols.iter()
                .map(|c| (0..n).fold(0, |acc, i| f.add(acc, f.mul(c[i], x[i]))))
                .collect()
        })
        .collect();
    OrthogonalArray::new(name, vec![q; cols.len()], rows)
}

/// L49(7^8) arranged as the seed's Table 2 (see the module comment).
fn seed_l49(name: &str) -> Result<OrthogonalArray, DesignError> {
    let f = GaloisField::new(7)?;
    let rows = (0..49)
        .map(|run| {
            let (a, b) = (run / 7, run % 7);
            let slope = f.sub(b, a);
            let mut row: Vec<usize> = (0..7).map(|m| f.add(a, f.mul(m, slope))).collect();
            row.push(slope);
            row
        })
        .collect();
    OrthogonalArray::new(name, vec![7; 8], rows)
}

/// OA(2q², 2^1 q^(2q+1)) for odd prime q: block indicator + Addelman–Kempthorne columns.
///
/// Block 1, run (i, j): j; i + m·j (m = 1…q−1); i; i² + m·i + j (m = 0…q−1).
/// Block 2, with κ a quadratic non-residue, b_m = (κ − 1)/(4κm), c_m = m²(κ − 1)/4, k_m = κm
/// (b₀ = c₀ = k₀ = 0): j; i + m·j + b_m; i; κi² + k_m·i + j + c_m
/// (Addelman & Kempthorne 1961; HSS Theorem 3.16).
fn addelman_kempthorne_mixed(name: &str, q: usize) -> Result<OrthogonalArray, DesignError> {
    let f = GaloisField::new(q)?;
    let err = || DesignError::UnsupportedField { order: q };
    let squares: Vec<usize> = (1..q).map(|y| f.mul(y, y)).collect();
    let kappa = (1..q).find(|x| !squares.contains(x)).ok_or_else(err)?;
    let four = f.add(f.add(1, 1), f.add(1, 1));
    let four_inv = f.inv(four).ok_or_else(err)?;
    let kappa_minus_one = f.sub(kappa, 1);
    let mut b = vec![0; q];
    let mut c = vec![0; q];
    let mut k = vec![0; q];
    for m in 1..q {
        k[m] = f.mul(kappa, m);
        let denom = f.mul(f.mul(kappa, four), m);
        b[m] = f.mul(kappa_minus_one, f.inv(denom).ok_or_else(err)?);
        c[m] = f.mul(f.mul(f.mul(m, m), kappa_minus_one), four_inv);
    }
    let mut rows = Vec::with_capacity(2 * q * q);
    for block in 0..2 {
        for i in 0..q {
            for j in 0..q {
                let mut row = vec![block, j];
                let isq = f.mul(i, i);
                for m in 1..q {
                    let base = f.add(i, f.mul(m, j));
                    row.push(if block == 0 { base } else { f.add(base, b[m]) });
                }
                row.push(i);
                for m in 0..q {
                    row.push(if block == 0 {
                        f.add(f.add(isq, f.mul(m, i)), j)
                    } else {
                        f.add(f.add(f.add(f.mul(kappa, isq), f.mul(k[m], i)), j), c[m])
                    });
                }
                rows.push(row);
            }
        }
    }
    let mut levels = vec![2];
    levels.extend(std::iter::repeat_n(q, 2 * q + 1));
    OrthogonalArray::new(name, levels, rows)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_standard_array_builds_with_strength_two_and_its_stated_shape() {
        for array in all_standard().unwrap() {
            // The name states N and the level multiset, e.g. L18(2^1 3^7).
            let name = array.name().to_string();
            let inner = name.trim_end_matches(')');
            let (n, spec) = inner.split_once('(').unwrap();
            assert_eq!(n[1..].parse::<usize>().unwrap(), array.runs(), "{name}");
            let mut expected = Vec::new();
            for part in spec.split(' ') {
                let (s, count) = part.split_once('^').unwrap();
                expected.extend(std::iter::repeat_n(
                    s.parse::<usize>().unwrap(),
                    count.parse().unwrap(),
                ));
            }
            assert_eq!(array.column_levels(), expected.as_slice(), "{name}");
            array.check_strength_two().unwrap();
        }
    }

    #[test]
    fn integer_arithmetic_mod_4_would_not_be_orthogonal() {
        // The same Bose construction with Z/4 in place of GF(4) fails strength 2: this is the
        // failure the Galois-field arithmetic exists to avoid, and the check catches it.
        let rows: Vec<Vec<usize>> = (0..16)
            .map(|r| {
                let (a, b) = (r / 4, r % 4);
                let mut row = vec![a, b];
                row.extend((1..4).map(|l| (b + l * a) % 4));
                row
            })
            .collect();
        assert!(matches!(
            OrthogonalArray::new("Z4", vec![4; 5], rows),
            Err(DesignError::NotOrthogonal { .. })
        ));
    }

    #[test]
    fn taguchi_l8_and_l9_tables() {
        // Taguchi's L8 and L9 as printed in Taguchi, *System of Experimental Design* (1987).
        let l8 = [
            "1111111", "1112222", "1221122", "1222211", "2121212", "2122121", "2211221", "2212112",
        ];
        let l9 = [
            "1111", "1222", "1333", "2123", "2231", "2312", "3132", "3213", "3321",
        ];
        for (name, table) in [("L8", &l8[..]), ("L9", &l9[..])] {
            let a = standard(name).unwrap();
            let got: Vec<String> = a
                .rows()
                .iter()
                .map(|r| r.iter().map(|l| char::from(b'1' + *l as u8)).collect())
                .collect();
            assert_eq!(got, table, "{name}");
        }
    }

    #[test]
    fn lookup_by_short_and_full_name() {
        assert_eq!(standard("L49").unwrap().name(), "L49(7^8)");
        assert_eq!(standard("l18(2^1 3^7)").unwrap().runs(), 18);
        assert!(matches!(
            standard("L16"),
            Err(DesignError::AmbiguousArray { .. })
        ));
        assert!(matches!(
            standard("L12"),
            Err(DesignError::UnknownArray { .. })
        ));
    }

    fn spec(levels: &[usize]) -> Vec<(String, usize)> {
        levels
            .iter()
            .enumerate()
            .map(|(i, &l)| (format!("f{i}"), l))
            .collect()
    }

    #[test]
    fn smallest_array_for_a_specification() {
        assert_eq!(smallest_for(&spec(&[2, 2, 2])).unwrap().name(), "L4(2^3)");
        assert_eq!(
            smallest_for(&spec(&[2, 2, 2, 2])).unwrap().name(),
            "L8(2^7)"
        );
        assert_eq!(smallest_for(&spec(&[3; 4])).unwrap().name(), "L9(3^4)");
        assert_eq!(smallest_for(&spec(&[3; 5])).unwrap().name(), "L18(2^1 3^7)");
        assert_eq!(
            smallest_for(&spec(&[2, 3, 3])).unwrap().name(),
            "L18(2^1 3^7)"
        );
        assert_eq!(smallest_for(&spec(&[7; 8])).unwrap().name(), "L49(7^8)");
        assert_eq!(
            smallest_for(&spec(&[5; 7])).unwrap().name(),
            "L50(2^1 5^11)"
        );
        assert!(matches!(
            smallest_for(&spec(&[6])),
            Err(DesignError::NoArrayFits { .. })
        ));
    }

    #[test]
    fn column_assignment_and_unused_columns() {
        let a = standard("L18").unwrap();
        let f = spec(&[3, 2, 3]);
        let cols = a.assign_columns(&f, &[Some(5), None, None]).unwrap();
        assert_eq!(cols, vec![4, 0, 1]);
        assert_eq!(a.unused_columns(&cols), vec![2, 3, 5, 6, 7]);
        assert!(matches!(
            a.assign_columns(&f, &[Some(1), None, None]),
            Err(DesignError::LevelCount { .. })
        ));
        assert!(matches!(
            a.assign_columns(&f, &[Some(3), None, Some(3)]),
            Err(DesignError::ColumnTaken { .. })
        ));
        assert!(matches!(
            a.assign_columns(&f, &[Some(9), None, None]),
            Err(DesignError::ColumnOutOfRange { .. })
        ));
        assert!(matches!(
            standard("L9")
                .unwrap()
                .assign_columns(&spec(&[3; 5]), &[None; 5]),
            Err(DesignError::TooManyFactors { .. })
        ));
    }
}
