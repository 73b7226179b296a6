"""Property-based fuzzing of every decoder on the wire (issue 34): whatever bytes, nesting,
numbers or types arrive, a decoder raises MalformedMessageError (which the receiving side
counts and drops) and nothing else. 10,000+ examples here; bench/soak.py runs more."""

import contextlib
import json

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from transport.codec import Packet, decode_packet, encode_packet, parse_csv
from transport.errors import MalformedMessageError
from transport.session import LocalBus
from transport.steplink import (
    MAX_DEPTH,
    _Inbox,
    check_command,
    check_reply,
    decode_message,
)

FAST = settings(max_examples=2500, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow])

numbers = st.one_of(st.integers(), st.integers(min_value=-(10**400), max_value=10**400),
                    st.floats(allow_nan=True, allow_infinity=True),
                    st.sampled_from([2**53, 2**53 + 1, -(2**63), 1e308, 5e-324, -0.0]))
scalars = st.one_of(st.none(), st.booleans(), numbers, st.text(max_size=20))
values = st.recursive(scalars, lambda inner: st.one_of(
    st.lists(inner, max_size=4), st.dictionaries(st.text(max_size=6), inner, max_size=4)),
    max_leaves=30)
KEYS = ("e", "s", "k", "t", "ms", "cmd", "obs", "kind", "radio", "error", "info")
messages = st.dictionaries(st.sampled_from(KEYS), values, max_size=8)


def only_malformed(fn, *args) -> None:
    with contextlib.suppress(MalformedMessageError):  # anything else fails the test
        fn(*args)


def dumps(obj) -> bytes:
    try:
        return json.dumps(obj).encode()
    except (ValueError, OverflowError):
        return repr(obj).encode()


@FAST
@given(st.binary(max_size=400))
def test_any_bytes_decode_or_are_rejected(data):
    for fn in (lambda: decode_message(data, "k", ("e", "s")), lambda: decode_packet(data, "k"),
               lambda: parse_csv(data, where="k"), lambda: parse_csv(data, words=True)):
        only_malformed(fn)


@FAST
@given(messages)
def test_any_json_message_is_checked_or_rejected(msg):
    data = dumps(msg)

    def both():
        m = decode_message(data, "k", ("e", "s"))
        only_malformed(check_command, dict(m), "k", 32, 10_000)
        only_malformed(check_reply, dict(m), "k")
    only_malformed(both)


@FAST
@given(st.integers(min_value=1, max_value=5000), st.sampled_from("[{"))
def test_nesting_bombs_are_rejected_before_parsing(depth, opener):
    closer = {"[": "]", "{": "}"}[opener]
    body = (opener * depth + closer * depth).encode()
    data = b'{"e":0,"s":1,"a":' + body + b"}"
    if depth + 1 > MAX_DEPTH:
        with pytest.raises(MalformedMessageError, match="levels deep"):
            decode_message(data, "k", ("e", "s"))
    else:
        only_malformed(decode_message, data, "k", ("e", "s"))


@FAST
@given(st.integers(0, 2**32 - 1), st.integers(0, 2**32 - 1), st.integers(-2**31, 2**31 - 1),
       st.binary(max_size=64), st.text(max_size=30), st.integers(0, 80))
def test_packets_round_trip_and_any_truncation_is_rejected(ep, step, ch, payload, sender, cut):
    if len(sender.encode()) > 255:
        return
    frame = encode_packet(Packet(ep, step, ch, payload, sender))
    assert decode_packet(frame) == Packet(ep, step, ch, payload, sender)
    only_malformed(decode_packet, frame[:cut])


@pytest.mark.parametrize("side, required, check", [
    ("supervisor", ("e", "s"), lambda m, k: check_command(m, k, 32, 10_000)),
    ("robot", ("e", "s", "kind"), check_reply)])
def test_the_nesting_bomb_is_counted_and_dropped_on_both_sides(side, required, check):
    """The issue's 2 kB message, delivered to a live inbox on each side: rejected and
    counted, never raised into the env or the robot."""
    bus = LocalBus("zenbots/fuzz")
    inbox = _Inbox(bus, f"zenbots/fuzz/{side}", required, check)
    bomb = b'{"e":0,"s":1,"kind":"step","obs":' + b"[" * 1000 + b"]" * 1000 + b"}"
    bus.put(f"zenbots/fuzz/{side}", bomb)
    assert inbox.rejected == 1 and not inbox.items
    assert "levels deep" in inbox.errors[-1]


@pytest.fixture(scope="module")
def host():
    from supervisor_env.world_host import WorldHost
    from worlds import Simulator, load_world

    sim = Simulator(load_world("nav_fixed_empty"), seed=0)
    yield WorldHost(sim)
    sim.close()


MOTOR = st.sampled_from(["left wheel motor", "right wheel motor", "nothing", ""])
DEVICE = st.sampled_from(["ps0", "gs1", "camera", "", "left wheel motor"])
commands = st.dictionaries(st.sampled_from(["motors", "enable", "other"]), st.one_of(
    st.dictionaries(MOTOR, st.one_of(st.lists(st.one_of(st.none(), numbers), max_size=4),
                                     values), max_size=3),
    st.dictionaries(DEVICE, st.one_of(numbers, values), max_size=3), values), max_size=3)


@settings(max_examples=2500, deadline=None, derandomize=True,
          suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])
@given(commands)
def test_the_simulators_check_of_a_command_accepts_or_rejects(host, cmd):
    """What passes the supervisor's check (a robot's own motors and devices, finite
    numbers) is applied without error; the rest is MalformedMessageError."""
    try:
        host.check("EPUCK", cmd)
    except MalformedMessageError:
        return
    host.apply("EPUCK", cmd)
