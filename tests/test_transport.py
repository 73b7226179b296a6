import contextlib
import math
import multiprocessing as mp
import os
import signal
import time

import numpy as np
import peers
import pytest

from transport import (
    Emitter,
    LocalBus,
    MalformedMessageError,
    Packet,
    PeerDiedError,
    PeerTimeoutError,
    Receiver,
    TransportConfig,
    ZenohBus,
    decode_packet,
    encode_packet,
    format_csv,
    parse_csv,
)
from transport.codec import MAX_PAYLOAD
from transport.liveliness import Peer, alive_key

SPAWN = mp.get_context("spawn")


# --- codecs --------------------------------------------------------------------------
def test_packet_frame_round_trip_and_rejects():
    p = Packet(3, 41, -1, b"1.5,2", sender="EPUCK")
    assert decode_packet(encode_packet(p)) == p
    with pytest.raises(MalformedMessageError, match="shorter than"):
        decode_packet(b"ZB2", where="k")
    with pytest.raises(MalformedMessageError, match="on k/x from an unknown sender does not"):
        decode_packet(b"XXX" + b"\0" * 13, where="k/x")
    with pytest.raises(MalformedMessageError, match="shorter than its 9-byte sender"):
        decode_packet(b"ZB2" + b"\0" * 12 + b"\x09ab")
    with pytest.raises(MalformedMessageError, match="exceeds"):
        encode_packet(Packet(0, 0, 0, b"\0" * (MAX_PAYLOAD + 1)))


def test_csv_floats_round_trip_exactly():
    rng = np.random.default_rng(0)
    values = np.concatenate([rng.standard_normal(500) * 10.0 ** rng.integers(-300, 300, 500),
                             [0.1, 1 / 3, -0.0, 5e-324, 1.7976931348623157e308]])
    text = format_csv(values)
    assert parse_csv(text) == values.tolist()
    assert format_csv((1, True, 2.5)) == "1,1,2.5"
    assert format_csv("a,b") == "a,b"
    with pytest.raises(MalformedMessageError, match="non-finite"):
        format_csv([math.nan])


@pytest.mark.parametrize("msg, expected, words", [
    (b"\xff\xfe", None, "not UTF-8"),
    ("1,2", 3, "has 2 fields, expected 3"),
    ("1,abc", None, "field 1 of message on k is not a number"),
    ("1,nan", None, "not finite"),
    ("inf", None, "not finite"),
])
def test_csv_malformed_messages(msg, expected, words):
    with pytest.raises(MalformedMessageError, match=words):
        parse_csv(msg, expected, where="k")


# --- in-process channels ---------------------------------------------------------------
def test_local_emitter_receiver_semantics():
    bus = LocalBus()
    tx, rx, all_rx = Emitter(bus, channel=1), Receiver(bus, channel=1), Receiver(bus, channel=-1)
    tx.send("before enable")
    rx.enable(32)
    all_rx.enable(32)
    assert rx.getQueueLength() == 0  # a disabled receiver hears nothing
    tx.send("a")
    tx.send(b"b")
    tx.setChannel(2)
    tx.send("other channel")
    assert rx.getQueueLength() == 2 and all_rx.getQueueLength() == 3
    assert rx.getString() == "a" and rx.getString() == "a"  # reading does not pop
    rx.nextPacket()
    assert rx.getData() == b"b"
    rx.nextPacket()
    with pytest.raises(IndexError, match="empty"):
        rx.getString()
    tx.send(b"\xff")
    assert all_rx.getQueueLength() == 4
    for _ in range(3):
        all_rx.nextPacket()
    with pytest.raises(MalformedMessageError, match="not UTF-8"):
        all_rx.getString()


def test_queue_overflow_drops_the_oldest():
    bus = LocalBus()
    tx, rx = Emitter(bus), Receiver(bus, queue_size=4)
    rx.enable(32)
    for i in range(10):
        tx.send(str(i))
    assert rx.getQueueLength() == 4 and rx.dropped == 6 and rx.getString() == "6"


def test_old_episode_packets_are_never_delivered_after_a_reset():
    bus = LocalBus()
    tx, rx = Emitter(bus), Receiver(bus)
    rx.enable(32)
    tx.send("old")
    rx.episode = 1  # reset: the queued old packet goes
    assert rx.getQueueLength() == 0
    tx.send("late old")  # a straggler of episode 0 arriving after the reset
    tx.episode = 1
    tx.send("new")
    assert rx.getQueueLength() == 1 and rx.getString() == "new"


def test_wait_times_out_and_sees_a_dead_peer():
    bus = LocalBus()
    rx = Receiver(bus)
    rx.enable(32)
    t0 = time.monotonic()
    with pytest.raises(PeerTimeoutError, match="within 0.2 s"):
        rx.wait(0.2)
    assert time.monotonic() - t0 < 1.0
    drop = bus.token(alive_key(bus.prefix, "robot"))
    peer = Peer(bus, "robot")
    peer.wait_alive(0.1)
    drop()
    with pytest.raises(PeerDiedError, match="robot"):
        rx.wait(5.0, peer=peer)


# --- over zenoh, real processes ------------------------------------------------------------
def start(target, *args):
    proc = SPAWN.Process(target=target, args=args, daemon=True)
    proc.start()
    return proc


def stop(proc):
    proc.join(10)
    if proc.is_alive():
        proc.kill()
        proc.join(5)


def ping_pong(bus, n, payload=lambda i: f"{i},{i * 0.1!r}".encode(), peer=None):
    tx, rx = Emitter(bus, channel=1), Receiver(bus, channel=2)
    rx.enable(32)
    got = []
    for i in range(n):
        tx.step = i
        tx.send(payload(i))
        p = rx.wait(10, peer=peer)
        rx.nextPacket()
        got.append((p.step, p.payload))
    return got, rx


@contextlib.contextmanager
def echo_peer():
    """A listening bus in this process and an echo peer process joined to it."""
    cfg = TransportConfig.listener(auth=False)
    with ZenohBus(cfg) as bus:
        proc = start(peers.echo, cfg.connector())
        bus.token(alive_key(bus.prefix, "parent"))
        echo = Peer(bus, "echo")
        echo.wait_alive(15)
        try:
            yield cfg, bus, proc, echo
        finally:
            if proc.is_alive():
                Emitter(bus, channel=1).send(b"quit")
    stop(proc)


def test_ping_pong_between_processes():
    with echo_peer() as (cfg, bus, proc, echo):
        got, rx = ping_pong(bus, 200, peer=echo)
        assert got == [(i, f"{i},{i * 0.1!r}".encode()) for i in range(200)]
        assert rx.rejected == 0 and rx.dropped == 0
        Emitter(bus, channel=1).send(b"quit")
    assert proc.exitcode == 0


def test_sigkill_of_the_peer_is_a_named_error_within_2_s():
    with echo_peer() as (cfg, bus, proc, echo):
        ping_pong(bus, 20, peer=echo)
        os.kill(proc.pid, signal.SIGKILL)
        t0 = time.monotonic()
        with pytest.raises(PeerDiedError, match="echo"):
            _wait_long(bus, echo)
        assert time.monotonic() - t0 < 2.0


def _wait_long(bus, peer):
    rx = Receiver(bus, channel=2)
    rx.enable(32)
    rx.wait(30, peer=peer)


def test_a_hung_peer_is_a_timeout():
    with echo_peer() as (cfg, bus, proc, echo):
        os.kill(proc.pid, signal.SIGSTOP)
        try:
            t0 = time.monotonic()
            with pytest.raises(PeerTimeoutError, match="within 0.5 s"):
                tx, rx = Emitter(bus, channel=1), Receiver(bus, channel=2)
                rx.enable(32)
                tx.send(b"are you there")
                rx.wait(0.5, peer=echo)
            assert time.monotonic() - t0 < 1.5
        finally:
            os.kill(proc.pid, signal.SIGCONT)
            proc.kill()


def test_garbage_on_the_same_key_is_rejected_and_the_run_goes_on():
    cfg = TransportConfig.listener(auth=False)
    with ZenohBus(cfg) as bus:
        echo_proc = start(peers.echo, cfg.connector())
        junk_proc = start(peers.garbage, cfg.connector())
        bus.token(alive_key(bus.prefix, "parent"))
        echo = Peer(bus, "echo")
        echo.wait_alive(15)
        Peer(bus, "garbage").wait_alive(15)
        got, rx = ping_pong(bus, 300, peer=echo)
        assert [s for s, _ in got] == list(range(300))
        assert rx.rejected > 0
        assert any("does not start with" in e or "shorter than" in e for e in rx.errors)
        assert all(f"zenbots/{cfg.run_id}/radio" in e for e in rx.errors)
        Emitter(bus, channel=1).send(b"quit")
    stop(echo_proc)
    stop(junk_proc)
    assert echo_proc.exitcode == 0


def _drain(rx):
    out = []
    while rx.getQueueLength():
        out.append(rx.getBytes())
        rx.nextPacket()
    return out


def test_two_runs_on_one_network_never_exchange_a_message():
    a = TransportConfig.listener(auth=False)
    b = TransportConfig(run_id="other" + a.run_id, connect=a.listen)  # same zenoh network
    with ZenohBus(a) as bus_a, ZenohBus(b) as bus_b:
        rx_a, rx_b = Receiver(bus_a, channel=-1), Receiver(bus_b, channel=-1)
        rx_a.enable(32)
        rx_b.enable(32)
        bus_b.token(alive_key(bus_a.prefix, "probe"))  # proves the two sessions are connected
        Peer(bus_a, "probe").wait_alive(10)
        for _ in range(50):
            Emitter(bus_b).send(b"from b")
            Emitter(bus_a).send(b"from a")
        time.sleep(0.5)
        assert _drain(rx_a) == [b"from a"] * 50
        assert _drain(rx_b) == [b"from b"] * 50


def _socket_inodes(pid: int) -> set[str]:
    out = set()
    for fd in os.listdir(f"/proc/{pid}/fd"):
        try:
            link = os.readlink(f"/proc/{pid}/fd/{fd}")
        except OSError:
            continue
        if link.startswith("socket:["):
            out.add(link[8:-1])
    return out


def _proc_net(kind: str):
    with open(f"/proc/net/{kind}") as f:
        next(f)
        for line in f:
            parts = line.split()
            yield parts[1], parts[3], parts[9]  # local address, state, inode


def test_default_config_opens_loopback_sockets_only():
    cfg = TransportConfig.listener(auth=False)
    with ZenohBus(cfg) as bus:
        Receiver(bus).enable(32)
        time.sleep(0.3)
        mine = _socket_inodes(os.getpid())
        seen = []
        for kind in ("tcp", "tcp6", "udp", "udp6"):
            for local, state, inode in _proc_net(kind):
                if inode in mine:
                    seen.append((kind, local, state))
    listening = [s for s in seen if s[0].startswith("tcp") and s[2] == "0A"]
    assert listening, seen
    port = int(cfg.listen[0].rsplit(":", 1)[1])
    for kind, local, _state in seen:
        assert kind == "tcp", f"unexpected {kind} socket {local}"  # no UDP: no scouting
        addr, p = local.split(":")
        assert addr == "0100007F", f"socket on {local} is not 127.0.0.1"
    assert any(int(s[1].split(":")[1], 16) == port for s in listening)


def test_express_puts_reach_the_controller_and_a_run_steps_with_them(monkeypatch):
    from conftest import nav_two
    from robot_controller.launch import controller_environment
    from robot_controller.robot import config_from_environment

    cfg = TransportConfig.listener(express=True)
    env_vars = controller_environment("EPUCK", cfg.connector("EPUCK"))
    assert env_vars["ZENBOTS_EXPRESS"] == "1"
    for k, v in env_vars.items():
        monkeypatch.setenv(k, v)
    assert config_from_environment()[1].express is True
    assert controller_environment("EPUCK", TransportConfig())["ZENBOTS_EXPRESS"] == ""
    env = nav_two("nav_fixed_empty", transport=cfg, max_episode_steps=20)
    try:
        env.reset(seed=0)
        for _ in range(5):
            obs, *_ = env.step(np.zeros(2, np.float32))
        assert obs.shape == (10,)
    finally:
        env.close()


def test_polling_waits_reach_the_controller_and_give_the_blocking_trajectory(monkeypatch):
    """spin_us travels to the robot; a run whose waits poll first steps exactly as one
    whose waits block at once; a wait that would poll for 1 s returns within about its
    timeout, as a blocking one does."""
    import time

    from conftest import nav_two
    from robot_controller.launch import controller_environment
    from robot_controller.robot import config_from_environment
    from transport import ZenohBus

    cfg = TransportConfig.listener(spin_us=500)
    env_vars = controller_environment("EPUCK", cfg.connector("EPUCK"))
    assert env_vars["ZENBOTS_SPIN_US"] == "500"
    for k, v in env_vars.items():
        monkeypatch.setenv(k, v)
    assert config_from_environment()[1].spin_us == 500
    monkeypatch.setenv("ZENBOTS_SPIN_US", "fast")
    with pytest.raises(ValueError, match="ZENBOTS_SPIN_US='fast': expected an int"):
        config_from_environment()
    for bad in (-1, 1.5, True, 2_000_000):
        with pytest.raises(ValueError, match=r"TransportConfig.spin_us=.*microseconds"):
            TransportConfig(spin_us=bad)
    actions = np.random.default_rng(0).uniform(-1, 1, (8, 2)).astype(np.float32)
    runs = []
    for transport in (cfg, TransportConfig.listener()):
        env = nav_two("nav_fixed_empty", transport=transport, max_episode_steps=50)
        try:
            runs.append([env.reset(seed=3)[0], *(env.step(a)[0] for a in actions)])
        finally:
            env.close()
    assert all(np.array_equal(a, b) for a, b in zip(*runs, strict=True))
    with ZenohBus(TransportConfig.listener(auth=False, spin_us=1_000_000)) as bus:
        bus.subscribe(f"{bus.prefix}/nothing", lambda data, key: None)
        t = time.monotonic()
        bus.wait(0.01)  # a 1 s poll still returns within about the timeout: the tick
        assert time.monotonic() - t < 0.2  # (a local sample after 50 ms) ends it


@pytest.mark.parametrize("preset", [None, "(rx: (worker_threads: 2))"])
def test_zenoh_runtime_defaults_to_one_worker_unless_the_user_set_it(preset):
    import subprocess
    import sys

    code = ("import os; from transport import TransportConfig, ZenohBus; "
            "b = ZenohBus(TransportConfig.listener(auth=False)); b.close(); "
            "print(os.environ['ZENOH_RUNTIME'])")
    env = {k: v for k, v in os.environ.items() if k != "ZENOH_RUNTIME"}
    if preset is not None:
        env["ZENOH_RUNTIME"] = preset
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True,
                         text=True, timeout=60, check=True).stdout.strip()
    from transport.session import ZENOH_RUNTIME
    assert out == (preset or ZENOH_RUNTIME)
