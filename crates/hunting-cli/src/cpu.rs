//! The CPU features this binary was built for, checked against the machine's before anything
//! else runs (issue 43): the release build is `target-cpu=native` (`.cargo/config.toml`), so a
//! binary built on an AVX-512 login node would die with SIGILL on an older compute node. It
//! refuses instead, naming the missing features and how to rebuild.
//!
//! The check itself is plain scalar code at the start of `main`; the compiler could still place
//! an instruction of the build's features before it (in the runtime's start-up), which no check
//! inside the program can prevent: the README's cluster section says to build for the oldest
//! node.

/// The x86-64 features a build may assume (the x86-64-v2/v3/v4 levels' members that change
/// code generation), each with whether this build assumes it and whether this CPU has it.
#[cfg(target_arch = "x86_64")]
fn features() -> Vec<(&'static str, bool, bool)> {
    macro_rules! feature {
        ($name:tt) => {
            (
                $name,
                cfg!(target_feature = $name),
                std::arch::is_x86_feature_detected!($name),
            )
        };
    }
    vec![
        feature!("sse3"),
        feature!("ssse3"),
        feature!("sse4.1"),
        feature!("sse4.2"),
        feature!("popcnt"),
        feature!("avx"),
        feature!("avx2"),
        feature!("fma"),
        feature!("bmi1"),
        feature!("bmi2"),
        feature!("lzcnt"),
        feature!("movbe"),
        feature!("avx512f"),
        feature!("avx512bw"),
        feature!("avx512cd"),
        feature!("avx512dq"),
        feature!("avx512vl"),
    ]
}

/// The features the build assumes and this CPU lacks.
pub fn missing_features() -> Vec<&'static str> {
    #[cfg(target_arch = "x86_64")]
    {
        features()
            .into_iter()
            .filter(|&(_, built, here)| built && !here)
            .map(|(name, ..)| name)
            .collect()
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        Vec::new()
    }
}

/// Why this binary cannot run here, if it cannot.
pub fn refusal() -> Option<String> {
    let missing = missing_features();
    (!missing.is_empty()).then(|| {
        format!(
            "this hunting binary was built for a CPU with {} and this machine lacks them, so it \
             would stop with an illegal instruction. Rebuild it for the oldest machine it must run \
             on, e.g. `RUSTFLAGS=\"-C target-cpu=x86-64-v3\" cargo build --release -p hunting-cli` \
             (or x86-64-v2 for CPUs without AVX2), on any node",
            missing.join(", ")
        )
    })
}

#[cfg(test)]
mod tests {
    /// The build machine runs its own build: nothing is missing here (a test that would fail on
    /// a binary copied to an older CPU, which is the case the check exists for).
    #[test]
    fn the_build_machine_has_every_feature_the_build_assumes() {
        assert_eq!(super::missing_features(), Vec::<&str>::new());
    }
}
