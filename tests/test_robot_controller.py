"""The controller side: Webots device API, step semantics, the CSV robot class."""

import math

import numpy as np
import pytest

from robot_controller import Robot, RobotEmitterReceiverCSV
from robot_controller.emitter_receiver import CSVRobot, EmitterReceiverRobot, RobotEmitterReceiver
from robot_controller.launch import import_ref
from supervisor_env.world_host import WorldHost
from transport import Emitter, LocalBus, Receiver
from transport.steplink import LocalStepLink
from worlds import Simulator, load_world


@pytest.fixture
def local_robot():
    """A Robot on the local link to a real nav_fixed_empty e-puck, and its simulator."""
    with Simulator(load_world("nav_fixed_empty"), seed=0) as sim:
        sim.reset(seed=0)
        host = WorldHost(sim)
        link = LocalStepLink(host.round, "EPUCK", host.clock)
        bus = LocalBus()
        robot = Robot("EPUCK", link=link, bus=bus, info=host.info("EPUCK"))
        yield robot, sim, bus, link


def test_unknown_device_lists_the_available_ones(local_robot):
    robot, *_ = local_robot
    listed = "no device 'ps9'; its devices: .*'left wheel motor'.*'ps0'.*'receiver'"
    with pytest.raises(KeyError, match=listed):
        robot.getDevice("ps9")
    assert robot.getDevice("ps3") is robot.getDevice("ps3")
    assert robot.getBasicTimeStep() == 32.0 and robot.getName() == "EPUCK"


def test_sensor_values_come_from_the_cache_filled_by_step(local_robot):
    robot, sim, *_ = local_robot
    ps0, gps = robot.getDevice("ps0"), robot.getDevice("gps")
    with pytest.raises(RuntimeError, match="'ps0' is not enabled"):
        ps0.getValue()
    ps0.enable(32)
    gps.enable(32)
    assert math.isnan(ps0.getValue())  # enabled, but no step yet: NaN, as Webots
    assert robot.step(32) == 0
    assert 30 < ps0.getValue() < 100  # nothing near: the lookup table's far value
    x, y, _ = gps.getValues()
    assert (x, y) == pytest.approx((-0.35, -0.35), abs=1e-3)
    assert sim.steps == 1
    ps0.disable()
    with pytest.raises(RuntimeError, match="not enabled"):
        ps0.getValue()


def test_motor_commands_act_at_the_next_step(local_robot):
    robot, sim, *_ = local_robot
    left, right = robot.getDevice("left wheel motor"), robot.getDevice("right wheel motor")
    enc = robot.getDevice("left wheel sensor")
    enc.enable(32)
    for m in (left, right):
        m.setPosition(math.inf)
        m.setVelocity(100.0)  # clamped to the limit, as Webots
    assert left.getVelocity() == left.getMaxVelocity() == pytest.approx(6.28)
    with pytest.raises(ValueError, match="finite"):
        left.setVelocity(math.nan)
    x0 = sim.getFromDef("EPUCK").getPosition()[0]
    for _ in range(31):
        robot.step(32)
    assert enc.getValue() > 5.0  # about 1 s at 6.28 rad/s
    assert sim.getFromDef("EPUCK").getPosition()[0] > x0 + 0.05
    assert robot.getTime() == pytest.approx(sim.time)


def test_step_returns_minus_one_when_the_simulation_ends(local_robot):
    robot, _, _, link = local_robot
    assert robot.step(32) == 0
    link.ended = True
    assert robot.step(32) == -1


class _Csv(RobotEmitterReceiverCSV):
    def __init__(self, robot, message):
        self.message, self.got = message, []
        super().__init__(robot=robot)

    def create_message(self):
        return self.message

    def use_message_data(self, message):
        self.got.append(message)


@pytest.mark.parametrize("message, text", [
    ([1.5, 2], "1.5,2"), ((0.1, -3.0), "0.1,-3.0"), (np.array([1 / 3, 2.0]), repr(1 / 3) + ",2.0"),
    ("raw,text", "raw,text"),
])
def test_csv_robot_accepts_lists_tuples_arrays_and_str(local_robot, message, text):
    robot, _, bus, _ = local_robot
    rx = Receiver(bus, node="supervisor")
    rx.enable(32)
    ctrl = _Csv(robot, message)
    ctrl.handle_emitter()
    assert rx.getString() == text and rx.getPacket().sender == "EPUCK"


def test_csv_robot_drains_the_queue_parses_floats_and_skips_malformed(local_robot):
    """Numbers arrive as floats and words as words; a non-finite value is skipped, named."""
    robot, _, bus, _ = local_robot
    ctrl = _Csv(robot, [0.0])
    tx = Emitter(bus, node="supervisor")
    for text in ("0.25,-1", "1,two", "1,nan", "0.5,0.5"):
        tx.send(text)
    ctrl.emitter.send("own packet")  # a node never hears its own emitter
    ctrl.handle_receiver()
    assert ctrl.got == [[0.25, -1.0], [1.0, "two"], [0.5, 0.5]]
    assert ctrl.receiver.getQueueLength() == 0 and ctrl.receiver.rejected == 1
    assert "field 1" in ctrl.receiver.errors[-1] and "'supervisor'" in ctrl.receiver.errors[-1]


def test_deepbots_aliases_and_abstract_hooks():
    assert EmitterReceiverRobot is RobotEmitterReceiver and CSVRobot is RobotEmitterReceiverCSV
    with pytest.raises(TypeError, match="abstract"):
        RobotEmitterReceiverCSV(robot=object())


def test_robot_outside_a_launched_process_says_what_is_missing(monkeypatch):
    monkeypatch.delenv("ZENBOTS_ROBOT", raising=False)
    monkeypatch.delenv("ZENBOTS_RUN_ID", raising=False)
    with pytest.raises(RuntimeError, match="ZENBOTS_ROBOT, ZENBOTS_RUN_ID not set"):
        Robot()


def test_import_ref_errors_name_the_part():
    assert import_ref("math:pi") == math.pi
    with pytest.raises(ValueError, match="expected a class reference"):
        import_ref("nocolon")
    with pytest.raises(ValueError, match="cannot import module 'no_such_mod'"):
        import_ref("no_such_mod:X")
    with pytest.raises(ValueError, match="has no 'nothing'"):
        import_ref("math:nothing")
