"""The quality a synthetic dataset carries in its manifest (and its card): how well the arm did what it was asked,
and whether the policy was asked something it was trained for."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field

QUALITY_SCHEMA_VERSION = "1.0.0"


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class QualityThresholds(_Strict):
    """Beyond these a generator refuses to publish (unless told to keep the dataset, which its card then says)."""

    schema_version: str = QUALITY_SCHEMA_VERSION
    max_mean_error_cm: float = Field(1.0, gt=0, description="mean fingertip-to-point distance")
    max_p95_error_cm: float = Field(3.0, gt=0, description="95th percentile of that distance")
    require_training_distribution: bool = Field(
        True, description="the task must lie inside the distribution the policy was trained on"
    )


class DatasetQuality(_Strict):
    """Measured on the published data (``motionsets.quality`` recomputes every number from the channels)."""

    schema_version: str = QUALITY_SCHEMA_VERSION
    mean_error_cm: float = Field(ge=0, description="mean fingertip-to-point distance over every frame")
    p95_error_cm: float = Field(ge=0, description="95th percentile of that distance")
    worst_target_id: int | None = Field(
        description="the target with the largest mean distance (None: no target)"
    )
    worst_target_mean_error_cm: float = Field(ge=0, description="that target's mean distance")
    mean_palm_err_deg: float | None = Field(None, ge=0, description="mean palm angle from straight down")
    joint_limit_fraction: float = Field(ge=0, le=1, description="frames with any joint at a limit")
    joint_limit_fraction_per_joint: dict[str, float] = Field(default_factory=dict)
    joint_limits_deg: dict[str, tuple[float, float]] = Field(
        default_factory=dict, description="the arm's joint ranges the fraction was counted against"
    )
    joint_limit_margin_deg: float = Field(ge=0, description="a joint within this of a limit counts as at it")
    training_distribution: str = Field(description="what the policy was trained on, in words")
    outside_training_distribution: list[str] = Field(
        default_factory=list, description="each way the task lies outside that distribution"
    )
    thresholds: QualityThresholds = Field(default_factory=QualityThresholds)
    problems: list[str] = Field(
        default_factory=list, description="every threshold this dataset does not meet"
    )
    kept_despite_problems: bool = Field(False, description="published on request although it has problems")

    @property
    def passed(self) -> bool:
        return not self.problems
