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

That is ``stepping="lockstep"``, the default. ``stepping="webots"`` is Webots' own
semantics, which ``zenbots.deepbots`` uses: the step is a barrier of simulated time for
every controller, and the radio is queued. Emitted packets ride on the next step of the
step link (one round trip a step), a packet sent during step *t* is read after step
*t + 1* returns, and neither side ever waits for a packet, so any order of emit and
step, and any number of packets a step (none included), runs, the same for the same
seed. Robot controllers learn which it is from the hello.
"""

from __future__ import annotations

import abc
import os
import sys
import threading
import weakref
from pathlib import Path

from robot_controller.launch import ControllerProcess, check_ref
from robot_controller.robot import SUPERVISOR
from supervisor_env.env import SupervisorEnv
from supervisor_env.world_host import WorldHost
from transport import (
    Emitter,
    PeerDiedError,
    Receiver,
    TransportConfig,
    TransportError,
    ZenohBus,
    format_csv,
    parse_csv,
)
from transport.auth import write_credentials
from transport.channels import radio_key
from transport.codec import decode_packet
from transport.config import EXTERNAL_RUN_ID, reachable, split_endpoint
from transport.errors import IntruderError, MalformedMessageError, quiet_reactions
from transport.liveliness import Peer, Peers, alive_key
from transport.steplink import ControllerError, ZenohStepServer
from transport.waiting import wait_until
from worlds.spec import World

_UNCLOSED: weakref.WeakSet = weakref.WeakSet()  # envs whose robots have not been told the end


def _close_unclosed() -> None:
    """A script that ends without ``env.close()`` (deepworlds' do) still ends its run
    cleanly: the robots are told the end and exit 0, as when Webots' supervisor returns."""
    for env in list(_UNCLOSED):
        env.close()


# threading's exit hooks run last-registered first, so this runs before transport.session's
# hook closes the zenoh sessions (registered when transport.session was imported)
try:
    threading._register_atexit(_close_unclosed)
except (AttributeError, RuntimeError):  # pragma: no cover - other interpreters
    import atexit

    atexit.register(_close_unclosed)

LISTEN_VARIABLE = "ZENBOTS_LISTEN"  # set by ``zenbots run``: it started the controllers
SECRET_VARIABLE = "ZENBOTS_SECRET"  # and the run's secret (transport.auth), with it
LOOPBACK = ("127.0.0.1", "localhost", "[::1]")
CONFIG_VARIABLE = "ZENBOTS_SUPERVISOR_CONFIG"  # and its zenoh file (zenbots run --config)


def launched_transport() -> TransportConfig | None:
    """The transport ``zenbots run`` gave this supervisor process, if it started it. The
    first env takes it: a second env of the process starts controllers of its own."""
    listen = os.environ.pop(LISTEN_VARIABLE, None)
    secret = os.environ.pop(SECRET_VARIABLE, None) or None
    config = os.environ.pop(CONFIG_VARIABLE, None) or None
    if not (listen or config):
        return None
    return TransportConfig(os.environ.get("ZENBOTS_RUN_ID") or EXTERNAL_RUN_ID,
                           listen=tuple(e for e in (listen or "").split(",") if e),
                           config_file=config, secret=secret)


class SupervisorEmitterReceiver(SupervisorEnv):
    """A supervisor with an emitter and a receiver; robot controllers run elsewhere.

    The world file names each robot's controller (``controller = "module:Class"`` or a
    ``.py`` script) and this env starts it as its own interpreter (never re-importing the
    caller's ``__main__``, so no main guard is needed), unless the robot is ``external`` (or
    ``external=True``): then it waits for ``zenbots robot`` to join, on this host or
    another. ``controllers`` overrides the world's controller references by DEF name.
    Started by ``zenbots run``, it finds the controllers that command started.
    ``stepping``: ``"lockstep"`` (zero delay) or ``"webots"`` (Webots' barrier and queued
    radio), as the module docstring says.
    """

    STEPPINGS = ("lockstep", "webots")

    def __init__(self, world: str | Path | World | None = None, emitter_name: str = "emitter",
                 receiver_name: str = "receiver", timestep: int | None = None, *,
                 transport: TransportConfig | None = None,
                 controllers: dict[str, str] | None = None, external: bool | None = None,
                 join_timeout: float | None = None, seed: int | None = None,
                 render_mode: str | None = None, gui: bool = False,
                 max_episode_steps: int | None = None, check: bool = True,
                 stepping: str = "lockstep"):
        if stepping not in self.STEPPINGS:
            raise ValueError(f"stepping={stepping!r}: expected one of "
                             f"{', '.join(self.STEPPINGS)}")
        super().__init__(world, timestep=timestep, seed=seed, render_mode=render_mode,
                         gui=gui, max_episode_steps=max_episode_steps, check=check)
        self.stepping = stepping
        self._outbox: list[bytes] | None = [] if stepping == "webots" else None
        self._radio: dict[str, Emitter | Receiver] = {}  # the supervisor's radio devices
        self.relay_rejected = 0
        self.processes: dict[str, ControllerProcess] = {}
        self.bus = None
        self._credential_files: list[Path] = []
        self._sessions: set[str] | None = None
        self._session_limit = 0
        launched = launched_transport() if transport is None else None
        self._launched = launched is not None
        if self._launched:
            transport, external = launched, True
        refs = self._controller_refs(controllers or {}, external)
        self.transport = transport or TransportConfig.listener()
        self.host = WorldHost(self.simulator)
        self.bus = ZenohBus(self.transport, robots=list(refs))
        try:
            self.peers = {name: Peer(self.bus, name) for name in refs}
            hint = None if stepping == "webots" else (
                "its controller waits for a radio packet that this supervisor has not sent: "
                "in the zero-delay lockstep a supervisor emits before it steps (deepbots' "
                "step-then-emit order needs stepping='webots', which zenbots.deepbots' "
                "classes have)")
            basic = int(self.simulator.getBasicTimeStep())  # a robot's step: the world's
            longest = min(self.transport.max_step_ms,  # control step, unless it allows more
                          self.world.simulation.max_step_ms or basic)
            self.server = ZenohStepServer(self.bus, list(refs), self.transport.timeout_s,
                                          self.peers, basic, longest, self.host.check, hint)
            self.emitter, self.receiver = self.initialize_comms(emitter_name, receiver_name)
            self.bus.token(alive_key(self.bus.prefix, SUPERVISOR))
            # zenbots' per-run logins are one per robot, so one session per robot: a
            # further session holds a login twice (a file's own logins may be shared)
            self._sessions = self.bus.watch_sessions() if self.transport.secret else None
            self._session_limit = len(refs)
            _UNCLOSED.add(self)
            quiet_reactions()
            self._join(refs, join_timeout)
        except BaseException:
            self.close()
            raise
        self._received: tuple | None = None
        self._held: list = []  # this step's packets kept for a later wait_packet(robot=...)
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
            if ref is None and not r.external:
                continue  # a passive body: no controller, so it joins no lockstep
            if r.external if external is None else external:
                refs[r.def_name] = None
            else:
                refs[r.def_name] = ref
        if not refs:
            raise ValueError(f"world {self.world.name!r}: no robot names a controller; set "
                             "controller = 'module:Class' in its [[robot]] table, pass "
                             "controllers={DEF: ref}, or external=True")
        return refs

    def _join(self, refs: dict, join_timeout: float | None) -> None:
        """Start the controllers, wait until each is alive, send it its hello."""
        for name, ref in refs.items():  # a reference that cannot work fails here, named
            if ref is not None:
                check_ref(ref, f"{self.world.path or self.world.name}: [[robot]] {name}: "
                               "controller")
        for name, ref in refs.items():
            if ref is None:  # under zenbots run, only the world's external robots wait
                if not self._launched or self.world.robot(name).external:
                    print(self._join_hint(name), file=sys.stderr, flush=True)
                continue
            self.processes[name] = ControllerProcess(ref, name, self.transport.connector(name))
        for name, ref in refs.items():
            timeout = join_timeout or (30.0 if ref or self._launched else 300.0)
            p = self.processes.get(name)

            def joined(name=name, ref=ref, p=p) -> bool | None:
                if self.peers[name].alive.is_set():
                    return True
                if p is not None and p.exitcode is not None:
                    raise PeerDiedError(f"controller {ref!r} of robot {name!r} exited with "
                                        f"code {p.exitcode} before joining (its "
                                        "output above says why)")
                return None

            wait_until(self.bus, joined, timeout, None,
                       lambda t, name=name: f"robot {name!r} did not join within {t:g} s")
            self.server.hello(name, {**self.host.info(name), "stepping": self.stepping})

    @property
    def transport_stats(self) -> dict[str, int]:
        """Messages dropped so far: malformed or misattributed radio frames, radio frames
        lost to a full queue, rejected step-link commands, and stale packets."""
        return {"radio_rejected": self.receiver.rejected + self.relay_rejected,
                "radio_dropped": self.receiver.dropped,
                "step_rejected": sum(i.rejected for i in self.server.inboxes.values()),
                "stale": self.stale}

    def _join_hint(self, robot: str) -> str:
        """The command that joins this run, for the endpoints actually listened on; a
        robot on another host needs a zenoh file of its own for TLS (``--config``)."""
        where = self.world.path or self.world.name
        connect = self.transport.connector(robot, remote=True).connect if \
            self.transport.secret is not None else tuple(
                reachable(e, remote=True) for e in self.transport.endpoints())
        login = ""
        if self.transport.secret is not None:
            path = write_credentials(self.transport.connector(robot, remote=True))
            self._credential_files.append(path)
            login = f" --credentials {path}"
            join = ""  # the login holds the run id and the endpoints
        else:
            join = f" --run-id {self.transport.run_id}" + (
                f" --connect {','.join(connect)}" if connect else "")
        secure = any(e.split("/")[0] in ("tls", "quic") for e in connect)
        if secure or self.transport.config_file and not login:
            join += " --config ROBOT.json5"
        note = ("\n  (ROBOT.json5: the robot's zenoh file, with the CA that verifies this "
                "host's certificate and, without --credentials, its login; docs/zenoh/"
                "robot.json5)" if "ROBOT.json5" in join else "")
        if login and not all(split_endpoint(e)[1] in LOOPBACK for e in connect):
            note += "\n  (copy the credentials file to the robot's host: it is its login)"
        at = ", ".join(connect) or "the routers of the zenoh file"
        return (f"zenbots: waiting for robot {robot!r} at {at}: run\n  zenbots robot "
                f"--world {where} --robot {robot}{join}{login}{note}")

    # --- deepbots API ----------------------------------------------------------------
    def getDevice(self, name: str) -> Emitter | Receiver:
        """The supervisor's own radio devices: any name starting with ``emitter`` or
        ``receiver`` (Webots' supervisor node has no other devices here)."""
        dev = self._radio.get(name)
        if dev is None:
            queued = self._outbox is not None
            if name.startswith("emitter"):
                dev = Emitter(self.bus, name, node=SUPERVISOR, outbox=self._outbox)
            elif name.startswith("receiver"):
                dev = Receiver(self.bus, name, node=SUPERVISOR, queued=queued)
            else:
                raise KeyError(f"the supervisor has no device {name!r}: its devices are its "
                               "emitters and receivers (names starting with 'emitter' or "
                               "'receiver'); a robot's devices are its controller's")
            dev.episode = self.episode
            self._radio[name] = dev
        return dev

    def initialize_comms(self, emitter_name: str = "emitter",
                         receiver_name: str = "receiver") -> tuple[Emitter, Receiver]:
        emitter = self.getDevice(emitter_name)
        receiver = self.getDevice(receiver_name)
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
        for dev in {*self._radio.values(), self.emitter, self.receiver}:
            dev.episode = self.episode
        self._received = None
        self._held.clear()
        if self._outbox:
            self._outbox.clear()  # the old episode's packets are not carried into the new
        self._guard(self.server.begin_episode, self.episode)
        self._round(0, "reset")

    def _act(self, action) -> None:
        self.emitter.step = self.simulator.steps + 1
        self.handle_emitter(action)

    def _advance(self) -> None:
        # Webots' semantics: the world advances by the supervisor's own step
        self._round(self.timestep if self._outbox is not None else None, "step")

    def _round(self, ms: int | None, kind: str) -> None:
        relay = self._relay if self._outbox is not None else None
        self._guard(self.server.serve, self._advance_checked, ms, kind, self.host.clock,
                    relay)

    def _advance_checked(self, commands: dict, ms: int) -> dict:
        """The world's round, once no second session holds a robot's login: commands
        that may be an intruder's are never applied."""
        self._check_sessions()
        return self.host.round(commands, ms)

    def _check_sessions(self) -> None:
        if self._sessions is not None and len(self._sessions) > self._session_limit:
            raise IntruderError(
                f"run {self.transport.run_id!r}: {len(self._sessions)} sessions hold the "
                f"logins of its {self._session_limit} robot(s); one login was used twice, "
                "so a robot's messages could be another session's. The run stops; the "
                "logins are in the credentials files (0600) and the controllers' "
                "environments: find who else read them")
        for dev in self._radio.values():
            if isinstance(dev, Emitter):
                dev.step = self.simulator.steps

    def _relay(self, frames: dict[str, list[bytes]]) -> dict[str, list[bytes]]:
        """Webots' stepping: the frames the robots' steps carried go into the supervisor's
        receivers; each robot's reply carries the supervisor's queued frames and those of
        the other robots (each checked to come from the robot whose step carried it)."""
        checked: dict[str, list[bytes]] = {}
        for robot, fs in frames.items():
            where = f"{self.bus.prefix}/step/{robot}/cmd"
            for dev in self._radio.values():
                if isinstance(dev, Receiver):
                    dev.deliver(fs, robot, where)
            if len(frames) > 1:
                checked[robot] = [f for f in fs if self._from(f, robot, where)]
        out = list(self._outbox)
        self._outbox.clear()
        return {r: out + [f for other, fs in checked.items() if other != r for f in fs]
                for r in frames}

    def _from(self, frame: bytes, robot: str, where: str) -> bool:
        try:
            ok = decode_packet(frame, where).sender == robot
        except MalformedMessageError:
            ok = False
        self.relay_rejected += not ok
        return ok

    def wait_packet(self, timeout: float | None = None, robot: str | None = None):
        """The packet of this episode and step from ``robot`` (default: from any robot;
        older ones are dropped). The wait ends as soon as a robot it may come from dies."""
        timeout = self.transport.timeout_s if timeout is None else timeout
        if robot is not None and robot not in self.peers:
            raise ValueError(f"wait_packet(robot={robot!r}): world {self.world.name!r} has no "
                             f"such robot with a controller; its robots: "
                             f"{', '.join(self.peers)}")
        peer = self.peers[robot] if robot is not None else Peers(self.peers.values())
        now = (self.episode, self.simulator.steps)
        held = self._held  # packets of this step from other robots than the one asked for

        def current():
            for i, p in enumerate(held):
                if robot is None or p.sender == robot:
                    return held.pop(i)
            while True:
                p, dropped = self.receiver.take(lambda p: (p.episode, p.step) == now)
                self.stale += dropped
                if p is not None:
                    self._check_sessions()  # not a packet an intruder could have sent
                if p is None or robot is None or p.sender == robot:
                    return p if p is not None else self._check_reports()
                held.append(p)

        if held and (held[0].episode, held[0].step) != now:
            held.clear()
        where = f"{self.receiver.key} from {robot!r}" if robot else self.receiver.key
        return self._guard(wait_until, self.bus, current, timeout, peer,
                           lambda t: f"receiver {self.receiver.name!r}: no packet on "
                                     f"{where} within {t:g} s")

    def _guard(self, fn, *args):
        """Run a wait. A robot that died of its controller's own error is named with that
        error (:meth:`_announce`); otherwise the controllers' exit codes are added."""
        try:
            return fn(*args)
        except ControllerError as e:
            self._announce(e)
            raise
        except TransportError as e:
            for name in self.peers:
                failure = self.server.reported_failure(name)
                if failure is not None:
                    error = ControllerError(f"robot {name!r}: its controller failed: "
                                            f"{failure}", robot=name)
                    self._announce(error)
                    raise error from None
            codes = {n: p.exitcode for n, p in self.processes.items() if p.exitcode is not None}
            if codes:
                raise type(e)(f"{e} (controller process exit codes: {codes})") from None
            raise

    def _check_reports(self) -> None:
        """Raise at once when a controller has reported its own failure (it reports before
        it prints its traceback and dies): the wait for its packet ends now."""
        for name in self.peers:
            failure = self.server.reported_failure(name, poll=False)
            if failure is not None:
                raise ControllerError(f"robot {name!r}: its controller failed: {failure}",
                                      robot=name)

    def _announce(self, error: ControllerError, timeout: float = 3.0) -> None:
        """Name a controller's failure in one line now, then let its process print its
        traceback and end (a robot reports its error before it prints it): the traceback
        of the user's code is the last thing printed, and this process ends quietly."""
        p = self.processes.get(error.robot)
        where = "its traceback follows" if p is not None else \
            "its traceback is in its own process's output"
        print(f"zenbots: stopped, as {error}; {where}", file=sys.stderr, flush=True)
        error.announced = True
        if p is not None:
            p.join(timeout)

    def close(self) -> None:
        """End the simulation: controllers are told, joined (killed if they hang), and the
        session is closed."""
        _UNCLOSED.discard(self)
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
        for path in self._credential_files:
            path.unlink(missing_ok=True)
        super().close()


class SupervisorCSV(SupervisorEmitterReceiver):
    """Actions out and observations in as CSV values: numbers as floats that round-trip
    exactly, words (which deepbots' string messages could carry) as str."""

    def handle_emitter(self, action) -> None:
        self.emitter.send(format_csv(action))

    def _next_packet(self, robot: str | None):
        """Lockstep: this step's packet, waited for. Webots' stepping: the oldest queued
        one (one is queued each step: the robot's message of the step before), or None."""
        if self.stepping != "webots":
            return self.wait_packet(robot=robot)
        self.receiver.getQueueLength()
        return self.receiver.pop(lambda p: robot is None or p.sender == robot)

    def handle_receiver(self) -> list[float | str] | None:
        """The robot's values for this step. A second call in the same step returns the
        same values; a malformed message raises :class:`~transport.MalformedMessageError`
        naming the key and the robot. With Webots' stepping: the oldest queued message
        (the robot's of the step before), or None when none is queued."""
        return self.receive_values(words=True)

    def receive_values(self, words: bool, robot: str | None = None) -> list | None:
        """This step's message (from ``robot``, or the first to come) as values; without
        ``words`` every field must be a number. In a world of several robots, ask each
        by name. None only with Webots' stepping, when no message is queued."""
        now = (self.episode, self.simulator.steps)
        if self._received is None or self._received[0] != now:
            self._received = (now, {})
        seen = self._received[1]
        if (robot, words) in seen:
            return seen[robot, words][1]
        got = next((pv for (r, _), pv in seen.items() if r == robot), None)
        p = got[0] if got is not None else self._next_packet(robot)
        if p is None:
            return None
        # only the robot itself may publish on its key (transport.auth): a bad message is
        # its own controller's bug, named at once rather than waited out
        values = parse_csv(p.payload, where=f"{radio_key(self.bus.prefix, p.sender)} from "
                           f"{p.sender!r} (episode {p.episode}, step {p.step})", words=words)
        seen[robot, words] = (p, values)
        return values


EmitterReceiverSupervisorEnv = SupervisorEmitterReceiver  # deepbots 1.0 names
CSVSupervisorEnv = SupervisorCSV
