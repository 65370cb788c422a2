//! A fuzz target that can fail both ways: it counts the inputs each parser accepted and
//! the ones it refused, prints the counts, and fails when a parser did only one of the two.
//!
//! A mutation fuzzer whose parser refused every input never reached the validation past
//! the first syntax error; one whose parser took every input never saw an error path.
//! Either way its "no panic, errors name the file" property passed without testing much,
//! so the count of each outcome is part of the test.

use std::fmt::Debug;
use std::sync::atomic::{AtomicUsize, Ordering};

use proptest::strategy::Strategy;
use proptest::test_runner::{TestCaseError, TestRunner};

use crate::fuzz_config;

/// What a parser did with one input.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Verdict {
    /// It returned a value (which the target then checked).
    Accepted,
    /// It returned an error (which the target then checked).
    Rejected,
}

impl Verdict {
    /// [`Verdict::Accepted`] for `Ok`, [`Verdict::Rejected`] for `Err`.
    pub fn of<T, E>(result: &Result<T, E>) -> Self {
        if result.is_ok() {
            Self::Accepted
        } else {
            Self::Rejected
        }
    }
}

/// The counts of one parser over a fuzz run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Tally {
    pub accepted: usize,
    pub rejected: usize,
}

/// Runs the fuzz target `target` on `strategy`'s inputs ([`fuzz_config`]`(default_cases)`:
/// `PROPTEST_CASES` where set). `test` checks one input against the `parsers.len()` parsers
/// named in `parsers` and returns each one's [`Verdict`], or the failed property (proptest
/// then shrinks the input, and the run panics with the minimal one, as `proptest!` does).
/// After the run it prints one line, `target: parser A accepted / R rejected, …`, and
/// panics unless every parser both accepted and rejected at least one input.
pub fn fuzz_both_ways<S, const N: usize>(
    target: &str,
    parsers: [&str; N],
    default_cases: u32,
    strategy: S,
    test: impl Fn(S::Value) -> Result<[Verdict; N], TestCaseError>,
) -> [Tally; N]
where
    S: Strategy,
    S::Value: Debug,
{
    let accepted: [AtomicUsize; N] = std::array::from_fn(|_| AtomicUsize::new(0));
    let rejected: [AtomicUsize; N] = std::array::from_fn(|_| AtomicUsize::new(0));
    let mut runner = TestRunner::new(fuzz_config(default_cases));
    let outcome = runner.run(&strategy, |input| {
        // Counted only when every property held: a failing input (and the shrinking after
        // it) ends the run with a panic below, so it never reaches the counts.
        for (k, verdict) in test(input)?.into_iter().enumerate() {
            let count = match verdict {
                Verdict::Accepted => &accepted[k],
                Verdict::Rejected => &rejected[k],
            };
            count.fetch_add(1, Ordering::Relaxed);
        }
        Ok(())
    });
    if let Err(e) = outcome {
        panic!("{target}: {e}\n{runner}");
    }
    let tallies: [Tally; N] = std::array::from_fn(|k| Tally {
        accepted: accepted[k].load(Ordering::Relaxed),
        rejected: rejected[k].load(Ordering::Relaxed),
    });
    let counts: Vec<String> = parsers
        .iter()
        .zip(&tallies)
        .map(|(p, t)| format!("{p} {} accepted / {} rejected", t.accepted, t.rejected))
        .collect();
    eprintln!("{target}: {}", counts.join(", "));
    for (p, t) in parsers.iter().zip(&tallies) {
        assert!(
            t.accepted > 0 && t.rejected > 0,
            "{target}: the {p} parser accepted {} and rejected {} inputs; a fuzz target must \
             see both (a parser that refuses every mutation never reaches its validation, one \
             that takes every input never shows an error)",
            t.accepted,
            t.rejected
        );
    }
    tallies
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// A parser of unsigned integers: accepts "7", rejects "x".
    fn parse(text: &str) -> Verdict {
        Verdict::of(&text.parse::<u32>())
    }

    #[test]
    fn a_parser_that_accepts_and_rejects_passes_with_its_counts() {
        let digits_or_letters = prop_oneof!["[0-9]{1,3}", "[a-z]{1,3}"];
        let [t] = fuzz_both_ways("mixed", ["u32"], 200, digits_or_letters, |s| {
            Ok([parse(&s)])
        });
        // Every input counted once, none of them twice (no failure, so no shrinking).
        let cases = fuzz_config(200).cases as usize;
        assert_eq!(t.accepted + t.rejected, cases);
        assert!(t.accepted > 0 && t.rejected > 0, "{t:?}");
    }

    #[test]
    #[should_panic(expected = "accepted 0 and rejected")]
    fn a_parser_that_rejects_everything_fails() {
        fuzz_both_ways("letters", ["u32"], 50, "[a-z]{1,3}", |s| Ok([parse(&s)]));
    }

    #[test]
    #[should_panic(expected = "rejected 0 inputs")]
    fn a_parser_that_accepts_everything_fails() {
        fuzz_both_ways("digits", ["u32"], 50, "[0-9]{1,3}", |s| Ok([parse(&s)]));
    }

    /// Each parser of a target must see both outcomes: the second parser here only accepts.
    #[test]
    #[should_panic(expected = "the always parser accepted")]
    fn every_parser_of_a_target_is_held_to_both() {
        let digits_or_letters = prop_oneof!["[0-9]{1,3}", "[a-z]{1,3}"];
        fuzz_both_ways(
            "two parsers",
            ["u32", "always"],
            100,
            digits_or_letters,
            |s| Ok([parse(&s), Verdict::Accepted]),
        );
    }

    /// A failed property still fails the run, with proptest's minimal input.
    #[test]
    #[should_panic(expected = "minimal failing input")]
    fn a_failed_property_fails_the_run() {
        fuzz_both_ways("failing", ["u32"], 50, "[0-9]{1,3}", |s| {
            prop_assert!(s.len() < 2, "long input {s}");
            Ok([parse(&s)])
        });
    }
}
