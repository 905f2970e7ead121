"""Result of one benchmark run (model x scenario), written by the benchmark as JSON."""

from __future__ import annotations

from datetime import datetime
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, field_validator

from schemas._base import DATASET_ID_PATTERN, SEMVER_PATTERN, Artifact, check_finite_floats, to_utc


class DatasetRef(BaseModel):
    """A dataset version, ``<dataset_id>@<version>``."""

    model_config = ConfigDict(extra="forbid")

    dataset_id: str = Field(pattern=DATASET_ID_PATTERN)
    version: str = Field(pattern=SEMVER_PATTERN)

    def __str__(self) -> str:
        return f"{self.dataset_id}@{self.version}"


class BenchmarkResult(Artifact):
    """Metrics of one model trained on some datasets and tested on some subjects, over seeds."""

    model: str = Field(min_length=1, description='e.g. "cnn_lstm"')
    scenario: str = Field(min_length=1, description='e.g. "human-avg", "drl", "hybrid"')
    train_data: list[DatasetRef]
    test_data: list[DatasetRef] = Field(default_factory=list)
    test_subjects: list[str] = Field(default_factory=list)
    seeds: list[int] = Field(min_length=1)
    metrics: dict[str, float] = Field(description="name -> value, units in the name (elbow_rmse_deg)")
    config: dict[str, Any] = Field(default_factory=dict)
    package_versions: dict[str, str] = Field(default_factory=dict)
    code_revision: str = "unknown"
    created_utc: datetime
    duration_s: float = Field(ge=0)

    @field_validator("metrics")
    @classmethod
    def _finite(cls, v: dict[str, float]) -> dict[str, float]:
        check_finite_floats(v)
        return v

    @field_validator("created_utc")
    @classmethod
    def _utc(cls, v: datetime) -> datetime:
        return to_utc(v)
