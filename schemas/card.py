"""Front matter (YAML) of a dataset card, compatible with the Hugging Face Hub's dataset card metadata."""

from __future__ import annotations

from pydantic import BaseModel, ConfigDict, Field, field_validator

from schemas._base import DATASET_ID_PATTERN, SEMVER_PATTERN, Artifact

#: The Hub's size buckets, smallest first, with their exclusive upper bound.
SIZE_CATEGORIES: tuple[tuple[str, float], ...] = (
    ("n<1K", 1e3),
    ("1K<n<10K", 1e4),
    ("10K<n<100K", 1e5),
    ("100K<n<1M", 1e6),
    ("1M<n<10M", 1e7),
    ("10M<n<100M", 1e8),
    ("100M<n<1B", 1e9),
    ("n>1B", float("inf")),
)


def size_category(n: int) -> str:
    """The Hub's size category of ``n`` rows (frames): ``size_category(100_000) == "100K<n<1M"``."""
    for name, upper in SIZE_CATEGORIES:
        if n < upper:
            return name
    raise AssertionError("unreachable")  # the last bound is infinite


class DataFilesEntry(BaseModel):
    model_config = ConfigDict(extra="forbid")

    split: str
    path: str | list[str]


class ConfigEntry(BaseModel):
    """One entry of the Hub's ``configs:`` list (``datasets.load_dataset`` reads it)."""

    model_config = ConfigDict(extra="forbid")

    config_name: str = "default"
    data_files: list[DataFilesEntry] | str
    default: bool | None = None


class CardFrontMatter(Artifact):
    """YAML front matter of ``card.md``/``README.md``: the Hub fields plus the dataset's identity."""

    license: str = Field(min_length=1)
    task_categories: list[str] = Field(min_length=1)
    tags: list[str] = Field(default_factory=list)
    size_categories: list[str] = Field(min_length=1)
    configs: list[ConfigEntry] = Field(default_factory=list)
    pretty_name: str | None = None
    source_datasets: list[str] | None = None
    dataset_id: str = Field(pattern=DATASET_ID_PATTERN)
    version: str = Field(pattern=SEMVER_PATTERN)

    @field_validator("size_categories")
    @classmethod
    def _known_sizes(cls, v: list[str]) -> list[str]:
        known = [name for name, _ in SIZE_CATEGORIES]
        bad = [s for s in v if s not in known]
        if bad:
            raise ValueError(f"unknown size categories {bad}; the Hub knows {known}")
        return v
