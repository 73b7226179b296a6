"""World files that say what Webots worlds say: static bodies of any shape (a mesh, a
heightfield terrain, a fixed URDF prop), tilted boxes, user fields on DEF nodes, robots
without a controller, and modules named beside the world file."""

import base64
import math
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from worlds import Simulator, load_world
from worlds.spec import WorldError

MODELS = Path(__file__).resolve().parents[1] / "worlds" / "data" / "models"
BOX_OBJ = """\
v -0.05 -0.05 0
v 0.05 -0.05 0
v 0.05 0.05 0
v -0.05 0.05 0
v -0.05 -0.05 0.1
v 0.05 -0.05 0.1
v 0.05 0.05 0.1
v -0.05 0.05 0.1
f 1 3 2
f 1 4 3
f 5 6 7
f 5 7 8
f 1 2 6
f 1 6 5
f 2 3 7
f 2 7 6
f 3 4 8
f 3 8 7
f 4 1 5
f 4 5 8
"""
EPUCK = '[[robot]]\ndef = "EPUCK"\nmodel = "epuck"\nposition = [0.0, 0.0]\n'
BOT = f"""
[[robot]]
def = "BOT"
urdf = "{MODELS / 'diffbot.urdf'}"
position = [0.0, 0.0]
[[robot.device]]
name = "lidar"
type = "lidar"
pose = [0.0, 0.0, 0.1]
beams = 72
max_range = 2.0
min_range = 0.09
[[robot.device]]
name = "camera"
type = "camera"
pose = [0.07, 0.0, 0.09]
width = 32
height = 24
"""
RIDGE = [[0.0, 0.0, 0.3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]] * 3  # a wall of terrain at column 2


def obj(kind: str, x: float) -> str:
    """An object of ``kind`` whose near face is about 5 cm past ``x``."""
    return "[[object]]\ndef = \"THING\"\n" + {
        "mesh": f'mesh = "box.obj"\nconcave = true\nscale = [1.0, 1.0, 3.0]\n'
                f"position = [{x + 0.1}, 0.0, 0.0]",
        "urdf": f'urdf = "cube.urdf"\nscale = 0.3\nposition = [{x + 0.2}, 0.0, 0.15]',
        "heightfield": f"heights = {RIDGE}\nsize = [0.4, 0.1]\nposition = [{x + 0.2}, 0.0, 0.0]",
    }[kind] + "\n"


@pytest.fixture
def write(tmp_path):
    (tmp_path / "box.obj").write_text(BOX_OBJ)

    def w(text: str, name: str = "w.toml") -> Path:
        p = tmp_path / name
        p.write_text('[arena]\nsize = [2.0, 2.0]\n' + textwrap.dedent(text))
        return p
    return w


def readings(path: Path, robot: str, devices: set[str]) -> dict:
    with Simulator(load_world(path), seed=0) as sim:
        sim.reset(seed=0)
        r = sim.robots[robot]
        r.enabled.update(devices)
        sim.sense()
        return {**r.readings, "_collided": sim.in_collision(r),
                "_z": sim.getFromDef(robot).getPosition()[2]}


@pytest.mark.parametrize("kind", ["mesh", "urdf", "heightfield"])
def test_every_object_kind_is_seen_by_ir_lidar_and_camera(write, kind):
    ir = {f"ps{i}" for i in range(8)}
    bare = readings(write(EPUCK, "bare.toml"), "EPUCK", ir)
    near = readings(write(obj(kind, 0.01) + EPUCK), "EPUCK", ir)
    assert near["ps0"] > 2 * bare["ps0"] and near["ps7"] > 2 * bare["ps7"]  # front sensors
    assert not near["_collided"] and near["_z"] == pytest.approx(bare["_z"], abs=1e-6)
    bare = readings(write(BOT, "bare_bot.toml"), "BOT", {"lidar", "camera"})
    near = readings(write(obj(kind, 0.3) + BOT, "bot.toml"), "BOT", {"lidar", "camera"})
    ahead = np.asarray(near["lidar"])[32:41]  # the beams around +x
    assert ahead.min() == pytest.approx(0.35, abs=0.02) and min(bare["lidar"]) > 0.9
    image = [np.frombuffer(base64.b64decode(r["camera"]), np.uint8) for r in (bare, near)]
    assert np.abs(image[0].astype(int) - image[1]).mean() > 5  # the object is in view


def test_a_heightfield_is_floor_robots_stand_on_it(write):
    heights = [[0.02 * c for c in range(5)] for _ in range(5)]  # a ramp up along +x
    path = write(f"[[object]]\ndef = \"HILL\"\nheights = {heights}\nsize = [0.4, 0.4]\n"
                 "position = [0.0, 0.0, 0.0]\n" + EPUCK.replace("[0.0, 0.0]", "[0.1, 0.0]"))
    with Simulator(load_world(path), seed=0) as sim:
        sim.reset(seed=0)
        robot = sim.robots["EPUCK"]
        z = sim.getFromDef("EPUCK").getPosition()[2]
        assert z == pytest.approx(0.06, abs=0.002)  # the ramp's height at x = 0.1
        for _ in range(20):
            sim.step()
        assert not sim.in_collision(robot)  # standing on terrain is no collision


def test_boxes_and_cylinders_take_a_full_orientation(write):
    path = write('[[obstacle]]\ndef = "RAMP"\nshape = "box"\nsize = [0.3, 0.1, 0.02]\n'
                 "position = [0.4, 0.0]\nz = 0.05\nrpy_deg = [0.0, 20.0, 90.0]\n" + EPUCK)
    world = load_world(path)
    with Simulator(world, seed=0) as sim:
        sim.reset(seed=0)
        node = sim.getFromDef("RAMP")
        assert node.getPosition() == pytest.approx([0.4, 0.0, 0.05])
        m = np.array(node.getOrientation()).reshape(3, 3)
        ry = np.array([[math.cos(0.349), 0, math.sin(0.349)], [0, 1, 0],
                       [-math.sin(0.349), 0, math.cos(0.349)]])
        rz = np.array([[0, -1, 0], [1, 0, 0], [0, 0, 1]])
        assert m == pytest.approx(rz @ ry, abs=1e-3)


def test_user_fields_read_write_and_reset(write):
    path = write('[[object]]\ndef = "PIT"\nheights = [[0.0, 0.1], [0.1, 0.0]]\n'
                 'size = [0.2, 0.2]\nposition = [0.5, 0.5]\n'
                 'fields = { pitRadius = 2.7, sides = 4, open = true, label = "pit", '
                 'centre = [0.5, 0.5, 0.0] }\n' + EPUCK + "fields = { maxSpeed = 6 }\n")
    with Simulator(load_world(path), seed=0) as sim:
        sim.reset(seed=0)
        pit = sim.getFromDef("PIT")
        radius = pit.getField("pitRadius")
        assert radius.getSFFloat() == 2.7 and radius.getTypeName() == "SFFloat"
        radius.setSFFloat(3.0)
        assert pit.getField("pitRadius").getSFFloat() == 3.0
        assert pit.getField("sides").getSFInt32() == 4
        assert pit.getField("open").getSFBool() is True
        assert pit.getField("label").getSFString() == "pit"
        assert pit.getField("centre").getSFVec3f() == [0.5, 0.5, 0.0]
        assert pit.getField("name").getSFString() == "PIT"  # Solid.name: the DEF name
        assert sim.getFromDef("EPUCK").getField("maxSpeed").getSFFloat() == 6.0  # an int
        with pytest.raises(TypeError, match="PIT.label is an SFString field, not SFFloat"):
            pit.getField("label").getSFFloat()
        with pytest.raises(KeyError, match="no field 'depth'; available: translation, "
                                           "rotation, name, pitRadius"):
            pit.getField("depth")
        sim.reset(seed=0)
        assert sim.getFromDef("PIT").getField("pitRadius").getSFFloat() == 2.7


@pytest.mark.parametrize("text, key, expected", [
    ('[[object]]\ndef = "X"\nmesh = "box.obj"\nheights = [[0, 1], [1, 0]]\n', "object[0]",
     "exactly one of"),
    ('[[object]]\ndef = "X"\nheights = [[0, 1], [1]]\nsize = [1, 1]\n', "object[0].heights",
     "rows of equal length"),
    ('[[object]]\ndef = "X"\nmesh = "nope.obj"\n', "object[0].mesh", "an OBJ mesh file"),
    ('[[object]]\ndef = "X"\nurdf = "no_such_prop.urdf"\n', "object[0].urdf",
     "pybullet_data name"),
    ('[[object]]\ndef = "X"\nmesh = "box.obj"\nfields = { a = { b = 1 } }\n',
     "object[0].fields.a", "a number, a bool"),
    ('[[obstacle]]\ndef = "B"\nshape = "box"\nsize = [0.1, 0.1, 0.1]\nposition = [0.5, 0.5]\n'
     "yaw_deg = 10\nrpy_deg = [0, 0, 10]\n", "obstacle[0].rpy_deg", "one of yaw_deg"),
    ('[[object]]\ndef = "EPUCK"\nmesh = "box.obj"\n', "robot[0].def", "unique DEF names"),
])
def test_bad_objects_are_named_by_file_and_key(write, text, key, expected):
    path = write(text + EPUCK)
    with pytest.raises(WorldError) as e:
        load_world(path)
    assert str(e.value).startswith(f"{path}: {key}:") and expected in str(e.value)


def test_reading_a_world_with_objects_loads_no_pybullet(write):
    path = write(obj("mesh", 0.3) + obj("heightfield", 0.3).replace("THING", "HILL") + EPUCK)
    code = (f"import sys; from worlds import load_world; w = load_world({str(path)!r}); "
            "print(len(w.objects), 'pybullet' in sys.modules)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=60, check=True, cwd=Path(__file__).resolve().parents[1])
    assert r.stdout.split() == ["2", "False"]


def test_a_model_module_beside_the_world_file_imports(tmp_path):
    (tmp_path / "my_models.py").write_text("from worlds.models import EpuckModel\n\n\n"
                                           "class Mine(EpuckModel):\n    pass\n")
    (tmp_path / "w.toml").write_text('[[robot]]\ndef = "R"\nmodel = "my_models:Mine"\n'
                                     "position = [0.0, 0.0]\n")
    code = ("from worlds import load_world; w = load_world('w.toml'); print(w.robots[0].model)")
    r = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                       timeout=60, cwd=tmp_path)  # no PYTHONPATH
    assert r.returncode == 0, r.stderr
    assert r.stdout.strip() == "my_models:Mine"


def test_a_robot_without_a_controller_is_a_passive_body(tmp_path):
    """It is simulated and found by getFromDef, but joins no lockstep: ``zenbots run``
    neither waits for it nor starts a process for it."""
    here = Path(__file__).parent / "webots_stepping"
    text = (here / "world.toml").read_text()
    text = text.replace('"echo_robot.py"', f'"{here / "echo_robot.py"}"')
    text = text.replace('"deepworlds_supervisor.py"', f'"{here / "deepworlds_supervisor.py"}"')
    text = text.replace("[supervisor]", '[[robot]]\ndef = "PROP"\nurdf = "models/deepbots_'
                                        'cartpole.urdf"\nposition = [0.3, 0.3]\n\n[supervisor]')
    world = tmp_path / "w.toml"
    world.write_text(text)
    assert [r.passive for r in load_world(world).robots] == [False, True]
    r = subprocess.run([sys.executable, "-m", "zenbots", "run", str(world), "--timeout", "60"],
                       capture_output=True, text=True, timeout=120, cwd=tmp_path)
    assert r.returncode == 0, r.stderr
    assert r.stdout.count("count 1 last tag8") == 2 and "did not join" not in r.stderr


def test_an_object_that_is_not_solid_is_a_marker(write):
    """``solid = false`` (Webots' Solid without a boundingObject): cameras see it, rays
    and bodies pass through it."""
    ir = {f"ps{i}" for i in range(8)}
    bare = readings(write(EPUCK, "bare.toml"), "EPUCK", ir)
    ghost = readings(write(obj("mesh", 0.01) + "solid = false\n" + EPUCK), "EPUCK", ir)
    assert ghost["ps0"] == bare["ps0"] and ghost["ps7"] == bare["ps7"]
    path = write(obj("mesh", -0.14) + "solid = false\n" + EPUCK, "inside.toml")
    with Simulator(load_world(path), seed=0) as sim:  # the robot stands inside the marker
        sim.reset(seed=0)
        assert not sim.in_collision(sim.robots["EPUCK"])
        assert sim.clearance(sim.robots["EPUCK"], 0.05) == 0.05


@pytest.mark.parametrize("world", sorted(p.name for p in (
    Path(__file__).resolve().parents[1] / "examples" / "deepworlds").glob("*.toml")))
def test_the_deepworlds_example_worlds_load_and_step(tmp_path, world):
    """Each world file of examples/deepworlds loads and steps once its programs are beside
    it (run.sh copies them there; stand-ins here)."""
    import re
    import shutil

    src = Path(__file__).resolve().parents[1] / "examples" / "deepworlds"
    shutil.copy(src / world, tmp_path / world)
    shutil.copytree(src / "models", tmp_path / "models")
    for ref in re.findall(r'controller = "([^"]+\.py)"', (src / world).read_text()):
        (tmp_path / ref).parent.mkdir(parents=True, exist_ok=True)
        (tmp_path / ref).write_text("")
    w = load_world(tmp_path / world)
    with Simulator(w, seed=0) as sim:
        sim.reset(seed=0)
        for _ in range(10):
            sim.step()
        for r in w.robots:  # nothing fell through the floor or flew off
            assert abs(sim.getFromDef(r.def_name).getPosition()[2]) < 0.5, r.def_name


def test_a_heightmap_image_and_array_give_the_same_terrain(write, tmp_path):
    """``heightmap = "x.png"`` (grey 0..255 times ``height`` m, the image's top row
    north) and ``heightmap = "x.npy"`` (metres, rows along y) describe the same ground."""
    from PIL import Image

    grey = np.array([[0, 0, 255], [0, 0, 0], [0, 0, 0]], np.uint8)  # the north-east corner up
    Image.fromarray(grey).save(tmp_path / "hill.png")
    np.save(tmp_path / "hill.npy", grey[::-1] / 255.0 * 0.2)
    worlds = [load_world(write(f'[[object]]\ndef = "HILL"\nheightmap = "hill.{ext}"\n'
                               f"{extra}size = [0.4, 0.4]\n" + EPUCK, f"{ext}.toml"))
              for ext, extra in (("png", "height = 0.2\n"), ("npy", ""))]
    assert np.allclose(worlds[0].objects[0].heights, worlds[1].objects[0].heights)
    assert worlds[1].objects[0].heights[2][2] == pytest.approx(0.2)  # y = +0.2, x = +0.2


def test_groups_and_bodiless_nodes_form_a_scene_tree(write):
    """find_and_avoid_v2's pattern: boxes kept off the arena in an OBSTACLES group, a
    supervisor iterating the group's children and moving one in front of the robot; a
    Viewpoint's fields; the robot's own children field."""
    text = ("".join(f'[[object]]\ndef = "BOX_{i}"\nbox = [0.1, 0.1, 0.1]\n'
                    f"position = [{5 + 0.2 * i}, 0.0, 0.05]\n" for i in range(3))
            + '[[node]]\ndef = "OBSTACLES"\nchildren = ["BOX_0", "BOX_1", "BOX_2"]\n'
            '[[node]]\ndef = "VIEWPOINT"\ntype = "Viewpoint"\n'
            "fields = { position = [0.0, -7.0, 8.0], orientation = [0.0, 0.0, 1.0, 1.5] }\n"
            '[[node]]\ndef = "DS"\n' + EPUCK + 'children = ["DS"]\n')
    with Simulator(load_world(write(text)), seed=0) as sim:
        sim.reset(seed=0)
        group = sim.getFromDef("OBSTACLES").getField("children")
        assert group.getCount() == 3 and group.getMFNode(-1).getDef() == "BOX_2"
        assert group.getMFNode(1).getField("translation").getSFVec3f() == \
            pytest.approx([5.2, 0.0, 0.05])
        robot = sim.robots["EPUCK"]
        robot.enabled.add("ps0")
        sim.sense()
        far = robot.readings["ps0"]
        group.getMFNode(0).getField("translation").setSFVec3f([0.09, -0.02, 0.05])
        sim.sense()
        assert robot.readings["ps0"] > 2 * far  # the box moved in is seen
        view = sim.getFromDef("VIEWPOINT")
        assert view.getTypeName() == "Viewpoint"
        assert view.getField("orientation").getSFRotation() == [0.0, 0.0, 1.0, 1.5]
        kids = sim.getFromDef("EPUCK").getField("children")
        assert kids.getMFNode(0).getTypeName() == "Group" and kids.getCount() == 1
        with pytest.raises(IndexError, match="index 3 of 3"):
            group.getMFNode(3)
        sim.reset(seed=0)  # a reset puts the objects back where the file has them
        assert sim.getFromDef("BOX_0").getPosition() == pytest.approx([5.0, 0.0, 0.05])
    with pytest.raises(WorldError, match="node\\[0\\].children: 'NOPE' is no DEF name"):
        load_world(write('[[node]]\ndef = "G"\nchildren = ["NOPE"]\n' + EPUCK, "bad.toml"))


def test_a_distance_sensor_is_a_node_whose_fields_reconfigure_it(write):
    """find_and_avoid_v2 reads its sensors from a group in the robot's children and sets
    their lookup table, type, rays, aperture and resolution: each write takes effect."""
    sensor = ('[[robot.device]]\nname = "ds"\ntype = "distance_sensor"\npose = [0.05, 0, 0.03]\n'
              "lookup = [[0.0, 0.0, 0.0], [1.0, 100.0, 0.0]]\n")
    path = write('[[object]]\ndef = "WALL"\nbox = [0.02, 1.0, 0.3]\nposition = [0.5, 0.0, 0.15]\n'
                 '[[node]]\ndef = "DS"\ndevices = ["ds"]\n'
                 + BOT.replace("position = [0.0, 0.0]\n", 'position = [0.0, 0.0]\nchildren = '
                               '["DS"]\n', 1) + sensor)
    with Simulator(load_world(path), seed=0) as sim:
        sim.reset(seed=0)
        robot = sim.robots["BOT"]
        robot.enabled.add("ds")
        sim.sense()
        generic = robot.readings["ds"]
        group = sim.getFromDef("BOT").getField("children").getMFNode(0)
        ds = group.getField("children").getMFNode(0)
        assert ds.getTypeName() == "DistanceSensor" and ds.getField("name").getSFString() == "ds"
        table = ds.getField("lookupTable")
        assert table.getCount() == 2 and table.getMFVec3f(1) == [1.0, 100.0, 0.0]
        table.setMFVec3f(1, [1.0, 50.0])  # a short row: padded with zeros, as Webots does
        sim.sense()
        assert robot.readings["ds"] == pytest.approx(generic / 2)
        ds.getField("resolution").setSFFloat(10.0)
        sim.sense()
        assert robot.readings["ds"] % 10.0 == pytest.approx(0.0, abs=1e-9)
        ds.getField("resolution").setSFFloat(-1.0)
        ds.getField("type").setSFString("sonar")
        ds.getField("numberOfRays").setSFInt32(4)
        ds.getField("aperture").setSFFloat(0.1)
        sim.sense()
        assert ds.getField("numberOfRays").getSFInt32() == 4
        assert robot.readings["ds"] == pytest.approx(generic / 2, rel=0.02)  # a wall head-on
        with pytest.raises(ValueError, match="not one of"):
            ds.getField("type").setSFString("radar")
        with pytest.raises(ValueError, match="increasing distances"):
            table.setMFVec3f(0, [2.0, 0.0, 0.0])
        assert robot.readings["ds"] > 0  # the refused write left the sensor as it was
        sim.sense()
        assert robot.readings["ds"] == pytest.approx(generic / 2, rel=0.02)


def test_a_sonar_misses_a_surface_it_meets_at_a_grazing_angle(write):
    """A sonar's echo is lost beyond 22.5 degrees of incidence; a generic sensor reads
    the surface at any angle."""
    readings = {}
    for kind in ("generic", "sonar"):
        sensor = ('[[robot.device]]\nname = "ds"\ntype = "distance_sensor"\n'
                  'pose = [0.05, 0, 0.03]\nlookup = [[0.0, 0.0, 0.0], [1.0, 100.0, 0.0]]\n'
                  f'sensor_type = "{kind}"\n')
        path = write('[[object]]\ndef = "WALL"\nbox = [0.02, 2.0, 0.3]\n'
                     "position = [0.5, 0.0, 0.15]\nrpy_deg = [0, 0, 50]\n" + BOT + sensor,
                     f"{kind}.toml")
        with Simulator(load_world(path), seed=0) as sim:
            sim.reset(seed=0)
            sim.robots["BOT"].enabled.add("ds")
            sim.sense()
            readings[kind] = sim.robots["BOT"].readings["ds"]
    assert readings["generic"] < 60 and readings["sonar"] == 100.0
