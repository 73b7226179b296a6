"""Sim-to-real effects as a world file declares them: latency and packet loss, actuator
dynamics, sensor effects beyond the lookup table's noise, and per-episode randomisation of
the dynamics. Plain data and its parser; :mod:`worlds.reality` applies them in the
simulator, in simulated time.

    [effects.latency]             # in control steps (or *_ms, multiples of the step)
    observation_steps = 3         # a reading reaches the controller 3 steps late
    observation_jitter_steps = 1  # each reading's delay: 3 +- 1, never out of order
    action_steps = 1              # a motor command takes effect a step late
    packet_loss = 0.1             # each reading and each command lost with this chance
    control_jitter = 0.1          # a control step lasts dt * (1 + u), u in [-0.1, 0.1]

    [effects.actuators]           # every velocity-controlled motor
    time_constant_s = 0.05        # first-order lag towards the command
    max_acceleration = 60.0       # rad/s^2 (m/s^2 for a linear motor)
    dead_band = 0.05              # rad/s: a smaller command is 0
    resolution = 0.00628          # rad/s: commands round to multiples (e-puck steppers)

    [effects.sensors]
    noise_scale = 2.0             # x the lookup tables' noise (distance sensors)
    bias = 0.0                    # added to every distance value
    dropout = 0.01                # a value lost this often reads the table's far value
    bits = 12                     # ADC: values on 2^bits levels over the table's span
    encoder_resolution = 0.00628  # rad: position sensors round to multiples
    encoder_bias = 0.02           # the left encoder reads 2 % more than its wheel turned,
                                  # the right 2 % less (a calibration error; needs wheels)

    [randomize.dynamics]          # drawn per episode: [lo, hi] uniform, or a table
    mass = [0.8, 1.2]             # x the base's mass
    floor_friction = [0.5, 1.5]   # x the floor's friction
    wheel_friction = [0.8, 1.2]   # x the wheels' (every non-base link's) friction
    wheel_radius = [-0.05, 0.05]  # relative error of the wheels' radius (needs wheels)
    axle_length = [-0.05, 0.05]   # relative error of the axle (needs wheels)
    motor_gain = [0.9, 1.1]       # x each motor's speed, drawn per motor
    sensor_gain = {normal = [1.0, 0.05]}  # x each distance sensor's value, per sensor
    light = [0.6, 1.4]            # x the cameras' light, shone from a random direction

A distribution is ``[lo, hi]`` (uniform), ``{uniform = [lo, hi]}``,
``{loguniform = [lo, hi]}`` (lo > 0) or ``{normal = [mean, std]}`` (clipped to 3 std).
Reading a world file with effects does not import PyBullet.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, fields
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the parser's tables; worlds.spec imports this module's data
    from worlds.tables import _Table

DISTRIBUTIONS = ("uniform", "loguniform", "normal")


@dataclass(frozen=True)
class Distribution:
    """A scalar drawn per episode: uniform or log-uniform on [a, b], or normal with mean a
    and std b, clipped to 3 std."""

    kind: str
    a: float
    b: float

    def sample(self, rng) -> float:
        if self.kind == "uniform":
            return float(rng.uniform(self.a, self.b)) if self.b > self.a else self.a
        if self.kind == "loguniform":
            return float(math.exp(rng.uniform(math.log(self.a), math.log(self.b))))
        return float(self.a + self.b * float(max(-3.0, min(3.0, rng.standard_normal()))))

    @classmethod
    def fixed(cls, value: float) -> Distribution:
        return cls("uniform", float(value), float(value))

    @property
    def span(self) -> tuple[float, float]:
        """The values it can take."""
        if self.kind == "normal":
            return self.a - 3 * self.b, self.a + 3 * self.b
        return self.a, self.b


@dataclass(frozen=True)
class Latency:
    observation_steps: int = 0
    observation_jitter_steps: int = 0
    action_steps: int = 0
    action_jitter_steps: int = 0
    packet_loss: float = 0.0
    control_jitter: float = 0.0


@dataclass(frozen=True)
class Actuators:
    time_constant_s: float = 0.0
    max_acceleration: float = 0.0  # 0: none
    dead_band: float = 0.0
    resolution: float = 0.0  # 0: none


@dataclass(frozen=True)
class SensorEffects:
    noise_scale: float = 1.0
    bias: float = 0.0
    dropout: float = 0.0
    bits: int = 0  # 0: no quantisation
    encoder_resolution: float = 0.0
    encoder_bias: float = 0.0  # the left wheel's encoder reads 1 + this, the right's 1 - this


@dataclass(frozen=True)
class DynamicsRandomization:
    mass: Distribution | None = None
    floor_friction: Distribution | None = None
    wheel_friction: Distribution | None = None
    wheel_radius: Distribution | None = None
    axle_length: Distribution | None = None
    motor_gain: Distribution | None = None
    sensor_gain: Distribution | None = None
    light: Distribution | None = None  # x the cameras' light, from a random direction

    def drawn(self) -> dict[str, Distribution]:
        return {f.name: getattr(self, f.name) for f in fields(self)
                if getattr(self, f.name) is not None}


@dataclass(frozen=True)
class Effects:
    latency: Latency = Latency()
    actuators: Actuators = Actuators()
    sensors: SensorEffects = SensorEffects()
    dynamics: DynamicsRandomization = DynamicsRandomization()

    @property
    def active(self) -> bool:
        return self != Effects()

    @property
    def needs_wheels(self) -> bool:
        return (self.dynamics.wheel_radius is not None or self.dynamics.axle_length is not None
                or self.sensors.encoder_bias != 0)


# the bounds of each randomised factor: (lowest, highest) a draw may reach
DYNAMICS_BOUNDS = {"mass": (0.01, 100.0), "floor_friction": (0.0, 10.0),
                   "wheel_friction": (0.0, 10.0), "wheel_radius": (-0.5, 0.5),
                   "axle_length": (-0.5, 0.5), "motor_gain": (0.0, 10.0),
                   "sensor_gain": (0.0, 10.0), "light": (0.0, 3.0)}


def _steps(t: _Table, name: str, step_ms: int) -> int:
    """``<name>_steps`` or ``<name>_ms`` (a multiple of the control step)."""
    steps, ms = f"{name}_steps", f"{name}_ms"
    if steps in t.data and ms in t.data:
        t.fail(ms, f"given with {steps}", f"one of {steps} and {ms}")
    if ms in t.data:
        v = t.integer(ms, lo=0)
        if v % step_ms:
            t.fail(ms, f"{v} is not a multiple of basic_time_step_ms={step_ms}",
                   f"a multiple of {step_ms} (or {steps})")
        return v // step_ms
    return t.integer(steps, 0, lo=0)


def _probability(t: _Table, k: str) -> float:
    return t.number(k, 0.0, lo=0.0, hi=1.0)


def _latency(t: _Table | None, step_ms: int) -> Latency:
    if t is None:
        return Latency()
    t.check_keys(tuple(f"{n}_{u}" for n in ("observation", "observation_jitter", "action",
                                              "action_jitter") for u in ("steps", "ms"))
                 + ("packet_loss", "control_jitter"))
    out = Latency(_steps(t, "observation", step_ms), _steps(t, "observation_jitter", step_ms),
                  _steps(t, "action", step_ms), _steps(t, "action_jitter", step_ms),
                  _probability(t, "packet_loss"),
                  t.number("control_jitter", 0.0, lo=0.0, hi=0.5))
    for name in ("observation", "action"):
        delay, jitter = getattr(out, f"{name}_steps"), getattr(out, f"{name}_jitter_steps")
        if jitter > delay:
            key = f"{name}_jitter_steps" if f"{name}_jitter_steps" in t.data else \
                f"{name}_jitter_ms"
            t.fail(key, f"{jitter} steps of jitter around a delay of {delay}",
                   f"a jitter of at most the delay ({delay} steps): a reading cannot arrive "
                   "before it was made")
    return out


def _actuators(t: _Table | None) -> Actuators:
    if t is None:
        return Actuators()
    t.check_keys(("time_constant_s", "max_acceleration", "dead_band", "resolution"))
    return Actuators(t.number("time_constant_s", 0.0, lo=0.0),
                     t.number("max_acceleration", 0.0, lo=0.0),
                     t.number("dead_band", 0.0, lo=0.0), t.number("resolution", 0.0, lo=0.0))


def _sensors(t: _Table | None) -> SensorEffects:
    if t is None:
        return SensorEffects()
    t.check_keys(("noise_scale", "bias", "dropout", "bits", "encoder_resolution",
                  "encoder_bias"))
    bits = t.integer("bits", 0, lo=0)
    if bits > 32:
        t.fail("bits", f"got {bits}", "an ADC of 1 to 32 bits (0: none)")
    return SensorEffects(t.number("noise_scale", 1.0, lo=0.0), t.number("bias", 0.0),
                         _probability(t, "dropout"), bits,
                         t.number("encoder_resolution", 0.0, lo=0.0),
                         t.number("encoder_bias", 0.0, lo=-0.5, hi=0.5))


def distribution(t: _Table, k: str) -> Distribution:
    """``[lo, hi]`` or ``{uniform|loguniform|normal = [a, b]}``, within DYNAMICS_BOUNDS."""
    v = t.raw(k)
    expected = ("[lo, hi] (uniform), {uniform = [lo, hi]}, {loguniform = [lo, hi]} or "
                "{normal = [mean, std]}")
    if isinstance(v, dict):
        if len(v) != 1 or next(iter(v)) not in DISTRIBUTIONS:
            t.fail(k, f"got {v!r}", expected)
        from worlds.tables import _Table

        kind = next(iter(v))
        a, b = _Table(t.source, t.key(k), v).vector(kind, 2)
    elif isinstance(v, list):
        kind = "uniform"
        a, b = t.vector(k, 2)
    else:
        t.fail(k, f"got {v!r}", expected)
    if kind != "normal" and b < a:
        t.fail(k, f"got [{a:g}, {b:g}]", "[lo, hi] with lo <= hi")
    if kind == "normal" and b < 0:
        t.fail(k, f"std {b:g}", "a std >= 0")
    if kind == "loguniform" and a <= 0:
        t.fail(k, f"got [{a:g}, {b:g}]", "a log-uniform range above 0")
    d = Distribution(kind, a, b)
    lo, hi = DYNAMICS_BOUNDS[k]
    span = d.span
    if span[0] < lo or span[1] > hi:
        what = "3 std around the mean reach" if kind == "normal" else "reaches"
        t.fail(k, f"{kind} [{a:g}, {b:g}] {what} [{span[0]:g}, {span[1]:g}]",
               f"values within [{lo:g}, {hi:g}]")
    return d


def _dynamics(t: _Table | None) -> DynamicsRandomization:
    if t is None:
        return DynamicsRandomization()
    t.check_keys(tuple(DYNAMICS_BOUNDS))
    return DynamicsRandomization(**{k: distribution(t, k) for k in DYNAMICS_BOUNDS
                                    if k in t.data})


def parse_effects(effects: _Table | None, dynamics: _Table | None, step_ms: int) -> Effects:
    """The ``[effects]`` table and ``[randomize.dynamics]``."""
    if effects is not None:
        effects.check_keys(("latency", "actuators", "sensors"))
    sub = (lambda k: effects.table(k, None)) if effects is not None else (lambda k: None)
    return Effects(_latency(sub("latency"), step_ms), _actuators(sub("actuators")),
                   _sensors(sub("sensors")), _dynamics(dynamics))


def effects_from(table: dict, source: str, step_ms: int, base: Effects | None = None) -> Effects:
    """Effects from a dict in the world file's syntax (``latency``, ``actuators``,
    ``sensors`` and ``dynamics``: ``[randomize.dynamics]``), as a recipe or ``zenbots eval
    --perturb`` gives them. Its sections replace ``base``'s; the others stay."""
    from worlds.tables import _Table

    t = _Table(source, "", table)
    t.check_keys(("latency", "actuators", "sensors", "dynamics"))
    given = {k: v for k, v in table.items() if k != "dynamics"}
    parsed = parse_effects(_Table(source, "effects", given) if given else None,
                           t.table("dynamics", None), step_ms)
    base = base or Effects()
    return Effects(*(getattr(parsed if name in table else base, name)
                     for name in ("latency", "actuators", "sensors", "dynamics")))
