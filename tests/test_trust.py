"""Trust: an outsider can neither read nor change a run, one robot cannot speak for
another, bad step-link messages are dropped and counted, and a controller's own failure
is named on the supervisor's side."""

import dataclasses
import os
import random
import signal
import time

import numpy as np
import pytest

from conftest import nav_two
from transport import Emitter, PeerTimeoutError, Receiver, TransportConfig, ZenohBus
from transport.auth import access_rules, password, robot_user, write_credentials
from transport.codec import Packet, encode_packet
from transport.liveliness import Peer, alive_key
from transport.session import LocalBus
from transport.steplink import ControllerError, ZenohStepServer, encode_message

ACTIONS = [np.array([0.8, 0.3 * np.sin(i / 7)], np.float32) for i in range(60)]


def trajectory(env, forge=None) -> list[np.ndarray]:
    obs, _ = env.reset(seed=3)
    out = [obs]
    for i, a in enumerate(ACTIONS):
        if forge is not None:
            forge(i)
        obs, *_ = env.step(a)
        out.append(obs)
    return out


def undisturbed() -> list[np.ndarray]:
    """The reference trajectory: the same run with nobody else on the wire."""
    env = nav_two("nav_fixed_empty")
    try:
        return trajectory(env)
    finally:
        env.close()


def junk(rng: random.Random, prefix: str, i: int) -> tuple[str, bytes]:
    """A hostile message for a key of the run: forged but well-formed, or garbage."""
    keys = [f"{prefix}/radio/supervisor", f"{prefix}/radio/EPUCK", f"{prefix}/step/EPUCK/cmd",
            f"{prefix}/step/EPUCK/obs", f"{prefix}/alive/supervisor"]
    key = keys[i % len(keys)]
    kind = rng.randrange(4)
    if kind == 0:  # a valid frame claiming to be the real sender, for a plausible step
        data = encode_packet(Packet(1, i, 0, b"1.0,0.0", key.rsplit("/", 1)[-1]))
    elif kind == 1:
        data = encode_message({"e": 1, "s": i + 1, "ms": 32,
                               "cmd": {"motors": {"left wheel motor": [None, 6.0]}}})
    elif kind == 2:
        data = encode_message({"kind": "end", "e": 1, "s": i})
    else:
        data = os.urandom(rng.randrange(0, 64))
    return key, data


def test_an_outsider_without_credentials_reads_and_changes_nothing():
    expected = undisturbed()
    env = nav_two("nav_fixed_empty")
    cfg = env.unwrapped.transport
    assert cfg.secret is not None  # authenticated by default
    outsider = ZenohBus(dataclasses.replace(cfg.connector("EPUCK"), password="guessed"))
    anonymous = ZenohBus(dataclasses.replace(cfg.connector("EPUCK"), user=None, password=None))
    listener = ZenohBus(dataclasses.replace(cfg.connector("EPUCK"), user=None, password=None))
    heard = []  # the eavesdropper only listens (a session hears its own puts)
    for key in ("radio/*", "step/EPUCK/obs", "step/EPUCK/cmd"):
        listener.subscribe(f"{listener.prefix}/{key}", lambda d, k: heard.append(k))
    rng = random.Random(0)

    def forge(i):
        for bus in (outsider, anonymous):
            for j in range(20):
                bus.put(*junk(rng, bus.prefix, 20 * i + j))
        listener.poll()

    try:
        got = trajectory(env, forge)
        stats = env.unwrapped.transport_stats
    finally:
        env.close()
        for bus in (outsider, anonymous, listener):
            bus.close()
    assert all(np.array_equal(a, b) for a, b in zip(got, expected, strict=True))
    assert heard == []  # refused at the handshake: not one message of the run reached them
    assert stats["radio_rejected"] == 0  # nothing of theirs even arrived to be rejected


def test_a_robot_cannot_speak_for_another():
    cfg = TransportConfig.listener()
    with ZenohBus(cfg, robots=["A", "B"]) as sup:
        rx = Receiver(sup, node="supervisor")
        rx.enable(32)
        server = ZenohStepServer(sup, ["A"], timeout=5)
        a, b = ZenohBus(cfg.connector("A")), ZenohBus(cfg.connector("B"))
        try:
            a.token(alive_key(a.prefix, "A"))
            b.token(alive_key(b.prefix, "B"))
            b.token(alive_key(b.prefix, "A"))  # a false token: denied by the access rules
            Peer(sup, "A").wait_alive(10)
            Peer(sup, "B").wait_alive(10)
            time.sleep(0.3)
            Emitter(b, node="A").send(b"B as A")  # radio/A: not B's key, dropped by zenoh
            b.put(f"{b.prefix}/radio/B", encode_packet(Packet(0, 0, 0, b"B says A", "A")))
            b.put(f"{b.prefix}/step/A/cmd", encode_message({"e": 0, "s": 1, "ms": 32,
                                                            "cmd": {"forged": True}}))
            Emitter(b, node="B").send(b"B as B")
            Emitter(a, node="A").send(b"A as A")
            a.put(f"{a.prefix}/step/A/cmd", encode_message({"e": 0, "s": 1, "ms": 32,
                                                            "cmd": {"real": True}}))
            assert server.wait_commands()["A"]["cmd"] == {"real": True}
            deadline = time.monotonic() + 5
            while rx.getQueueLength() < 2 and time.monotonic() < deadline:
                sup.wait(0.05)
            time.sleep(0.3)
            heard = []
            while rx.getQueueLength():
                p = rx.getPacket()
                heard.append((p.sender, p.payload))
                rx.nextPacket()
            assert sorted(heard) == [("A", b"A as A"), ("B", b"B as B")]
            assert rx.rejected == 1 and "claims to be from 'A', not 'B'" in rx.errors[-1]
        finally:
            a.close()
            b.close()


def test_access_rules_and_passwords_are_per_robot():
    rules = access_rules("zenbots/r", ["A", "B"])
    assert rules["default_permission"] == "deny"
    own = {r["id"]: r for r in rules["rules"]}
    assert own["own A in"]["key_exprs"] == ["zenbots/r/step/A/cmd", "zenbots/r/radio/A"]
    assert own["own B out"]["key_exprs"] == ["zenbots/r/step/B/obs"]
    assert password("s", robot_user("A")) != password("s", robot_user("B"))
    assert password("s", "robot-A") != password("t", "robot-A")
    path = write_credentials(TransportConfig.listener().connector("A"))
    try:
        assert (os.stat(path).st_mode & 0o777) == 0o600
        assert (os.stat(path.parent).st_mode & 0o777) == 0o700
    finally:
        path.unlink()
    with pytest.raises(ValueError, match="admits robots only"):
        TransportConfig.listener().connector()


def test_bad_step_link_messages_are_counted_and_dropped():
    bus = LocalBus("zenbots/t")
    server = ZenohStepServer(bus, ["r"], timeout=0.5, basic_ms=32, max_ms=320)
    key = "zenbots/t/step/r/cmd"
    bad = [{"e": 0, "s": 1, "ms": 32000000000, "cmd": {}}, {"e": 0, "s": 1, "ms": -32, "cmd": {}},
           {"e": 0, "s": 1, "ms": 33, "cmd": {}}, {"e": 0, "s": 1, "ms": True, "cmd": {}},
           {"e": True, "s": 1, "ms": 32, "cmd": {}}, {"e": 0, "s": 1, "ms": 32, "cmd": [1]},
           {"e": 0, "s": 2**40, "ms": 32, "cmd": {}}, {"e": 10**6, "s": 1, "ms": 32, "cmd": {}},
           {"e": 0, "s": 1, "ms": "32", "cmd": {}}]
    for m in bad:
        bus.put(key, encode_message(m))
    bus.put(key, b"\xff not json")
    bus.put(key, encode_message({"e": 0, "s": 1, "ms": 64, "cmd": {"ok": 1}}))
    got = server.wait_commands()["r"]
    assert got["cmd"] == {"ok": 1} and got["ms"] == 64  # the real robot is not locked out
    inbox = server.inboxes["r"]
    assert inbox.rejected == len(bad) + 1
    assert any("ms=32000000000" in e for e in inbox.errors)
    assert any("ahead of the run" in e for e in inbox.errors)  # s = 2**40, e = 10**6
    with pytest.raises(PeerTimeoutError):
        server.wait_commands()  # nothing valid left: a bounded wait, not a hang


def test_rejections_are_logged_at_a_bounded_rate(caplog):
    bus = LocalBus("zenbots/t")
    rx = Receiver(bus, node="supervisor")
    rx.enable(32)
    with caplog.at_level("WARNING"):
        for _ in range(1250):
            bus.put("zenbots/t/radio/EPUCK", b"garbage")
    assert rx.rejected == 1250
    assert len([r for r in caplog.records if "dropped a message" in r.message]) == 1


def test_a_controller_that_raises_is_named_on_the_supervisor_side():
    env = nav_two("nav_fixed_empty", controllers={"EPUCK": "controllers:FailingController"})
    try:
        env.reset(seed=0)
        t0 = time.monotonic()
        with pytest.raises(ControllerError, match="ZeroDivisionError: the controller's own bug"):
            for _ in range(10):
                env.step(np.zeros(2, np.float32))
        assert time.monotonic() - t0 < 5
    finally:
        env.close()


def test_a_stopped_robot_is_a_timeout_and_a_killed_one_died():
    for sig, error, limit in ((signal.SIGSTOP, PeerTimeoutError, 4.0),
                              (signal.SIGKILL, None, 2.0)):
        env = nav_two("nav_fixed_empty", transport=TransportConfig.listener(timeout_s=1.5),
                      controllers={"EPUCK": "controllers:PidController"})
        try:
            obs, _ = env.reset(seed=0)
            pid = env.unwrapped.processes["EPUCK"].pid
            os.kill(pid, sig)
            t0 = time.monotonic()
            with pytest.raises(Exception) as e:
                for _ in range(100):
                    env.step(np.zeros(2, np.float32))
            waited = time.monotonic() - t0
            if error is not None:
                assert isinstance(e.value, error), e.value
            else:
                assert "died" in str(e.value) or "exit" in str(e.value), e.value
            assert waited < limit
        finally:
            if sig == signal.SIGSTOP:
                os.kill(pid, signal.SIGCONT)
            env.close()


def test_a_fuzzing_robot_changes_nothing_of_another():
    """2,000 fuzzed frames from an authenticated robot B on every key of robot A's run,
    between A's lockstep steps: A's every command and reply go through, none of B's."""
    cfg = TransportConfig.listener()
    rng = random.Random(1)
    with ZenohBus(cfg, robots=["A", "B"]) as sup:
        server = ZenohStepServer(sup, ["A"], timeout=10, basic_ms=32, max_ms=320)
        rx = Receiver(sup, node="supervisor")
        rx.enable(32)
        a, b = ZenohBus(cfg.connector("A")), ZenohBus(cfg.connector("B"))
        try:
            a.token(alive_key(a.prefix, "A"))
            b.token(alive_key(b.prefix, "B"))
            Peer(sup, "A").wait_alive(10)
            Peer(sup, "B").wait_alive(10)
            keys = [f"{cfg.prefix}/{k}" for k in ("step/A/cmd", "step/A/obs", "radio/A",
                                                  "radio/supervisor", "alive/A", "radio/B")]
            got = []
            for s in range(1, 41):
                for _ in range(50):
                    key = rng.choice(keys)
                    data = rng.choice([
                        encode_message({"e": 0, "s": s + rng.randrange(3), "ms": 32,
                                        "cmd": {"fuzz": rng.random()}}),
                        encode_packet(Packet(0, s, 0, b"fuzz", rng.choice(["A", "B", ""]))),
                        os.urandom(rng.randrange(80))])
                    b.put(key, data)
                a.put(f"{cfg.prefix}/step/A/cmd", encode_message(
                    {"e": 0, "s": s, "ms": 32, "cmd": {"real": s}}))
                got.append(server.wait_commands()["A"]["cmd"])
            assert got == [{"real": s} for s in range(1, 41)]
            time.sleep(0.3)
            sup.poll()
            while rx.getQueueLength():  # only B's own, truthful packets may be heard
                assert rx.getPacket().sender == "B"
                rx.nextPacket()
        finally:
            a.close()
            b.close()


def test_a_supervisor_of_another_protocol_is_named():
    from transport.steplink import PROTOCOL, ZenohStepClient

    bus = LocalBus("zenbots/t")
    client = ZenohStepClient(bus, "r", timeout=1)
    bus.put("zenbots/t/step/r/obs", encode_message({"kind": "hello", "e": 0, "s": 0,
                                                    "info": {}, "protocol": PROTOCOL - 1}))
    with pytest.raises(Exception, match="speaks step-link protocol 1, this controller 2"):
        client.hello()


def test_a_second_session_with_a_robots_login_stops_the_run_before_it_is_heard():
    """Issue 34: two sessions held one login, and the second's forged observations were
    accepted. Now the run refuses to go on once a second session holds a login; every
    observation it returned before was the real robot's."""
    from transport.errors import IntruderError

    expected = undisturbed()
    env = nav_two("nav_fixed_empty")
    cfg = env.unwrapped.transport
    obs, _ = env.reset(seed=3)
    got = [obs]
    twin = None
    try:
        for i, a in enumerate(ACTIONS):
            if i == 10:
                twin = ZenohBus(cfg.connector("EPUCK"))  # the robot's own login, again
                time.sleep(0.3)
            if twin is not None:  # it forges the robot's next observations
                for s in range(i, i + 3):
                    twin.put(f"{twin.prefix}/radio/EPUCK",
                             encode_packet(Packet(1, s + 1, 0, b"0,0,0,0,0,0,0,0,9,9",
                                                  "EPUCK")))
            try:
                obs, *_ = env.step(a)
            except IntruderError as e:
                assert "sessions hold the logins of its 1 robot(s)" in str(e)
                break
            got.append(obs)
        else:
            raise AssertionError("the second session was never noticed")
    finally:
        env.close()
        if twin is not None:
            twin.close()
    assert 10 <= len(got) <= 12  # it stopped at once
    assert all(np.array_equal(a, b) for a, b in zip(got, expected, strict=False))
