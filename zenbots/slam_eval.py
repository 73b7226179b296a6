"""``zenbots slam``: run the RBPF on a lidar robot's own sensors and score it against the
simulator's ground truth.

    zenbots slam --world slam_room [--steps 1875] [--seed 0] [--particles 30] --json
        [--png map.png] [--gif growing.gif]

The robot wanders (forward; turning on the spot, the way with more room, while its lidar
sees something ahead); each control step the filter gets the wheel encoders' increments
and the scan, nothing privileged. The filter's frame is the robot's start pose; the
scores bring the truth into it:

- ``ate_m``: RMSE of the estimated positions (``odometry_ate_m``: of the wheel odometry
  alone, for comparison); ``heading_err_deg``: RMS heading error;
- ``map_f1``: occupied cells of the heaviest particle's map against the true surfaces
  (the cells a wall or obstacle boundary crosses), each counted a match within one cell;
  recall over the true cells within lidar range of the true path;
- ``updates_per_s``: filter updates per second of wall clock (one core).
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

LIDAR, LEFT, RIGHT = "lidar", "left wheel sensor", "right wheel sensor"


def _need(world, robot) -> None:
    kinds = {d.name: d.kind for d in robot.devices.values()}
    missing = [n for n, k in ((LIDAR, "Lidar"), (LEFT, "PositionSensor"),
                              (RIGHT, "PositionSensor")) if kinds.get(n) != k]
    if missing:
        raise ValueError(f"world {world.name!r}: robot {robot.spec.def_name!r} needs the "
                         f"devices {', '.join(map(repr, missing))} for SLAM; add a "
                         "[[robot.device]] with type = 'lidar' (and 'position_sensor' on "
                         f"each wheel joint) in {world.path or 'the world file'}")


def wander(ranges: np.ndarray, turn: float, near: float = 0.35) -> float:
    """The wandering robot's next move from its scan (beam ``k`` of ``n`` looks at
    ``pi - 2 pi k / n``): 0 to drive on, +1 to turn left on the spot, -1 right. While
    something is nearer than ``near`` ahead it turns the way of the side with more room,
    picked once per turn: picking again each step swaps sides as it turns, and it would
    turn back and forth on the spot for good."""
    n = len(ranges)
    if np.min(ranges[5 * n // 12: 7 * n // 12]) >= near:  # clear within 30 degrees ahead
        return 0.0
    if turn:
        return turn
    left = ranges[n // 8: 3 * n // 8].mean()  # around +pi/2
    right = ranges[5 * n // 8: 7 * n // 8].mean()  # around -pi/2
    return 1.0 if left > right else -1.0


def true_surfaces(world, layout, grid) -> np.ndarray:
    """The cells (of ``grid``, in the world frame) that a wall or obstacle surface
    crosses: inside or on a footprint, and next to free space."""
    from worlds.layout import footprint_distance
    from worlds.spec import Obstacle

    rows, cols = np.indices(grid.shape)
    centres = grid.origin + (np.stack([cols, rows], -1) + 0.5) * grid.resolution
    pts = centres.reshape(-1, 2)
    w, h = world.arena.size
    t = 0.05
    walls = [Obstacle("W1", "box", (w + 2 * t, t, 0.1), (0.0, h / 2 + t / 2), 0.0),
             Obstacle("W2", "box", (w + 2 * t, t, 0.1), (0.0, -h / 2 - t / 2), 0.0),
             Obstacle("W3", "box", (t, h + 2 * t, 0.1), (w / 2 + t / 2, 0.0), 0.0),
             Obstacle("W4", "box", (t, h + 2 * t, 0.1), (-w / 2 - t / 2, 0.0), 0.0)]
    d = np.min([footprint_distance(pts, ob) for ob in (*layout.obstacles, *walls)], 0)
    d = d.reshape(grid.shape)
    solid = d <= 0.0
    free = ~solid
    near_free = np.zeros_like(free)
    near_free[1:] |= free[:-1]
    near_free[:-1] |= free[1:]
    near_free[:, 1:] |= free[:, :-1]
    near_free[:, :-1] |= free[:, 1:]
    return solid & near_free


def _dilate(mask: np.ndarray) -> np.ndarray:
    out = mask.copy()
    for dr in (-1, 0, 1):
        for dc in (-1, 0, 1):
            out |= np.roll(np.roll(mask, dr, 0), dc, 1)
    return out


def run(world_ref: str, steps: int = 1875, seed: int = 0, particles: int = 30,
        resolution: float = 0.02, png: str | None = None, encoder_bias: float | None = None,
        gif: str | None = None) -> dict:
    """``encoder_bias``: the left encoder reads that much more than its wheel turned and
    the right that much less (a calibration error, as worn or unequal wheels give): the
    odometry drifts, and the filter must hold the pose with its scans. None: the world's
    ``[effects.sensors] encoder_bias`` (the simulator's encoders then carry it), else
    0.02."""
    from slam import RBPF, OccupancyGrid, OdometryModel
    from worlds import Simulator, load_world

    world = load_world(world_ref)
    declared = world.effects.sensors.encoder_bias
    if encoder_bias is None:  # the world's, applied by the simulator, else 2 % here
        encoder_bias, applied = (declared, 0.0) if declared else (0.02, 0.02)
    else:
        applied = encoder_bias
    sim = Simulator(world, seed=seed)
    try:
        layout = sim.reset(seed=seed)
        robot = next(iter(sim.robots.values()))
        _need(world, robot)
        robot.enabled.update([LIDAR, LEFT, RIGHT])
        sim.sense()
        info = robot.devices[LIDAR].params
        beams, max_range = int(info["beams"]), float(info["max_range"])
        angles = math.pi - np.arange(beams) * (2 * math.pi / beams)
        from robot_controller.controllers.slam_navigation import SlamNavigationController

        # the geometry the robot's own SLAM controller assumes (the bundled lidar robot's)
        wheel, axle = SlamNavigationController.wheel_radius, SlamNavigationController.axle
        x0, y0, th0 = robot.pose2d()
        size = (2 * math.hypot(*world.arena.size),) * 2
        f = RBPF(OdometryModel(wheel, axle), size, resolution, particles, max_range,
                 seed=seed)
        c, s = math.cos(th0), math.sin(th0)

        def to_start(x, y, th):  # world frame -> the filter's (the start pose's) frame
            dx, dy = x - x0, y - y0
            return c * dx + s * dy, -s * dx + c * dy, th - th0

        from worlds.kinematics import odometry

        truth, est, dead = [], [], [(0.0, 0.0, 0.0)]  # dead: odometry alone, for comparison
        enc = (robot.readings[LEFT], robot.readings[RIGHT])
        f.update(0.0, 0.0, np.array(robot.readings[LIDAR]), angles)
        truth.append(to_start(*robot.pose2d()))
        est.append(f.pose())
        vmax = 6.0
        spent = 0.0
        frames = []
        turn = 0.0  # the way the robot is turning in place (0: driving), kept until clear
        for k in range(steps):
            if gif and k % 25 == 0:  # the map as it grows, 1.25 frames per simulated second
                frames.append(_frame(f.map(), f.pose()))
            turn = wander(np.array(robot.readings[LIDAR]), turn)
            wl, wr = (-0.5 * vmax * turn, 0.5 * vmax * turn) if turn else (vmax, vmax)
            robot.set_motor("left wheel motor", math.inf, wl)
            robot.set_motor("right wheel motor", math.inf, wr)
            sim.step()
            new = (robot.readings[LEFT], robot.readings[RIGHT])
            dl = (new[0] - enc[0]) * (1 + applied)
            dr = (new[1] - enc[1]) * (1 - applied)
            t = time.perf_counter()
            out = f.update(dl, dr, np.array(robot.readings[LIDAR]), angles)
            spent += time.perf_counter() - t
            dead.append(odometry(dead[-1], dl, dr, wheel, axle))
            enc = new
            truth.append(to_start(*robot.pose2d()))
            est.append(f.pose())
        truth, est, dead = np.array(truth), np.array(est), np.array(dead)
        pos_err = np.hypot(*(truth[:, :2] - est[:, :2]).T)
        dead_err = np.hypot(*(truth[:, :2] - dead[:, :2]).T)
        head_err = np.degrees(np.arctan2(np.sin(truth[:, 2] - est[:, 2]),
                                         np.cos(truth[:, 2] - est[:, 2])))
        # the map, in the world frame
        world_grid = OccupancyGrid(world.arena.size, resolution)
        world_grid.origin = np.array([-world.arena.size[0] / 2 - 0.06,
                                      -world.arena.size[1] / 2 - 0.06])
        world_grid.shape = (int(np.ceil((world.arena.size[1] + 0.12) / resolution)),
                            int(np.ceil((world.arena.size[0] + 0.12) / resolution)))
        surfaces = true_surfaces(world, layout, world_grid)
        m = f.map()
        occ_r, occ_c = np.nonzero(m.log_odds > 0)
        centres = m.origin + (np.stack([occ_c, occ_r], -1) + 0.5) * m.resolution
        wx = x0 + c * centres[:, 0] - s * centres[:, 1]
        wy = y0 + s * centres[:, 0] + c * centres[:, 1]
        row, col, inside = world_grid.cells(np.stack([wx, wy], -1))
        predicted = np.zeros(world_grid.shape, bool)
        predicted[row[inside], col[inside]] = True
        rows, cols = np.indices(world_grid.shape)
        cells = world_grid.origin + (np.stack([cols, rows], -1) + 0.5) * resolution
        path_w = np.stack([x0 + c * truth[:, 0] - s * truth[:, 1],
                           y0 + s * truth[:, 0] + c * truth[:, 1]], -1)[::10]
        reach = np.min(np.hypot(cells[..., None, 0] - path_w[:, 0],
                                cells[..., None, 1] - path_w[:, 1]), -1) < max_range
        observable = surfaces & reach
        tp_p = int((predicted & _dilate(surfaces)).sum())
        precision = tp_p / max(int(predicted.sum()), 1)
        recall = int((observable & _dilate(predicted)).sum()) / max(int(observable.sum()), 1)
        f1 = 2 * precision * recall / max(precision + recall, 1e-12)
        result = {"world": world.name, "steps": steps, "seed": seed, "particles": particles,
                  "encoder_bias": encoder_bias,
                  "beams": beams, "resolution_m": resolution,
                  "ate_m": float(np.sqrt(np.mean(pos_err ** 2))),
                  "odometry_ate_m": float(np.sqrt(np.mean(dead_err ** 2))),
                  "heading_err_deg": float(np.sqrt(np.mean(head_err ** 2))),
                  "map_precision": precision, "map_recall": recall, "map_f1": f1,
                  "updates_per_s": steps / spent, "resamples": f.resamples,
                  "min_n_eff": float(min(f.n_eff_history)),
                  "sim_seconds": steps * sim.getBasicTimeStep() / 1000.0,
                  "last_update": out}
        if png:
            _picture(png, m, truth, est, result)
        if gif and frames:
            frames[0].save(gif, save_all=True, append_images=frames[1:], duration=80, loop=0)
        return result
    finally:
        sim.close()


def _frame(grid, pose):
    """The map as an image (white free, black occupied, grey unknown), the robot red."""
    from PIL import Image

    img = (255 * (1 - grid.probability()))[::-1].astype(np.uint8)
    rgb = np.stack([img] * 3, -1)
    row, col, inside = grid.cells(np.array([pose[:2]]))
    if inside[0]:
        r = grid.shape[0] - 1 - row[0]
        rgb[max(0, r - 2):r + 3, max(0, col[0] - 2):col[0] + 3] = (220, 30, 30)
    return Image.fromarray(rgb)


def _picture(path: str, grid, truth, est, result: dict) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6, 6), constrained_layout=True)
    h, w = grid.shape
    ext = [grid.origin[0], grid.origin[0] + w * grid.resolution, grid.origin[1],
           grid.origin[1] + h * grid.resolution]
    ax.imshow(1 - grid.probability(), origin="lower", extent=ext, cmap="gray", vmin=0, vmax=1)
    ax.plot(truth[:, 0], truth[:, 1], "g-", lw=1, label="true path")
    ax.plot(est[:, 0], est[:, 1], "r--", lw=1, label="SLAM estimate")
    rows, cols = np.nonzero(grid.log_odds != 0)  # frame what the map has seen
    xs = grid.origin[0] + (cols + 0.5) * grid.resolution
    ys = grid.origin[1] + (rows + 0.5) * grid.resolution
    ax.set(xlim=(xs.min() - 0.1, xs.max() + 0.1), ylim=(ys.min() - 0.1, ys.max() + 0.1),
           title=f"{result['world']}: ATE {100 * result['ate_m']:.1f} cm, map F1 "
                 f"{result['map_f1']:.2f}")
    ax.legend(loc="upper right")
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=90)


def main(argv: list[str] | None = None) -> int:
    from zenbots.cli import summary

    ap = argparse.ArgumentParser(prog="zenbots slam", description=summary(__doc__))
    ap.add_argument("--world", required=True)
    ap.add_argument("--steps", type=int, default=1875, help="control steps (1875: 60 s)")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--particles", type=int, default=30)
    ap.add_argument("--resolution", type=float, default=0.02)
    ap.add_argument("--png", help="write the map with the true and estimated paths")
    ap.add_argument("--gif", help="write a GIF of the map growing")
    ap.add_argument("--encoder-bias", type=float,
                    help="left encoder reads this much more, right this much less (default: "
                    "the world's [effects.sensors] encoder_bias, else 0.02)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    r = run(args.world, args.steps, args.seed, args.particles, args.resolution, args.png,
            args.encoder_bias, args.gif)
    if args.json:
        print(json.dumps(r, indent=2))
    else:
        print(f"{r['world']}: ATE {100 * r['ate_m']:.1f} cm (odometry alone "
              f"{100 * r['odometry_ate_m']:.1f} cm), heading {r['heading_err_deg']:.1f}"
              f" deg, map F1 {r['map_f1']:.2f}, {r['updates_per_s']:.1f} updates/s "
              f"({r['particles']} particles, {r['beams']} beams)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
