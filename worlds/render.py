"""Headless top-view frames of a world (PyBullet's CPU renderer, no display needed)."""

from __future__ import annotations

import math

import numpy as np
import pybullet as pb

HEIGHT = 3.0  # camera height (m): far enough that the perspective is nearly orthographic


def top_view(client: int, arena_size: tuple[float, float], width: int = 320,
             height: int = 320, margin: float = 0.05) -> np.ndarray:
    """An RGB ``(height, width, 3)`` uint8 frame looking down on the arena, +y up."""
    half = max(arena_size) / 2 + margin
    fov = math.degrees(2 * math.atan(half / (HEIGHT - 0.1)))
    view = pb.computeViewMatrix([0, 0, HEIGHT], [0, 0, 0], [0, 1, 0])
    proj = pb.computeProjectionMatrixFOV(fov, width / height, HEIGHT - 0.5, HEIGHT + 0.5)
    _, _, rgba, _, _ = pb.getCameraImage(width, height, view, proj,
                                         renderer=pb.ER_TINY_RENDERER, physicsClientId=client)
    return np.asarray(rgba, dtype=np.uint8).reshape(height, width, 4)[:, :, :3].copy()


def world_to_pixel(x: float, y: float, arena_size: tuple[float, float], width: int = 320,
                   height: int = 320, margin: float = 0.05) -> tuple[int, int]:
    """Pixel (column, row) of a ground point in a :func:`top_view` frame."""
    half = max(arena_size) / 2 + margin
    scale = (HEIGHT - 0.1) / HEIGHT  # the ground is 0.1 m further than the fitted plane
    col = (x / half * scale * (height / width) + 1) / 2 * width
    row = (1 - y / half * scale) / 2 * height
    return int(round(col)), int(round(row))
