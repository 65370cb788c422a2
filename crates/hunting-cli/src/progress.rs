//! Progress display: an indicatif bar on a terminal, plain lines otherwise (logs, CI).

use std::io::{IsTerminal, Write};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};

use hunting_design::{JobCounts, JobRecord, JobStatus, Progress};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

/// Reports on stderr.
#[derive(Debug)]
pub struct Reporter {
    bar: Option<ProgressBar>,
    done: AtomicUsize,
    failed: AtomicUsize,
    total: AtomicUsize,
}

impl Reporter {
    /// A bar if stderr is a terminal, else plain lines.
    pub fn new() -> Self {
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = ProgressBar::with_draw_target(Some(0), ProgressDrawTarget::stderr());
            let style = ProgressStyle::with_template(
                "{bar:40.cyan/blue} {pos}/{len} jobs  {per_sec}  ETA {eta}  {msg}",
            )
            .unwrap_or_else(|_| ProgressStyle::default_bar());
            bar.set_style(style);
            bar
        });
        Self {
            bar,
            done: AtomicUsize::new(0),
            failed: AtomicUsize::new(0),
            total: AtomicUsize::new(0),
        }
    }
}

impl Progress for Reporter {
    /// Called once per set of jobs (the array, then its confirmation run): each adds its jobs
    /// to the bar.
    fn start(&self, total: usize, skipped: usize) {
        let to_run = total - skipped;
        let all = self.total.fetch_add(to_run, Ordering::SeqCst) + to_run;
        match &self.bar {
            Some(bar) => {
                bar.set_length(all as u64);
                bar.set_message(format!("failed {}", self.failed.load(Ordering::SeqCst)));
            }
            None => eprintln!("{to_run} jobs to run ({skipped} of {total} already done)"),
        }
    }

    fn job_done(&self, record: &JobRecord) {
        let done = self.done.fetch_add(1, Ordering::SeqCst) + 1;
        let failed =
            self.failed.load(Ordering::SeqCst) + usize::from(record.status == JobStatus::Failed);
        if record.status == JobStatus::Failed {
            self.failed.fetch_add(1, Ordering::SeqCst);
        }
        match &self.bar {
            Some(bar) => {
                bar.inc(1);
                bar.set_message(format!("failed {failed}"));
            }
            None => {
                let total = self.total.load(Ordering::SeqCst);
                let what = match (&record.status, &record.error) {
                    (JobStatus::Failed, Some(e)) => format!("failed: {e}"),
                    _ => "ok".to_string(),
                };
                // One write per line: stderr is unbuffered, and eprintln! would make ~15
                // system calls of each line (strace: 2374 writes for the 157 linear jobs).
                let line = format!(
                    "[{done}/{total}] {} {what} ({:.2} s, failed {failed})\n",
                    record.job_id, record.wall_time_s
                );
                let _ = std::io::stderr().write_all(line.as_bytes());
            }
        }
    }

    fn finish(&self, counts: &JobCounts) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
        eprintln!(
            "{} jobs: {} ok, {} failed, {} skipped",
            counts.total, counts.ok, counts.failed, counts.skipped
        );
    }
}

/// Warns on stderr about a shard's torn last line and unreadable lines.
pub fn report_shard_lines(shard: &Path, torn: Option<usize>, unreadable: &[usize]) {
    if let Some(line) = torn {
        eprintln!(
            "warning: {} line {line} is a torn last line (a task killed while writing it, or \
             still writing it): ignored, left in place, and its job counts as not done",
            shard.display()
        );
    }
    if !unreadable.is_empty() {
        eprintln!(
            "warning: {} has unreadable lines {unreadable:?} (left in place, ignored)",
            shard.display()
        );
    }
}
