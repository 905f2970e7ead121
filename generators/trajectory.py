"""The moving point: centre-out-centre paths through a layout, sampled at the control rate.

Pure NumPy; no physics. Positions are relative to the shoulder joint centre (x forward, y left, z up).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from schemas.layout import ArmGeometry, TargetLayout, Timing

PHASE_PAUSE, PHASE_OUT, PHASE_BACK, PHASE_HOLD = 0, 1, 2, 3
PHASE_NAMES = {PHASE_PAUSE: "pause", PHASE_OUT: "out", PHASE_HOLD: "hold", PHASE_BACK: "back"}

#: Fraction of the straight-arm reach the moving point may ask for (a fully straight arm is singular).
MAX_REACH_FRACTION = 0.97
#: Closest the point may come to the shoulder joint centre, metres.
MIN_DISTANCE_M = 0.15


class UnreachableLayoutError(ValueError):
    """The layout at this desk height asks the arm for a point it cannot reach."""


def minimum_jerk_fraction(s: np.ndarray) -> np.ndarray:
    """Flash and Hogan (1985): 10 s^3 - 15 s^4 + 6 s^5 for normalised time s in [0, 1]."""
    s = np.clip(s, 0.0, 1.0)
    return s**3 * (10.0 - 15.0 * s + 6.0 * s**2)


def centre_position(layout: TargetLayout, desk_height_m: float, geometry: ArmGeometry) -> np.ndarray:
    return np.array(
        [
            layout.centre_forward_m,
            layout.centre_left_m,
            desk_height_m + layout.centre_above_desk_m - geometry.shoulder_height_m,
        ]
    )


def target_positions(layout: TargetLayout, desk_height_m: float, geometry: ArmGeometry) -> dict[int, np.ndarray]:
    centre = centre_position(layout, desk_height_m, geometry)
    return {t.id: centre + np.asarray(t.offset_m) for t in layout.targets}


def reachable_desk_heights(layout: TargetLayout, geometry: ArmGeometry, step_m: float = 0.01) -> tuple[float, float]:
    """The interval of desk heights at which every point of the layout is reachable (empty: (nan, nan))."""
    heights = np.arange(0.3, 1.8, step_m)
    ok = []
    for h in heights:
        try:
            check_reachable(layout, float(h), geometry)
            ok.append(h)
        except UnreachableLayoutError:
            pass
    if not ok:
        return (float("nan"), float("nan"))
    return (round(float(min(ok)), 2), round(float(max(ok)), 2))


def check_reachable(layout: TargetLayout, desk_height_m: float, geometry: ArmGeometry) -> None:
    points = {0: centre_position(layout, desk_height_m, geometry)}
    points.update(target_positions(layout, desk_height_m, geometry))
    limit = MAX_REACH_FRACTION * geometry.reach_m
    problems = []
    for target_id, point in points.items():
        distance = float(np.linalg.norm(point))
        name = "the centre" if target_id == 0 else f"target {target_id}"
        if distance > limit:
            problems.append(f"{name} is {distance:.3f} m from the shoulder, beyond the reach {limit:.3f} m")
        elif distance < MIN_DISTANCE_M:
            problems.append(f"{name} is {distance:.3f} m from the shoulder, closer than {MIN_DISTANCE_M} m")
    if problems:
        raise UnreachableLayoutError(
            f"layout {layout.name!r} at desk height {desk_height_m:.2f} m: " + "; ".join(problems)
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
    """Centre-out-centre through ``target_order`` (default: every target once, in id order)."""
    check_reachable(layout, desk_height_m, geometry)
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
        target_ids.append(np.concatenate([np.zeros(n_pause, int), np.full(n_out + n_hold + n_back, target_id)]))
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
