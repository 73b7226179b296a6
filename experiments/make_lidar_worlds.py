"""The lidar versions of Table 2's five worlds and the three detour worlds, for SLAM:
each layout scaled by 2.5 (the lidar robot is 16 cm across, the e-puck 7 cm), the e-puck
replaced by slam_room's lidar robot, the task zenbots/SlamNavigation-v0.

    .venv/bin/python experiments/make_lidar_worlds.py   # writes worlds/data/slam_<world>.toml
"""

from __future__ import annotations

import sys
from pathlib import Path

import tomllib

DATA = Path(__file__).resolve().parents[1] / "worlds" / "data"
WORLDS = ("nav_fixed_empty", "nav_random_empty", "nav_fixed_obstacles", "nav_random_obstacles",
          "nav_all_random", "nav_detour_wall", "nav_detour_packed", "nav_detour_utrap")
K = 2.5
HEIGHT = 0.25  # walls and obstacles: the lidar sits 10 cm up


def scaled(d: dict, path: str = "") -> dict:
    out = {}
    for k, v in d.items():
        where = f"{path}.{k}" if path else k
        if isinstance(v, dict):
            out[k] = scaled(v, where)
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            out[k] = [scaled(x, where) for x in v]
        elif k in ("position", "x", "y", "region_x", "region_y", "radius", "clearance",
                   "min_robot_target_distance", "wall_thickness") and not isinstance(v, str):
            out[k] = [x * K for x in v] if isinstance(v, list) else v * K
        elif k == "size" and where.startswith("obstacle"):
            out[k] = [v[0] * K, v[1] * K, HEIGHT]
        elif k == "size" and where.startswith(("randomize", "arena")):
            out[k] = [x * K for x in v]
        elif k in ("height", "wall_height"):
            out[k] = HEIGHT
        else:
            out[k] = v
    if path == "obstacle" and out.get("shape") == "cylinder":
        out["height"] = HEIGHT  # a cylinder given no height is 10 cm: under the lidar
    return out


def value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(v, float):
        return repr(round(v, 6))
    if isinstance(v, list):
        return "[" + ", ".join(value(x) for x in v) + "]"
    return str(v)


def dump(d: dict, prefix: str = "") -> str:
    """TOML for the tables and arrays of tables a world file holds."""
    lines = [f"{k} = {value(v)}" for k, v in d.items()
             if not isinstance(v, dict) and not (isinstance(v, list) and v
                                                 and isinstance(v[0], dict))]
    text = "\n".join(lines) + ("\n" if lines else "")
    for k, v in d.items():
        name = f"{prefix}{k}"
        if isinstance(v, dict):
            text += f"\n[{name}]\n" + dump(v, name + ".")
        elif isinstance(v, list) and v and isinstance(v[0], dict):
            for item in v:
                text += f"\n[[{name}]]\n" + dump(item, name + ".")
    return text


def main() -> int:
    robot = tomllib.loads((DATA / "slam_room.toml").read_text())["robot"]
    for w in WORLDS:
        src = tomllib.loads((DATA / f"{w}.toml").read_text())
        out = scaled(src)
        out["name"] = f"slam_{w}"
        out["description"] = ("SLAM version of " + w + " (layout x2.5, the lidar robot): "
                              + src.get("description", ""))
        pos = out["robot"][0]["position"]
        yaw = out["robot"][0].get("yaw_deg")
        out["robot"] = [dict(robot[0], position=pos, **({"yaw_deg": yaw} if yaw else {}))]
        out["supervisor"] = {"task": "zenbots/SlamNavigation-v0",
                             "controller": "supervisor_env.controllers.episodes"}
        order = ["name", "description", "simulation", "arena", "obstacle", "target", "robot",
                 "randomize", "supervisor"]
        out = {k: out[k] for k in order if k in out}
        (DATA / f"slam_{w}.toml").write_text(dump(out))
        print(f"wrote slam_{w}.toml")
    return 0


if __name__ == "__main__":
    sys.exit(main())
