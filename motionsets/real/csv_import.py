"""Generic importer of a user's own recordings: CSV files with a column mapping.

    mapping = CSVColumnMapping(
        columns={"elbow_flexion_deg": "Elbow Flex", "shoulder_flexion_deg": "Sh Flex", ...},
        sampling_rate_hz=100.0,                      # or time_column="t" (seconds)
        scale={"elbow_flexion_deg": 57.29578},       # e.g. radians -> degrees; value * scale + offset
        angle_convention="motionsets-arm-v1",
    )
    result = import_csv_files(paths, mapping, task="reach_forward", subject="P01", side="right")
    result.episodes, result.problems

A mapped column may hold one component of a vector channel: ``"fingertip_pos_m[0]": "tip x"``. Bad files (a
missing column, non-numeric or empty cells, no rows) are reported with file and line and skipped; the other
files are imported. Write the episodes with :func:`motionsets.store.write_dataset` and
:func:`channel_specs`.
"""

from __future__ import annotations

import csv
import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator

from motionsets.channels import STANDARD_CHANNELS, TIME
from motionsets.conventions import SIM_CONVENTION
from motionsets.episode import Episode
from motionsets.real.errors import ImportProblem, RealDataImportError
from schemas import ChannelSpec, EpisodeMeta, unit_from_name

__all__ = ["CSVColumnMapping", "CSVImport", "channel_specs", "import_csv_files", "read_csv_episode"]

_TARGET_RE = re.compile(r"^(?P<channel>[a-z][a-z0-9_]*)(?:\[(?P<index>\d)\])?$")
_MAX_CELL_PROBLEMS = 10


class CSVColumnMapping(BaseModel):
    """How the columns of a CSV become channels."""

    model_config = ConfigDict(extra="forbid")

    columns: dict[str, str] = Field(
        min_length=1, description="channel (or 'channel[i]' for a vector component) -> CSV column header"
    )
    time_column: str | None = Field(
        default=None, description="column of time in seconds (else sampling_rate_hz)"
    )
    time_scale: float = Field(default=1.0, gt=0, description="multiplies the time column (e.g. 0.001 for ms)")
    sampling_rate_hz: float | None = Field(
        default=None, gt=0, description="used when there is no time column"
    )
    scale: dict[str, float] = Field(
        default_factory=dict, description="channel -> factor (value * scale + offset)"
    )
    offset: dict[str, float] = Field(default_factory=dict, description="channel -> added after scaling")
    delimiter: str = Field(default=",", min_length=1, max_length=1)
    skip_rows: int = Field(default=0, ge=0, description="lines before the header")
    angle_convention: str = Field(default=SIM_CONVENTION, description="convention the mapped angles follow")

    @model_validator(mode="after")
    def _check(self) -> CSVColumnMapping:
        problems = []
        if (self.time_column is None) == (self.sampling_rate_hz is None):
            problems.append("give exactly one of time_column and sampling_rate_hz")
        targets = {}
        for target in self.columns:
            m = _TARGET_RE.match(target)
            if not m:
                problems.append(f"columns: {target!r} is not a channel name or 'channel[i]'")
                continue
            targets.setdefault(m["channel"], set()).add(None if m["index"] is None else int(m["index"]))
        if TIME in targets:
            problems.append("columns: map time with time_column, not as a channel")
        for ch, idx in targets.items():
            if None in idx and len(idx) > 1:
                problems.append(f"columns: {ch!r} is mapped both whole and by component")
            if None not in idx and sorted(idx) != list(range(len(idx))):
                problems.append(f"columns: components of {ch!r} must be 0..n-1, got {sorted(idx)}")
        for key in list(self.scale) + list(self.offset):
            if key not in targets:
                problems.append(f"scale/offset: {key!r} is not a mapped channel")
        if problems:
            raise ValueError("\n".join(problems))
        return self

    def channel_layout(self) -> dict[str, list[tuple[int | None, str]]]:
        """channel -> [(component or None, column)], components in order."""
        out: dict[str, list[tuple[int | None, str]]] = {}
        for target, column in self.columns.items():
            m = _TARGET_RE.match(target)
            out.setdefault(m["channel"], []).append((None if m["index"] is None else int(m["index"]), column))
        return {k: sorted(v, key=lambda x: -1 if x[0] is None else x[0]) for k, v in out.items()}


def channel_specs(mapping: CSVColumnMapping) -> list[ChannelSpec]:
    """Channel descriptions for the mapped channels: the standard ones where the name is standard (with the
    mapping's angle convention), else a unit from the name's suffix (``"1"`` when it has none)."""
    out = [STANDARD_CHANNELS[TIME]]
    for ch, comps in mapping.channel_layout().items():
        shape = [] if comps[0][0] is None else [len(comps)]
        if ch in STANDARD_CHANNELS:
            std = STANDARD_CHANNELS[ch]
            upd = {"shape": shape}
            if std.unit == "deg":
                upd["convention"] = mapping.angle_convention
            out.append(std.model_copy(update=upd))
        else:
            out.append(
                ChannelSpec(
                    name=ch, unit=unit_from_name(ch) or "1", shape=shape, description="imported from CSV"
                )
            )
    return out


def read_csv_episode(
    path: str | Path,
    mapping: CSVColumnMapping,
    meta: EpisodeMeta,
    problems: list[ImportProblem] | None = None,
) -> Episode | None:
    """One CSV file as an Episode. Problems (file and line) go to ``problems`` and give None; without
    ``problems`` they raise :class:`RealDataImportError`."""
    found: list[ImportProblem] = []
    ep = _read(Path(path), mapping, meta, found)
    if found:
        if problems is None:
            raise RealDataImportError(found, f"read_csv_episode {Path(path).name}")
        problems.extend(found)
        return None
    return ep


def _read(
    path: Path, mapping: CSVColumnMapping, meta: EpisodeMeta, out: list[ImportProblem]
) -> Episode | None:
    try:
        with path.open(newline="", encoding="utf-8-sig") as fh:
            rows = list(csv.reader(fh, delimiter=mapping.delimiter))
    except (OSError, UnicodeDecodeError) as err:
        out.append(ImportProblem.at(path, f"cannot read: {err}"))
        return None
    header_line = mapping.skip_rows + 1
    if len(rows) < header_line:
        out.append(ImportProblem.at(path, "no header line", header_line))
        return None
    header = [c.strip() for c in rows[mapping.skip_rows]]
    wanted = list(mapping.columns.values()) + ([mapping.time_column] if mapping.time_column else [])
    missing = [c for c in wanted if c not in header]
    if missing:
        out.append(
            ImportProblem.at(path, f"missing column(s) {missing}; the header has {header}", header_line)
        )
        return None
    data = [
        (n, r) for n, r in enumerate(rows[header_line:], start=header_line + 1) if any(c.strip() for c in r)
    ]
    if not data:
        out.append(ImportProblem.at(path, "empty recording: no data rows after the header"))
        return None
    idx = {c: header.index(c) for c in wanted}
    values = {c: np.empty(len(data)) for c in wanted}
    n_bad = 0
    for k, (line, row) in enumerate(data):
        for c in wanted:
            i = idx[c]
            cell = row[i].strip() if i < len(row) else ""
            try:
                x = float(cell)
                if not np.isfinite(x):
                    raise ValueError
                values[c][k] = x
            except ValueError:
                n_bad += 1
                if n_bad <= _MAX_CELL_PROBLEMS:
                    what = "empty cell" if cell == "" else f"non-numeric value {cell!r}"
                    out.append(ImportProblem.at(path, f"column {c!r}: {what}", line))
    if n_bad > _MAX_CELL_PROBLEMS:
        out.append(ImportProblem.at(path, f"... {n_bad - _MAX_CELL_PROBLEMS} more bad cells"))
    if out:
        return None
    if mapping.time_column:
        t = values[mapping.time_column] * mapping.time_scale
        t = t - t[0]
        bad = np.nonzero(np.diff(t) <= 0)[0]
        if bad.size:
            out.append(
                ImportProblem.at(
                    path, f"time column {mapping.time_column!r} does not increase", data[int(bad[0]) + 1][0]
                )
            )
            return None
    else:
        t = np.arange(len(data)) / mapping.sampling_rate_hz
    channels: dict[str, np.ndarray] = {TIME: t}
    for ch, comps in mapping.channel_layout().items():
        cols = [values[col] for _, col in comps]
        arr = cols[0] if comps[0][0] is None else np.stack(cols, axis=1)
        channels[ch] = arr * mapping.scale.get(ch, 1.0) + mapping.offset.get(ch, 0.0)
    return Episode(meta=meta, channels=channels)


@dataclass
class CSVImport:
    episodes: list[Episode]
    problems: list[ImportProblem] = field(default_factory=list)


def import_csv_files(
    paths: Iterable[str | Path],
    mapping: CSVColumnMapping,
    *,
    task: str = "recording",
    subject: str | None = None,
    side: Literal["right", "left"] | None = None,
    source: Literal["real", "synthetic"] = "real",
) -> CSVImport:
    """Every file as one episode (id = the file's stem made safe, trial = its order); bad files reported and
    skipped."""
    episodes, problems = [], []
    for trial, p in enumerate(sorted(Path(x) for x in paths), start=1):
        eid = re.sub(r"[^A-Za-z0-9_.\-]", "_", p.stem) or f"trial{trial}"
        meta = EpisodeMeta(
            episode_id=eid,
            task=task,
            subject=subject,
            side=side,
            trial=trial,
            source=source,
            extra={"file": p.name},
        )
        ep = read_csv_episode(p, mapping, meta, problems)
        if ep is not None:
            episodes.append(ep)
    return CSVImport(episodes=episodes, problems=problems)
