#!/usr/bin/env python3
"""Benchmark of a whole study (`just bench-study`): runs a design (default designs/l49.json)
with the release binary in a temporary folder and prints

- the wall time of `hunting run --report` and its peak resident memory (ru_maxrss of that
  process, from `wait4`);
- the time per job by analysis and situation, median and max (each job runs on one
  worker thread, so its wall time is its CPU time unless the machine is oversubscribed);
- the 1- versus 2-thread speed-up of the whole study (one run on 1 thread right after the
  run on 2) and of the design's linear half (from the medians and from the fastest of
  REPEATS runs each), and whether the tables of 1 and 2 threads are byte-identical.

Measure on an idle machine and say so: other processes inflate every figure here.
HUNTING_BIN=path runs another binary instead of this checkout's release build.
"""

import csv
import json
import os
import pathlib
import resource
import statistics
import subprocess
import sys
import tempfile
import time

ROOT = pathlib.Path(__file__).resolve().parent.parent
# HUNTING_BIN=path times another build (an A/B against an older commit's binary) and skips
# the `cargo build`.
BIN = pathlib.Path(os.environ.get("HUNTING_BIN", ROOT / "target" / "release" / "hunting"))
# Runs of the linear half on 1 and on 2 threads each.
REPEATS = 9


def run(args, log: pathlib.Path):
    """Runs the binary (its output to `log`); returns (wall seconds, peak RSS of this run in
    MiB). The peak is the run's own (`wait4` on its pid), not RUSAGE_CHILDREN, which would
    also hold the `cargo build` that ran before it (rustc's peak: 545 MiB read as the
    study's before this was fixed)."""
    t = time.perf_counter()
    with open(log, "w") as out:
        child = subprocess.Popen([str(BIN), *args], stdout=out, stderr=subprocess.STDOUT)
        _, status, usage = os.wait4(child.pid, 0)
        child.returncode = os.waitstatus_to_exitcode(status)
    wall = time.perf_counter() - t
    if child.returncode not in (0, 1):  # 1: some jobs failed, reported below
        sys.exit(f"hunting {' '.join(args)} exited with {child.returncode}:\n"
                 + "\n".join(log.read_text().splitlines()[-20:]))
    return wall, usage.ru_maxrss / 1024


def jobs(results: pathlib.Path):
    return [json.loads(l) for l in (results / "jobs.jsonl").read_text().splitlines() if l.strip()]


def main():
    design_path = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else ROOT / "designs" / "l49.json")
    if "HUNTING_BIN" not in os.environ:
        subprocess.run(
            ["cargo", "build", "--release", "-q", "-p", "hunting-cli"], cwd=ROOT, check=True
        )
    design = json.loads(design_path.read_text())
    name = design["name"]
    with tempfile.TemporaryDirectory(prefix="hunting-bench-") as tmp:
        tmp = pathlib.Path(tmp)
        wall, rss = run(
            ["run", str(design_path), "--threads", "2", "--results", str(tmp / "results"),
             "--report", str(tmp / "reports")],
            tmp / "study.log",
        )
        records = jobs(tmp / "results" / name)
        confirm = tmp / "results" / name / "confirm.jsonl"
        confirm_records = [json.loads(l) for l in confirm.read_text().splitlines() if l.strip()] \
            if confirm.exists() else []
        confirmed = len(confirm_records)
        print(f"study {design_path.name}: {len(records)} jobs"
              + (f" and {confirmed} confirmation jobs" if confirmed else "")
              + f", {wall:.1f} s wall on 2 threads (report included), peak RSS {rss:.0f} MiB")
        failed = [r["job_id"] for r in records if r["status"] != "ok"]
        if failed:
            print(f"  {len(failed)} jobs failed: {', '.join(failed[:10])}")
        groups = {}
        for r in records:
            groups.setdefault((r["analysis"], r["situation"]), []).append(r["wall_time_s"])
        print(f"  {'analysis':<10} {'situation':<9} {'jobs':>4} {'median s':>9} {'max s':>8} {'total s':>8}")
        for (analysis, situation), times in sorted(groups.items()):
            print(f"  {analysis:<10} {situation:<9} {len(times):>4} {statistics.median(times):>9.3f} "
                  f"{max(times):>8.3f} {sum(times):>8.1f}")
        cpu = sum(r["wall_time_s"] for r in records)
        # The packing counts the confirmation jobs too: they run on the same two workers
        # (before, it left them out and read 1.10 where the packing was 1.01, L49 12-20).
        cpu_all = cpu + sum(r["wall_time_s"] for r in confirm_records)
        print(f"  job time in total {cpu:.1f} s"
              + (f", {cpu_all - cpu:.1f} s more in the confirmation jobs" if confirmed else "")
              + f"; wall × 2 threads / all job time = {2 * wall / cpu_all:.2f}"
              " (1.00 is perfect packing)")

        # The whole study once more on 1 thread, right after: its speed-up is the one an
        # engineer sees. The jobs' own time barely grows when two run at once (L49,
        # 12-20: 168.6 s of job time on 1 thread, 170.3 s on 2), so what it measures is
        # the packing and the serial parts (the contact table, the report).
        wall1, _ = run(
            ["run", str(design_path), "--threads", "1", "--results", str(tmp / "results1"),
             "--report", str(tmp / "reports1")],
            tmp / "study1.log",
        )
        same = (tmp / "results" / name / "table.csv").read_bytes() == \
            (tmp / "results1" / name / "table.csv").read_bytes()
        print(f"whole study on 1 thread: {wall1:.1f} s; speed-up 1 -> 2 threads {wall1 / wall:.2f}; "
              f"tables {'byte-identical' if same else 'DIFFER'}")

        if "linear" in design["analyses"]:
            linear = dict(design, name=f"{name}-linear", analyses=["linear"])
            lin_path = tmp / f"{name}-linear.json"
            lin_path.write_text(json.dumps(linear))
            # The linear half takes ~1 s on 2 threads, so one noisy moment on the host moves a
            # single ratio by 0.3 or more (measured: 1.40, 1.74 and 1.80 in three runs of one
            # build; 1.49-2.01 in nine runs on 2026-12-20). The runs alternate 1 and 2
            # threads, REPEATS of each. Two estimates: the ratio of the medians, and the
            # ratio of the fastest runs, which estimates the idle machine (another guest on
            # the host only ever adds time; the usual rule for compute-bound timings).
            walls = {1: [], 2: []}
            tables = {}
            for k in range(REPEATS):
                for threads in (1, 2):
                    out = tmp / f"lin{threads}-{k}"
                    wall_k, _ = run(["run", str(lin_path), "--threads", str(threads),
                                     "--results", str(out)], tmp / f"lin{threads}-{k}.log")
                    walls[threads].append(wall_k)
                    tables.setdefault(threads, (out / linear["name"] / "table.csv").read_bytes())
            same = tables[1] == tables[2]
            one, two = statistics.median(walls[1]), statistics.median(walls[2])
            fast1, fast2 = min(walls[1]), min(walls[2])
            print(f"linear half, median of {REPEATS} runs each: {one:.2f} s on 1 thread, "
                  f"{two:.2f} s on 2: speed-up {one / two:.2f}; fastest runs {fast1:.2f} s "
                  f"and {fast2:.2f} s: speed-up {fast1 / fast2:.2f} (single runs: "
                  + ", ".join(f"{a / b:.2f}" for a, b in zip(walls[1], walls[2]))
                  + f"); tables {'byte-identical' if same else 'DIFFER'}")
    load = os.getloadavg()
    print(f"load average after the run: {load[0]:.2f} {load[1]:.2f} {load[2]:.2f} "
          f"({os.cpu_count()} CPUs)")


if __name__ == "__main__":
    main()
