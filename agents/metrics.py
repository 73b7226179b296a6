"""Training metrics: one JSON object per line in ``metrics.jsonl``, and TensorBoard events.

Rows: ``{"kind": "episode" | "train" | "eval", "step": N, ...}``. On resume the rows
after the checkpoint's step are dropped and TensorBoard is told to purge them too.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from tensorboardX import SummaryWriter


class Metrics:
    def __init__(self, run_dir: Path, resume_step: int | None = None):
        Path(run_dir).mkdir(parents=True, exist_ok=True)
        self.path = Path(run_dir) / "metrics.jsonl"
        if resume_step is not None and self.path.exists():
            keep = [line for line, row in zip(*_rows(self.path), strict=True)
                    if row["step"] <= resume_step]
            self.path.write_text("".join(line + "\n" for line in keep))
        self.file = open(self.path, "a", encoding="utf-8")  # noqa: SIM115 - closed in close()
        self.tb = SummaryWriter(str(Path(run_dir) / "tensorboard"), purge_step=resume_step,
                                flush_secs=10)

    def log(self, kind: str, step: int, **values: float) -> None:
        self.file.write(json.dumps({"kind": kind, "step": step, **values}) + "\n")
        for k, v in values.items():
            if isinstance(v, (int, float)) and not isinstance(v, bool):
                self.tb.add_scalar(f"{kind}/{k}", v, step)

    def flush(self, sync: bool = False) -> None:
        """Write the rows out (``sync``: to the disk, before a checkpoint)."""
        self.file.flush()
        if sync:
            os.fsync(self.file.fileno())
        self.tb.flush()

    def close(self) -> None:
        self.file.close()
        self.tb.close()


class NullMetrics:
    """Metrics that go nowhere: for measuring the training loop without its logging."""

    def log(self, *args, **values) -> None:
        pass

    def flush(self, sync: bool = False) -> None:
        pass

    def close(self) -> None:
        pass


def _rows(path: Path) -> tuple[list[str], list[dict]]:
    """The lines and rows of ``metrics.jsonl``. A torn last line (a kill while writing) is
    dropped; any other bad line is an error naming the file and the line."""
    lines = [line for line in path.read_text(encoding="utf-8").splitlines() if line]
    rows = []
    for i, line in enumerate(lines):
        try:
            rows.append(json.loads(line))
        except json.JSONDecodeError as e:
            if i == len(lines) - 1:
                return lines[:-1], rows
            raise ValueError(f"{path}: line {i + 1} is not JSON ({e})") from None
    return lines, rows


def read_metrics(run_dir: Path) -> list[dict]:
    path = Path(run_dir) / "metrics.jsonl"
    if not path.is_file():
        raise FileNotFoundError(f"{run_dir}: no metrics.jsonl; is this a zenbots run directory?")
    return _rows(path)[1]
