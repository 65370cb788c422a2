# hunting: critical speeds of high-speed railway cars. `just --list` explains each recipe.

# Run a design from designs/NAME.json (results in results/NAME), then write its report (reports/NAME)
run-design NAME *ARGS:
    cargo run --release -p hunting-cli -- run designs/{{NAME}}.json {{ARGS}}
    cargo run --release -p hunting-cli -- report results/{{NAME}}

# Regenerate the report of a finished (or partly finished) run from its results alone
report NAME:
    cargo run --release -p hunting-cli -- report results/{{NAME}}

# Run every test of the workspace (the same command the README and CI use)
test:
    cargo test --workspace

# Run the criterion benchmarks (contact evaluation, linear and nonlinear critical speed)
bench:
    cargo bench -p hunting-dynamics

# Exactly what CI runs: fmt, clippy, tests, and the end-to-end smoke design through the binary
ci:
    .ci/run
