//! Test support shared by the integration tests of the hunting crates: the fuzz harness.
//!
//! Every parser is fuzzed with two kinds of input (issue 14, part 5): arbitrary text
//! ([`arbitrary_text`]: random bytes, random Unicode, and a soup of the format's own tokens)
//! and structure-aware mutations of real, valid files ([`mutated_text`] for line-oriented
//! formats, [`mutated_json`] for JSON), so that most inputs get past the first syntax error
//! and into the deep validation code. The property each test checks is the same: the parser
//! returns `Ok` or an `Err` with a message, and never panics (proptest catches the panic and
//! shrinks the input to a minimal one). A target over mutations of valid files also counts
//! what each parser accepted and refused ([`fuzz_both_ways`]) and fails unless it saw both,
//! so that it cannot pass by never reaching the validation or never seeing an error.
//!
//! ```
//! use hunting_testkit::{fuzz_config, mutated_text};
//! use proptest::test_runner::TestRunner;
//!
//! let mut runner = TestRunner::new(fuzz_config(64));
//! let inputs = mutated_text(vec!["0 0\n1 0.1\n2 0.4\n".to_string()], &["#"]);
//! runner
//!     .run(&inputs, |text| {
//!         assert!(text.len() < 10_000);
//!         Ok(())
//!     })
//!     .unwrap();
//! ```
//!
//! Nothing here knows the formats: the callers pass their seed files and a dictionary of
//! the format's keywords.

pub use both_ways::{Tally, Verdict, fuzz_both_ways};
pub use config::fuzz_config;
pub use json::mutated_json;
pub use text::{arbitrary_text, mutated_text};

mod both_ways;
mod config;
mod json;
mod text;
