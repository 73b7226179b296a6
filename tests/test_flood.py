"""Floods on a robot's keys (issue 34) from a second session, while a two-process env
steps with a busy main thread (as a learner's): 10,000 garbage messages a second for
10 s on each key, and 1 MiB frames. Admitted (authentication off, so that the flood
reaches the transport), the run stops with a FloodError that names the robot once a key
brings more than TransportConfig.rate_limit messages in a second; with the limit lifted
it carries on with its drops counted, and nothing hangs. With the robot's own login, the
run stops at once with IntruderError (bench/flood.py; 10 runs of each in
docs/results/flood.jsonl)."""

import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "bench"))

pytestmark = [pytest.mark.slow, pytest.mark.timeout(120)]


@pytest.mark.parametrize("key, rate, size", [("all", 10_000, 64), ("radio", 60, 1_100_000)])
def test_a_flood_on_a_robots_keys_costs_the_run_nothing(key, rate, size):
    """"all": the command, radio and observation keys at once, 10,000 a second each."""
    import flood

    r = flood.one_run(key, rate, 10, size, busy_ms=5, rate_limit=0)
    keys = 3 if key == "all" else 1
    assert r["sent"] > 0.9 * rate * 10 * keys or size > 1000  # the flood was really sent
    assert r["outcome"] == "carried on", r
    assert r["wall_s"] < 20 and r["steps"] > 200  # the env kept stepping, and returned
    stats, per_key = r["stats"], r["sent"] / keys
    assert stats["radio_rejected"] >= 0.9 * per_key  # every garbage frame counted
    if key == "all":
        assert stats["step_rejected"] >= 0.9 * per_key  # and every garbage command; the
        # observations are the robot's to drop (the supervisor never reads that key)


@pytest.mark.parametrize("key", ["cmd", "radio"])
def test_a_flood_past_the_rate_limit_stops_the_run_naming_the_robot(key):
    import flood

    r = flood.one_run(key, 10_000, 3, 64, busy_ms=5)
    assert r["outcome"].startswith("FloodError: robot 'EPUCK' flooded its keys: "), r
    named = {"cmd": "/step/EPUCK/cmd", "radio": "/radio/EPUCK"}[key]
    assert f"{named}, limit 5,000 a second" in r["outcome"], r  # the flooded key is named
    assert r["error_s"] < 3, r  # at the first second's excess, not at a timeout


def test_a_flood_from_a_second_session_with_the_robots_login_stops_the_run_named():
    import flood

    r = flood.one_run("radio", 10_000, 5, 64, busy_ms=5, auth=True)
    assert r["outcome"].startswith("IntruderError: run "), r
    assert "one login was used twice" in r["outcome"] and r["wall_s"] < 15
