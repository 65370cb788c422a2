//! The `hunting` binary: parses arguments, calls `run()`, maps errors to an exit code.
fn main() {
    println!("hunting");
}
