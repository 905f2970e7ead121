"""Normalised reach paths: a fingertip path from a start to a goal, resampled at evenly spaced normalised times
and expressed in its chord's frame as fractions of the chord, so that one person's path can be laid between any
other start and goal (task-space motion cloning: only the hand's path travels, never a joint angle).

The chord frame of a movement from ``start`` to ``goal`` (thorax frame: x forward, y left, z up):

- ``along``: the unit chord ``(goal - start) / |goal - start|``;
- ``up``: the vertical ``+z`` with its along-component removed (for a vertical chord: ``+x`` instead);
- ``left``: ``up x along``, to the left of the direction of travel.

A shape is an array (K, 3) of (along, left, up) at normalised times ``linspace(0, 1, K)``; a path's shape
starts at (0, 0, 0) and ends at (1, 0, 0). Its along column is the movement's progress (the speed profile),
the other two its deviation from the straight line. Pure NumPy.
"""

from __future__ import annotations

import numpy as np

__all__ = ["SHAPE_COLUMNS", "chord_frame", "minimum_jerk_shape", "path_along_shape", "path_shape"]

#: The columns of a shape.
SHAPE_COLUMNS: tuple[str, str, str] = ("along", "left", "up")


def chord_frame(start_m: np.ndarray, goal_m: np.ndarray) -> tuple[float, np.ndarray]:
    """(chord length in m, rows along / left / up as a (3, 3) orthonormal matrix) of a movement."""
    chord = np.asarray(goal_m, dtype=float) - np.asarray(start_m, dtype=float)
    length = float(np.linalg.norm(chord))
    if length == 0.0:
        raise ValueError("a movement whose start and goal coincide has no chord frame")
    along = chord / length
    up = np.array([0.0, 0.0, 1.0])
    if abs(float(along @ up)) > 0.999:  # a vertical chord: 'up' is undefined, take forward instead
        up = np.array([1.0, 0.0, 0.0])
    up = up - (up @ along) * along
    up /= np.linalg.norm(up)
    left = np.cross(up, along)
    return length, np.stack([along, left, up])


def path_shape(path_m: np.ndarray, n_points: int = 51) -> np.ndarray:
    """The shape (n_points, 3) of a path (T, 3), T >= 2, from its first to its last point: positions
    relative to the first point, in the chord frame, divided by the chord length, linearly interpolated at
    ``linspace(0, 1, n_points)`` of normalised time (samples taken evenly spaced in time)."""
    p = np.asarray(path_m, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 2:
        raise ValueError(f"a path is (T >= 2, 3) positions, got shape {p.shape}")
    length, frame = chord_frame(p[0], p[-1])
    local = (p - p[0]) @ frame.T / length
    t = np.linspace(0.0, 1.0, len(p))
    tau = np.linspace(0.0, 1.0, n_points)
    shape = np.column_stack([np.interp(tau, t, local[:, k]) for k in range(3)])
    shape[0], shape[-1] = (0.0, 0.0, 0.0), (1.0, 0.0, 0.0)  # exact ends (rounding of the frame aside)
    return shape


def path_along_shape(
    start_m: np.ndarray, goal_m: np.ndarray, shape: np.ndarray, tau: np.ndarray
) -> np.ndarray:
    """Positions (len(tau), 3) at normalised times ``tau`` (clipped to [0, 1]) of a path of ``shape`` laid from
    ``start_m`` to ``goal_m``: the inverse of :func:`path_shape` (linear interpolation between its samples)."""
    s = np.asarray(shape, dtype=float)
    grid = np.linspace(0.0, 1.0, len(s))
    tau = np.clip(np.asarray(tau, dtype=float), 0.0, 1.0)
    local = np.column_stack([np.interp(tau, grid, s[:, k]) for k in range(3)])
    length, frame = chord_frame(start_m, goal_m)
    return np.asarray(start_m, dtype=float) + length * local @ frame


def minimum_jerk_shape(n_points: int = 51) -> np.ndarray:
    """The straight minimum-jerk path's shape (Flash and Hogan 1985): along = 10 s^3 - 15 s^4 + 6 s^5."""
    s = np.linspace(0.0, 1.0, n_points)
    return np.column_stack([s**3 * (10.0 - 15.0 * s + 6.0 * s**2), np.zeros(n_points), np.zeros(n_points)])
