"""The moving point: centre-out-centre paths through a layout, sampled at the control rate.

Pure NumPy; no physics. Positions are relative to the shoulder joint centre (x forward, y left, z up).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motionsets.channels import PHASE_BACK, PHASE_HOLD, PHASE_OUT, PHASE_PAUSE
from schemas import MotionsetsError
from schemas.layout import ArmGeometry, TargetLayout, Timing
from schemas.task import describe_heights, layout_points_m, reach_problems
from schemas.task import reachable_desk_heights as reachable_intervals


class UnreachableLayoutError(MotionsetsError, ValueError):
    """The layout at this desk height asks the arm for a point it cannot reach."""


def minimum_jerk_fraction(s: np.ndarray) -> np.ndarray:
    """Flash and Hogan (1985): 10 s^3 - 15 s^4 + 6 s^5 for normalised time s in [0, 1]."""
    s = np.clip(s, 0.0, 1.0)
    return s**3 * (10.0 - 15.0 * s + 6.0 * s**2)


def centre_position(layout: TargetLayout, desk_height_m: float, geometry: ArmGeometry) -> np.ndarray:
    return np.array(layout_points_m(layout, desk_height_m, geometry)[0])


def target_positions(
    layout: TargetLayout, desk_height_m: float, geometry: ArmGeometry
) -> dict[int, np.ndarray]:
    points = layout_points_m(layout, desk_height_m, geometry)
    return {t.id: np.array(points[t.id]) for t in layout.targets}


def reachable_desk_heights(layout: TargetLayout, geometry: ArmGeometry) -> tuple[float, float]:
    """The lowest and highest desk height at which every point of the layout is reachable ((nan, nan): none).
    The heights between may not all be reachable: :func:`schemas.task.reachable_desk_heights` gives the set."""
    intervals = reachable_intervals(layout, geometry)
    if not intervals:
        return (float("nan"), float("nan"))
    return (intervals[0][0], intervals[-1][1])


def check_reachable(layout: TargetLayout, desk_height_m: float, geometry: ArmGeometry) -> None:
    """Raise :class:`UnreachableLayoutError` naming every point out of reach and the heights that would do."""
    problems = reach_problems(layout, desk_height_m, geometry)
    if problems:
        raise UnreachableLayoutError(
            f"layout {layout.name!r} at desk height {desk_height_m:.2f} m: "
            + "; ".join(problems)
            + f". Reachable desk heights for this layout and arm: "
            f"{describe_heights(reachable_intervals(layout, geometry))}"
        )


@dataclass(frozen=True)
class Schedule:
    """The moving point over one episode, one row per control step."""

    dt: float
    time_s: np.ndarray  # (T,)
    point_pos_m: np.ndarray  # (T, 3)
    point_vel_m_s: np.ndarray  # (T, 3)
    target_id: np.ndarray  # (T,) int, 0 while pausing at the centre
    phase: np.ndarray  # (T,) int, PHASE_*
    movement_index: np.ndarray  # (T,) int, which centre-out-centre movement (0-based)

    def __len__(self) -> int:
        return len(self.time_s)

    def ahead(self, step: int, seconds: float) -> np.ndarray:
        """The point's position ``seconds`` after ``step`` (held at the last sample at the end)."""
        return self.point_pos_m[min(step + round(seconds / self.dt), len(self) - 1)]


def build_schedule(
    layout: TargetLayout,
    desk_height_m: float,
    geometry: ArmGeometry,
    timing: Timing,
    target_order: list[int] | None = None,
    dt: float = 0.01,
) -> Schedule:
    """Centre-out-centre through ``target_order`` (default: every target once, in id order). The caller has
    checked that the layout is reachable (a parsed :class:`schemas.task.ReachingTask`, or the env's sampling)."""
    centre = centre_position(layout, desk_height_m, geometry)
    targets = target_positions(layout, desk_height_m, geometry)
    order = [t.id for t in layout.targets] if target_order is None else list(target_order)
    unknown = [t for t in order if t not in targets]
    if unknown:
        raise ValueError(f"unknown target ids {unknown}; layout {layout.name!r} has {sorted(targets)}")

    profile = minimum_jerk_fraction if timing.profile == "minimum_jerk" else (lambda s: np.clip(s, 0.0, 1.0))
    n_pause = round(timing.pause_s / dt)
    n_out = round(timing.out_s / dt)
    n_hold = round(timing.hold_s / dt)
    n_back = round(timing.back_s / dt)

    positions, target_ids, phases, movements = [], [], [], []
    for movement, target_id in enumerate(order):
        goal = targets[target_id]
        s_out = profile((np.arange(n_out) + 1) / n_out)[:, None]
        s_back = profile((np.arange(n_back) + 1) / n_back)[:, None]
        segment = [
            np.repeat(centre[None], n_pause, axis=0),
            centre + s_out * (goal - centre),
            np.repeat(goal[None], n_hold, axis=0),
            goal + s_back * (centre - goal),
        ]
        counts = [n_pause, n_out, n_hold, n_back]
        positions.extend(segment)
        target_ids.append(
            np.concatenate([np.zeros(n_pause, int), np.full(n_out + n_hold + n_back, target_id)])
        )
        phases.append(np.repeat([PHASE_PAUSE, PHASE_OUT, PHASE_HOLD, PHASE_BACK], counts))
        movements.append(np.full(sum(counts), movement))
    # a final pause so the last return settles before the episode ends
    positions.append(np.repeat(centre[None], n_pause, axis=0))
    target_ids.append(np.zeros(n_pause, int))
    phases.append(np.full(n_pause, PHASE_PAUSE))
    movements.append(np.full(n_pause, len(order) - 1))

    point = np.concatenate(positions)
    velocity = np.gradient(point, dt, axis=0) if len(point) > 1 else np.zeros_like(point)
    return Schedule(
        dt=dt,
        time_s=np.arange(len(point)) * dt,
        point_pos_m=point,
        point_vel_m_s=velocity,
        target_id=np.concatenate(target_ids),
        phase=np.concatenate(phases),
        movement_index=np.concatenate(movements),
    )
