//! Global sensitivity analysis for `hunting`, the math only: sampling designs in the unit cube
//! (Saltelli's scheme from an Owen-scrambled Sobol' sequence, Latin hypercubes, full
//! factorials, and [`Range`] to map a coordinate onto a factor), and variance-based Sobol'
//! indices with bootstrap intervals from the responses ([`sobol_indices`]). The design crate
//! draws the designs; the report crate estimates the indices from the results. This crate
//! knows nothing of vehicles, jobs or files.
//!
//! ```
//! use hunting_sensitivity::{Bootstrap, Range, saltelli, sobol_indices};
//!
//! // y = x0 + 2 x1 on [0, 1]²: S_0 = 1/5, S_1 = 4/5, no interaction.
//! let sample = saltelli(2, 1024, 7)?;
//! let x = Range::new(0.0, 1.0, false)?;
//! let y: Vec<Option<f64>> = sample
//!     .rows()
//!     .map(|u| Some(x.map(u[0]) + 2.0 * x.map(u[1])))
//!     .collect();
//! let s = sobol_indices(sample.layout(), &y, &Bootstrap::default())?;
//! assert!(s.total[0].contains(0.2) && s.total[1].contains(0.8));
//! assert!(s.interaction.value.abs() < 0.1);
//! # Ok::<(), hunting_sensitivity::SensitivityError>(())
//! ```
//!
//! Every result is deterministic: the same arguments and seeds give the same numbers bit for
//! bit, on every machine and thread count (one thread computes each; the random streams are
//! portable ones).

pub use error::SensitivityError;
pub use sampling::{
    Block, MAX_BASE_ROWS, MAX_FACTORS, Range, SaltelliLayout, SaltelliSample, full_factorial,
    latin_hypercube, saltelli,
};
pub use sobol::{Bootstrap, Estimate, PairInteraction, SobolIndices, sobol_indices};

mod error;
pub mod sampling;
pub mod sobol;
