"""Run directories: the one record of what a run trains, and its env and agent.

``<run>/run.json`` holds the fully resolved configuration, written once when the run
starts: the world and scheme, the task options, every DDPG setting and every training
setting. ``--resume``, ``eval``, ``render``, ``plot`` and ``table2`` build from it alone,
so a resumed ablation keeps its settings; a checkpoint's DDPG settings must agree with it.

A run directory is data, not code: :meth:`RunSpec.check_trust` refuses a record whose
world is not a bundled one, or whose task options name code (controllers, ``module:Class``
references, ``.py`` files), unless the user names that world again on the command line or
passes ``--trust-run`` (docs/security.md).
"""

from __future__ import annotations

import dataclasses
import json
import re
from dataclasses import dataclass, field
from pathlib import Path

from robot_controller.launch import import_ref
from worlds.loader import load_world
from worlds.spec import World

SCHEMES = ("two-process", "single-process")
FORMAT = 2
_CODE = re.compile(r"^[A-Za-z_][\w.]*:[A-Za-z_][\w.]*$|\.py$")  # module:Class, file.py
# the world-file keys whose values name code to import or run
_CODE_KEYS = ("controller", "task", "model", "env", "robot_supervisor")


class UntrustedRunError(ValueError):
    """A run record would import code the user did not name (see check_trust)."""


def is_bundled(world: str) -> bool:
    """Whether ``world`` names a world shipped with zenbots (by name or by its path), or a
    generated family (``family:NAME``: the bundled row 5 with generated obstacles)."""
    from worlds.families import FAMILIES
    from worlds.loader import bundled_worlds

    if world.startswith("family:") and world.partition(":")[2] in FAMILIES:
        return True
    shipped = bundled_worlds()
    if world in {p.stem for p in shipped}:
        return True
    try:
        return Path(world).resolve() in {p.resolve() for p in shipped}
    except OSError:
        return False


def world_code(path: str) -> list[str]:
    """The code a world file names (its controllers, task, models, env classes), read as
    TOML data only: nothing of it is imported."""
    try:
        import tomllib
    except ModuleNotFoundError:  # Python 3.10
        import tomli as tomllib
    try:
        data = tomllib.loads(Path(path).read_text())
    except (OSError, ValueError) as e:
        return [f"(unreadable: {e})"]
    found: list[str] = []

    def walk(node) -> None:
        if isinstance(node, dict):
            for k, v in node.items():
                if k in _CODE_KEYS and isinstance(v, str):
                    found.append(f"{k} = {v!r}")
                else:
                    walk(v)
        elif isinstance(node, list):
            for v in node:
                walk(v)
    walk(data)
    return found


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

    def check_trust(self, run_dir: Path, world: str | None = None, trust: bool = False,
                    trusted_env: frozenset[str] = frozenset()) -> None:
        """Refuse a record that would import code the user did not name: a world outside
        the bundled set (unless ``world``, given on the command line, names the same
        file, or replaces it), and task options that name code (unless in
        ``trusted_env``, given on the command line too). ``trust``: accept it as it is
        (``--trust-run``)."""
        if trust:
            return
        where = Path(run_dir) / "run.json"
        problems = []
        if world is None and not is_bundled(self.world):  # else the user named the world
            code = world_code(self.world)
            problems.append(f"'world' is {self.world!r}, a world file outside the bundled "
                            f"set, which names code: {', '.join(code) or 'none it shows'}")
        for key, value in self.env.items():
            if key in trusted_env:
                continue
            code = [v for v in _strings(value) if _CODE.search(v)]
            if key == "controllers" or code:
                problems.append(f"'env.{key}' names code: {json.dumps(value)[:120]}")
        if problems:
            raise UntrustedRunError(
                f"{where}: refused, a run directory is data, not code: "
                + "; ".join(problems) + ". If you wrote this run, name its world again "
                "(--world) or pass --trust-run")

    def make_env(self, world: str | None = None, scheme: str | None = None, **kw):
        """The run's env (or the same task in another world or scheme)."""
        return make_env(world or self.world, scheme or self.scheme, **{**self.env, **kw})


def _strings(value) -> list[str]:
    """Every str inside a JSON value."""
    if isinstance(value, str):
        return [value]
    if isinstance(value, dict):
        return [s for k, v in value.items() for s in (*_strings(k), *_strings(v))]
    if isinstance(value, list):
        return [s for v in value for s in _strings(v)]
    return []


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


def task_class(world: World):
    """The world's Task class (None: its task is not a zenbots Task)."""
    import gymnasium

    import zenbots  # noqa: F401  (registers the bundled tasks)

    ref = world.task
    if ref in gymnasium.registry:
        ref = gymnasium.spec(ref).kwargs.get("task")
    if ref is None:
        return None
    return import_ref(ref, "task class") if isinstance(ref, str) else ref


def task_parameters(world: World) -> tuple[type | None, str, frozenset[str] | None]:
    """The world's Task class, its name, and the options it takes (None: any, or not a
    Task), so that options meant for another task are named, not a ``TypeError``."""
    import inspect

    from supervisor_env.registration import ENV_KEYS, MAKE_KEYS

    cls = task_class(world)
    if cls is None:
        return None, str(world.task), None
    params = inspect.signature(cls.__init__).parameters.values()
    if any(p.kind is p.VAR_KEYWORD for p in params):
        return cls, cls.__name__, None
    names = {p.name for p in params if p.name != "self"}
    return cls, cls.__name__, frozenset(names | ENV_KEYS | MAKE_KEYS)


def make_env(world: str | Path | World, scheme: str, **options):
    """The env of ``world`` in ``scheme``: its registered task through ``gymnasium.make``
    (``max_episode_steps`` is then gymnasium's TimeLimit), or its deepbots-style classes.
    A ``max_episode_steps`` given here is the episode's limit, over the world file's and
    the task's."""
    w = world if isinstance(world, World) else load_world(world)
    if w.task is not None:
        import gymnasium

        import zenbots  # noqa: F401  (registers the bundled tasks)

        if scheme not in SCHEMES:
            raise ValueError(f"scheme {scheme!r}: expected one of {', '.join(SCHEMES)}")
        if w.task not in gymnasium.registry and ":" in w.task and "/" not in w.task:
            from supervisor_env.registration import make  # a Task class of the user's

            return make(w.task, w, scheme, **options)
        if options.get("max_episode_steps") is not None:  # the argument over the world's
            w = dataclasses.replace(w, max_episode_steps=None)
        return gymnasium.make(w.task, world=w, scheme=scheme, **options)
    return env_class(w, scheme)(w, **options)
