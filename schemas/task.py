"""The reaching task: one task (:class:`ReachingTask`, parsed and checked at the edge) and the distribution of
task variations one goal-conditioned policy is trained over (:class:`TaskVariation`)."""

from __future__ import annotations

import hashlib
import math

from pydantic import BaseModel, ConfigDict, Field, model_validator

from schemas.layout import ArmGeometry, TargetLayout, Timing

TASK_SCHEMA_VERSION = "1.0.0"


class TaskVariation(BaseModel):
    """Ranges sampled (through the env's ``np_random``) at every reset while training.

    With probability ``base_layout_probability`` an episode uses the env's own layout (circle8 by default) at a
    sampled desk height; otherwise a random circle (2 to 8 targets, random diameter, centre and rotation) or a
    random set of free points (the ue-adl kind: forward and across reaches from near the body).
    """

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    schema_version: str = TASK_SCHEMA_VERSION
    desk_height_m: tuple[float, float] = (0.70, 1.10)
    base_layout_probability: float = Field(0.4, ge=0.0, le=1.0)
    free_points_probability: float = Field(0.3, ge=0.0, le=1.0)
    circle_diameter_m: tuple[float, float] = (0.2, 0.6)
    centre_forward_m: tuple[float, float] = (0.2, 0.5)
    centre_left_m: tuple[float, float] = (-0.25, 0.25)
    arm_scale: tuple[float, float] = (0.85, 1.15)
    movement_time_scale: tuple[float, float] = (0.8, 1.6)
    targets_per_episode: int = Field(3, ge=1, le=16)

    @model_validator(mode="after")
    def _ordered(self) -> TaskVariation:
        problems = [
            f"{name}: low {lo} > high {hi}"
            for name in (
                "desk_height_m",
                "circle_diameter_m",
                "centre_forward_m",
                "centre_left_m",
                "arm_scale",
                "movement_time_scale",
            )
            for lo, hi in [getattr(self, name)]
            if lo > hi
        ]
        if self.base_layout_probability + self.free_points_probability > 1.0:
            problems.append("base_layout_probability + free_points_probability must be <= 1")
        if problems:
            raise ValueError("; ".join(problems))
        return self


# -- one reaching task: what the main command, the env, the twins and a manifest's variation hold ---------------

#: Desk heights a task may ask for (m above the floor): from a low coffee table to a high standing desk. Which of
#: them a given layout and arm can reach is narrower: :func:`reachable_desk_heights`.
DESK_HEIGHT_BOUNDS_M: tuple[float, float] = (0.5, 1.5)
#: Fraction of the straight-arm reach the moving point may ask for (a fully straight arm is singular).
MAX_REACH_FRACTION = 0.97
#: Closest the point may come to the shoulder joint centre, metres.
MIN_DISTANCE_M = 0.15


def layout_points_m(
    layout: TargetLayout, desk_height_m: float, arm: ArmGeometry
) -> dict[int, tuple[float, float, float]]:
    """The centre (id 0) and every target relative to the shoulder joint centre (x forward, y left, z up), m."""
    centre = (
        layout.centre_forward_m,
        layout.centre_left_m,
        desk_height_m + layout.centre_above_desk_m - arm.shoulder_height_m,
    )
    points = {0: centre}
    for target in layout.targets:
        points[target.id] = (
            centre[0] + target.offset_m[0],
            centre[1] + target.offset_m[1],
            centre[2] + target.offset_m[2],
        )
    return points


def reach_problems(layout: TargetLayout, desk_height_m: float, arm: ArmGeometry) -> list[str]:
    """Each point of the layout that the arm cannot reach at this desk height, said in words (empty: all reachable)."""
    limit = MAX_REACH_FRACTION * arm.reach_m
    problems = []
    for point_id, point in layout_points_m(layout, desk_height_m, arm).items():
        distance = math.dist(point, (0.0, 0.0, 0.0))
        name = "the centre" if point_id == 0 else f"target {point_id}"
        if distance > limit:
            problems.append(f"{name} is {distance:.3f} m from the shoulder, beyond the reach {limit:.3f} m")
        elif distance < MIN_DISTANCE_M:
            problems.append(f"{name} is {distance:.3f} m from the shoulder, closer than {MIN_DISTANCE_M} m")
    return problems


def reachable_desk_heights(layout: TargetLayout, arm: ArmGeometry) -> list[tuple[float, float]]:
    """The desk heights (m) within :data:`DESK_HEIGHT_BOUNDS_M` at which every point is reachable: a sorted list of
    closed intervals (empty: none). Exact, not scanned: point i at horizontal distance a_i and height h + c_i
    above the shoulder is reachable when MIN_DISTANCE_M <= sqrt(a_i^2 + (h + c_i)^2) <= limit, so each point
    allows h in [-c_i - R_i, -c_i + R_i] minus the open band (-c_i - r_i, -c_i + r_i), with R_i = sqrt(limit^2 -
    a_i^2) and r_i = sqrt(MIN_DISTANCE_M^2 - a_i^2) when a_i < MIN_DISTANCE_M. A layout passing under the shoulder
    can make the set two intervals (below and above the shoulder)."""
    limit = MAX_REACH_FRACTION * arm.reach_m
    allowed = [DESK_HEIGHT_BOUNDS_M]
    for x, y, z in layout_points_m(layout, 0.0, arm).values():  # z = c_i at a desk height of 0
        horizontal_sq = x * x + y * y
        if horizontal_sq > limit * limit:
            return []
        outer = math.sqrt(limit * limit - horizontal_sq)
        inner = math.sqrt(max(MIN_DISTANCE_M**2 - horizontal_sq, 0.0))
        point_allows = (
            [(-z - outer, -z - inner), (-z + inner, -z + outer)] if inner > 0 else [(-z - outer, -z + outer)]
        )
        allowed = [
            (max(lo, plo), min(hi, phi))
            for lo, hi in allowed
            for plo, phi in point_allows
            if max(lo, plo) <= min(hi, phi)
        ]
    return sorted(allowed)


def describe_heights(intervals: list[tuple[float, float]]) -> str:
    """``0.571 m to 1.067 m, or 1.333 m to 1.500 m``: rounded inward to the millimetre, so every height the
    text names is one the task accepts."""
    shown = [
        (math.ceil(lo * 1000 - 1e-9) / 1000, math.floor(hi * 1000 + 1e-9) / 1000) for lo, hi in intervals
    ]
    shown = [(lo, hi) for lo, hi in shown if lo <= hi]
    if not shown:
        return "none"
    return ", or ".join(f"{lo:.3f} m to {hi:.3f} m" for lo, hi in shown)


class ReachingTask(BaseModel):
    """One reaching task: a layout of targets at a desk height, for an arm, at a timing.

    Parsed once, at the edge (the command line, a JSON file, a manifest): values are bounded and finite, the layout
    holds at most :data:`schemas.layout.MAX_TARGETS` targets, and every point is reachable by the arm at this desk
    height; the env, the rollout and the store trust a parsed task and check nothing again.
    """

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    schema_version: str = TASK_SCHEMA_VERSION
    desk_height_m: float = Field(
        0.9,
        description=f"desk height above the floor (m), within {DESK_HEIGHT_BOUNDS_M[0]}-{DESK_HEIGHT_BOUNDS_M[1]} m "
        "and where the arm reaches the whole layout; the layout's centre lies on the desk",
    )
    layout: TargetLayout = Field(default_factory=lambda: TargetLayout.circle(8, 0.5))
    arm: ArmGeometry = Field(default_factory=ArmGeometry)
    timing: Timing = Field(default_factory=Timing)

    @model_validator(mode="after")
    def _reachable(self) -> ReachingTask:
        # the bounds are checked here, not by Field(ge=, le=), so that one message says which heights would do
        low, high = DESK_HEIGHT_BOUNDS_M
        problems = reach_problems(self.layout, self.desk_height_m, self.arm)
        if not low <= self.desk_height_m <= high:
            problems.insert(0, f"the desk height is outside {low:.2f} m to {high:.2f} m")
        if problems:
            raise ValueError(
                f"layout {self.layout.name!r} at desk height {self.desk_height_m:.2f} m: {'; '.join(problems)}. "
                "Reachable desk heights for this layout and arm: "
                f"{describe_heights(reachable_desk_heights(self.layout, self.arm))}"
            )
        return self

    def dataset_id(self) -> str:
        """``reaching-<layout>-h<desk height>[-arm<hash>]``: the id the main command publishes this task under
        (the arm's hash only when it is not the default arm)."""
        dataset_id = f"reaching-{self.layout.name}-h{self.desk_height_m:.2f}"
        if self.arm != ArmGeometry():
            dataset_id += f"-arm{hashlib.sha256(self.arm.model_dump_json().encode()).hexdigest()[:6]}"
        return dataset_id
