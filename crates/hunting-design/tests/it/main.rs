//! Integration tests of `hunting-design`: the seed's L49, design validation, the pipeline,
//! job arrays, sampling designs, and the design parser fuzzed.

mod array;
mod common;
mod confirm;
mod fuzz;
mod pipeline;
mod sampling;
mod seed_table2;
mod validation;
