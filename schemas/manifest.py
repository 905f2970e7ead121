"""The manifest of a published dataset (``<root>/<dataset_id>/<version>/manifest.json``)."""

from __future__ import annotations

from collections import Counter
from datetime import datetime
from typing import Any, Literal

from pydantic import BaseModel, ConfigDict, Field, field_validator, model_validator

from schemas._base import DATASET_ID_PATTERN, SEMVER_PATTERN, Artifact, to_utc
from schemas.channel import ChannelSpec
from schemas.episode import EpisodeMeta
from schemas.provenance import Provenance
from schemas.variation import Variation


class ManifestEpisode(EpisodeMeta):
    """Episode metadata as the manifest lists it: plus its number of frames."""

    n_frames: int = Field(ge=1)


class FileEntry(BaseModel):
    """Checksum and size of one file of the dataset folder."""

    model_config = ConfigDict(extra="forbid")

    sha256: str = Field(pattern=r"^[0-9a-f]{64}$")
    size: int = Field(ge=0, description="bytes")


class Counts(BaseModel):
    """Counts derived from ``episodes``; checked against them on read."""

    model_config = ConfigDict(extra="forbid")

    n_episodes: int = Field(ge=0)
    n_frames: int = Field(ge=0)
    episodes_per_task: dict[str, int] = Field(default_factory=dict)
    episodes_per_target: dict[str, int] = Field(default_factory=dict, description='"none" for no target')
    episodes_per_subject: dict[str, int] = Field(default_factory=dict, description='"none" for no subject')

    @classmethod
    def of(cls, episodes: list[ManifestEpisode]) -> Counts:
        def tally(values) -> dict[str, int]:
            c = Counter("none" if v is None else str(v) for v in values)
            return {
                k: c[k] for k in sorted(c, key=lambda s: (not s.isdigit(), int(s) if s.isdigit() else 0, s))
            }

        return cls(
            n_episodes=len(episodes),
            n_frames=sum(e.n_frames for e in episodes),
            episodes_per_task=tally(e.task for e in episodes),
            episodes_per_target=tally(e.target_id for e in episodes),
            episodes_per_subject=tally(e.subject for e in episodes),
        )


class StorageInfo(BaseModel):
    """How the arrays are stored: the HDF5 layout is ``/episodes/<episode_id>/<channel>``."""

    model_config = ConfigDict(extra="forbid")

    format: Literal["hdf5"] = "hdf5"
    layout: str = "motionsets-hdf5-1.0"
    data_file: str = "data.h5"
    compression: str = "gzip"


class DatasetManifest(Artifact):
    """Identity, contents, checksums and provenance of one dataset version."""

    dataset_id: str = Field(
        pattern=DATASET_ID_PATTERN, description="task + variation, e.g. reaching-circle8-h0.90"
    )
    version: str = Field(pattern=SEMVER_PATTERN, description="semver, TFDS rule (see motionsets.ids)")
    description: str = ""
    license: str = Field(min_length=1)
    created_utc: datetime = Field(description="equals provenance.created_utc")
    angle_convention: str = Field(description="name of the joint-angle convention of the angle channels")
    variation: Variation = Field(
        default_factory=dict,
        description="a synthetic dataset's task and tracking (typed, by its kind), else the importer's mapping",
    )
    channels: list[ChannelSpec]
    episodes: list[ManifestEpisode]
    counts: Counts
    splits: dict[str, list[str]] | None = None
    storage: StorageInfo = Field(default_factory=StorageInfo)
    files: dict[str, FileEntry] = Field(
        description="relative POSIX path -> checksum, every file but manifest.json"
    )
    provenance: Provenance

    @field_validator("created_utc")
    @classmethod
    def _utc(cls, v: datetime) -> datetime:
        return to_utc(v)

    @model_validator(mode="after")
    def _consistent(self) -> DatasetManifest:
        problems = []
        names = [c.name for c in self.channels]
        dup_ch = sorted(n for n, k in Counter(names).items() if k > 1)
        if dup_ch:
            problems.append(f"channels: duplicate names {dup_ch}")
        ids = [e.episode_id for e in self.episodes]
        dup_ep = sorted(n for n, k in Counter(ids).items() if k > 1)
        if dup_ep:
            problems.append(f"episodes: duplicate episode_id {dup_ep[:10]}")
        expected = Counts.of(self.episodes)
        if self.counts != expected:
            problems.append(
                f"counts: {self.counts.model_dump()} do not match the episodes ({expected.model_dump()})"
            )
        if self.splits:
            known = set(ids)
            seen: dict[str, str] = {}
            for split, members in self.splits.items():
                unknown = [m for m in members if m not in known]
                if unknown:
                    problems.append(f"splits.{split}: unknown episode ids {unknown[:10]}")
                for m in members:
                    if m in seen and seen[m] != split:
                        problems.append(f"splits: episode {m!r} is in both {seen[m]!r} and {split!r}")
                    seen[m] = split
        if self.storage.data_file not in self.files:
            problems.append(f"files: the data file {self.storage.data_file!r} has no checksum")
        if "manifest.json" in self.files:
            problems.append("files: manifest.json cannot list its own checksum")
        if self.created_utc != self.provenance.created_utc:
            problems.append("created_utc: differs from provenance.created_utc")
        if problems:
            raise ValueError("\n".join(problems))
        return self

    def variation_mapping(self) -> dict[str, Any]:
        """The variation as plain JSON values, whatever its kind (for a card, ``motionsets info``, an export)."""
        if isinstance(self.variation, BaseModel):
            return self.variation.model_dump(mode="json")
        return dict(self.variation)

    def channel(self, name: str) -> ChannelSpec:
        for c in self.channels:
            if c.name == name:
                return c
        raise KeyError(
            f"{self.dataset_id}@{self.version} has no channel {name!r}; "
            f"it has {[c.name for c in self.channels]}"
        )
