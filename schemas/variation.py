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

VARIATION_SCHEMA_VERSION = "1.0.0"


class ReachingVariation(ReachingTask):
    """A dataset of the main command: its task (desk height, layout, arm, timing) and its quality."""

    kind: Literal["reaching"] = "reaching"
    quality: DatasetQuality


class TwinVariation(BaseModel):
    """A synthetic twin of a real subject: the subject's arm and table, the protocol's targets, its tracking."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    schema_version: str = VARIATION_SCHEMA_VERSION
    kind: Literal["twin"] = "twin"
    twin_of: str = Field(description="the real subject's id")
    desk_height_m: float = Field(gt=0, description="the table's height above the floor (m)")
    layout: TargetLayout
    arm: ArmGeometry
    timings: dict[str, Timing] = Field(default_factory=dict, description="per task: the moving point's timing")
    geometry: dict[str, Any] = Field(
        default_factory=dict, description="how the start and targets were found: protocol targets, pull-in, start"
    )
    final_tracking_error_cm: dict[str, float] = Field(
        default_factory=dict, description="per task: mean fingertip-to-target distance at the end of the reach"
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
