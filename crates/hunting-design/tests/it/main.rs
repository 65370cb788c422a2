//! Integration tests of `hunting-design`: the seed's L49, design validation and the pipeline.

mod common;
mod pipeline;
mod seed_table2;
mod validation;
