"""How far a policy degrades under each sim-to-real effect: ``zenbots eval --perturb``.

One policy is evaluated over a grid of perturbations, each factor alone with the others at
nominal, and then all at once. The grid runs past the issue's ranges (latency to 8 steps,
IR noise x8, friction x0.25, wheel radius +-10 %, 40 % loss) to show where a policy breaks.
A cell's effects replace the world's and the run's own (a policy trained under
randomisation meets exactly the cell's perturbation), and every cell uses the same
evaluation seeds, so the cells differ only by their perturbation.
"""

from __future__ import annotations

import json
from pathlib import Path

# factor -> [(level label, numeric level for the plot, effects in the world file's syntax)]
FACTORS: dict[str, list[tuple[str, float, dict]]] = {
    "latency": [(f"{k} steps", k, {"latency": {"observation_steps": k}})
                for k in (0, 1, 2, 3, 4, 6, 8)]
    + [("3 +- 1 steps", 3.0, {"latency": {"observation_steps": 3,
                                          "observation_jitter_steps": 1}})],
    "ir_noise": [(f"x{k}", k, {"sensors": {"noise_scale": float(k)}})
                 for k in (1, 2, 3, 4, 8)],
    "friction": [(f"x{k:g}", k, {"dynamics": {"floor_friction": [k, k]}})
                 for k in (0.25, 0.5, 0.75, 1.0, 1.25, 1.5)],
    "wheel_radius": [(f"{k:+.0%}", k, {"dynamics": {"wheel_radius": [k, k]}})
                     for k in (-0.1, -0.05, 0.0, 0.05, 0.1)],
    "packet_loss": [(f"{k:.0%}", k, {"latency": {"packet_loss": k}})
                    for k in (0.0, 0.05, 0.1, 0.2, 0.4)],
}
# the goal, all at once: 3 +- 1 steps late, IR noise x2, friction x0.5-x1.5 and a
# wheel radius error of +-5 % drawn per episode, 10 % of readings and commands lost
ALL = {"latency": {"observation_steps": 3, "observation_jitter_steps": 1, "packet_loss": 0.1},
       "sensors": {"noise_scale": 2.0},
       "dynamics": {"floor_friction": [0.5, 1.5], "wheel_radius": [-0.05, 0.05]}}


def cells(factors: list[str] | None = None) -> list[dict]:
    """The grid's cells: ``factor``, ``level``, ``x`` and ``effects``; a nominal cell is
    kept once per factor (its figures are evaluated once)."""
    chosen = factors or list(FACTORS)
    unknown = [f for f in chosen if f not in (*FACTORS, "all")]
    if unknown:
        raise ValueError(f"--perturb {','.join(unknown)}: unknown factor; expected a comma "
                         f"list of {', '.join(FACTORS)}, all")
    out = [{"factor": f, "level": label, "x": x, "effects": fx}
           for f in chosen if f != "all" for label, x, fx in FACTORS[f]]
    if factors is None or "all" in chosen:
        out.append({"factor": "all", "level": "all together", "x": 0.0, "effects": ALL})
    return out


def evaluate_grid(make_env, policy_for, episodes: int, seed: int, grid: list[dict],
                  step_ms: int = 32, log=lambda m: None) -> list[dict]:
    """Each cell's figures: ``make_env(effects)`` builds the env of a cell (an Effects
    that replaces the world's and the run's), ``policy_for(env)`` the policy on it.
    Cells with the same effects share one evaluation."""
    from worlds.effects import effects_from
    from zenbots.evaluation import evaluate_policy

    done: dict = {}
    rows = []
    for cell in grid:
        fx = effects_from(cell["effects"], f"--perturb {cell['factor']}", step_ms)
        if fx not in done:
            env = make_env(fx)
            try:
                done[fx] = evaluate_policy(policy_for(env), env, episodes, seed)
            finally:
                env.close()
        r = done[fx]
        rows.append({**{k: cell[k] for k in ("factor", "level", "x")},
                     "effects": cell["effects"], **r})
        log(f"{cell['factor']} {cell['level']}: success {r['success_rate']:.0%}, "
            f"collision {r['collision_rate']:.0%}")
    return rows


def table(rows: list[dict], title: str = "") -> str:
    """A markdown table of the grid."""
    def pct(v) -> str:
        return f"{100 * v:.0f} %"

    lines = [f"**{title}**", ""] if title else []
    lines += ["| factor | level | success | collision | timeout | path / straight |",
              "|---|---|---|---|---|---|"]
    for r in rows:
        ratio = f"{r['path_ratio']:.2f}" if r.get("path_ratio") is not None else "–"
        lines.append(f"| {r['factor']} | {r['level']} | {pct(r['success_rate'])} | "
                     f"{pct(r['collision_rate'])} | {pct(r['timeout_rate'])} | {ratio} |")
    return "\n".join(lines) + "\n"


def plot(series: dict[str, list[dict]], out: Path) -> None:
    """Success, collision and path ratio against each factor, one line per policy."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    factors = [f for f in FACTORS if any(r["factor"] == f for rs in series.values()
                                         for r in rs)]
    fig, axes = plt.subplots(3, len(factors), figsize=(max(3.2 * len(factors), 6.0), 8),
                             constrained_layout=True, squeeze=False)
    for j, f in enumerate(factors):
        for name, rows in series.items():
            pts = sorted((r["x"], r) for r in rows if r["factor"] == f
                         and "+-" not in r["level"])
            xs = [x for x, _ in pts]
            for i, (k, label) in enumerate((("success_rate", "success"),
                                            ("collision_rate", "collision"),
                                            ("path_ratio", "path / straight"))):
                ys = [r.get(k) if r.get(k) is not None else float("nan") for _, r in pts]
                axes[i, j].plot(xs, ys, marker="o", label=name)
                axes[i, j].set_ylabel(label)
        axes[2, j].set_xlabel(f)
        axes[0, j].set_ylim(-0.02, 1.02)
        axes[1, j].set_ylim(-0.02, 1.02)
    axes[0, 0].legend(fontsize=7)
    fig.savefig(out, dpi=90)
    plt.close(fig)


def write(rows: list[dict], out: Path, title: str) -> None:
    """``out`` (JSON rows) and, beside it, the table (.md) and the plot (.png)."""
    out.write_text(json.dumps(rows, indent=1) + "\n")
    out.with_suffix(".md").write_text(table(rows, title))
    plot({title: rows}, out.with_suffix(".png"))
