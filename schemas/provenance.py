"""What made a dataset: the command that remakes it, config, seeds, policy, versions, revision, source."""

from __future__ import annotations

from datetime import datetime
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, field_validator

from schemas._base import Artifact, to_utc


class SourceInfo(BaseModel):
    """Where external data (or the study cloned) comes from, with its licence and how to cite it."""

    model_config = ConfigDict(extra="forbid")

    name: str
    url: str | None = None
    license: str | None = None
    citation: str | None = None


class Provenance(Artifact):
    """Everything needed to remake a dataset byte for byte."""

    command: str = Field(min_length=1, description="shell command that remakes the dataset")
    config: dict[str, Any] = Field(default_factory=dict, description="resolved generator/importer config")
    seeds: list[int] = Field(default_factory=list)
    policy: dict[str, Any] | None = Field(
        default=None, description="policy provenance (checkpoint, sha256, ...)"
    )
    package_versions: dict[str, str] = Field(default_factory=dict)
    code_revision: str = Field(default="unknown", description="git commit, '-dirty' when the tree had edits")
    created_utc: datetime = Field(
        description="creation time, UTC; fixed by the inputs (SOURCE_DATE_EPOCH, commit time): rebuilds match"
    )
    source: SourceInfo | None = None

    @field_validator("created_utc")
    @classmethod
    def _utc(cls, v: datetime) -> datetime:
        return to_utc(v)
