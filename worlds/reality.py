"""Sim-to-real effects in the simulator (:mod:`worlds.effects` declares them), all in
simulated time: a delayed reading is a property of the world's step, not a sleep.

Per control step, in this order: each robot's motor commands enter a delay line (a command
may be lost; the newest one that has arrived holds), then pass the actuator model
(resolution, dead band, the episode's gains and wheel errors, lag and acceleration
limit) into PyBullet; after the physics, each robot's fresh readings pass the sensor
model (gains, bias, dropout, ADC) into a second delay line, and the controller reads the
newest reading that has arrived. Readings never arrive out of order.

Every random draw comes from the simulator's effects stream (seeded from the reset seed,
apart from the layout and the lookup-table noise), drawn per step in a fixed order, so a
seed gives the same run in both schemes, and a world without effects is unchanged.
"""

from __future__ import annotations

import collections
import math
from dataclasses import dataclass

import numpy as np
import pybullet as pb

from worlds import devices as dv
from worlds.effects import Effects
from worlds.robots import MotorState, SimRobot

BLOCK = 256  # steps of uniforms drawn at once


@dataclass(slots=True)
class _Reading:
    stamp: int  # the step it was made at
    arrives: int  # the step from which the controller sees it
    lost: bool
    values: dict


class RobotReality:
    """One robot's delay lines, actuator state and the episode's drawn values."""

    def __init__(self, robot: SimRobot, effects: Effects, dt: float):
        self.robot, self.fx, self.dt = robot, effects, dt
        names = dict(robot.spec.rename)  # the world's names for a model's devices
        model = tuple(names.get(n, n) for n in robot.model.wheels or ()) or None
        self.wheels = (robot.spec.wheels or model) if effects.needs_wheels else None
        self.distance = [n for n, d in robot.devices.items() if d.kind == dv.DISTANCE_SENSOR]
        self.encoders = [n for n, d in robot.devices.items() if d.kind == dv.POSITION_SENSOR]
        self.table_span = {n: (robot.devices[n].params["min_value"],
                               robot.devices[n].params["max_value"]) for n in self.distance}
        self.far = {n: _far_value(robot, n) for n in self.distance}
        bits = effects.sensors.bits
        self.adc = [(lo, hi, (hi - lo) / (2 ** bits - 1) if bits else 0.0)
                    for lo, hi in self.table_span.values()]
        c = robot.client
        self.nominal_mass = pb.getDynamicsInfo(robot.body, -1, physicsClientId=c)[0]
        self.nominal_friction = {link: pb.getDynamicsInfo(robot.body, link,
                                                          physicsClientId=c)[1]
                                 for link in range(pb.getNumJoints(robot.body,
                                                                   physicsClientId=c))}
        if effects.sensors.noise_scale != 1.0:
            for n in self.distance:
                rows = robot.distance_sensor_params(n).get("lookup")
                if rows is not None:
                    robot.configure_distance_sensor(n, lookup=[
                        [d, v, noise * effects.sensors.noise_scale] for d, v, noise in rows])
        lat = effects.latency
        self._draws = (lat.action_steps, lat.action_jitter_steps, lat.observation_steps,
                       lat.observation_jitter_steps, lat.packet_loss, effects.sensors.dropout)
        a = effects.actuators
        self.alpha = 1 - math.exp(-dt / a.time_constant_s) if a.time_constant_s > 0 else None
        self.step_max = a.max_acceleration * dt if a.max_acceleration > 0 else None
        self.states = {n: MotorState(m.joint, m.max_velocity, m.max_force)
                       for n, m in robot.motors.items()}  # what is in force, reused
        self.values: dict[str, float] = {}
        self.begin({})

    # --- episodes --------------------------------------------------------------------
    def draw(self, rng: np.random.Generator) -> dict[str, float]:
        """The episode's randomised values of this robot, in a fixed order (the floor's
        friction is the world's: :class:`Reality` draws it)."""
        out: dict[str, float] = {}
        for name, dist in self.fx.dynamics.drawn().items():
            if name == "floor_friction":
                continue
            if name == "motor_gain":
                for m in self.robot.motors:
                    out[f"motor_gain[{m}]"] = dist.sample(rng)
            elif name == "sensor_gain":
                for s in self.distance:
                    out[f"sensor_gain[{s}]"] = dist.sample(rng)
            elif name == "light":
                out["light"] = dist.sample(rng)
                out["light_azimuth_deg"] = float(rng.uniform(-180.0, 180.0))
                out["light_elevation_deg"] = float(rng.uniform(20.0, 90.0))
            else:
                out[name] = dist.sample(rng)
        return out

    def begin(self, values: dict[str, float]) -> None:
        """Start an episode with these drawn values: masses and frictions set, lines empty."""
        r, c = self.robot, self.robot.client
        self.values = values
        self.gains = {m: values[f"motor_gain[{m}]"] for m in r.motors
                      if f"motor_gain[{m}]" in values}
        self.sensor_gains = [values.get(f"sensor_gain[{n}]", 1.0) for n in self.distance]
        self.dist_params = [(n, g, lo, hi, q, self.far[n]) for n, g, (lo, hi, q) in
                            zip(self.distance, self.sensor_gains, self.adc, strict=True)]
        sfx = self.fx.sensors
        self.sensor_fx = bool(sfx.bias or sfx.dropout or sfx.bits or any(
            g != 1.0 for g in self.sensor_gains))
        if "light" in values:  # the cameras' light: its brightness and where it comes from
            az, el = (math.radians(values[k]) for k in ("light_azimuth_deg",
                                                        "light_elevation_deg"))
            r.light = (values["light"], [math.cos(el) * math.cos(az),
                                         math.cos(el) * math.sin(az), math.sin(el)])
        self.radius = 1.0 + values.get("wheel_radius", 0.0)
        self.axle = 1.0 + values.get("axle_length", 0.0)
        if "mass" in values:  # only what is randomised is touched
            pb.changeDynamics(r.body, -1, mass=self.nominal_mass * values["mass"],
                              physicsClientId=c)
        if "wheel_friction" in values:
            for link, friction in self.nominal_friction.items():
                pb.changeDynamics(r.body, link, physicsClientId=c,
                                  lateralFriction=friction * values["wheel_friction"])
        self.readings: collections.deque[_Reading] = collections.deque()  # not yet seen
        self.observed: _Reading | None = None  # the newest reading that has arrived
        self.next_delay, self.next_lost = 0, False
        self.commands: collections.deque[tuple[int, bool, dict]] = collections.deque()
        self.held: dict[str, tuple] = {}  # the command in force, per motor
        self.speed: dict[str, float] = {}  # each velocity motor's actual speed
        self.dropped: set[str] | tuple = ()
        self._block: list[list[float]] = []  # this episode's uniforms still to use

    # --- each step -------------------------------------------------------------------
    def draw_step(self, step: int, rng: np.random.Generator) -> None:
        """This step's draws, before the physics, in one call: the command's delay and
        loss, and the coming reading's delay, loss and dropouts."""
        ka, ja, ko, jo, p, dropout = self._draws
        u = self._block.pop() if self._block else self._uniforms(rng)
        command = {n: (m.position, m.velocity, m.torque) for n, m in self.robot.motors.items()}
        self.commands.append((step + ka + (int(u[0] * (2 * ja + 1)) - ja if ja else 0),
                              u[1] < p, command))
        self.next_delay = ko + (int(u[2] * (2 * jo + 1)) - jo if jo else 0)
        self.next_lost = u[3] < p
        if dropout > 0:
            self.dropped = {n for n, x in zip(self.distance, u[4:], strict=True) if x < dropout}

    def _uniforms(self, rng: np.random.Generator) -> list[float]:
        """This step's uniforms: a row of a block drawn BLOCK steps at a time (the draws
        per step are fixed, so a seed still gives one sequence)."""
        n = 4 + (len(self.distance) if self.fx.sensors.dropout > 0 else 0)
        self._block = rng.random((BLOCK, n)).tolist()[::-1]
        return self._block.pop()

    def actuate(self, step: int) -> dict[str, MotorState]:
        """The motor states in force at ``step``, through the delay line and the actuators."""
        while self.commands and self.commands[0][0] <= step:
            _, lost, command = self.commands.popleft()
            if not lost:
                self.held = command
        a, out, gains = self.fx.actuators, self.states, self.gains
        for name, m in out.items():
            m.position, velocity, m.torque = self.held.get(name, (math.inf, 0.0, None))
            if a.resolution > 0:
                velocity = round(velocity / a.resolution) * a.resolution
            if abs(velocity) < a.dead_band:
                velocity = 0.0
            m.velocity = velocity * gains.get(name, 1.0)
        if self.wheels and (self.radius != 1.0 or self.axle != 1.0):
            # the wheels' radius and the axle, as the speeds that give the motion
            left, right = out[self.wheels[0]], out[self.wheels[1]]
            mean = (left.velocity + right.velocity) / 2
            half = (right.velocity - left.velocity) / 2 / self.axle
            left.velocity, right.velocity = (mean - half) * self.radius, \
                (mean + half) * self.radius
        if self.alpha is not None or self.step_max is not None:
            for name, m in out.items():
                if m.torque is not None or m.position != math.inf:
                    continue
                before = self.speed.get(name, 0.0)
                target = m.velocity
                if self.alpha is not None:
                    target = before + (target - before) * self.alpha
                if self.step_max is not None:
                    target = before + max(-self.step_max, min(self.step_max, target - before))
                m.velocity = self.speed[name] = target
        return out

    def sense(self, step: int) -> None:
        """Turn the fresh readings into the ones the controller sees at ``step``."""
        fresh = self.robot.readings
        values = fresh.copy()
        if self.sensor_fx:
            bias, dropped, get = self.fx.sensors.bias, self.dropped, values.get
            for n, gain, lo, hi, q, far in self.dist_params:
                x = get(n)
                if x is None:
                    continue
                x = far if n in dropped else x * gain + bias
                if q:
                    x = lo + round(((hi if x > hi else lo if x < lo else x) - lo) / q) * q
                values[n] = x
        if self.fx.sensors.encoder_resolution > 0 or self.wheels:
            values.update(self._encoders(values))
        last = self.readings[-1] if self.readings else self.observed
        if last is not None and last.stamp == step:  # sensed again at the same step
            last.values = values
        elif last is None:  # the episode's first reading is seen at once
            self.readings.append(_Reading(step, step, False, values))
        else:
            self.readings.append(_Reading(step, step + self.next_delay, self.next_lost, values))
        while self.readings and self.readings[0].arrives <= step:
            r = self.readings.popleft()
            if not r.lost:
                self.observed = r
        if self.observed is not None:
            fresh.update(self.observed.values)  # a device enabled since shows its own

    def _encoders(self, values: dict) -> dict:
        """What the encoders read: the joints turn at the speeds that emulate the episode's
        wheel errors, so their angles are mapped back to the wheels' own turns."""
        out = {}
        if self.wheels and self.wheels[2] in values and self.wheels[3] in values:
            left, right = values[self.wheels[2]], values[self.wheels[3]]
            radius, axle = self.radius, self.axle
            if radius != 1.0 or axle != 1.0:
                mean, half = (left + right) / 2 / radius, (right - left) / 2 / radius * axle
                left, right = mean - half, mean + half
            b = self.fx.sensors.encoder_bias
            out[self.wheels[2]], out[self.wheels[3]] = left * (1 + b), right * (1 - b)
        q = self.fx.sensors.encoder_resolution
        if q > 0:
            for n in self.encoders:
                if n in values:
                    out[n] = round(out.get(n, values[n]) / q) * q
        return out


class Reality:
    """The world's effects over all its robots, and the world-level ones (floor friction,
    the control period's jitter)."""

    def __init__(self, sim, effects: Effects):
        self.sim, self.fx = sim, effects
        dt = sim.world.simulation.dt
        self.robots = {name: RobotReality(r, effects, dt) for name, r in sim.robots.items()}
        c = sim.client
        self.floor_friction = pb.getDynamicsInfo(sim.ground, -1, physicsClientId=c)[1]
        self.values: dict[str, dict[str, float]] = {}
        self._periods: list[float] = []

    def begin_episode(self, rng: np.random.Generator) -> dict[str, dict[str, float]]:
        """Draw and apply the episode's values; returns them per robot (and ``world``)."""
        world: dict[str, float] = {}
        if self.fx.dynamics.floor_friction is not None:
            world["floor_friction"] = self.fx.dynamics.floor_friction.sample(rng)
            pb.changeDynamics(self.sim.ground, -1, physicsClientId=self.sim.client,
                              lateralFriction=self.floor_friction * world["floor_friction"])
        self.values = {"world": world} if world else {}
        self._periods: list[float] = []  # this episode's control periods still to use
        for name, r in self.robots.items():
            drawn = r.draw(rng)
            r.begin(drawn)
            if drawn:
                self.values[name] = drawn
        return self.values

    def before_step(self, step: int, rng: np.random.Generator) -> None:
        """Draw this step's randomness, then apply each robot's motors in force."""
        for r in self.robots.values():
            r.draw_step(step, rng)
        jitter = self.fx.latency.control_jitter
        if jitter > 0:  # a block of BLOCK steps' periods at once, as the robots' draws
            if not self._periods:
                dt = self.sim.world.simulation.dt
                self._periods = (dt * (1 + rng.uniform(-jitter, jitter, BLOCK))).tolist()[::-1]
            pb.setPhysicsEngineParameter(fixedTimeStep=self._periods.pop(),
                                         physicsClientId=self.sim.client)
        for r in self.robots.values():
            r.robot.apply_motors(r.actuate(step))

    def after_sense(self, step: int) -> None:
        for r in self.robots.values():
            r.sense(step)


def _far_value(robot: SimRobot, name: str) -> float:
    """A distance sensor's value when it sees nothing: its table's value at full range."""
    rows = robot.distance_sensor_params(name).get("lookup")
    if rows is None:
        return float(robot.devices[name].params["max_range"])
    return float(max(rows, key=lambda row: row[0])[1])
