"""The report's models: what ``humanlike.json`` holds."""

from __future__ import annotations

from typing import Literal

from pydantic import BaseModel, ConfigDict, Field


class JointCorrelation(BaseModel):
    """Figure 6 numbers of one (task, joint)."""

    model_config = ConfigDict(extra="forbid")

    task: str
    joint: str
    real_subject_r: dict[str, float] = Field(
        description="each real subject's mean curve vs the others' average"
    )
    real_median_r: float
    synthetic_r: float | None = Field(
        default=None, description="mean synthetic curve vs the all-subject average"
    )
    synthetic_episode_r_median: float | None = Field(default=None, description="median r of single movements")
    n_synthetic: int = 0
    meets_goal: bool | None = Field(default=None, description="synthetic_r >= real_median_r (elbow joints)")


class KinematicSignature(BaseModel):
    """Medians (and interquartile ranges) of the kinematic signatures of one (source, task)."""

    model_config = ConfigDict(extra="forbid")

    source: Literal["real", "synthetic", "minimum_jerk"]
    task: str
    n_movements: int
    sparc_median: float
    sparc_iqr: tuple[float, float]
    straightness_median: float | None
    straightness_iqr: tuple[float, float] | None
    duration_s_median: float
    peak_speed_m_s_median: float
    speed_profile_r_vs_minimum_jerk: float = Field(
        description="r of the mean normalised speed profile vs min-jerk"
    )
    note: str = ""


class HumanlikeReport(BaseModel):
    """Everything the report computed; written as ``humanlike.json``."""

    model_config = ConfigDict(extra="forbid")

    schema_version: str = "1.0"
    real_dataset: str
    synthetic_dataset: str | None
    angle_convention: str
    side: str | None
    n_points: int
    tasks: list[str]
    joints: list[str]
    correlations: list[JointCorrelation]
    signatures: list[KinematicSignature]
    goal_failures: list[str] = Field(
        default_factory=list, description="(task, elbow joint) where synthetic < median"
    )
    figures: list[str] = Field(default_factory=list)
    notes: list[str] = Field(default_factory=list)

    def correlation(self, task: str, joint: str) -> JointCorrelation:
        for c in self.correlations:
            if c.task == task and c.joint == joint:
                return c
        raise KeyError(f"no correlation for task {task!r}, joint {joint!r}")
