#!/usr/bin/env python3
"""Compare two results directories of the same design (e.g. a run before and after a refactor).

`table.csv` must be byte-identical; every `jobs.jsonl` (and `confirm.jsonl`) record must be
identical in every field except the times: `wall_time_s`, `finished_at`, and any `wall_time`
or `*_wall_s` key inside `stats`. Prints the first differences and exits 1 when there are any.

    python3 scripts/compare_results.py results/l49 /tmp/before/results/l49
"""

import json
import sys
from pathlib import Path

TIME_KEYS = {"wall_time_s", "finished_at", "wall_time", "wall_s"}


def strip_times(value):
    """The value with every time key removed, recursively."""
    if isinstance(value, dict):
        return {
            k: strip_times(v)
            for k, v in value.items()
            if k not in TIME_KEYS and not k.endswith("_wall_s")
        }
    if isinstance(value, list):
        return [strip_times(v) for v in value]
    return value


def records(path: Path):
    """job_id -> record without times (the latest record of a job wins, as the readers do)."""
    out = {}
    if not path.exists():
        return out
    for n, line in enumerate(path.read_text().splitlines(), 1):
        if not line.strip():
            continue
        try:
            r = json.loads(line)
        except json.JSONDecodeError as e:
            sys.exit(f"{path}:{n}: not JSON ({e})")
        out[r.get("job_id", f"line {n}")] = strip_times(r)
    return out


def first_difference(a, b, where=""):
    """Path and values of the first difference between two JSON values."""
    if type(a) is not type(b):
        return where, a, b
    if isinstance(a, dict):
        for k in sorted(set(a) | set(b)):
            if k not in a or k not in b:
                return f"{where}.{k}", a.get(k, "<absent>"), b.get(k, "<absent>")
            d = first_difference(a[k], b[k], f"{where}.{k}")
            if d:
                return d
        return None
    if isinstance(a, list):
        if len(a) != len(b):
            return f"{where}[len]", len(a), len(b)
        for i, (x, y) in enumerate(zip(a, b)):
            d = first_difference(x, y, f"{where}[{i}]")
            if d:
                return d
        return None
    return None if a == b else (where, a, b)


def main() -> int:
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    new, old = Path(sys.argv[1]), Path(sys.argv[2])
    bad = 0
    ta, tb = (new / "table.csv").read_bytes(), (old / "table.csv").read_bytes()
    if ta == tb:
        print("table.csv: byte-identical")
    else:
        bad += 1
        la, lb = ta.decode().splitlines(), tb.decode().splitlines()
        diff = [i for i, (x, y) in enumerate(zip(la, lb)) if x != y]
        print(f"table.csv: DIFFERS ({len(diff)} lines; {len(la)} vs {len(lb)} lines)")
        for i in diff[:5]:
            print(f"  line {i + 1}:\n    new {la[i]}\n    old {lb[i]}")
    for name in ("jobs.jsonl", "confirm.jsonl"):
        ra, rb = records(new / name), records(old / name)
        if set(ra) != set(rb):
            bad += 1
            print(f"{name}: job sets differ: only new {sorted(set(ra) - set(rb))[:5]}, "
                  f"only old {sorted(set(rb) - set(ra))[:5]}")
        differing = [j for j in sorted(set(ra) & set(rb)) if ra[j] != rb[j]]
        if differing:
            bad += 1
            print(f"{name}: {len(differing)} of {len(ra)} records differ beyond times")
            for j in differing[:5]:
                where, x, y = first_difference(ra[j], rb[j])
                print(f"  {j} at {where}: new {str(x)[:160]} / old {str(y)[:160]}")
        else:
            print(f"{name}: {len(ra)} records identical except times")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
