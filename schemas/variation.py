"""The typed ``variation`` of a synthetic dataset's manifest: what task it holds and how well it was tracked.

A manifest's variation is one of these models, told apart by its ``kind``; datasets of other origins (real
recordings, a user's CSV) keep a free-form mapping, whose keys their importer documents.
"""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Discriminator, Field, Tag

from schemas.layout import ArmGeometry, TargetLayout, Timing
from schemas.quality import DatasetQuality
from schemas.task import ReachingTask

#: :class:`TwinVariation`'s version. 1.1.0: ``sources`` (what the twin takes from which other subjects) and
#: ``variability`` (how its repetitions differ); both default to empty, so 1.0.0 manifests still read.
VARIATION_SCHEMA_VERSION = "1.1.0"

Vector3 = tuple[float, float, float]


class ReachingVariation(ReachingTask):
    """A dataset of the main command: its task (desk height, layout, arm, timing) and its quality."""

    kind: Literal["reaching"] = "reaching"
    quality: DatasetQuality


#: How every number of :class:`TwinStartSource` and :class:`TwinTaskSource` was computed from the donors' trials.
TWIN_STATISTIC = (
    "lengths as fractions of each donor's arm (shoulder centre -> elbow -> wrist -> fingertip, its static trial); "
    "value: median over the donors of each donor's median over its trials (path: each donor's mean path, then "
    "the pointwise median); spread: median over the donors of each donor's within-subject sd (ddof 1)"
)


class TwinStartSource(BaseModel):
    """Where a twin's hand rests before both reaches, from the other subjects' markers (thorax frame: x forward,
    y left, z up, from the shoulder centre at rest), pooled over their reach-forward and reach-across trials."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    n_trials: int = Field(ge=1, description="the donors' trials used")
    start_fraction_of_arm: Vector3 = Field(description="fingertip at movement onset / arm length")
    table_below_shoulder_fraction_of_arm: float = Field(
        gt=0, description="fingertip at onset below the shoulder centre / arm length: the table"
    )
    start_sd_fraction_of_arm: Vector3 = Field(description="within-subject spread of the start point")


class TwinTaskSource(BaseModel):
    """One task of a twin, from the other subjects' markers (see :data:`TWIN_STATISTIC`)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    n_trials: int = Field(ge=1, description="the donors' trials of this task")
    target_heading_deg: float = Field(
        description="horizontal direction of the fingertip at offset from the shoulder at rest, from x towards y"
    )
    target_reach_fraction_of_arm: float = Field(
        gt=0, description="fingertip at offset to the (moving) shoulder centre / arm length"
    )
    target_sd_fraction_of_arm: Vector3 = Field(description="within-subject spread of the target point")
    movement_time_s: float = Field(gt=0, description="onset to offset (3 % of peak fingertip speed), seconds")
    movement_time_cv: float = Field(
        ge=0, description="within-subject coefficient of variation of movement time"
    )
    peak_speed_fraction_of_arm_per_s: float = Field(gt=0, description="peak fingertip speed / arm length")
    time_to_peak_fraction: float = Field(ge=0, le=1, description="onset to peak speed / movement time")
    path_shape: tuple[Vector3, ...] = Field(
        min_length=2,
        description="fingertip path onset -> offset at evenly spaced normalised times, in its chord's frame "
        "(along the chord, left of it, up) as fractions of the chord (motionsets.reach_paths)",
    )


class TwinSources(BaseModel):
    """Exactly what a twin takes from where: its own subject's anthropometrics, the other subjects' recordings."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    anthropometrics: str = Field(description="what of its own subject's table row the arm uses")
    markers: str = Field(description="the marker folder read (its name)")
    donors: tuple[str, ...] = Field(min_length=1, description="the subjects whose marker trials were used")
    statistic: str = Field(default=TWIN_STATISTIC, description="how each number was computed from the donors")
    start: TwinStartSource
    tasks: dict[str, TwinTaskSource] = Field(description="per task")
    start_posture_deg: dict[str, float] = Field(
        description="seed of the inverse kinematics that puts the fingertip on the start (simulator convention): "
        "median over start_posture_donors of each one's mean first sample of its reaching trials"
    )
    start_posture_donors: tuple[str, ...] = Field(
        description="the subjects of the real angle dataset used for it"
    )
    real_dataset: str = Field(description="the real angle dataset the start posture came from (id@version)")
    point_path: Literal["minimum_jerk", "measured_profile", "measured_path"] = Field(
        description="how the moving point goes out: a straight minimum-jerk line; a straight line at the measured "
        "speed profile (path_shape's along column); or along path_shape itself (task-space motion cloning)"
    )


class TwinVariability(BaseModel):
    """How a twin's repetitions differ (all zero: identical repetitions but for ``initial_noise_rad``)."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    motor_noise: float = Field(
        ge=0, description="signal-dependent motor noise: sd of each action = this x |action|"
    )
    start_jitter: float = Field(
        ge=0, description="start point drawn with this x the donors' within-subject sd"
    )
    target_jitter: float = Field(
        ge=0, description="target point drawn with this x the donors' within-subject sd"
    )
    timing_jitter: float = Field(
        ge=0, description="movement time drawn with this x the donors' within-subject cv"
    )
    path_jitter: float = Field(
        ge=0,
        description="each repetition's path shape: the nominal one plus this x one donor trial's deviation from its "
        "donor's mean path (the trial drawn at random; each episode's extra names it)",
    )
    initial_noise_rad: float = Field(ge=0, description="sd of the joint angles' noise at reset")
    seed: int = Field(description="seed of the draws (per subject, task and repetition, numpy default_rng)")


class TwinTracking(BaseModel):
    """How closely the fingertip followed the moving point in one task's out phase, over every repetition."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    mean_error_cm: float = Field(ge=0, description="mean fingertip-to-point distance over every frame")
    p95_error_cm: float = Field(ge=0, description="95th percentile of that distance")
    final_error_cm: float = Field(
        ge=0, description="mean over the repetitions of the distance at the last frame"
    )
    worst_repetition_mean_error_cm: float = Field(ge=0, description="the worst repetition's mean distance")
    mean_palm_err_deg: float = Field(ge=0, description="mean angle of the palm normal from straight down")
    outside_training_distribution: list[str] = Field(
        default_factory=list,
        description="each way a repetition's task lies outside what the policy was trained on (generators.quality)",
    )


class TwinVariation(BaseModel):
    """A synthetic twin of a real subject: the subject's arm, the other subjects' measured geometry, its tracking."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    schema_version: str = VARIATION_SCHEMA_VERSION
    kind: Literal["twin"] = "twin"
    twin_of: str = Field(description="the real subject's id")
    desk_height_m: float = Field(gt=0, description="the table's height above the floor (m)")
    layout: TargetLayout
    arm: ArmGeometry
    timings: dict[str, Timing] = Field(
        default_factory=dict, description="per task: the moving point's timing"
    )
    geometry: dict[str, Any] = Field(
        default_factory=dict,
        description="the twin's start, targets, table below the shoulder, reach (m) and how far each target "
        "was pulled in (1.0.0 twins: the protocol targets they came from)",
    )
    final_tracking_error_cm: dict[str, float] = Field(
        default_factory=dict,
        description="per task: mean fingertip-to-target distance at the end of the reach",
    )
    sources: TwinSources | None = Field(
        default=None,
        description="what the twin takes from which subjects (None: a 1.0.0 twin, see its geometry)",
    )
    variability: TwinVariability | None = Field(default=None, description="how its repetitions differ")
    tracking: dict[str, TwinTracking] = Field(
        default_factory=dict, description="per task: tracking of the out phase over every repetition"
    )


def _variation_kind(value: Any) -> str:
    kind = value.get("kind") if isinstance(value, dict) else getattr(value, "kind", None)
    return kind if kind in ("reaching", "twin") else "other"


#: What a manifest's ``variation`` holds.
Variation = Annotated[
    Annotated[ReachingVariation, Tag("reaching")]
    | Annotated[TwinVariation, Tag("twin")]
    | Annotated[dict[str, Any], Tag("other")],
    Discriminator(_variation_kind),
]
