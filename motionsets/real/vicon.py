"""Reader of Vicon Nexus "Trajectories" CSV exports (the format any Vicon lab can produce).

The layout (one section of a Nexus CSV export)::

    Trajectories                       line 1 (a section title; other sections, e.g. "Devices", are skipped)
    100                                line 2: the frame rate (Hz)
    ,,ADL001:RSHO1,,,ADL001:RSHO2,,,   line 3: marker names, ``Subject:Marker``, each over its X, Y, Z columns
    Frame,Sub Frame,X,Y,Z,X,Y,Z,...    line 4
    ,,mm,mm,mm,...                     line 5: units
    1,0,129.56,-277.53,354.29,...      one line per frame; a marker not seen in a frame has empty cells

What :func:`read_trajectories` does with it:

- positions are converted to metres (``mm``, ``cm`` and ``m`` are understood; anything else is an error);
- markers are keyed by their name without the subject prefix when the file holds one subject (the prefix is
  kept in :attr:`Trajectories.subject`), by the full ``Subject:Marker`` name otherwise;
- a gap (a run of frames where a marker has empty cells) of at most :data:`MAX_FILL_GAP_FRAMES` frames inside
  the trial is filled by a cubic spline through up to :data:`SPLINE_CONTEXT_FRAMES` valid frames on each side
  (linear when a side has a single valid frame). 10 frames is 0.1 s at 100 Hz: a reach of about 1 s changes
  direction slowly enough over 0.1 s for a cubic to bridge it to a fraction of a millimetre (tested on a smooth
  path); longer gaps, and gaps at the start or end of the trial (nothing to interpolate from on one side), stay
  NaN and are listed in :attr:`Trajectories.gaps` with their frames and file lines;
- a marker that a computation needs and that the file lacks (or never sees) raises
  :class:`MissingMarkersError` listing every such marker (:meth:`Trajectories.require`);
- every format problem of a file (bad header, a line with the wrong number of cells, a non-numeric cell, a
  jump in the frame numbers) is collected with its file and line into one :class:`ViconFormatError`.

:func:`read_trajectory_folder` reads every ``*.csv`` below a folder (symbolic links followed, each real
folder once); a bad file is reported and the others still import; a folder without any file is an error.
"""

from __future__ import annotations

import io
import os
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd
from scipy.interpolate import CubicSpline

from motionsets.real.errors import ImportProblem, RealDataImportError

__all__ = [
    "MAX_FILL_GAP_FRAMES",
    "SECTION_TITLE",
    "SPLINE_CONTEXT_FRAMES",
    "UNIT_TO_M",
    "Gap",
    "MissingMarkersError",
    "Trajectories",
    "TrajectoryFolder",
    "ViconFormatError",
    "find_csv_files",
    "read_trajectories",
    "read_trajectory_folder",
]

#: Longest gap (frames) filled by interpolation; 10 frames = 0.1 s at the 100 Hz of UE_ADL.
MAX_FILL_GAP_FRAMES = 10
#: Valid frames used on each side of a gap for its cubic spline.
SPLINE_CONTEXT_FRAMES = 10
SECTION_TITLE = "Trajectories"
#: Length units of a Nexus export -> metres.
UNIT_TO_M: dict[str, float] = {"mm": 1e-3, "cm": 1e-2, "m": 1.0}
#: Lines of a Trajectories section before its first frame (title, rate, names, axes, units).
_HEADER_LINES = 5
_MAX_CELL_PROBLEMS = 10


class ViconFormatError(RealDataImportError):
    """A file that is not a readable Trajectories export; ``problems`` name the file and line of each."""


class MissingMarkersError(RealDataImportError):
    """Markers that a computation needs are missing from a file (absent from its header, or never seen)."""

    def __init__(self, path: str | Path, purpose: str, absent: Iterable[str], empty: Iterable[str] = ()):
        self.path = Path(path)
        self.absent = sorted(absent)
        self.empty = sorted(empty)
        parts = []
        if self.absent:
            parts.append(f"marker(s) not in the file: {', '.join(self.absent)}")
        if self.empty:
            parts.append(f"marker(s) with no data in any frame: {', '.join(self.empty)}")
        super().__init__([ImportProblem.at(self.path, f"{purpose} needs {'; '.join(parts)}", 3)], purpose)


@dataclass(frozen=True)
class Gap:
    """A run of frames where one marker was not seen. Frames are the file's frame numbers (inclusive), lines
    its 1-based lines; ``filled`` says whether it was interpolated (see :data:`MAX_FILL_GAP_FRAMES`)."""

    marker: str
    first_frame: int
    last_frame: int
    first_line: int
    filled: bool

    @property
    def n_frames(self) -> int:
        return self.last_frame - self.first_frame + 1

    def __str__(self) -> str:
        what = "filled" if self.filled else "not filled"
        return (
            f"marker {self.marker}: gap of {self.n_frames} frame(s), frames {self.first_frame}-{self.last_frame} "
            f"(line {self.first_line}), {what}"
        )


@dataclass(frozen=True)
class Trajectories:
    """The markers of one Trajectories export, positions in metres in the laboratory frame.

    ``positions_m[name]`` has shape (T, 3), NaN where a gap was left unfilled; ``frames`` (T,) are the file's
    frame numbers and frame ``i`` is on line ``first_data_line + i``."""

    path: Path
    rate_hz: float
    frames: np.ndarray
    positions_m: dict[str, np.ndarray]
    subject: str | None
    unit: str
    first_data_line: int
    gaps: tuple[Gap, ...] = ()

    @property
    def n_frames(self) -> int:
        return len(self.frames)

    @property
    def markers(self) -> list[str]:
        return list(self.positions_m)

    def unfilled_gaps(self, markers: Iterable[str] | None = None) -> list[Gap]:
        """Gaps left as NaN, of ``markers`` (default: all)."""
        wanted = None if markers is None else set(markers)
        return [g for g in self.gaps if not g.filled and (wanted is None or g.marker in wanted)]

    def require(self, markers: Iterable[str], purpose: str) -> None:
        """Raise :class:`MissingMarkersError` listing every marker of ``markers`` that the file lacks or never
        sees; ``purpose`` says what needs them (it heads the message)."""
        markers = list(markers)
        absent = [m for m in markers if m not in self.positions_m]
        empty = [m for m in markers if m in self.positions_m and np.isnan(self.positions_m[m]).all()]
        if absent or empty:
            raise MissingMarkersError(self.path, purpose, absent, empty)

    def line_of(self, frame_index: int) -> int:
        """File line (1-based) of the frame at index ``frame_index``."""
        return self.first_data_line + int(frame_index)


# --- parsing ---------------------------------------------------------------------------------------------


def _cells(line: str) -> list[str]:
    return [c.strip() for c in line.rstrip("\r\n").split(",")]


def _find_section(lines: list[str]) -> int | None:
    for i, line in enumerate(lines):
        if _cells(line)[0] == SECTION_TITLE:
            return i
    return None


def _parse_header(path: Path, lines: list[str], start: int, out: list[ImportProblem]):
    """(rate_hz, names, unit_scale, unit) of the section starting at index ``start``, or None on problems."""
    n_before = len(out)
    if len(lines) < start + _HEADER_LINES:
        out.append(
            ImportProblem.at(path, "header ends early: expected title, rate, names, axes and units", 1)
        )
        return None
    line_no = start + 1  # 1-based line of the title
    rate_cell = _cells(lines[start + 1])[0]
    try:
        rate_hz = float(rate_cell)
        if not np.isfinite(rate_hz) or rate_hz <= 0:
            raise ValueError
    except ValueError:
        out.append(ImportProblem.at(path, f"frame rate is not a positive number: {rate_cell!r}", line_no + 1))
        rate_hz = float("nan")
    name_cells = _cells(lines[start + 2])
    axis_cells = _cells(lines[start + 3])
    unit_cells = _cells(lines[start + 4])
    if axis_cells[:2] != ["Frame", "Sub Frame"]:
        out.append(
            ImportProblem.at(
                path, f"expected 'Frame,Sub Frame' to open the axes line, got {axis_cells[:2]}", line_no + 3
            )
        )
    while name_cells and name_cells[-1] == "":
        name_cells.pop()
    names: list[str] = []
    for col in range(2, len(name_cells)):
        cell = name_cells[col]
        if (col - 2) % 3 == 0:
            if not cell:
                out.append(ImportProblem.at(path, f"column {col + 1}: marker name missing", line_no + 2))
            names.append(cell)
        elif cell:
            out.append(
                ImportProblem.at(
                    path, f"column {col + 1}: {cell!r} is not at the X column of a marker", line_no + 2
                )
            )
    if not names:
        out.append(ImportProblem.at(path, "no marker names", line_no + 2))
    dupes = sorted({n for n in names if n and names.count(n) > 1})
    if dupes:
        out.append(ImportProblem.at(path, f"marker name(s) repeated: {', '.join(dupes)}", line_no + 2))
    for k, name in enumerate(names):
        axes = axis_cells[2 + 3 * k : 5 + 3 * k]
        if axes != ["X", "Y", "Z"]:
            out.append(ImportProblem.at(path, f"marker {name}: axes {axes}, expected X, Y, Z", line_no + 3))
    units = set(unit_cells[2 : 2 + 3 * len(names)])
    unit = units.pop() if len(units) == 1 else ""
    if unit not in UNIT_TO_M:
        known = ", ".join(UNIT_TO_M)
        out.append(
            ImportProblem.at(
                path, f"units {sorted(set(unit_cells[2:]) - {''})}: expected one of {known}", line_no + 4
            )
        )
    if len(out) > n_before:
        return None
    return rate_hz, names, UNIT_TO_M[unit], unit


def _bad_cells(path: Path, rows: list[str], first_line: int, n_cols: int, out: list[ImportProblem]) -> None:
    """Slow path, run only when the fast parser failed: name the line and column of each non-numeric cell."""
    n_bad = 0
    for k, row in enumerate(rows):
        for col, cell in enumerate(_cells(row)[:n_cols]):
            if not cell:
                continue
            try:
                float(cell)
            except ValueError:
                n_bad += 1
                if n_bad <= _MAX_CELL_PROBLEMS:
                    out.append(
                        ImportProblem.at(
                            path, f"column {col + 1}: non-numeric value {cell!r}", first_line + k
                        )
                    )
    if n_bad > _MAX_CELL_PROBLEMS:
        out.append(ImportProblem.at(path, f"... {n_bad - _MAX_CELL_PROBLEMS} more non-numeric cells"))
    if n_bad == 0:
        out.append(ImportProblem.at(path, "data lines could not be parsed as numbers", first_line))


def _nan_runs(missing: np.ndarray) -> list[tuple[int, int]]:
    """(start, stop) index pairs (stop exclusive) of the runs of True in a 1-D boolean array."""
    d = np.diff(np.concatenate([[0], missing.astype(np.int8), [0]]))
    return list(zip(np.flatnonzero(d == 1).tolist(), np.flatnonzero(d == -1).tolist(), strict=True))


def _fill(xyz: np.ndarray, start: int, stop: int) -> None:
    """Interpolate ``xyz[start:stop]`` in place from up to SPLINE_CONTEXT_FRAMES valid frames on each side."""
    n = len(xyz)
    lo = np.arange(max(0, start - SPLINE_CONTEXT_FRAMES), start)
    hi = np.arange(stop, min(n, stop + SPLINE_CONTEXT_FRAMES))
    idx = np.concatenate([lo, hi])
    idx = idx[~np.isnan(xyz[idx]).any(axis=1)]
    gap = np.arange(start, stop)
    if (idx < start).sum() >= 2 and (idx >= stop).sum() >= 2:
        xyz[gap] = CubicSpline(idx, xyz[idx], axis=0)(gap)
    else:  # a single valid frame on a side: a cubic would swing; a straight line does not
        for a in range(3):
            xyz[gap, a] = np.interp(gap, idx, xyz[idx, a])


def _fill_gaps(
    positions: dict[str, np.ndarray], frames: np.ndarray, first_line: int, max_fill: int
) -> list[Gap]:
    gaps = []
    for name, xyz in positions.items():
        missing = np.isnan(xyz).any(axis=1)
        if not missing.any() or missing.all():
            continue  # no gap, or a marker never seen: that is reported by require(), not as a gap
        xyz[missing] = np.nan  # a frame with one empty coordinate is a gap of the whole marker
        for start, stop in _nan_runs(missing):
            inside = start > 0 and stop < len(xyz)
            filled = inside and stop - start <= max_fill
            if filled:
                _fill(xyz, start, stop)
            gaps.append(
                Gap(
                    marker=name,
                    first_frame=int(frames[start]),
                    last_frame=int(frames[stop - 1]),
                    first_line=first_line + start,
                    filled=filled,
                )
            )
    return gaps


def read_trajectories(path: str | Path, max_fill_gap_frames: int = MAX_FILL_GAP_FRAMES) -> Trajectories:
    """Read one Nexus Trajectories export (see the module doc); :class:`ViconFormatError` lists every problem."""
    path = Path(path)
    out: list[ImportProblem] = []
    try:
        text = path.read_bytes().decode("utf-8-sig")  # Nexus writes a byte-order mark
    except (OSError, UnicodeDecodeError) as err:
        raise ViconFormatError([ImportProblem.at(path, f"cannot read: {err}")], f"read {path.name}") from None
    lines = text.splitlines()
    start = _find_section(lines)
    if start is None:
        raise ViconFormatError(
            [
                ImportProblem.at(
                    path, f"no '{SECTION_TITLE}' section: not a Vicon Nexus trajectories export", 1
                )
            ],
            f"read {path.name}",
        )
    header = _parse_header(path, lines, start, out)
    if header is None:
        raise ViconFormatError(out, f"read {path.name}")
    rate_hz, names, scale, unit = header
    first_line = start + _HEADER_LINES + 1
    rows = lines[start + _HEADER_LINES :]
    # the section ends at the first blank line (a later section, e.g. another export, may follow)
    end = next((k for k, r in enumerate(rows) if not r.strip(",\r\n \t")), len(rows))
    rows = rows[:end]
    n_cols = 2 + 3 * len(names)
    if not rows:
        raise ViconFormatError(
            [ImportProblem.at(path, "no frames after the header", first_line)], f"read {path.name}"
        )
    for k, row in enumerate(rows):
        n = row.count(",") + 1
        if n not in (n_cols, n_cols + 1):  # Nexus ends every line with a comma; accept both
            out.append(ImportProblem.at(path, f"{n} cells, the header has {n_cols}", first_line + k))
            if len(out) >= _MAX_CELL_PROBLEMS:
                break
    if out:
        raise ViconFormatError(out, f"read {path.name}")
    try:
        # the C parser reads empty cells as NaN; it is ~50x faster than a Python loop over the cells
        values = pd.read_csv(
            io.StringIO("\n".join(rows)), header=None, usecols=range(n_cols), dtype=np.float64, engine="c"
        ).to_numpy()
    except ValueError:
        _bad_cells(path, rows, first_line, n_cols, out)
        raise ViconFormatError(out, f"read {path.name}") from None
    frame_col = values[:, 0]
    bad_frame = np.flatnonzero(np.isnan(frame_col) | (frame_col != np.round(frame_col)))
    if len(bad_frame):
        out.append(
            ImportProblem.at(path, "frame number missing or not an integer", first_line + int(bad_frame[0]))
        )
    else:
        jumps = np.flatnonzero(np.diff(frame_col) != 1)
        for j in jumps[:_MAX_CELL_PROBLEMS]:
            out.append(
                ImportProblem.at(
                    path,
                    f"frame numbers jump from {int(frame_col[j])} to {int(frame_col[j + 1])}",
                    first_line + int(j) + 1,
                )
            )
    if out:
        raise ViconFormatError(out, f"read {path.name}")
    frames = frame_col.astype(np.int64)
    subjects = {n.split(":", 1)[0] for n in names if ":" in n}
    single = len(subjects) == 1 and all(":" in n for n in names)
    subject = subjects.pop() if single else None
    positions = {
        (n.split(":", 1)[1] if single else n): values[:, 2 + 3 * k : 5 + 3 * k] * scale
        for k, n in enumerate(names)
    }
    gaps = _fill_gaps(positions, frames, first_line, max_fill_gap_frames)
    return Trajectories(
        path=path,
        rate_hz=rate_hz,
        frames=frames,
        positions_m=positions,
        subject=subject,
        unit=unit,
        first_data_line=first_line,
        gaps=tuple(gaps),
    )


# --- folders ---------------------------------------------------------------------------------------------


def find_csv_files(root: str | Path) -> list[Path]:
    """Every ``*.csv`` file below ``root``, sorted; symbolic links to folders and files are followed, and each
    real folder is walked once (a link cycle cannot loop)."""
    root = Path(root)
    seen: set[str] = set()
    found: list[Path] = []
    for dirpath, dirnames, filenames in os.walk(root, followlinks=True):
        real = os.path.realpath(dirpath)
        if real in seen:
            dirnames[:] = []
            continue
        seen.add(real)
        dirnames.sort()
        for f in filenames:
            p = Path(dirpath) / f
            if f.lower().endswith(".csv") and p.is_file():
                found.append(p)
    return sorted(found)


@dataclass
class TrajectoryFolder:
    """Result of :func:`read_trajectory_folder`: the files read (by path) and the problems of the others."""

    root: Path
    trials: dict[Path, Trajectories]
    problems: list[ImportProblem] = field(default_factory=list)
    files_seen: int = 0


def read_trajectory_folder(
    root: str | Path, max_fill_gap_frames: int = MAX_FILL_GAP_FRAMES
) -> TrajectoryFolder:
    """Read every Trajectories export below ``root``; bad files go to ``problems``, the rest is read.

    Raises :class:`RealDataImportError` when ``root`` is not a folder or holds no ``*.csv`` file at all
    (an empty import is a mistake, not a success)."""
    root = Path(root)
    if not root.is_dir():
        raise RealDataImportError([ImportProblem.at(root, "not a folder")], "read_trajectory_folder")
    files = find_csv_files(root)
    if not files:
        raise RealDataImportError(
            [ImportProblem.at(root, "no *.csv trajectory files in this folder or below it")],
            "read_trajectory_folder",
        )
    result = TrajectoryFolder(root=root, trials={}, files_seen=len(files))
    for p in files:
        try:
            result.trials[p] = read_trajectories(p, max_fill_gap_frames)
        except RealDataImportError as err:
            result.problems.extend(err.problems)
    return result
