//! Slurm, at the runner's edge: [`SlurmArray`] is the [`Scheduler`] that writes
//! `results/<design>/slurm/submit.sbatch` (one array task per chunk of the design's
//! [`ArrayPlan`]) and submits it with `sbatch`; [`queued_tasks`] asks `squeue` which of the
//! array's tasks are still queued or running, [`wait`] polls it with a bar of finished jobs, and
//! [`code_id`] names the build that tasks and shards must share. Each task runs
//! `hunting run-task`, and `hunting collect` merges the shards (the design crate's `run_task` and
//! `collect`, which know no batch system).
//!
//! Only `squeue` is polled, not `sacct`: `sacct` needs Slurm's accounting database, which many
//! small clusters (and the CI's) do not run, and nothing here needs Slurm's verdict on a task.
//! A task that has left the queue is over, and whether its jobs are done is read from its
//! shard, which is the truth a task's exit code only summarises.

use std::collections::BTreeSet;
use std::fs::File;
use std::io::{IsTerminal, Write};
use std::path::{Path, PathBuf};
use std::process::Command;
use std::sync::OnceLock;
use std::time::{Duration, Instant};

use anyhow::{Context, bail};
use hunting_design::{
    ARRAY_DIR, ArrayOptions, ArrayPlan, DEFAULT_CHUNK, DEFAULT_MAX_ARRAY_SIZE, ResultsStore,
    Scheduler, Work, array_ranges, finished_jobs,
};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use crate::cli::SlurmArgs;

/// The batch script's name in `results/<design>/slurm/`.
pub const SCRIPT: &str = "submit.sbatch";
/// The copy of the design file the tasks validate again, in `results/<design>/slurm/`.
pub const DESIGN_COPY: &str = "design.json";

/// Submits a design's work as a Slurm job array.
#[derive(Debug, Clone)]
pub struct SlurmArray {
    args: SlurmArgs,
    design_file: PathBuf,
    threads: usize,
    code: String,
}

/// What [`SlurmArray`] did.
#[derive(Debug, Clone)]
pub struct Submission {
    /// The batch script.
    pub script: PathBuf,
    /// The plan written beside it.
    pub plan: ArrayPlan,
    /// The `--array` value, e.g. `0-5%2`.
    pub array: String,
    /// The array job id `sbatch` gave; `None` on a dry run.
    pub job_id: Option<String>,
}

impl SlurmArray {
    /// An array for `design_file` (already validated), `threads` worker threads per task unless
    /// `--cpus-per-task` says otherwise.
    pub fn new(args: &SlurmArgs, design_file: &Path, threads: usize) -> anyhow::Result<Self> {
        if !args.dry_run {
            // Before anything is written: no half-made submission when Slurm is not there.
            require_command("sbatch")?;
        }
        Ok(Self {
            args: args.clone(),
            design_file: design_file.to_path_buf(),
            threads: args.cpus_per_task.map_or(threads, usize::from),
            code: code_id()?,
        })
    }
}

impl Scheduler for SlurmArray {
    type Outcome = Submission;
    type Error = anyhow::Error;

    fn schedule(&self, work: &Work<'_>) -> anyhow::Result<Submission> {
        if !self.args.dry_run {
            require_command("sbatch")?;
        }
        let dir = work.dir;
        // design.resolved.json, detail/ and jobs.jsonl, as a local run starts them.
        ResultsStore::open(dir, work.design)
            .with_context(|| format!("preparing {}", dir.display()))?;
        let slurm = dir.join(ARRAY_DIR);
        let logs = slurm.join("logs");
        std::fs::create_dir_all(&logs).with_context(|| format!("creating {}", logs.display()))?;
        let copy = slurm.join(DESIGN_COPY);
        // The copy the tasks read lies in another folder: its `solver.vehicle` is written as
        // the absolute path the design's own folder gives (crate::loading::design_relative).
        let text = std::fs::read_to_string(&self.design_file)
            .with_context(|| format!("reading {}", self.design_file.display()))?;
        let mut value: serde_json::Value = serde_json::from_str(&text)
            .with_context(|| format!("{}: malformed JSON", self.design_file.display()))?;
        if let Some(serde_json::Value::String(path)) =
            value.get("solver").and_then(|s| s.get("vehicle"))
        {
            let resolved = crate::loading::design_relative(&self.design_file, path);
            let absolute = std::path::absolute(&resolved).unwrap_or(resolved);
            value["solver"]["vehicle"] = serde_json::Value::String(absolute.display().to_string());
        }
        let copied = serde_json::to_string_pretty(&value)?;
        std::fs::write(&copy, copied).with_context(|| {
            format!(
                "copying {} to {}",
                self.design_file.display(),
                copy.display()
            )
        })?;
        let plan = ArrayPlan::new(
            work.design,
            &work.chains,
            &ArrayOptions {
                chunk: self.args.chunk.map_or(DEFAULT_CHUNK, |c| c as usize),
                threads: self.threads,
                program: env!("CARGO_BIN_NAME").to_string(),
                version: env!("CARGO_PKG_VERSION").to_string(),
                code: self.code.clone(),
            },
        );
        plan.write(dir)?;
        let array = match self.args.max_parallel {
            Some(k) => format!("0-{}%{k}", plan.tasks.len() - 1),
            None => format!("0-{}", plan.tasks.len() - 1),
        };
        let script = slurm.join(SCRIPT);
        let text = batch_script(&ScriptSpec {
            design: &work.design.name,
            dir: &absolute(dir)?,
            cwd: &std::env::current_dir().context("the current directory")?,
            exe: &std::env::current_exe().context("locating the hunting executable")?,
            array: &array,
            tasks: plan.tasks.len(),
            chunk: plan.chunk,
            jobs: plan.total_jobs,
            threads: self.threads,
            args: &self.args,
        });
        std::fs::write(&script, text).with_context(|| format!("writing {}", script.display()))?;
        let job_id = if self.args.dry_run {
            None
        } else {
            Some(sbatch(&[], &script)?)
        };
        Ok(Submission {
            script,
            plan,
            array,
            job_id,
        })
    }
}

/// Prints what was submitted; with `--wait`, waits until the array has left the queue.
pub fn report_submission(
    out: &mut impl Write,
    args: &SlurmArgs,
    dir: &Path,
    submission: &Submission,
) -> anyhow::Result<SubmissionEnd> {
    let plan = &submission.plan;
    if plan.tasks.len() > DEFAULT_MAX_ARRAY_SIZE {
        eprintln!(
            "warning: {} tasks exceed Slurm's default MaxArraySize of {DEFAULT_MAX_ARRAY_SIZE}; \
             a cluster with the default refuses the array (raise --chunk)",
            plan.tasks.len()
        );
    }
    if args.dry_run {
        let text = std::fs::read_to_string(&submission.script)
            .with_context(|| format!("reading {}", submission.script.display()))?;
        write!(out, "{text}")?;
    }
    writeln!(
        out,
        "{}: {} jobs in {} array tasks of up to {} jobs (--array={}, {} threads each)",
        submission.script.display(),
        plan.total_jobs,
        plan.tasks.len(),
        plan.chunk,
        submission.array,
        plan.threads,
    )?;
    let Some(job_id) = &submission.job_id else {
        writeln!(
            out,
            "dry run: nothing submitted; submit with: sbatch {}",
            submission.script.display()
        )?;
        return Ok(SubmissionEnd::DryRun);
    };
    writeln!(out, "submitted array job {job_id}")?;
    writeln!(
        out,
        "each task appends to {}/shards/task-<id>.jsonl; gather them with: hunting collect {}",
        dir.display(),
        dir.display()
    )?;
    if args.wait {
        wait(dir, plan)?;
        return Ok(SubmissionEnd::Finished);
    }
    Ok(SubmissionEnd::Submitted)
}

/// How a submission ended: the runner decides what follows (collecting a finished array).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SubmissionEnd {
    /// `--dry-run`: the script was written, nothing submitted.
    DryRun,
    /// Submitted; the tasks run on.
    Submitted,
    /// `--wait`: submitted and every task has left the queue.
    Finished,
}

/// The build of this program: its version and the blake3 hash of its executable. Tasks refuse
/// to run under another build than the one that submitted the array, and `collect` refuses
/// shard records written by another, since another build may give other numbers. Hashing the
/// executable takes about a second for an unstripped debug build; it is done once per process.
pub fn code_id() -> anyhow::Result<String> {
    static CODE: OnceLock<String> = OnceLock::new();
    if let Some(code) = CODE.get() {
        return Ok(code.clone());
    }
    let exe = std::env::current_exe().context("locating the hunting executable")?;
    let file = File::open(&exe).with_context(|| format!("reading {}", exe.display()))?;
    let mut hasher = blake3::Hasher::new();
    hasher
        .update_reader(file)
        .with_context(|| format!("reading {}", exe.display()))?;
    let code = format!(
        "{} {} blake3:{}",
        env!("CARGO_BIN_NAME"),
        env!("CARGO_PKG_VERSION"),
        hasher.finalize().to_hex()
    );
    Ok(CODE.get_or_init(|| code).clone())
}

/// Everything the batch script says.
struct ScriptSpec<'a> {
    design: &'a str,
    dir: &'a Path,
    cwd: &'a Path,
    exe: &'a Path,
    array: &'a str,
    tasks: usize,
    chunk: usize,
    jobs: usize,
    threads: usize,
    args: &'a SlurmArgs,
}

/// The comment every task of a results directory's arrays carries, so that `squeue` finds
/// them again (resubmissions included) without a job id.
fn comment(dir: &Path) -> String {
    format!("hunting:{}", dir.display())
}

/// The text of `submit.sbatch`.
fn batch_script(s: &ScriptSpec<'_>) -> String {
    let mut options = vec![
        format!("--job-name=hunting-{}", s.design),
        format!("--array={}", s.array),
        format!("--cpus-per-task={}", s.threads),
        format!(
            "--output={}",
            s.dir.join(ARRAY_DIR).join("logs/task-%a.%A.out").display()
        ),
        format!("--chdir={}", s.cwd.display()),
        format!("--comment={}", comment(s.dir)),
    ];
    if let Some(p) = &s.args.partition {
        options.push(format!("--partition={p}"));
    }
    if let Some(t) = &s.args.time {
        options.push(format!("--time={t}"));
    }
    options.extend(s.args.sbatch_arg.iter().cloned());
    let mut text = format!(
        "#!/bin/bash\n\
         # Written by `hunting run --slurm` for design `{design}`: {jobs} jobs in {tasks} array\n\
         # tasks of up to {chunk} jobs (the plan: slurm/plan.json). Each task solves its chunk into\n\
         # shards/task-<id>.jsonl, skipping jobs already there; `hunting collect {dir}` merges the\n\
         # shards. Resubmit some tasks only with: sbatch --array=IDS {script}\n",
        design = s.design,
        jobs = s.jobs,
        tasks = s.tasks,
        chunk = s.chunk,
        dir = s.dir.display(),
        script = s.dir.join(ARRAY_DIR).join(SCRIPT).display(),
    );
    for o in &options {
        text.push_str("#SBATCH ");
        text.push_str(&sbatch_word(o));
        text.push('\n');
    }
    text.push_str(&format!(
        "set -eu\nexec {} run-task {} --task \"$SLURM_ARRAY_TASK_ID\" --threads \"${{SLURM_CPUS_PER_TASK:-{}}}\"\n",
        shell_quote(&s.exe.display().to_string()),
        shell_quote(&s.dir.display().to_string()),
        s.threads,
    ));
    text
}

/// An `#SBATCH` option word: quoted when it holds white space (sbatch reads these lines as
/// words, with double quotes).
fn sbatch_word(word: &str) -> String {
    if word.chars().any(char::is_whitespace) {
        match word.split_once('=') {
            Some((k, v)) => format!("{k}=\"{v}\""),
            None => format!("\"{word}\""),
        }
    } else {
        word.to_string()
    }
}

/// A word for the shell: single-quoted, with `'` as `'\''`.
fn shell_quote(word: &str) -> String {
    format!("'{}'", word.replace('\'', r"'\''"))
}

fn absolute(path: &Path) -> anyhow::Result<PathBuf> {
    std::path::absolute(path).with_context(|| format!("making {} absolute", path.display()))
}

/// Fails with a message naming `name` when it cannot be run (not on PATH).
pub fn require_command(name: &str) -> anyhow::Result<()> {
    match Command::new(name).arg("--version").output() {
        Ok(_) => Ok(()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => bail!(
            "`{name}` was not found on PATH: it is Slurm's, and it is needed to talk to the \
             cluster (on a machine without Slurm, `hunting run --slurm --dry-run` writes the \
             batch script without submitting it)"
        ),
        Err(e) => Err(e).with_context(|| format!("running `{name} --version`")),
    }
}

/// Submits `script` with `sbatch --parsable [extra…]` and returns the job id.
pub fn sbatch(extra: &[String], script: &Path) -> anyhow::Result<String> {
    require_command("sbatch")?;
    let output = Command::new("sbatch")
        .arg("--parsable")
        .args(extra)
        .arg(script)
        .output()
        .context("running sbatch")?;
    if !output.status.success() {
        bail!(
            "sbatch {} failed ({}): {}",
            script.display(),
            output.status,
            String::from_utf8_lossy(&output.stderr).trim()
        );
    }
    // `--parsable` prints `jobid` or `jobid;cluster`.
    let stdout = String::from_utf8_lossy(&output.stdout);
    let id = stdout
        .trim()
        .split(';')
        .next()
        .unwrap_or_default()
        .to_string();
    if id.is_empty() {
        bail!("sbatch {} printed no job id", script.display());
    }
    Ok(id)
}

/// The array task ids of `dir`'s arrays that Slurm still has queued or running (by the
/// script's `--comment`). `None` when `squeue` is not on PATH.
pub fn queued_tasks(dir: &Path) -> anyhow::Result<Option<BTreeSet<usize>>> {
    let want = comment(&absolute(dir)?);
    let output = match Command::new("squeue")
        // Only this user's jobs (`--me`, Slurm ≥ 20.11): a large cluster's queue is long.
        .args(["--me", "--noheader", "--array", "--format=%K|%k"])
        .output()
    {
        Ok(output) => output,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(None),
        Err(e) => return Err(e).context("running squeue"),
    };
    if !output.status.success() {
        bail!(
            "squeue failed ({}): {}",
            output.status,
            String::from_utf8_lossy(&output.stderr).trim()
        );
    }
    Ok(Some(parse_queued(
        &String::from_utf8_lossy(&output.stdout),
        &want,
    )))
}

/// The task ids in `squeue --array --format=%K|%k` output whose comment is `want`.
fn parse_queued(stdout: &str, want: &str) -> BTreeSet<usize> {
    let mut tasks = BTreeSet::new();
    for line in stdout.lines() {
        let Some((task, comment)) = line.split_once('|') else {
            continue;
        };
        if comment.trim() != want {
            continue;
        }
        // A pending array not yet split shows its ranges, e.g. `3-5%2`; expand them.
        let task = task
            .trim()
            .trim_matches(|c| c == '[' || c == ']')
            .split('%')
            .next()
            .unwrap_or_default();
        for part in task.split(',') {
            match part.split_once('-') {
                Some((a, b)) => {
                    if let (Ok(a), Ok(b)) = (a.parse::<usize>(), b.parse::<usize>()) {
                        tasks.extend(a..=b);
                    }
                }
                None => {
                    if let Ok(t) = part.parse::<usize>() {
                        tasks.insert(t);
                    }
                }
            }
        }
    }
    tasks
}

/// Waits until none of `dir`'s array tasks is queued or running, polling `squeue` every 2 s at
/// first and backing off to every 30 s (a scheduler is shared: sites ask for slow polling),
/// with a bar (or plain lines) of finished jobs counted from the shards.
pub fn wait(dir: &Path, plan: &ArrayPlan) -> anyhow::Result<()> {
    require_command("squeue")?;
    let total = plan.total_jobs as u64;
    let bar = std::io::stderr().is_terminal().then(|| {
        let bar = ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr());
        let style = ProgressStyle::with_template(
            "{bar:40.cyan/blue} {pos}/{len} jobs  {elapsed_precise}  {msg}",
        )
        .unwrap_or_else(|_| ProgressStyle::default_bar());
        bar.set_style(style);
        bar
    });
    let started = Instant::now();
    let mut last = None;
    loop {
        let queued = queued_tasks(dir)?.unwrap_or_default();
        let done = finished_jobs(dir, plan)? as u64;
        let message = format!("{} tasks queued or running", queued.len());
        match &bar {
            Some(bar) => {
                bar.set_position(done);
                bar.set_message(message);
            }
            None if last != Some((done, queued.len())) => {
                eprintln!("[{done}/{total}] jobs finished, {message}");
            }
            None => {}
        }
        last = Some((done, queued.len()));
        if queued.is_empty() {
            break;
        }
        let elapsed = started.elapsed().as_secs_f64();
        std::thread::sleep(Duration::from_secs_f64((2.0 + elapsed / 10.0).min(30.0)));
    }
    if let Some(bar) = bar {
        bar.finish_and_clear();
    }
    Ok(())
}

/// The `--array` throttle (`%K`) of a written batch script, if it has one.
pub fn script_throttle(script: &Path) -> Option<String> {
    let text = std::fs::read_to_string(script).ok()?;
    text.lines()
        .find_map(|l| l.strip_prefix("#SBATCH --array="))
        .and_then(|a| a.split_once('%'))
        .map(|(_, k)| k.trim().to_string())
}

/// The line that resubmits only `tasks` of `dir`'s array.
pub fn resubmit_line(dir: &Path, tasks: &[usize]) -> String {
    let script = dir.join(ARRAY_DIR).join(SCRIPT);
    let throttle = script_throttle(&script)
        .map(|k| format!("%{k}"))
        .unwrap_or_default();
    format!(
        "sbatch --array={}{throttle} {}",
        array_ranges(tasks),
        script.display()
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_batch_script_runs_one_task_of_the_plan_with_the_site_options() {
        let args = SlurmArgs {
            slurm: true,
            partition: Some("rail".into()),
            time: Some("30:00".into()),
            sbatch_arg: vec!["--account=dyn".into(), "--constraint=a b".into()],
            ..Default::default()
        };
        let text = batch_script(&ScriptSpec {
            design: "l49",
            dir: Path::new("/data/results/l49"),
            cwd: Path::new("/data"),
            exe: Path::new("/opt/it's/hunting"),
            array: "0-2%2",
            tasks: 3,
            chunk: 100,
            jobs: 294,
            threads: 4,
            args: &args,
        });
        insta::assert_snapshot!(text);
    }

    #[test]
    fn queued_tasks_are_read_from_squeue_lines_with_our_comment() {
        let out = "4|hunting:/r/smoke\n3-5%2|hunting:/r/smoke\n7|hunting:/r/other\nN/A|x\n\
                   [9,11-12%1]|hunting:/r/smoke\n";
        let tasks: Vec<usize> = parse_queued(out, "hunting:/r/smoke").into_iter().collect();
        assert_eq!(tasks, vec![3, 4, 5, 9, 11, 12]);
        assert!(parse_queued("", "hunting:/r/smoke").is_empty());
    }

    #[test]
    fn quoting() {
        assert_eq!(shell_quote("a'b"), r"'a'\''b'");
        assert_eq!(sbatch_word("--x=a b"), "--x=\"a b\"");
        assert_eq!(sbatch_word("--x=ab"), "--x=ab");
    }
}
