"""Run directories: the one record of what a run trains, and its env and agent.

``<run>/run.json`` holds the fully resolved configuration, written once when the run
starts: the world and scheme, the task options, every DDPG setting and every training
setting. ``--resume``, ``eval``, ``render``, ``plot`` and ``table2`` build from it alone,
so a resumed ablation keeps its settings; a checkpoint's DDPG settings must agree with it.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path

from robot_controller.launch import import_ref
from worlds.loader import load_world
from worlds.spec import World

SCHEMES = ("two-process", "single-process")
FORMAT = 2


@dataclass
class RunSpec:
    world: str
    scheme: str
    ddpg: dict  # agents.presets.DDPGConfig, every field
    train: dict  # agents.train.TrainConfig, every field
    env: dict = field(default_factory=dict)  # the task's options (and max_episode_steps)
    preset: str = "seed"  # what ddpg was resolved from: a label only
    recipe: str | None = None  # the zenbots table2 recipe, if one was used
    format: int = FORMAT

    @classmethod
    def resolve(cls, world: str, scheme: str, preset_name: str, overrides: dict | None = None,
                train: dict | None = None, env: dict | None = None,
                recipe: str | None = None) -> RunSpec:
        """A spec with every setting spelled out: ``preset_name`` with ``overrides``, and
        TrainConfig's defaults for what ``train`` does not set."""
        from agents.presets import preset
        from agents.train import TrainConfig

        if scheme not in SCHEMES:
            raise ValueError(f"scheme {scheme!r}: expected one of {', '.join(SCHEMES)}")
        cfg = preset(preset_name).replace(**(overrides or {}))
        return cls(world=world, scheme=scheme, ddpg=dataclasses.asdict(cfg),
                   train=dataclasses.asdict(TrainConfig.from_dict(train or {})),
                   env=dict(env or {}), preset=preset_name, recipe=recipe)

    def ddpg_config(self):
        from agents.presets import DDPGConfig

        return DDPGConfig.from_dict(self.ddpg)

    def train_config(self):
        from agents.train import TrainConfig

        return TrainConfig.from_dict(self.train)

    def save(self, run_dir: Path) -> None:
        run_dir.mkdir(parents=True, exist_ok=True)
        (run_dir / "run.json").write_text(json.dumps(dataclasses.asdict(self), indent=2) + "\n")

    @classmethod
    def load(cls, run_dir: Path) -> RunSpec:
        path = Path(run_dir) / "run.json"
        if not path.is_file():
            raise FileNotFoundError(f"{run_dir}: no run.json; is this a zenbots run directory?")
        try:
            data = json.loads(path.read_text())
            if not isinstance(data, dict):
                raise ValueError(f"a JSON {type(data).__name__}, not an object")
        except ValueError as e:
            raise ValueError(f"{path}: not a run record ({e})") from None
        if "ddpg" not in data:  # format 1 recorded the preset's name only
            old = {k: data.pop(k) for k in ("steps", "seed", "eval_every", "eval_episodes",
                                            "checkpoint_every", "log_every") if k in data}
            if "steps" in old:
                old["total_steps"] = old.pop("steps")
            return cls.resolve(data["world"], data.get("scheme", "two-process"),
                               data.get("preset", "seed"), train=old, env=data.get("env"))
        unknown = set(data) - {f.name for f in dataclasses.fields(cls)}
        if unknown:
            raise ValueError(f"{path}: unknown keys {', '.join(sorted(unknown))}")
        try:
            spec = cls(**data)
            spec.ddpg_config(), spec.train_config()  # every setting known and in range
        except (TypeError, ValueError) as e:
            raise ValueError(f"{path}: {e}") from None
        return spec

    def make_env(self, world: str | None = None, scheme: str | None = None, **kw):
        """The run's env (or the same task in another world or scheme)."""
        return make_env(world or self.world, scheme or self.scheme, **{**self.env, **kw})


def load_agent(run_dir: Path, env, checkpoint: str | Path | None = None):
    """The run's DDPG agent at ``checkpoint`` (default: the latest; ``"best"``: the best
    periodic evaluation's): ``(agent, path, step)``. Its settings come from run.json; a
    checkpoint that disagrees is refused."""
    from agents.checkpoint import BEST, latest_checkpoint, load_checkpoint
    from agents.ddpg import DDPG

    spec = RunSpec.load(run_dir)
    if checkpoint == "best":
        path = Path(run_dir) / "checkpoints" / BEST
        if not path.is_file():
            raise FileNotFoundError(f"{run_dir}: no {BEST} (it is written by the periodic "
                                    "evaluations of a run trained with --eval-every > 0)")
    else:
        path = Path(checkpoint) if checkpoint else latest_checkpoint(run_dir)
    ck = load_checkpoint(path)
    cfg = spec.ddpg_config()
    if dataclasses.asdict(cfg) != dataclasses.asdict(type(cfg).from_dict(ck["ddpg"])):
        raise ValueError(f"{path}: its DDPG settings differ from {run_dir}/run.json")
    agent = DDPG(env.observation_space, env.action_space, cfg)
    agent.load_state_dict(ck["agent"])
    return agent, path, ck["step"]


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


def task_parameters(world: World) -> tuple[str, frozenset[str] | None]:
    """The name of the world's Task class and the options it takes (None: any, or not a
    Task), so that options meant for another task are named, not a ``TypeError``."""
    import inspect

    import gymnasium

    import zenbots  # noqa: F401  (registers the bundled tasks)
    from supervisor_env.registration import ENV_KEYS

    ref = world.task
    if ref in gymnasium.registry:
        ref = gymnasium.spec(ref).kwargs.get("task")
    if ref is None:
        return str(world.task), None
    cls = import_ref(ref, "task class") if isinstance(ref, str) else ref
    params = inspect.signature(cls.__init__).parameters.values()
    if any(p.kind is p.VAR_KEYWORD for p in params):
        return cls.__name__, None
    names = {p.name for p in params if p.name != "self"}
    return cls.__name__, frozenset(names | ENV_KEYS | {"history"})


def make_env(world: str | Path | World, scheme: str, **options):
    """The env of ``world`` in ``scheme``: its registered task through ``gymnasium.make``
    (``max_episode_steps`` is then gymnasium's TimeLimit), or its deepbots-style classes."""
    w = world if isinstance(world, World) else load_world(world)
    if w.task is not None:
        import gymnasium

        import zenbots  # noqa: F401  (registers the bundled tasks)

        if scheme not in SCHEMES:
            raise ValueError(f"scheme {scheme!r}: expected one of {', '.join(SCHEMES)}")
        if w.task not in gymnasium.registry and ":" in w.task and "/" not in w.task:
            from supervisor_env.registration import make  # a Task class of the user's

            steps = options.pop("max_episode_steps", None)
            env = make(w.task, w, scheme, **options)
            return gymnasium.wrappers.TimeLimit(env, steps) if steps else env
        return gymnasium.make(w.task, world=w, scheme=scheme, **options)
    return env_class(w, scheme)(w, **options)
