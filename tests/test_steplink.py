import contextlib
import multiprocessing as mp
import os
import signal
import time

import peers
import pytest

from transport import MalformedMessageError, PeerDiedError, TransportConfig, ZenohBus
from transport.liveliness import Peer, alive_key
from transport.steplink import LocalStepLink, ZenohStepServer, decode_message, encode_message

SPAWN = mp.get_context("spawn")


def test_messages_reject_nan_and_bad_fields():
    assert decode_message(encode_message({"e": 1, "s": 2, "obs": {"x": 0.1}}), "k",
                          ("e", "s", "obs"))["obs"] == {"x": 0.1}
    with pytest.raises(MalformedMessageError, match="cannot send"):
        encode_message({"x": float("nan")})
    for bad, words in [(b'{"e":1,"s":2,"obs":NaN}', "not valid JSON"),
                       (b"\xff", "not valid JSON"), (b'{"e":1}', "lacks the fields"),
                       (b'{"e":"1","s":2,"obs":1}', "e='1' is not an int"),
                       (b'{"e":true,"s":2,"obs":1}', "e=True is not an int"),
                       (b'{"e":-1,"s":2,"obs":1}', "e=-1 is not an int in")]:
        with pytest.raises(MalformedMessageError, match=words):
            decode_message(bad, "zenbots/x/step/r/obs", ("e", "s", "obs"))


def test_local_link_advances_in_lockstep():
    calls = []

    def advance(cmds, ms):
        calls.append((cmds, ms))
        return {"r": {"n": len(calls)}}

    link = LocalStepLink(advance, "r")
    assert link.step(32, {"a": 1}) == {"n": 1}
    assert link.step(64, {"a": 2}) == {"n": 2}
    assert calls == [({"r": {"a": 1}}, 32), ({"r": {"a": 2}}, 64)]


def run_server(server):
    steps_seen = []

    def advance(cmds, ms):
        k = cmds["robot"]["k"]
        steps_seen.append(k)
        if k == -1:
            return {"robot": None}
        return {"robot": {"echo": k, "v": cmds["robot"]["v"]}}

    while server.serve(advance):
        pass
    return steps_seen


@contextlib.contextmanager
def stepping_robot(steps, timeout):
    """A step server here and a controller process that steps ``steps`` times."""
    cfg = TransportConfig.listener(auth=False)
    with ZenohBus(cfg) as bus:
        robot = Peer(bus, "robot")
        server = ZenohStepServer(bus, ["robot"], timeout=timeout, peers={"robot": robot})
        bus.token(alive_key(bus.prefix, "simulator"))
        proc = SPAWN.Process(target=peers.stepping_robot, args=(cfg.connector(), steps),
                             daemon=True)
        proc.start()
        try:
            robot.wait_alive(15)
            yield server, proc
        finally:
            proc.join(15)
            if proc.is_alive():
                proc.kill()


def test_1000_lockstep_steps_between_processes_lose_nothing():
    with stepping_robot(1000, timeout=20) as (server, proc):
        seen = run_server(server)
        assert seen == list(range(1, 1001)) + [-1]
        assert server.inboxes["robot"].rejected == 0
    assert proc.exitcode == 0


def test_killed_controller_is_a_named_error_within_2_s():
    with stepping_robot(10**6, timeout=30) as (server, proc):
        for _ in range(50):
            msgs = server.wait_commands()
            server.reply("robot", msgs["robot"]["s"], {"echo": msgs["robot"]["cmd"]["k"],
                                                       "v": msgs["robot"]["cmd"]["v"]})
        os.kill(proc.pid, signal.SIGKILL)
        t0 = time.monotonic()
        with pytest.raises(PeerDiedError, match="robot"):
            for _ in range(10**6):
                msgs = server.wait_commands()
                server.reply("robot", msgs["robot"]["s"], {})
        assert time.monotonic() - t0 < 2.0
