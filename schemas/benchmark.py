"""Result of one benchmark run (model x scenario), written by the benchmark as JSON.

Version history of :class:`BenchmarkResult`:

- 2.0: ``metrics`` maps a name to a :class:`Metric` (mean, spreads, per-subject values) instead of flat
  ``name``, ``name_std_subjects``, ``name@subject`` and ``name@train>test`` keys; ``n_folds`` left the metrics
  (``config.folds`` lists them). :func:`read_benchmark_result` reads 1.x records by :func:`upgrade_v1`.
- 1.0: the first version.
"""

from __future__ import annotations

import json
from collections import defaultdict
from collections.abc import Mapping
from datetime import datetime
from pathlib import Path
from typing import Any, ClassVar

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from schemas._base import (
    DATASET_ID_PATTERN,
    SCHEMA_VERSION_PATTERN,
    SEMVER_PATTERN,
    Artifact,
    ArtifactValidationError,
    check_finite_floats,
    load_artifact,
    to_utc,
)

__all__ = ["BenchmarkResult", "DatasetRef", "Metric", "read_benchmark_result", "upgrade_v1"]

BENCHMARK_SCHEMA_VERSION = "2.0"


class DatasetRef(BaseModel):
    """A dataset version, ``<dataset_id>@<version>``."""

    model_config = ConfigDict(extra="forbid")

    dataset_id: str = Field(pattern=DATASET_ID_PATTERN)
    version: str = Field(pattern=SEMVER_PATTERN)

    def __str__(self) -> str:
        return f"{self.dataset_id}@{self.version}"


class Metric(BaseModel):
    """One metric (units in its name: ``elbow_rmse_deg``), measured per (subject, seed)."""

    model_config = ConfigDict(extra="forbid")

    mean: float = Field(description="mean over subjects of each subject's mean over seeds")
    std_subjects: float = Field(ge=0, description="population std over subjects of the per-subject means")
    std_seeds: float = Field(
        ge=0, description="std over seeds of the per-seed means over subjects (0: one seed)"
    )
    per_subject: dict[str, float] = Field(
        default_factory=dict,
        description="subject -> mean over seeds. The test subject; in the cross-subject scenarios (human-sparse, "
        'hybrid) the training subject, averaged over its test subjects; "synthetic" for synthetic test data',
    )
    cross_subject: dict[str, dict[str, float]] = Field(
        default_factory=dict,
        description="cross-subject scenarios only: training subject -> test subject -> mean over seeds",
    )

    @model_validator(mode="after")
    def _finite(self) -> Metric:
        check_finite_floats(
            {"mean": self.mean, "std_subjects": self.std_subjects, "std_seeds": self.std_seeds}
        )
        check_finite_floats(self.per_subject)
        for train, tests in self.cross_subject.items():
            check_finite_floats({f"{train}>{test}": v for test, v in tests.items()})
        return self


class BenchmarkResult(Artifact):
    """Metrics of one model trained on some datasets and tested on some subjects, over seeds."""

    SCHEMA_VERSION: ClassVar[str] = BENCHMARK_SCHEMA_VERSION

    schema_version: str = Field(
        default=BENCHMARK_SCHEMA_VERSION,
        pattern=SCHEMA_VERSION_PATTERN,
        description="Format version of this artifact, MAJOR.MINOR. A reader refuses another major.",
    )
    model: str = Field(min_length=1, description='e.g. "cnn_lstm"')
    scenario: str = Field(min_length=1, description='e.g. "human-avg", "drl", "hybrid"')
    train_data: list[DatasetRef]
    test_data: list[DatasetRef] = Field(default_factory=list)
    test_subjects: list[str] = Field(default_factory=list)
    seeds: list[int] = Field(min_length=1)
    metrics: dict[str, Metric] = Field(description="name -> metric, units in the name (elbow_rmse_deg)")
    config: dict[str, Any] = Field(default_factory=dict)
    package_versions: dict[str, str] = Field(default_factory=dict)
    code_revision: str = "unknown"
    created_utc: datetime
    duration_s: float = Field(ge=0)

    @field_validator("created_utc")
    @classmethod
    def _utc(cls, v: datetime) -> datetime:
        return to_utc(v)


_SPREADS = ("_std_subjects", "_std_seeds")


def upgrade_v1(data: Mapping[str, Any]) -> dict[str, Any]:
    """A 1.x record in the 2.0 form: its flat metrics (``name``, ``name_std_subjects``, ``name_std_seeds``,
    ``name@key``, ``name@train>test``, ``n_folds``) gathered into one :class:`Metric` per name; no value
    changes."""
    flat: Mapping[str, float] = data.get("metrics") or {}
    names = [k for k in flat if "@" not in k and not k.endswith(_SPREADS) and k != "n_folds"]
    metrics = {}
    for name in names:
        per_subject: dict[str, float] = {}
        cross: defaultdict[str, dict[str, float]] = defaultdict(dict)
        for key, value in flat.items():
            head, _, tail = key.partition("@")
            if head != name or not tail:
                continue
            if ">" in tail:
                train, test = tail.split(">", 1)
                cross[train][test] = value
            else:
                per_subject[tail] = value
        metrics[name] = {
            "mean": flat[name],
            "std_subjects": flat.get(f"{name}_std_subjects", 0.0),
            "std_seeds": flat.get(f"{name}_std_seeds", 0.0),
            "per_subject": per_subject,
            "cross_subject": dict(cross),
        }
    return {**data, "schema_version": BENCHMARK_SCHEMA_VERSION, "metrics": metrics}


def read_benchmark_result(path: str | Path) -> BenchmarkResult:
    """Read a record of any version this motionsets knows (1.x is upgraded by :func:`upgrade_v1`); errors name
    the file and every problem (:class:`ArtifactValidationError`)."""
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise FileNotFoundError(f"{path}: no such file") from None
    except json.JSONDecodeError as err:
        raise ArtifactValidationError(str(path), "BenchmarkResult", [f"not valid JSON: {err}"]) from None
    if isinstance(data, Mapping) and str(data.get("schema_version", "")).startswith("1."):
        data = upgrade_v1(data)
    return load_artifact(BenchmarkResult, data, str(path))
