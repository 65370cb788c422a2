# hunting: critical speeds of high-speed railway cars. `just --list` explains each recipe.

# Run a design from designs/NAME.json (results in results/NAME), then write its report (reports/NAME); pass --fresh or --resume when results/NAME already holds a run
run-design NAME *ARGS:
    cargo run --release -p hunting-cli -- run designs/{{NAME}}.json {{ARGS}}
    cargo run --release -p hunting-cli -- report results/{{NAME}}

# Regenerate the report of a finished (or partly finished) run from its results alone
report NAME:
    cargo run --release -p hunting-cli -- report results/{{NAME}}

# Submit designs/NAME.json to Slurm as a job array (results/NAME/slurm/submit.sbatch), e.g. `just slurm l49 --chunk 100 --wait`
slurm NAME *ARGS:
    cargo run --release -p hunting-cli -- run designs/{{NAME}}.json --slurm {{ARGS}}

# Merge the shards of a Slurm run into results/NAME (jobs.jsonl, table, manifest) and list what is missing
collect NAME *ARGS:
    cargo run --release -p hunting-cli -- collect results/{{NAME}} {{ARGS}}

# CI's cluster test: a one-node Slurm cluster on localhost (as root; installs slurm-wlm and munge), the smoke design as an array
slurm-e2e:
    .ci/slurm-e2e

# Run every test of the workspace (the same command the README and CI use)
test:
    cargo test --workspace

# Fuzz every parser (design JSON, vehicle JSON, SIMPACK and two-column profiles, RSGEO) with N inputs per target, release build, one target at a time; prints each mutated target's accepted / rejected counts
fuzz N="1000000":
    PROPTEST_CASES={{N}} cargo test --release -p hunting-design --test it fuzz_ -- --test-threads=1 --nocapture
    PROPTEST_CASES={{N}} cargo test --release -p hunting-dynamics --test it fuzz_ -- --test-threads=1 --nocapture

# Run the criterion benchmarks (contact, rhs, Jacobian, eigenvalues, linear and nonlinear critical speeds)
bench:
    cargo bench -p hunting-dynamics

# Time a whole study (default the seed's L49) in a temporary folder: wall time, time per job by
# analysis and situation, peak RSS, and the 1- vs 2-thread speed-up of its linear half
bench-study DESIGN="designs/l49.json":
    python3 scripts/bench_study.py {{DESIGN}}

# Exactly what CI runs: fmt, clippy, tests, and the end-to-end smoke design through the binary
ci:
    .ci/run
