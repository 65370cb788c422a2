//! Sampling designs in the unit cube: Saltelli's scheme for Sobol' indices, Latin hypercubes,
//! full factorials, and the [`Range`] that maps a unit coordinate onto a factor.

pub use factorial::full_factorial;
pub use latin_hypercube::latin_hypercube;
pub use range::Range;
pub use saltelli::{Block, MAX_BASE_ROWS, MAX_FACTORS, SaltelliLayout, SaltelliSample, saltelli};

mod factorial;
mod latin_hypercube;
mod range;
mod saltelli;
