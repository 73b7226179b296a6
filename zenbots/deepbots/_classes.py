"""deepbots' classes with deepbots' semantics, as a layer over zenbots' gymnasium classes.

A deepbots program ports by changing ``from deepbots...`` into ``from zenbots.deepbots...``
and ``gym`` into ``gymnasium``. Inside this package:

- ``step(action)`` returns deepbots' ``(observation, reward, done, info)``, ``reset()``
  returns ``get_default_observation()`` (the real first observation when that is not
  written), and ``info`` is what ``get_info`` returned (``None`` included);
- spaces may be ints (``observation_space = 4``), as deepbots never checked them;
- CSV messages are lists of str, as deepbots split them;
- the 1.0 robots *are* Robots (``self.getDevice``, ``self.step``), the 0.1 ones hold
  ``self.robot``; ``self.supervisor`` of the 0.1 supervisors answers Webots' supervisor
  calls and ``step(ms)``;
- ``timestep`` (1.0) and ``time_step=`` (0.1), ``get_timestep()``, ``getSelf()``,
  ``simulationReset()``, ``simulationResetPhysics()`` and ``render(mode=)``.

Stepping is Webots' (``stepping="webots"``): a controller's ``step(ms)`` is the barrier
of simulated time, emitters queue packets that the next step carries, receivers hold them
until read, and nothing ever waits for a packet. So a supervisor may step before it emits
(``super(Supervisor, self).step(ms)``, as deepworlds' do), emit twice or not at all; the
robots run deepbots' loop (``step``, ``handle_receiver``, ``handle_emitter``). The delay
is Webots': a packet sent during step *t* is read after step *t + 1*.

Randomness is Webots': without ``seed=``, the world's random streams (sensor noise, the
layouts it randomises) start from Webots' default ``WorldInfo.randomSeed`` of 0, so a
program that seeds its own generators repeats its run exactly, as on Webots. A world
file's ``[simulation] random_seed`` is ``randomSeed`` (-1: unseeded) and takes its place,
in zenbots' native envs too, which otherwise keep gymnasium's convention (unseeded until
``reset(seed=...)``).

What zenbots does better stays: nothing of an old episode is read after a reset, and the
simulation ending returns instead of calling ``exit()``.
"""

from __future__ import annotations

from robot_controller.webots import Supervisor
from supervisor_env.emitter_receiver import SupervisorEmitterReceiver as _NativeSupER
from supervisor_env.env import SupervisorEnv as _NativeEnv
from supervisor_env.env import resolve_world
from supervisor_env.robot_supervisor import RobotSupervisor as _NativeRobotSup
from transport import MalformedMessageError
from zenbots.deepbots._robots import (  # noqa: F401 - the robots, re-exported
    CSVRobot,
    EmitterReceiverRobot,
    RobotEmitterReceiver,
    RobotEmitterReceiverCSV,
    _csv,
    _Timestep,
)


class _Simulation:
    """``self.supervisor`` of the 0.1 supervisors: Webots' supervisor calls on the env's
    world, and ``step(ms)``, which advances it in lockstep with the controllers."""

    def __init__(self, env):
        self._env = env

    def step(self, ms: int | None = None) -> int:
        return self._env._simulation_step(ms)

    def __getattr__(self, name: str):
        env = self.__dict__["_env"]
        for owner in (env, env.simulator):
            if hasattr(owner, name):
                return getattr(owner, name)
        raise AttributeError(f"supervisor.{name}: zenbots has no such Webots supervisor call; "
                             "see the migration guide (docs/deepbots.md) for what exists")


WEBOTS_RANDOM_SEED = 0  # WorldInfo.randomSeed's default: Webots' runs repeat


def _webots_seed(world, kw: dict):
    """The world, resolved, and ``kw`` with Webots' default seed unless a seed is given or
    the world file declares its own ``random_seed`` (which the simulator then uses)."""
    world = resolve_world(world)
    if world.simulation.random_seed is None:
        kw.setdefault("seed", WEBOTS_RANDOM_SEED)
    return world


class _DeepbotsFace(_Timestep):
    """deepbots' step, reset and helper calls over a zenbots env."""

    def _init_face(self) -> None:
        self.supervisor = _Simulation(self)  # the 0.1 name of the supervisor

    # --- deepbots' gym-era API -------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        """The world back to its initial state; deepbots returns
        ``get_default_observation()``."""
        import gymnasium as gym

        gym.Env.reset(self, seed=seed)
        self.simulator.reset(seed, sense=False)
        self.randomize_episode()
        self.episode += 1
        self.episode_steps = 0
        self._begin_episode()
        default = getattr(self, "get_default_observation", None)
        try:
            return default()
        except NotImplementedError:
            return self.get_observations()

    def get_default_observation(self):
        raise NotImplementedError

    def step(self, action):
        obs, reward, terminated, truncated, info = _NativeEnv.step(self, action)
        return obs, reward, terminated or truncated, info

    def _info(self):
        return self.get_info()  # deepbots hands back what get_info returns, None included

    def _check_action(self, action):
        return action  # deepbots hands the action over as it is, unchecked and unclipped

    def _checked(self, obs):
        return obs  # and the observation (a runner may send a word: Panda's "StillMoving")

    def is_done(self) -> bool:
        raise NotImplementedError

    def get_info(self):
        raise NotImplementedError

    def render(self, mode: str = "human"):
        """``"rgb_array"``: a top view; ``"human"``: nothing (zenbots is headless; pass
        ``gui=True`` to the env for a window)."""
        if mode == "rgb_array":
            return self.simulator.render()
        if mode != "human":
            raise ValueError(f"render(mode={mode!r}): expected 'human' or 'rgb_array'")
        return None

    # --- Webots supervisor calls -------------------------------------------------------
    def simulationReset(self) -> None:
        """Webots' ``simulationReset``: the world as the world file declares it, with the
        controllers brought along (a new episode, as ``reset()`` starts)."""
        self.reset()

    def simulationResetPhysics(self) -> None:
        """Webots' ``simulationResetPhysics``: every body and joint at rest."""
        for name in self.simulator.robots:
            self.simulator.getFromDef(name).resetPhysics()

    def getRoot(self):
        return self.simulator.getRoot()

    def _simulation_step(self, ms: int | None) -> int:
        ms = int(self.timestep if ms is None else ms)
        saved, self._timestep = self._timestep, ms
        try:
            self._advance()
        finally:
            self._timestep = saved
        return 0

    def _webots_step(self, duration: int | None) -> int:
        """``super(Supervisor, self).step(ms)``: Webots' Robot.step advances the world."""
        return self._simulation_step(duration)


class DeepbotsSupervisorEnv(_DeepbotsFace, Supervisor, _NativeEnv):
    """deepbots' base supervisor: write ``step`` (advance with ``self.supervisor.step``),
    ``get_observations``, ``get_reward``, ``is_done``, ``get_info``."""

    def __init__(self, timestep: int | None = None, *, time_step: int | None = None,
                 world=None, **kw):
        world = _webots_seed(world, kw)
        _NativeEnv.__init__(self, world, timestep=timestep or time_step, **kw)
        self._init_face()

    def step(self, action):
        raise NotImplementedError("DeepbotsSupervisorEnv.step: write it (deepbots' base "
                                  "class leaves it to you), or use CSVSupervisorEnv or "
                                  "RobotSupervisorEnv")


class EmitterReceiverSupervisorEnv(_DeepbotsFace, Supervisor, _NativeSupER):
    """deepbots' emitter-receiver supervisor, with Webots' stepping (the module's
    docstring); write ``handle_emitter`` and ``handle_receiver`` (or use
    :class:`CSVSupervisorEnv`)."""

    def __init__(self, emitter_name: str = "emitter", receiver_name: str = "receiver",
                 timestep: int | None = None, *, time_step: int | None = None, world=None,
                 **kw):
        kw.setdefault("stepping", "webots")
        world = _webots_seed(world, kw)
        _NativeSupER.__init__(self, world, emitter_name, receiver_name, timestep or time_step,
                              **kw)
        self._init_face()


class CSVSupervisorEnv(EmitterReceiverSupervisorEnv):
    """Actions out as ``",".join(map(str, action))``; the robot's message in as a list of
    str (this step's, never an older one)."""

    def handle_emitter(self, action) -> None:
        self.emitter.send(_csv(action, "the action"))

    def handle_receiver(self) -> list[str] | None:
        """The oldest queued message as a list of str, taken off the queue; None when
        none is queued (deepbots'). With ``stepping="lockstep"``: this step's message,
        waited for, the same on a second call."""
        if self.stepping == "webots":
            if not self.receiver.getQueueLength():
                return None
            text = self.receiver.getString()
            self.receiver.nextPacket()
            return text.split(",")
        key = (self.episode, self.simulator.steps)
        if self._received is not None and self._received[0] == key:
            return self._received[1]
        p = self.wait_packet()
        try:
            text = p.payload.decode("utf-8")
        except UnicodeDecodeError as e:
            raise MalformedMessageError(f"message from {p.sender!r} (episode {p.episode}, "
                                        f"step {p.step}) is not UTF-8: {e}") from None
        self._received = (key, text.split(","))
        return self._received[1]


class RobotSupervisorEnv(_DeepbotsFace, Supervisor, _NativeRobotSup):
    """deepbots' robot-supervisor: one program is the robot and the supervisor; write
    ``apply_action`` and the task methods. ``self.robot`` is yours to rebind. Stepping:
    Webots' (one controller, no radio: ``apply_action``, then the step, then the
    observation)."""

    def __init__(self, timestep: int | None = None, *, time_step: int | None = None,
                 world=None, **kw):
        world = _webots_seed(world, kw)
        _NativeRobotSup.__init__(self, world, timestep or time_step, **kw)
        self._init_face()


# --- deepbots 0.1 names of the supervisors -----------------------------------------------
class SupervisorEnv(DeepbotsSupervisorEnv):
    """deepbots 0.1's base supervisor (``self.supervisor`` is the Webots supervisor)."""


SupervisorEmitterReceiver = EmitterReceiverSupervisorEnv
SupervisorCSV = CSVSupervisorEnv
RobotSupervisor = RobotSupervisorEnv
