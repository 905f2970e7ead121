"""Trial files: finding them under the database folder and reading one ``<subject><task><side><trial>angles.csv``
into an :class:`~motionsets.episode.Episode` (angles kept in ``ue-adl-v1``)."""

from __future__ import annotations

import csv
import os
import re
from collections.abc import Mapping
from pathlib import Path

import numpy as np

from motionsets.channels import TIME
from motionsets.episode import Episode
from motionsets.real.errors import ImportProblem, RealDataImportError
from motionsets.real.ue_adl.layout import (
    ANGLE_COLUMNS,
    EXTRA_COLUMNS,
    FS_HZ,
    SIDES,
    SUBJECT_TABLE,
    TASKS,
    TRIAL_FILE_RE,
)
from motionsets.real.ue_adl.subjects import SubjectInfo
from schemas import EpisodeMeta

#: Bad cells reported one by one per file; the rest are counted in one more problem.
_MAX_CELL_PROBLEMS = 10


def trial_files(real_dir: Path) -> list[Path]:
    """Every ``*.csv`` file under ``real_dir`` at any depth, sorted.

    Symbolic links are followed, to folders and to files: a database assembled from links to the subject
    folders is the same database. A link to a folder the walk is already inside (a loop) is not followed."""
    found: list[Path] = []
    # the real folders on the way down to each folder still to walk: entering one of them again would loop
    on_the_way: dict[str, set[str]] = {str(real_dir): {os.path.realpath(real_dir)}}
    for folder, subfolders, names in os.walk(real_dir, followlinks=True):
        above = on_the_way.pop(folder)
        kept = []
        for name in subfolders:
            real = os.path.realpath(os.path.join(folder, name))
            if real not in above:
                kept.append(name)
                on_the_way[os.path.join(folder, name)] = above | {real}
        subfolders[:] = kept  # os.walk descends into what is left here
        found += [Path(folder, n) for n in names if n.endswith(".csv") and Path(folder, n).is_file()]
    return sorted(found)


def read_trial(
    path: str | Path, subjects: Mapping[str, SubjectInfo], problems: list[ImportProblem] | None = None
) -> Episode | None:
    """One trial file as an :class:`Episode` (angles in ``ue-adl-v1``). Problems (with file and line) go to
    ``problems`` and the file gives None; without ``problems`` they raise :class:`RealDataImportError`."""
    collect: list[ImportProblem] = []
    path = Path(path)
    ep = _read_trial(path, subjects, collect)
    if collect:
        if problems is None:
            raise RealDataImportError(collect, f"read_trial {path.name}")
        problems.extend(collect)
        return None
    return ep


def _norm(col: str) -> str:
    """A column name compared case- and spacing-insensitively."""
    return re.sub(r"\s+", " ", col.strip().lower())


def _read_trial(path: Path, subjects: Mapping[str, SubjectInfo], out: list[ImportProblem]) -> Episode | None:
    m = TRIAL_FILE_RE.match(path.name)
    if not m:
        out.append(ImportProblem.at(path, "file name is not <subject><F|A|D|C><L|R><trial>angles.csv"))
        return None
    sid = m["subject"]
    if sid not in subjects:
        out.append(
            ImportProblem.at(path, f"subject {sid} is not in {SUBJECT_TABLE} (or has no measurements)")
        )
    try:
        with path.open(newline="", encoding="utf-8-sig") as fh:
            rows = list(csv.reader(fh))
    except (OSError, UnicodeDecodeError) as err:
        out.append(ImportProblem.at(path, f"cannot read: {err}"))
        return None
    if not rows or not any(c.strip() for c in rows[0]):
        out.append(ImportProblem.at(path, "empty file (no header)", 1))
        return None
    header = [_norm(c) for c in rows[0]]
    col_idx: dict[str, int] = {}
    missing = []
    for col, channel in {**ANGLE_COLUMNS, **EXTRA_COLUMNS}.items():
        if _norm(col) in header:
            col_idx[channel] = header.index(_norm(col))
        else:
            missing.append(col)
    if missing:
        out.append(ImportProblem.at(path, f"missing column(s) {missing}; the header has {rows[0]}", 1))
        return None
    data = [(n, r) for n, r in enumerate(rows[1:], start=2) if any(c.strip() for c in r)]
    if not data:
        out.append(ImportProblem.at(path, "empty trial: no data rows after the header"))
        return None
    values = _cell_values(path, rows[0], data, col_idx, out)
    if out:
        return None
    channels = {TIME: np.arange(len(data)) / FS_HZ}
    for j, channel in enumerate(col_idx):
        channels[channel] = values[:, j].copy()
    meta = EpisodeMeta(
        episode_id=f"{sid}_{m['task']}{m['side']}{int(m['trial'])}",
        task=TASKS[m["task"]],
        subject=sid,
        side=SIDES[m["side"]],
        trial=int(m["trial"]),
        source="real",
        extra={"file": f"{path.parent.name}/{path.name}", "task_code": m["task"]},
    )
    return Episode(meta=meta, channels=channels)


def _cell_values(
    path: Path,
    header: list[str],
    data: list[tuple[int, list[str]]],
    col_idx: dict[str, int],
    out: list[ImportProblem],
) -> np.ndarray:
    """The (rows, channels) values of the wanted columns; an empty or non-numeric cell is a problem (NaN)."""
    values = np.full((len(data), len(col_idx)), np.nan)
    n_bad = 0
    for k, (line, row) in enumerate(data):
        for j, (channel, i) in enumerate(col_idx.items()):
            cell = row[i].strip() if i < len(row) else ""
            try:
                x = float(cell)
                if not np.isfinite(x):
                    raise ValueError
                values[k, j] = x
            except ValueError:
                n_bad += 1
                if n_bad <= _MAX_CELL_PROBLEMS:
                    what = "empty cell" if cell == "" else f"non-numeric value {cell!r}"
                    col = header[i] if i < len(header) else channel
                    out.append(ImportProblem.at(path, f"column {col!r}: {what}", line))
    if n_bad > _MAX_CELL_PROBLEMS:
        out.append(ImportProblem.at(path, f"... {n_bad - _MAX_CELL_PROBLEMS} more bad cells"))
    return values
