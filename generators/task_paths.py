"""The moving point's out phase along a given path shape (task-space motion cloning) instead of the straight
minimum-jerk line of :func:`generators.trajectory.build_schedule`. Pure NumPy; no physics.

A shape (:mod:`motionsets.reach_paths`) holds the path's progress along the chord (its speed profile) and its
deviation from the chord (left, up) at evenly spaced normalised times, as fractions of the chord; it is laid
between the layout's centre and each target. Only the out phase changes: pause, hold and back are kept.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from generators.trajectory import Schedule, centre_position, target_positions
from motionsets.channels import PHASE_OUT
from motionsets.reach_paths import path_along_shape
from schemas.layout import ArmGeometry, TargetLayout

__all__ = ["check_shape", "with_out_path"]


def check_shape(shape) -> np.ndarray:
    """``shape`` as a float array (K >= 2, 3) that starts at (0, 0, 0) and ends at (1, 0, 0), finite; else
    ValueError saying what is wrong."""
    s = np.asarray(shape, dtype=float)
    if s.ndim != 2 or s.shape[1] != 3 or len(s) < 2:
        raise ValueError(f"a path shape is (K >= 2, 3) rows of (along, left, up), got shape {s.shape}")
    if not np.isfinite(s).all():
        raise ValueError("a path shape must be finite")
    if not (np.allclose(s[0], 0.0, atol=1e-6) and np.allclose(s[-1], (1.0, 0.0, 0.0), atol=1e-6)):
        raise ValueError(
            f"a path shape runs from (0, 0, 0) to (1, 0, 0), got {s[0].tolist()} -> {s[-1].tolist()}"
        )
    return s


def with_out_path(
    schedule: Schedule, shape: np.ndarray, layout: TargetLayout, desk_height_m: float, geometry: ArmGeometry
) -> Schedule:
    """``schedule`` with every out phase along ``shape`` from the centre to its target; the k-th of n out rows
    is at normalised time (k + 1) / n, as :func:`generators.trajectory.build_schedule` samples its profile.
    Velocities are recomputed the way ``build_schedule`` computes them (``np.gradient``)."""
    shape = check_shape(shape)
    centre = centre_position(layout, desk_height_m, geometry)
    targets = target_positions(layout, desk_height_m, geometry)
    point = schedule.point_pos_m.copy()
    out = schedule.phase == PHASE_OUT
    edges = np.diff(np.concatenate([[0], out.astype(np.int8), [0]]))
    for first, stop in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True):
        n = stop - first
        goal = targets[int(schedule.target_id[first])]
        point[first:stop] = path_along_shape(centre, goal, shape, (np.arange(n) + 1) / n)
    velocity = np.gradient(point, schedule.dt, axis=0) if len(point) > 1 else np.zeros_like(point)
    return dataclasses.replace(schedule, point_pos_m=point, point_vel_m_s=velocity)
