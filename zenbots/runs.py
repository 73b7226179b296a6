"""Run directories: which world, scheme and preset a run trains, and its env factory.

``<run>/run.json`` records what ``zenbots train`` was asked, so ``--resume``, ``eval``,
``render`` and ``plot`` need only the directory.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path

from robot_controller.launch import import_ref
from worlds import World, load_world

SCHEMES = ("two-process", "single-process")


@dataclass
class RunSpec:
    world: str
    scheme: str = "two-process"
    preset: str = "seed"
    seed: int = 0
    steps: int = 100_000
    eval_every: int = 10_000
    eval_episodes: int = 10
    checkpoint_every: int = 10_000
    log_every: int = 1_000
    env: dict = field(default_factory=dict)  # keyword arguments of the env class

    def save(self, run_dir: Path) -> None:
        run_dir.mkdir(parents=True, exist_ok=True)
        (run_dir / "run.json").write_text(json.dumps(dataclasses.asdict(self), indent=2) + "\n")

    @classmethod
    def load(cls, run_dir: Path) -> RunSpec:
        path = Path(run_dir) / "run.json"
        if not path.is_file():
            raise FileNotFoundError(f"{run_dir}: no run.json; is this a zenbots run directory?")
        return cls(**json.loads(path.read_text()))


def env_class(world: World, scheme: str) -> type:
    """The world's env class for ``scheme`` (its ``[supervisor]`` table names both)."""
    if scheme not in SCHEMES:
        raise ValueError(f"scheme {scheme!r}: expected one of {', '.join(SCHEMES)}")
    ref = world.supervisor if scheme == "two-process" else world.robot_supervisor
    key = "env" if scheme == "two-process" else "robot_supervisor"
    if ref is None:
        raise ValueError(f"world {world.name!r} names no {scheme} env; set [supervisor] "
                         f"{key} = 'module:Class' in {world.path or 'the world file'}")
    return import_ref(ref, f"{scheme} env class")


def make_env(world: str | Path | World, scheme: str, **kw):
    w = world if isinstance(world, World) else load_world(world)
    return env_class(w, scheme)(w, **kw)
