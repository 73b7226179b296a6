"""slam/clearance.py: the body's free travel straight ahead against recent range hits."""

import math

import pytest

from slam.clearance import HitMemory

R = 0.04


def memory_with(*points, pose=(0.0, 0.0, 0.0), steps=90) -> HitMemory:
    """A memory holding ``points`` (robot frame at ``pose``), added as one step's hits."""
    m = HitMemory(R, steps)
    m.add(pose, [math.hypot(x, y) for x, y in points], [math.atan2(y, x) for x, y in points])
    return m


def test_the_free_travel_is_the_distance_to_the_first_hit_the_body_would_touch():
    here = (0.0, 0.0, 0.0)
    assert HitMemory(R).travel(here) == 0.1  # nothing seen: the reach
    assert memory_with((0.07, 0.0)).travel(here) == pytest.approx(0.03)  # dead ahead
    y = 0.03  # off the centre line, inside the body's path: its rim meets it sooner
    assert memory_with((0.07, y)).travel(here) == pytest.approx(0.07 - math.sqrt(R**2 - y**2))
    assert memory_with((0.07, 0.041)).travel(here) == 0.1  # beside the path
    assert memory_with((-0.05, 0.0)).travel(here) == 0.1  # behind
    assert memory_with((0.5, 0.0)).travel(here) == 0.1  # beyond the reach
    assert memory_with((0.02, 0.0)).travel(here) == 0.0  # already inside the front half
    assert memory_with((0.07, 0.0), (0.06, 0.01)).travel(here) == pytest.approx(
        0.06 - math.sqrt(R**2 - 0.01**2))  # the first of several


def test_hits_stay_where_they_were_seen_as_the_robot_moves_and_turns():
    m = memory_with((0.1, 0.0))  # seen from the origin, 10 cm ahead
    assert m.travel((0.03, 0.0, 0.0)) == pytest.approx(0.03)
    assert m.travel((0.1, -0.1, math.pi / 2)) == pytest.approx(0.06)  # now ahead, from below
    assert m.travel((0.03, 0.0, math.pi / 2)) == 0.1  # turned away from it
    rotated = memory_with((0.1, 0.0), pose=(1.0, 2.0, math.pi / 2))  # seen at (1, 2.1)
    assert rotated.travel((1.0, 2.0, math.pi / 2)) == pytest.approx(0.06)


def test_the_memory_forgets_after_its_steps_and_on_reset():
    m = memory_with((0.07, 0.0), steps=3)
    for _ in range(2):
        m.add((0.0, 0.0, 0.0), [math.inf], [0.0])  # steps that see nothing
    assert m.travel((0.0, 0.0, 0.0)) == pytest.approx(0.03)
    m.add((0.0, 0.0, 0.0), [math.inf], [0.0])
    assert m.travel((0.0, 0.0, 0.0)) == 0.1  # three steps on: forgotten
    m = memory_with((0.07, 0.0))
    m.reset()
    assert m.travel((0.0, 0.0, 0.0)) == 0.1


@pytest.mark.parametrize("kw", [{"radius": 0.0}, {"radius": R, "steps": 0},
                                {"radius": R, "steps": 2.5}, {"radius": R, "reach": -1}])
def test_a_bad_memory_is_refused_by_name(kw):
    with pytest.raises(ValueError, match="HitMemory"):
        HitMemory(**kw)
