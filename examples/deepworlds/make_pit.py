"""Writes models/pit.npy, the terrain of pit_escape.toml: a round pit whose wall rises as
h(r) = H g (1 - g), g = exp(-r^2 / (2 R^2)), from the floor at the centre to a rim of
H / 4 at r = 1.18 R, over a 20 m square (51 x 51 heights). H = 4 m and R = 2.7 m are the
depth and the pitRadius of deepworlds' pit_escape world; Webots' pit adds Perlin noise to
the wall, this one is smooth (and so the same in every run).

    python examples/deepworlds/make_pit.py
"""

from pathlib import Path

import numpy as np

SIZE, N, DEPTH, RADIUS = 20.0, 51, 4.0, 2.7


def pit() -> np.ndarray:
    x = np.linspace(-SIZE / 2, SIZE / 2, N)
    xx, yy = np.meshgrid(x, x)  # rows along y, columns along x
    g = np.exp(-(xx**2 + yy**2) / (2 * RADIUS**2))
    inside = (np.abs(xx) < 3 * RADIUS) & (np.abs(yy) < 3 * RADIUS)
    return np.where(inside, DEPTH * g * (1 - g), 0.0)


if __name__ == "__main__":
    out = Path(__file__).parent / "models" / "pit.npy"
    np.save(out, pit())
    print(f"{out}: {N} x {N} heights over {SIZE:g} m, rim {pit().max():.3f} m")
