"""The two-process scheme: the supervisor talks to robot-controller processes by radio.

Timing contract (no delay, nothing stale), one ``step(a)``::

    supervisor                         robot controller (its own process)
    ----------                         ----------------
    handle_emitter(a) --- radio a ---> wait_for_packet -> handle_receiver: apply a
                                       Robot.step(ms)  --- commands --->
    advance one control step <-------- (the simulator waits for every controller)
                          --- sensors (after a) ---> Robot.step returns
    handle_receiver() <--- radio obs - handle_emitter: obs of the state a produced

Packets carry the episode id and the simulator step they belong to, so
``handle_receiver`` returns the observation of this very step and nothing of an old
episode is ever read after a reset.
"""

from __future__ import annotations

import abc
import multiprocessing as mp
import sys
import time
from pathlib import Path

from robot_controller.launch import run_controller
from robot_controller.robot import SUPERVISOR
from supervisor_env.env import SupervisorEnv
from supervisor_env.world_host import WorldHost
from transport import (
    Emitter,
    PeerDiedError,
    PeerTimeoutError,
    Receiver,
    TransportConfig,
    TransportError,
    ZenohBus,
    format_csv,
    parse_csv,
)
from transport.config import EXTERNAL_ENDPOINT, EXTERNAL_RUN_ID
from transport.liveliness import Peer, alive_key
from transport.steplink import ZenohStepServer
from worlds import World

SPAWN = mp.get_context("spawn")


class SupervisorEmitterReceiver(SupervisorEnv):
    """A supervisor with an emitter and a receiver; robot controllers run elsewhere.

    The world file names each robot's controller class (``controller = "module:Class"``)
    and this env starts it in a spawned process, unless the robot is ``external`` (or
    ``external=True``): then it waits for ``zenbots robot`` to join, on this host or
    another. ``controllers`` overrides the world's controller references by DEF name.
    """

    def __init__(self, world: str | Path | World, emitter_name: str = "emitter",
                 receiver_name: str = "receiver", timestep: int | None = None, *,
                 transport: TransportConfig | None = None,
                 controllers: dict[str, str] | None = None, external: bool | None = None,
                 join_timeout: float | None = None, seed: int | None = None,
                 render_mode: str | None = None, gui: bool = False,
                 max_episode_steps: int | None = None):
        super().__init__(world, timestep=timestep, seed=seed, render_mode=render_mode,
                         gui=gui, max_episode_steps=max_episode_steps)
        self.processes: dict[str, mp.process.BaseProcess] = {}
        self.bus = None
        refs = self._controller_refs(controllers or {}, external)
        if transport is None and None in refs.values():  # someone must find us: fixed address
            transport = TransportConfig(EXTERNAL_RUN_ID, listen=(EXTERNAL_ENDPOINT,))
        self.transport = transport or TransportConfig.listener()
        self.host = WorldHost(self.simulator)
        self.bus = ZenohBus(self.transport)
        try:
            self.peers = {name: Peer(self.bus, name) for name in refs}
            self.server = ZenohStepServer(self.bus, list(refs), self.transport.timeout_s,
                                          self.peers)
            self.emitter, self.receiver = self.initialize_comms(emitter_name, receiver_name)
            self.bus.token(alive_key(self.bus.prefix, SUPERVISOR))
            self._join(refs, join_timeout)
        except BaseException:
            self.close()
            raise
        self._received: tuple | None = None
        self.stale = 0

    def _controller_refs(self, overrides: dict[str, str], external: bool | None) -> dict:
        """DEF name -> controller reference, or None for an external controller."""
        names = {r.def_name for r in self.world.robots}
        unknown = set(overrides) - names
        if unknown:
            raise ValueError(f"controllers: world {self.world.name!r} has no robot "
                             f"{', '.join(sorted(unknown))}; its robots: {', '.join(names)}")
        refs = {}
        for r in self.world.robots:
            ref = overrides.get(r.def_name, r.controller)
            ext = r.external if external is None else external
            if ext:
                refs[r.def_name] = None
            elif ref is not None:
                refs[r.def_name] = ref
        if not refs:
            raise ValueError(f"world {self.world.name!r}: no robot names a controller; set "
                             "controller = 'module:Class' in its [[robot]] table, pass "
                             "controllers={DEF: ref}, or external=True")
        return refs

    def _join(self, refs: dict, join_timeout: float | None) -> None:
        """Start the controllers, wait until each is alive, send it its hello."""
        for name, ref in refs.items():
            if ref is None:
                where = self.world.path or self.world.name
                join = (f"--connect {','.join(self.transport.listen)}" if self.transport.listen
                        else "--config <the robot's zenoh json5>")
                print(f"zenbots: waiting for robot {name!r}: run\n  zenbots robot --world "
                      f"{where} --robot {name} --run-id {self.transport.run_id} {join}",
                      file=sys.stderr, flush=True)
                continue
            p = SPAWN.Process(target=run_controller, name=f"controller-{name}", daemon=True,
                              args=(ref, name, self.transport.connector(), True))
            p.start()
            self.processes[name] = p
        for name, ref in refs.items():
            timeout = join_timeout or (30.0 if ref else 300.0)
            deadline = time.monotonic() + timeout
            while not self.peers[name].alive.wait(0.05):
                p = self.processes.get(name)
                if p is not None and p.exitcode is not None:
                    raise PeerDiedError(f"controller {ref!r} of robot {name!r} exited with code "
                                        f"{p.exitcode} before joining (see its traceback above)")
                if time.monotonic() > deadline:
                    raise PeerTimeoutError(f"robot {name!r} did not join within {timeout:g} s")
            self.server.hello(name, self.host.info(name))

    # --- deepbots API ----------------------------------------------------------------
    def initialize_comms(self, emitter_name: str = "emitter",
                         receiver_name: str = "receiver") -> tuple[Emitter, Receiver]:
        emitter = Emitter(self.bus, emitter_name, node=SUPERVISOR)
        receiver = Receiver(self.bus, receiver_name, node=SUPERVISOR)
        receiver.enable(self.timestep)
        return emitter, receiver

    @abc.abstractmethod
    def handle_emitter(self, action) -> None:
        """Send ``action`` to the robot."""

    @abc.abstractmethod
    def handle_receiver(self):
        """The robot's message for the current step."""

    # --- the lockstep -----------------------------------------------------------------------
    def _begin_episode(self) -> None:
        self.receiver.episode = self.emitter.episode = self.episode
        self._received = None
        self._guard(self.server.begin_episode, self.episode)
        self._round(0, "reset")

    def _act(self, action) -> None:
        self.emitter.step = self.simulator.steps + 1
        self.handle_emitter(action)

    def _advance(self) -> None:
        self._round(None, "step")

    def _round(self, ms: int | None, kind: str) -> None:
        msgs = self._guard(self.server.wait_commands)
        ms = max(m["ms"] for m in msgs.values()) if ms is None else ms
        obs = self.host.round({r: m["cmd"] for r, m in msgs.items()}, ms)
        for r, m in msgs.items():
            self.server.reply(r, m["s"], obs[r], self.simulator.time, kind=kind,
                              k=self.simulator.steps)

    def wait_packet(self, timeout: float | None = None):
        """The robot's packet of this episode and step (older ones are dropped)."""
        timeout = self.transport.timeout_s if timeout is None else timeout
        deadline = time.monotonic() + timeout
        peer = next(iter(self.peers.values()))
        while True:
            left = max(deadline - time.monotonic(), 0.0)
            p = self._guard(self.receiver.wait, left, peer)
            self.receiver.nextPacket()
            if p.episode == self.episode and p.step == self.simulator.steps:
                return p
            self.stale += 1

    def _guard(self, fn, *args):
        """Run a wait; name the controller's exit code if its process died."""
        try:
            return fn(*args)
        except TransportError as e:
            codes = {n: p.exitcode for n, p in self.processes.items() if p.exitcode is not None}
            if codes:
                raise type(e)(f"{e} (controller process exit codes: {codes})") from None
            raise

    def close(self) -> None:
        """End the simulation: controllers are told, joined (killed if they hang), and the
        session is closed."""
        if self.bus is not None:
            try:
                if hasattr(self, "server"):
                    self.server.end()
            except Exception:  # noqa: BLE001 - closing must go on
                pass
            for p in self.processes.values():
                p.join(2)  # a healthy controller ends within milliseconds of the notice
                if p.is_alive():
                    p.kill()
                    p.join(2)
            self.bus.close()
            self.bus = None
        super().close()


class SupervisorCSV(SupervisorEmitterReceiver):
    """Actions out and observations in as CSV numbers; floats round-trip exactly."""

    def handle_emitter(self, action) -> None:
        self.emitter.send(format_csv(action))

    def handle_receiver(self) -> list[float]:
        """The robot's numbers for this step. A second call in the same step returns the
        same values; a malformed message raises :class:`~transport.MalformedMessageError`
        naming the key and the robot."""
        key = (self.episode, self.simulator.steps)
        if self._received is not None and self._received[0] == key:
            return self._received[1]
        p = self.wait_packet()
        values = parse_csv(p.payload, where=f"{self.receiver.key} from {p.sender!r} "
                           f"(episode {p.episode}, step {p.step})")
        self._received = (key, values)
        return values


EmitterReceiverSupervisorEnv = SupervisorEmitterReceiver  # deepbots 1.0 names
CSVSupervisorEnv = SupervisorCSV
