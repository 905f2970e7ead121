"""Metadata of one episode (one trial of one movement)."""

from __future__ import annotations

from typing import Literal

from pydantic import Field

from schemas._base import EPISODE_ID_PATTERN, Artifact


class EpisodeMeta(Artifact):
    """Who/what/which of one episode. Arrays live in the store; this is what filters select on."""

    episode_id: str = Field(
        pattern=EPISODE_ID_PATTERN, description="unique in its dataset; an HDF5 group name"
    )
    task: str = Field(min_length=1, description='movement, e.g. "circle8", "reach_forward"')
    target_id: int | None = Field(default=None, ge=0, description="reaching target, 0 = centre; None if none")
    subject: str | None = Field(default=None, description="subject id for real data; None for synthetic")
    side: Literal["right", "left"] | None = None
    trial: int | None = Field(default=None, ge=0)
    rep: int | None = Field(default=None, ge=0, description="repetition within a trial")
    source: Literal["synthetic", "real"]
    extra: dict[str, str | int | float] = Field(default_factory=dict, description="other scalar metadata")
