//! The proptest configuration of a fuzz test: the case count and no failure files.

use proptest::test_runner::Config;

/// The configuration of a fuzz test running `default_cases` inputs, or `PROPTEST_CASES`
/// where that variable is set (the long runs: `just fuzz`). Failures are not persisted:
/// proptest would otherwise write `proptest-regressions/` into the source tree, and a
/// failure found here becomes a named regression unit test beside the parser instead.
pub fn fuzz_config(default_cases: u32) -> Config {
    // `Config::default()` reads PROPTEST_CASES (and the other PROPTEST_* variables) itself.
    let from_env = Config::default();
    let cases = if std::env::var_os("PROPTEST_CASES").is_some() {
        from_env.cases
    } else {
        default_cases
    };
    Config {
        cases,
        failure_persistence: None,
        ..from_env
    }
}
