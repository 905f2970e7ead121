"""The distribution of task variations one goal-conditioned policy is trained over."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field, model_validator

TASK_SCHEMA_VERSION = "1.0.0"


class TaskVariation(BaseModel):
    """Ranges sampled (through the env's ``np_random``) at every reset while training.

    With probability ``base_layout_probability`` an episode uses the env's own layout (circle8 by default) at a
    sampled desk height; otherwise a random circle (2 to 8 targets, random diameter, centre and rotation) or a
    random set of free points (the ue-adl kind: forward and across reaches from near the body).
    """

    model_config = ConfigDict(extra="forbid", frozen=True)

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
