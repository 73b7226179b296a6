"""The learning signal of a deepworlds run under zenbots, from its log.

    python examples/deepworlds/summarize.py runs/deepworlds/cartpole_er [...]

For each run folder (examples/deepworlds/run.sh's OUT): episodes played, mean score of the
first and the last 100, whether the runner printed its own "solved" line and after how
many episodes, the test episodes' mean reward, the mean of each block of 50 and of 500
episodes (the moving averages deepworlds' own plots draw: 50 for most examples, 500 for the
Panda), and the wall clock. Prints one JSON line per run.
"""

import json
import re
import sys
from pathlib import Path

SCORE = re.compile(r"Episode #?\s*(\d+)\s+score:?\s*(-?[\d.]+)")
TEST = re.compile(r"Reward accumulated\s*=\s*(-?[\d.]+)")
SOLVED = ("Task is solved", "======== + Solved + ========")


def summary(folder: Path) -> dict:
    lines = (folder / "log.txt").read_text(errors="replace").splitlines()
    scores, solved_at, tests = [], None, []
    for line in lines:
        if m := SCORE.search(line):
            scores.append(float(m[2]))
        elif m := TEST.search(line):
            tests.append(float(m[1]))
        if solved_at is None and line.startswith("Task is solved"):
            solved_at = len(scores)
    wall = (folder / "time.txt").read_text().strip() if (folder / "time.txt").exists() else ""

    def mean(xs):
        return round(sum(xs) / len(xs), 3) if xs else None

    return {"run": folder.name, "episodes": len(scores), "first_100": mean(scores[:100]),
            "last_100": mean(scores[-100:]), "solved_after": solved_at,
            "by_50": [mean(scores[i:i + 50]) for i in range(0, len(scores), 50)],
            "by_500": [mean(scores[i:i + 500]) for i in range(0, len(scores), 500)],
            "targets_reached": sum("+ Solved +" in x for x in lines),
            "test_episodes": len(tests), "test_mean": mean(tests), "wall": wall,
            "tracebacks": sum(x.startswith("Traceback") for x in lines)}


if __name__ == "__main__":
    for arg in sys.argv[1:]:
        print(json.dumps(summary(Path(arg))))
