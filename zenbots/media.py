"""A GIF of one episode (top view, trajectory drawn) and learning-curve plots."""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np

from agents.evaluate import eval_seed
from worlds.render import world_to_pixel


def render_episode(policy: Callable, env, out: Path, seed: int = 0, every: int = 2,
                   size: int = 320, episode: int = 0) -> dict:
    """Run one noise-free episode in ``env`` (``render_mode="rgb_array"``), the
    ``episode``-th of an evaluation with ``seed``, and write a GIF with the robot's path
    drawn. Returns the episode's outcome."""
    from PIL import Image, ImageDraw

    world = env.unwrapped.world
    robot = env.unwrapped.getFromDef(world.robots[0].def_name)
    arena = world.arena.size
    path: list[tuple[int, int]] = []
    frames: list[Image.Image] = []

    def capture(final: bool = False) -> None:
        x, y, _ = robot.getPosition()
        path.append(world_to_pixel(x, y, arena, size, size))
        if final or (len(path) - 1) % every == 0:
            img = Image.fromarray(env.unwrapped.simulator.render(size, size))
            d = ImageDraw.Draw(img)
            if len(path) > 1:
                d.line(path, fill=(20, 160, 20), width=2)
            c, r = path[-1]
            d.ellipse((c - 5, r - 5, c + 5, r + 5), outline=(0, 0, 0), width=2)
            frames.append(img)

    obs, info = env.reset(seed=eval_seed(seed, episode))
    capture()
    steps, total = 0, 0.0
    while True:
        obs, reward, terminated, truncated, info = env.step(policy(obs))
        steps, total = steps + 1, total + reward
        if terminated or truncated:
            capture(final=True)
            break
        capture()
    frames += [frames[-1]] * 10  # hold the last frame
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    frames[0].save(out, save_all=True, append_images=frames[1:], loop=0,
                   duration=int(env.unwrapped.timestep * every), optimize=False)
    return {"steps": steps, "return": total, "success": bool(info.get("success", False)),
            "collision": bool(info.get("collision", False)), "truncated": bool(truncated),
            "frames": len(frames)}


def plot_metrics(rows: list[dict], out: Path, title: str = "") -> None:
    """Return, success rate and losses against environment steps, in one PNG."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ep = [r for r in rows if r["kind"] == "episode"]
    tr = [r for r in rows if r["kind"] == "train"]
    ev = [r for r in rows if r["kind"] == "eval"]
    fig, ax = plt.subplots(2, 2, figsize=(11, 7), constrained_layout=True)

    def rolling(v, n=20):
        v = np.asarray(v, float)
        return np.array([v[max(0, i - n + 1):i + 1].mean() for i in range(len(v))])

    steps = [r["step"] for r in ep]
    if ep:
        ax[0, 0].plot(steps, [r["ret"] for r in ep], ".", ms=2, alpha=0.4, label="episode")
        ax[0, 0].plot(steps, rolling([r["ret"] for r in ep]), label="mean of 20")
        ax[0, 1].plot(steps, rolling([r["success"] for r in ep]), label="training, mean of 20")
    if ev:
        ax[0, 0].plot([r["step"] for r in ev], [r["mean_return"] for r in ev], "o-",
                      label="evaluation")
        ax[0, 1].plot([r["step"] for r in ev], [r["success_rate"] for r in ev], "o-",
                      label="evaluation (no noise)")
    for k, a in (("critic_loss", ax[1, 0]), ("actor_loss", ax[1, 1])):
        if tr:
            a.plot([r["step"] for r in tr], [r[k] for r in tr])
    for a, t in zip(ax.flat, ("episode return", "success rate", "critic loss",
                              "actor loss (-Q)"), strict=True):
        a.set_title(t)
        a.set_xlabel("environment steps")
        a.grid(alpha=0.3)
        if a.get_legend_handles_labels()[0]:
            a.legend(fontsize=8)
    ax[0, 1].set_ylim(-0.05, 1.05)
    if title:
        fig.suptitle(title)
    out = Path(out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=90)
    plt.close(fig)
