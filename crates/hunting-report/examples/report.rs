//! Writes a report from a results directory until `hunting report` lands in the CLI:
//! `cargo run -p hunting-report --example report -- results/<design> [reports]`.

use std::path::PathBuf;
use std::process::ExitCode;

fn main() -> ExitCode {
    let mut args = std::env::args_os().skip(1);
    let Some(results) = args.next().map(PathBuf::from) else {
        eprintln!("usage: report <results/DESIGN> [REPORTS_ROOT]");
        return ExitCode::from(2);
    };
    let root = args
        .next()
        .map_or_else(|| PathBuf::from("reports"), PathBuf::from);
    match hunting_report::generate(&results, &root) {
        Ok(dir) => {
            println!("report in {}", dir.join("index.html").display());
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
