//! Integration tests of `hunting-design`: the seed's L49, design validation, the pipeline and
//! job arrays.

mod array;
mod common;
mod pipeline;
mod seed_table2;
mod validation;
