"""The per-key rate limit (transport/meter.py): what it admits, whom it blames."""

import pytest

from transport import FloodError, TransportConfig
from transport.meter import RateMeter, sender_of

P = "zenbots/run"


class Clock:
    def __init__(self):
        self.t = 100.0

    def __call__(self):
        return self.t


def test_a_key_within_its_limit_is_admitted_every_second():
    clock = Clock()
    m = RateMeter(P, 10, clock)
    for _ in range(5):
        assert all(m.admit(f"{P}/step/R/cmd") for _ in range(10))
        clock.t += 1.0
    m.check()  # nothing to raise
    assert m.dropped == 0


def test_the_excess_is_dropped_and_the_error_names_sender_key_count_and_limit():
    clock = Clock()
    m = RateMeter(P, 10, clock)
    admitted = [m.admit(f"{P}/radio/EPUCK") for _ in range(25)]
    assert admitted == [True] * 10 + [False] * 15 and m.dropped == 15
    assert all(m.admit(f"{P}/step/EPUCK/cmd") for _ in range(10))  # other keys go on
    clock.t += 0.5
    with pytest.raises(FloodError) as e:
        m.check()
    assert str(e.value).startswith(
        f"robot 'EPUCK' flooded its keys: 25 messages in 0.50 s on {P}/radio/EPUCK, "
        "limit 10 a second (TransportConfig.rate_limit")
    clock.t += 5  # a new window admits again, but the run already stops
    assert m.admit(f"{P}/radio/EPUCK")
    with pytest.raises(FloodError, match="25 messages"):
        m.check()


def test_no_limit_admits_everything():
    m = RateMeter(P, 0, Clock())
    assert all(m.admit(f"{P}/radio/X") for _ in range(100_000))
    m.check()


@pytest.mark.parametrize("key, who", [
    ("step/EPUCK/cmd", "robot 'EPUCK'"), ("radio/EPUCK", "robot 'EPUCK'"),
    ("step/EPUCK/obs", "the supervisor"), ("radio/supervisor", "the supervisor")])
def test_each_key_is_blamed_on_the_process_that_publishes_it(key, who):
    assert sender_of(P, f"{P}/{key}") == who


@pytest.mark.parametrize("bad", [-1, 1.5, "5000", None])
def test_a_bad_rate_limit_is_refused_naming_the_field(bad):
    with pytest.raises(ValueError, match=r"TransportConfig.rate_limit=.*int >= 0"):
        TransportConfig(rate_limit=bad)
