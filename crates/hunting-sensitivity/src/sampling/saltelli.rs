//! Saltelli's sampling scheme for Sobol' indices: the matrices A, B and AB_i from one
//! Owen-scrambled Sobol' sequence, and the row order that the estimator reads back.
//!
//! Saltelli et al. 2010, "Variance based sensitivity analysis of model output. Design and
//! estimator for the total sensitivity index", Comput. Phys. Commun. 181, Sect. 3: take a
//! quasi-random sequence of dimension 2k, its first k columns as A (N × k) and its last k as
//! B; AB_i is A with its column i taken from B. The model is run on A, B and the k matrices
//! AB_i, (2 + k)·N runs, and every first-order and total index follows from these.
//!
//! The points come from `sobol_burley` (Burley 2020, "Practical Hash-based Owen Scrambling",
//! J. Comput. Graph. Tech. 9(4), with the Joe–Kuo direction numbers): an Owen-scrambled Sobol'
//! sequence, chosen over an unscrambled one (the `sobol` crate) because
//! - the seed gives statistically independent randomised replicates of the design, while
//!   keeping the sequence's stratification (Owen 1995): a second seed is a second, independent
//!   estimate, and the bootstrap's row resampling has independent-looking rows to resample;
//! - an unscrambled sequence starts at the origin (0, …, 0), a corner point that
//!   implementations commonly skip by hand; the scrambled one has no such point;
//! - it is integer arithmetic only (bit-identical results on every machine and thread count),
//!   has no dependencies, and is dual MIT / Apache-2.0 like this workspace.
//!
//! Its limits, checked here: at most 2^16 points and 256 dimensions (so k ≤ 128), and f32
//! output (23 bits below the binary point, far finer than any factor's range needs; each
//! coordinate is converted to f64 exactly).

use crate::SensitivityError;

/// The most base rows N: `sobol_burley` computes the first 2^16 points of its sequence.
pub const MAX_BASE_ROWS: usize = 1 << 16;

/// The most factors k: Saltelli's scheme takes 2k dimensions of a 256-dimensional sequence.
pub const MAX_FACTORS: usize = sobol_burley::NUM_DIMENSIONS as usize / 2;

/// One of the 2 + k matrices of Saltelli's scheme. Factors are 0-based here: `AB(0)` is
/// Saltelli's A_B^(1), A with its first column from B.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Block {
    /// The matrix A: the first k dimensions of the sequence.
    A,
    /// The matrix B: the last k dimensions of the sequence.
    B,
    /// A with column `i` (0-based) taken from B.
    AB(usize),
}

/// The shape of a Saltelli sample and its row order: what the estimator needs to read the
/// responses back, without the points themselves.
///
/// Rows come in blocks of N, in the order A, B, AB(0), …, AB(k − 1): row `b·N + j` is base row
/// `j` of block `b`, with A = 0, B = 1 and AB(i) = 2 + i. All (2 + k)·N rows together are the
/// sample, and responses are given to [`sobol_indices`](crate::sobol_indices) in this order.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SaltelliLayout {
    factors: usize,
    base_rows: usize,
}

impl SaltelliLayout {
    /// The layout of k = `factors` factors and N = `base_rows` base rows. The sequence limits
    /// ([`MAX_FACTORS`], [`MAX_BASE_ROWS`]) apply here too, so that a layout always has a
    /// sample that can be drawn for it.
    pub fn new(factors: usize, base_rows: usize) -> Result<Self, SensitivityError> {
        if factors == 0 {
            return Err(SensitivityError::NoFactors);
        }
        if factors > MAX_FACTORS {
            return Err(SensitivityError::TooManyFactors {
                factors,
                max: MAX_FACTORS,
            });
        }
        if base_rows == 0 {
            return Err(SensitivityError::NoPoints);
        }
        if base_rows > MAX_BASE_ROWS {
            return Err(SensitivityError::TooManyPoints {
                points: base_rows,
                max: MAX_BASE_ROWS,
            });
        }
        Ok(SaltelliLayout { factors, base_rows })
    }

    /// The number of factors k.
    pub fn factors(&self) -> usize {
        self.factors
    }

    /// The number of base rows N (rows of A, of B and of each AB_i).
    pub fn base_rows(&self) -> usize {
        self.base_rows
    }

    /// The number of rows of the whole sample, (2 + k)·N: the model runs it asks for.
    pub fn rows(&self) -> usize {
        (2 + self.factors) * self.base_rows
    }

    /// The row number of base row `j` of `block`; `None` when `j ≥ N` or the block's factor
    /// is not below k.
    pub fn row(&self, block: Block, j: usize) -> Option<usize> {
        let b = match block {
            Block::A => 0,
            Block::B => 1,
            Block::AB(i) if i < self.factors => 2 + i,
            Block::AB(_) => return None,
        };
        (j < self.base_rows).then_some(b * self.base_rows + j)
    }

    /// The block and base row of row number `row`; `None` past the last row. The inverse of
    /// [`row`](Self::row).
    pub fn locate(&self, row: usize) -> Option<(Block, usize)> {
        if row >= self.rows() {
            return None;
        }
        let (b, j) = (row / self.base_rows, row % self.base_rows);
        let block = match b {
            0 => Block::A,
            1 => Block::B,
            _ => Block::AB(b - 2),
        };
        Some((block, j))
    }
}

/// A Saltelli sample: (2 + k)·N points of the unit cube [0, 1)^k in the order of its
/// [`SaltelliLayout`]. Map each coordinate onto its factor with a [`Range`](crate::Range).
#[derive(Debug, Clone, PartialEq)]
pub struct SaltelliSample {
    layout: SaltelliLayout,
    /// Row-major, k values per row.
    points: Vec<f64>,
}

impl SaltelliSample {
    /// The sample's shape and row order.
    pub fn layout(&self) -> &SaltelliLayout {
        &self.layout
    }

    /// The point of row `row` (k coordinates in [0, 1)); `None` past the last row.
    pub fn row(&self, row: usize) -> Option<&[f64]> {
        let k = self.layout.factors;
        self.points.get(row * k..(row + 1) * k)
    }

    /// The point of base row `j` of `block`; `None` where [`SaltelliLayout::row`] is `None`.
    pub fn point(&self, block: Block, j: usize) -> Option<&[f64]> {
        self.row(self.layout.row(block, j)?)
    }

    /// All points, in row order.
    pub fn rows(&self) -> std::slice::ChunksExact<'_, f64> {
        self.points.chunks_exact(self.layout.factors)
    }
}

/// The Saltelli sample of k = `factors` factors and N = `base_rows` base rows, from the
/// Owen-scrambled Sobol' sequence with scramble `seed` (Saltelli et al. 2010, Sect. 3; see the
/// module comment).
///
/// Base row j of A is point j of the sequence, dimensions 0 … k − 1; of B the same point,
/// dimensions k … 2k − 1. Any N is accepted; a power of two keeps the sequence's balance
/// properties (Saltelli et al. 2010 use N = 2^m). The same arguments give the same points bit
/// for bit, on every machine and thread count.
pub fn saltelli(
    factors: usize,
    base_rows: usize,
    seed: u32,
) -> Result<SaltelliSample, SensitivityError> {
    let layout = SaltelliLayout::new(factors, base_rows)?;
    let (k, n) = (factors, base_rows);
    let mut points = vec![0.0; layout.rows() * k];
    for j in 0..n {
        // Within the limits checked above: j < 2^16 and d < 256.
        let coordinate = |d: usize| f64::from(sobol_burley::sample(j as u32, d as u32, seed));
        let a: Vec<f64> = (0..k).map(coordinate).collect();
        let b: Vec<f64> = (k..2 * k).map(coordinate).collect();
        let mut put = |block: Block, values: &[f64]| {
            let r = layout
                .row(block, j)
                .expect("block and row within the layout");
            points[r * k..(r + 1) * k].copy_from_slice(values);
        };
        put(Block::A, &a);
        put(Block::B, &b);
        let mut ab = a.clone();
        for i in 0..k {
            ab[i] = b[i];
            put(Block::AB(i), &ab);
            ab[i] = a[i];
        }
    }
    Ok(SaltelliSample { layout, points })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn row_and_locate_are_inverse() {
        let layout = SaltelliLayout::new(3, 5).unwrap();
        assert_eq!(layout.rows(), 25);
        for row in 0..layout.rows() {
            let (block, j) = layout.locate(row).unwrap();
            assert_eq!(layout.row(block, j), Some(row));
        }
        assert_eq!(layout.row(Block::A, 4), Some(4));
        assert_eq!(layout.row(Block::B, 0), Some(5));
        assert_eq!(layout.row(Block::AB(0), 0), Some(10));
        assert_eq!(layout.row(Block::AB(2), 4), Some(24));
        assert_eq!(layout.row(Block::AB(3), 0), None);
        assert_eq!(layout.row(Block::A, 5), None);
        assert_eq!(layout.locate(25), None);
    }

    #[test]
    fn layout_limits_are_typed_errors() {
        assert_eq!(SaltelliLayout::new(0, 8), Err(SensitivityError::NoFactors));
        assert_eq!(SaltelliLayout::new(2, 0), Err(SensitivityError::NoPoints));
        assert_eq!(
            SaltelliLayout::new(MAX_FACTORS + 1, 8),
            Err(SensitivityError::TooManyFactors {
                factors: 129,
                max: 128
            })
        );
        assert_eq!(
            SaltelliLayout::new(2, MAX_BASE_ROWS + 1),
            Err(SensitivityError::TooManyPoints {
                points: 65537,
                max: 65536
            })
        );
        assert!(saltelli(MAX_FACTORS, 2, 0).is_ok());
    }
}
