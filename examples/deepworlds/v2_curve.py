"""find_and_avoid_v2's learning curve under zenbots beside deepworlds' own, per difficulty.

    python examples/deepworlds/v2_curve.py ORIGINAL RUN [--window 65536] [--json]

ORIGINAL: deepworlds' `examples/find_and_avoid_v2/controllers/robot_supervisor_manager/
experiments/trained_agent` (the TensorBoard logs of the run its authors published); RUN:
the same folder in a run made by `examples/deepworlds/run.sh` (OUT/controllers/...). The
run's copy of the example holds deepworlds' logs too: event files whose names are in
ORIGINAL are skipped there. Both logs hold the trainer's own cumulative counters (episodes
ended, targets reached, collisions, timeouts); this prints them by window of environment
steps, so the two runs compare step for step. Needs `tensorboard`, the example's own
requirement.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

COUNTERS = {"ended": "rollout/reset count", "reached": "rollout/reach target count",
            "collisions": "rollout/collision termination count",
            "timeouts": "rollout/timeout count"}


def read_log(folder: Path, skip: set[str] = frozenset()) -> list[tuple[int, str, dict]]:
    """[(step, difficulty, {counter: cumulative value})] of one experiment folder, by step
    (the trainer's steps and counters run on across its difficulties)."""
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    out = []
    for sub in sorted(p for p in folder.iterdir() if p.is_dir() and p.name.startswith("diff_")):
        for f in sorted(sub.glob("events.out.tfevents.*")):
            if f.name in skip:
                continue
            acc = EventAccumulator(str(f), size_guidance={"scalars": 0})
            acc.Reload()
            if COUNTERS["ended"] not in acc.Tags()["scalars"]:
                continue
            series = {k: {e.step: e.value for e in acc.Scalars(t)} for k, t in COUNTERS.items()}
            for step in sorted(set.intersection(*(set(s) for s in series.values()))):
                out.append((step, sub.name.rsplit("_", 1)[0],
                            {k: series[k][step] for k in COUNTERS}))
    return sorted(out, key=lambda x: x[0])


def windows(log: list[tuple[int, str, dict]], size: int) -> dict[int, dict]:
    """{window's end: its difficulty, the log's last step in it and the counters' increments
    over it}, windows of `size` steps from step 0 (the last may end early, with the log)."""
    rows, before, i = {}, dict.fromkeys(COUNTERS, 0.0), 0
    if not log:
        return rows
    for edge in range(size, log[-1][0] + size, size):
        last = None
        while i < len(log) and log[i][0] <= edge:
            last, i = log[i], i + 1
        if last is None:
            continue
        rows[edge] = {"difficulty": last[1], "last_step": last[0],
                      **{k: int(last[2][k] - before[k]) for k in COUNTERS}}
        before = last[2]
    return rows


def compare(original: Path, run: Path, size: int) -> list[dict]:
    """One row per window: zenbots' and deepworlds' increments side by side."""
    skip = {f.name for f in original.glob("diff_*/events.out.tfevents.*")}
    by = {"zenbots": windows(read_log(run, skip), size),
          "deepworlds": windows(read_log(original), size)}
    rows = []
    for edge in sorted(set(by["zenbots"]) | set(by["deepworlds"])):
        got = {n: by[n].get(edge, {}) for n in by}
        diff = got["zenbots"].get("difficulty") or got["deepworlds"]["difficulty"]
        rows.append({"steps": edge, "zenbots_last_step": got["zenbots"].get("last_step"),
                     "difficulty": diff,
                     **{f"{n}_{k}": got[n].get(k) for n in by for k in COUNTERS}})
    return rows


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("original", type=Path)
    p.add_argument("run", type=Path)
    p.add_argument("--window", type=int, default=65536, help="steps per row")
    p.add_argument("--json", action="store_true", help="one JSON line per row")
    a = p.parse_args(argv)
    for folder in (a.original, a.run):
        if not folder.is_dir():
            p.error(f"{folder}: not a folder (an experiment's folder of TensorBoard logs)")
    rows = compare(a.original, a.run, a.window)
    if a.json:
        for r in rows:
            print(json.dumps(r))
        return 0
    print(f"{'difficulty':10} {'to step':>10}   zenbots: ended reached coll. timeout"
          f"   deepworlds: ended reached coll. timeout")
    for r in rows:
        cells = ["".join(f"{'-' if r[f'{n}_{k}'] is None else r[f'{n}_{k}']:>8}"
                         for k in COUNTERS) for n in ("zenbots", "deepworlds")]
        last = r["zenbots_last_step"]
        note = f"   (zenbots to step {last})" if last is not None and last < r["steps"] else ""
        print(f"{r['difficulty']:10} {r['steps']:>10}   {cells[0]}      {cells[1]}{note}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
