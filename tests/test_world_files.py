import math
import textwrap

import pytest

from worlds import WorldError, bundled_worlds, load_world, parse_world
from worlds.loader import tomllib

NAV = ["nav_fixed_empty", "nav_random_empty", "nav_fixed_obstacles", "nav_random_obstacles",
       "nav_all_random"]

GOOD = textwrap.dedent("""
    name = "t"
    [simulation]
    basic_time_step_ms = 32
    physics_step_ms = 4
    [[obstacle]]
    def = "B"
    shape = "box"
    size = [0.1, 0.1, 0.1]
    position = [0.0, 0.0]
    [target]
    position = [0.3, 0.3]
    [[robot]]
    def = "EPUCK"
    model = "epuck"
    position = [-0.3, -0.3]
    controller = "pkg.mod:Ctrl"
    [supervisor]
    env = "pkg.sup:Env"
""")


def write(tmp_path, text, name="w.toml"):
    p = tmp_path / name
    p.write_text(text)
    return p


def test_bundled_worlds_load():
    names = sorted(p.stem for p in bundled_worlds())
    assert set(NAV + ["cartpole", "nav_unseen_more", "nav_unseen_large", "lidar_nav",
                      "arm_reach", "nav_detour_wall", "nav_detour_utrap", "nav_detour_packed",
                      "slam_room"]) <= set(names)
    assert {f"slam_{n}" for n in NAV} <= set(names)  # their lidar versions, for SLAM
    for n in names:
        w = load_world(n)
        assert w.name == n and w.description
        assert w.simulation.basic_time_step_ms == 32 and w.simulation.substeps == 8


def test_table2_configurations_match_their_names():
    rows = {n: load_world(n) for n in NAV}
    for n, w in rows.items():
        assert w.arena.size == (1.0, 1.0)
        assert bool(w.obstacles) == ("obstacles" in n or "all" in n), n
        r = w.randomization
        assert (r.robot is not None) == (n in ("nav_random_empty", "nav_all_random")), n
        assert (r.target is not None) == (r.robot is not None), n
        assert (r.obstacles is not None) == (n in ("nav_random_obstacles", "nav_all_random")), n


def test_load_by_path_and_fields(tmp_path):
    w = load_world(write(tmp_path, GOOD))
    assert w.name == "t"
    assert w.obstacles[0].def_name == "B" and w.obstacles[0].size == (0.1, 0.1, 0.1)
    assert w.robots[0].controller == "pkg.mod:Ctrl" and w.supervisor == "pkg.sup:Env"
    assert w.target.position == (0.3, 0.3)


def test_unknown_world_name_lists_the_bundled_ones():
    with pytest.raises(WorldError, match="nav_fixed_empty"):
        load_world("no_such_world")


@pytest.mark.parametrize("edit, key, words", [
    (('physics_step_ms = 4', 'physics_step_ms = 5'), "simulation.physics_step_ms",
     "divisor"),
    (('basic_time_step_ms = 32', 'basic_time_step_ms = "32"'),
     "simulation.basic_time_step_ms", "integer"),
    (('shape = "box"', 'shape = "sphere"'), "obstacle[0].shape", "'box', 'cylinder'"),
    (('size = [0.1, 0.1, 0.1]', 'size = [0.1, 0.1]'), "obstacle[0].size", "3 numbers"),
    (('size = [0.1, 0.1, 0.1]', 'size = [0.1, -0.1, 0.1]'), "obstacle[0].size", "> 0"),
    (('model = "epuck"', 'model = "khepera"'), "robot[0].model", "'epuck'"),
    (('controller = "pkg.mod:Ctrl"', 'controller = "pkg.mod.Ctrl"'), "robot[0].controller",
     "module:Class"),
    (('env = "pkg.sup:Env"', 'env = 3'), "supervisor.env", "module:Class"),
    (('position = [-0.3, -0.3]', 'position = [-0.3, -0.3]\nspeed = 3'), "robot[0].speed",
     "one of"),
    (('def = "B"', 'def = "EPUCK"'), "robot[0].def", "unique DEF"),
    (('def = "B"', 'def = "my box"'), "obstacle[0].def", "DEF name"),
    (('position = [0.3, 0.3]', 'position = [0.3, 0.62]'), "target.position", "|y| <="),
    (('position = [0.0, 0.0]', 'position = [-0.3, -0.28]'), "obstacle[0].position", "robot radius"),
    (('position = [0.0, 0.0]', 'position = [0.3, 0.25]'), "obstacle[0].position", "reach"),
    (('position = [0.0, 0.0]', 'position = [0.0, 0.47]'), "obstacle[0].position",
     "inside the arena"),
    (('position = [-0.3, -0.3]', 'position = [-0.3, nan]'), "robot[0].position", "finite"),
])
def test_bad_files_name_file_key_and_expectation(tmp_path, edit, key, words):
    old, new = edit
    assert old in GOOD
    p = write(tmp_path, GOOD.replace(old, new, 1))
    with pytest.raises(WorldError) as e:
        load_world(p)
    msg = str(e.value)
    assert msg.startswith(str(p)), msg
    assert f": {key}:" in msg, msg
    assert "expected" in msg and words in msg, msg


def test_unreachable_target_is_rejected(tmp_path):
    wall = "".join(f"""
[[obstacle]]
def = "W{i}"
shape = "box"
size = [0.1, 0.1, 0.1]
position = [{-0.45 + 0.1 * i:.2f}, 0.1]
""" for i in range(10))
    text = GOOD.replace('[target]', wall + '[target]')
    with pytest.raises(WorldError, match="not reachable"):
        load_world(write(tmp_path, text))


def test_syntax_error_and_missing_file(tmp_path):
    with pytest.raises(WorldError, match="not valid TOML"):
        load_world(write(tmp_path, "name = \n"))
    with pytest.raises(WorldError, match="file not found"):
        load_world(tmp_path / "missing.toml")
    with pytest.raises(WorldError, match="robot: no \\[\\[robot\\]\\] table"):
        parse_world(tomllib.loads('name = "x"'), "mem")


def test_randomize_section_validation(tmp_path):
    bad = GOOD + '\n[randomize.obstacles]\ncount = [4, 2]\n'
    with pytest.raises(WorldError, match="randomize.obstacles.count"):
        load_world(write(tmp_path, bad))
    bad = GOOD + '\n[randomize.robot]\nx = [0.4, -0.4]\ny = [0, 0]\n'
    with pytest.raises(WorldError, match="randomize.robot.x.*low <= high"):
        load_world(write(tmp_path, bad))
    ok = GOOD + '\n[randomize.robot]\nx = [-0.4, 0.4]\ny = 0.1\nyaw_deg = [-90, 90]\n'
    r = load_world(write(tmp_path, ok)).randomization.robot
    assert r.y.lo == r.y.hi == 0.1 and math.isclose(r.yaw.hi, math.pi / 2)


def test_lidar_section(tmp_path):
    text = GOOD.replace('controller = "pkg.mod:Ctrl"',
                        'controller = "pkg.mod:Ctrl"\n[robot.lidar]\nbeams = 90\nfov_deg = 180')
    lidar = load_world(write(tmp_path, text)).robots[0].lidar
    assert lidar.beams == 90 and math.isclose(lidar.fov, math.pi)
    bad = text.replace("beams = 90", "beams = 0")
    with pytest.raises(WorldError, match="robot\\[0\\].lidar.beams"):
        load_world(write(tmp_path, bad))


def test_bundled_worlds_name_a_controller_a_registered_task_and_a_supervisor():
    import importlib

    import gymnasium as gym

    import zenbots  # noqa: F401
    from robot_controller import RobotEmitterReceiver
    from robot_controller.launch import import_ref

    for path in bundled_worlds():
        w = load_world(path)
        assert issubclass(import_ref(w.robots[0].controller), RobotEmitterReceiver), w.name
        assert w.task in gym.registry, w.name
        assert hasattr(importlib.import_module(w.supervisor_controller), "main"), w.name
        assert not any(str(ref).startswith("examples") for ref in
                       (w.robots[0].controller, w.task, w.supervisor_controller)), w.name


def test_the_bundled_lidars_see_every_wall_and_obstacle():
    """A planar lidar only sees what reaches above its beam plane; an obstacle below it is
    invisible to the robot's SLAM, and the map shows a way through it."""
    checked = 0
    for path in bundled_worlds():
        w = load_world(path)
        for r in w.robots:
            mounts = [d.position[2] for d in r.devices if d.kind == "Lidar"]
            mounts += [r.lidar.height] if r.lidar else []
            for z in mounts:
                checked += 1
                tall = [(o.def_name, o.height) for o in w.obstacles]
                if w.arena.walls:
                    tall.append(("arena walls", w.arena.wall_height))
                gen = w.randomization.obstacles
                if gen is not None and gen.count is not None:
                    tall.append(("generated obstacles", gen.height))
                low = [(n, h) for n, h in tall if h <= z]
                assert not low, f"{w.name}: lidar at {z} m is above {low}"
    assert checked >= 9  # slam_room, lidar_nav and the eight slam_nav_* worlds
