import math
from pathlib import Path

import numpy as np
import pytest

from conftest import IR_NAMES
from worlds import Simulator, load_world


def run(sim, seed, steps=250, policy_seed=99):
    """Drive mostly forward with noisy turns, so walls and obstacles get hit."""
    r = sim.robots["EPUCK"]
    r.enabled.update(IR_NAMES + ["gps", "compass", "touch", "left wheel sensor"])
    sim.reset(seed=seed)
    rng = np.random.default_rng(policy_seed)
    out = []
    for _ in range(steps):
        a = 4.0 + rng.uniform(-3, 2.28, 2)
        r.set_motor("left wheel motor", math.inf, a[0])
        r.set_motor("right wheel motor", math.inf, a[1])
        sim.step()
        out.append((r.pose2d(), tuple(sorted(r.readings.items()))))
    return out


GENERATED = str(Path(__file__).parent / "data" / "generated_obstacles.toml")


@pytest.mark.parametrize("name", ["nav_all_random", "nav_fixed_obstacles", GENERATED])
def test_same_seed_and_actions_give_a_bit_identical_trajectory(name):
    world = load_world(name)
    with Simulator(world) as fresh:
        first = run(fresh, 5)
    with Simulator(world) as reused:
        run(reused, 7)
        run(reused, 11, steps=40)
        again = run(reused, 5)
        other = run(reused, 6)
    assert again == first  # exact equality, no tolerance
    assert other != first
    touches = sum(dict(readings)["touch"] for _, readings in first)
    assert touches > 0  # the run includes contacts, where determinism is hardest


def test_time_and_steps(empty_sim):
    assert empty_sim.getTime() == 0.0 and empty_sim.getBasicTimeStep() == 32
    for _ in range(10):
        empty_sim.step()
    assert empty_sim.time == pytest.approx(0.32)
    empty_sim.simulationReset()
    assert empty_sim.time == 0.0


def test_nodes_by_def_name():
    with Simulator(load_world("nav_fixed_obstacles")) as sim:
        sim.reset(seed=0)
        robot, target = sim.getFromDef("EPUCK"), sim.getFromDef("TARGET")
        assert sim.getFromDef("NOPE") is None
        assert robot.getPosition() == pytest.approx([-0.35, -0.35, 0.0], abs=1e-3)
        assert target.getPosition()[:2] == pytest.approx([0.35, 0.35])
        assert sim.getFromDef("BAR").pose2d()[2] == pytest.approx(math.radians(30))
        rot = np.array(robot.getOrientation()).reshape(3, 3)
        assert rot[:, 0] == pytest.approx([math.cos(math.pi / 4), math.sin(math.pi / 4), 0],
                                          abs=1e-3)
        robot.getField("translation").setSFVec3f([0.2, -0.3, 0.0])
        robot.getField("rotation").setSFRotation([0, 0, 1, math.pi / 2])
        assert robot.pose2d() == pytest.approx((0.2, -0.3, math.pi / 2), abs=1e-6)
        robot.setVelocity([0.1, 0, 0, 0, 0, 0])
        assert robot.getVelocity()[0] == pytest.approx(0.1)
        robot.resetPhysics()
        assert robot.getVelocity() == pytest.approx([0.0] * 6)
        target.getField("translation").setSFVec3f([0.1, 0.1, 0.001])
        assert target.getPosition() == pytest.approx([0.1, 0.1, 0.001])
        assert robot.getField("children").getCount() == 0  # the world file names none
        with pytest.raises(KeyError, match="translation, rotation"):
            robot.getField("customData")


def test_reset_applies_the_randomisation_with_the_seed():
    with Simulator(load_world("nav_all_random")) as sim:
        a = sim.reset(seed=1)
        pos = sim.getFromDef("EPUCK").getPosition()
        assert pos[:2] == pytest.approx(a.robots[0][:2], abs=1e-9)
        assert sim.getFromDef("PILLAR").getPosition()[:2] == \
            pytest.approx(next(o for o in a.obstacles if o.def_name == "PILLAR").position)
        assert sim.reset(seed=1) == a
        assert sim.reset() != a  # without a seed the stream goes on


def test_generated_obstacles_rebuild_on_reset():
    world = load_world(GENERATED)
    with Simulator(world) as sim:
        counts = set()
        for seed in range(8):
            lay = sim.reset(seed=seed)
            names = {n for n in sim.nodes if n.startswith("OBSTACLE_")}
            assert names == {o.def_name for o in lay.obstacles}
            counts.add(len(names))
            sim.step()
        assert len(counts) > 1


def test_cartpole_world():
    """The tutorial's cart: 4 cm wheels at 5 rad/s roll it 0.2 m/s along -x (Webots' hinge
    axes), and the pole lags it."""
    with Simulator(load_world("cartpole")) as sim:
        robot = sim.robots["ROBOT"]
        robot.enabled.add("polePosSensor")
        sim.reset(seed=0)
        assert robot.readings == {"polePosSensor": 0.0}
        for i in range(1, 5):
            robot.set_motor(f"wheel{i}", math.inf, 5.0)
        for _ in range(10):
            sim.step()
        x = sim.getFromDef("ROBOT").getPosition()[0]
        assert x == pytest.approx(-0.2 * 0.32, abs=0.01)
        assert robot.readings["polePosSensor"] < -1e-3  # the pole lags the cart


def test_gui_without_display_is_a_clear_error(monkeypatch):
    monkeypatch.delenv("DISPLAY", raising=False)
    with pytest.raises(RuntimeError, match="DISPLAY"):
        Simulator(load_world("nav_fixed_empty"), gui=True)
