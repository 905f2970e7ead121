"""The Vicon Nexus Trajectories reader: files written here (known values, gaps, bad input) and the real
UE_ADL marker recordings when present."""

from __future__ import annotations

import os
import time
from pathlib import Path

import numpy as np
import pytest
from markers_files import real_markers_dir, write_vicon_csv

from motionsets.real import RealDataImportError
from motionsets.real.vicon import (
    MAX_FILL_GAP_FRAMES,
    MissingMarkersError,
    ViconFormatError,
    find_csv_files,
    read_trajectories,
    read_trajectory_folder,
)


def _smooth(n: int, phase: float = 0.0) -> np.ndarray:
    """A smooth path (m) a cubic spline interpolates closely: a slow reach-like curve."""
    t = np.arange(n) / 100.0
    return np.stack([0.2 + 0.1 * np.sin(2 * t + phase), -0.3 + 0.05 * t, 0.35 + 0.02 * np.cos(3 * t)], axis=1)


def test_header_units_names_and_values(tmp_path: Path):
    truth = {"RSHO1": _smooth(40), "RFTP": _smooth(40, 1.0)}
    path = write_vicon_csv(tmp_path / "a.csv", truth, subject="XYZ901", first_frame=17)
    tr = read_trajectories(path)
    assert tr.rate_hz == 100.0 and tr.unit == "mm" and tr.subject == "XYZ901"
    assert tr.markers == ["RSHO1", "RFTP"]  # subject prefix dropped, order kept
    assert tr.n_frames == 40 and tr.frames[0] == 17 and tr.frames[-1] == 56
    assert tr.first_data_line == 6 and tr.line_of(3) == 9
    np.testing.assert_allclose(tr.positions_m["RFTP"], truth["RFTP"], atol=1e-9)  # mm -> m
    assert tr.gaps == ()


def test_other_units_are_converted_to_metres(tmp_path: Path):
    truth = {"M1": _smooth(12)}
    tr = read_trajectories(write_vicon_csv(tmp_path / "cm.csv", truth, unit="cm"))
    np.testing.assert_allclose(tr.positions_m["M1"], truth["M1"], atol=1e-9)


def test_two_subjects_keep_full_names(tmp_path: Path):
    path = write_vicon_csv(tmp_path / "a.csv", {"M1": _smooth(10)}, subject="S1")
    text = path.read_text(encoding="utf-8-sig").replace("S1:M1,,", "S1:M1,,,S2:M2,,", 1)
    lines = text.splitlines()
    lines[3] += "X,Y,Z,"
    lines[4] += "mm,mm,mm,"
    lines[5:] = [row + "1.0,2.0,3.0," for row in lines[5:]]
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    tr = read_trajectories(path)
    assert tr.subject is None and tr.markers == ["S1:M1", "S2:M2"]
    np.testing.assert_allclose(tr.positions_m["S2:M2"][0], [0.001, 0.002, 0.003])


def test_short_gap_is_filled_by_a_spline_and_reported(tmp_path: Path):
    truth = _smooth(80)
    holed = truth.copy()
    holed[30 : 30 + MAX_FILL_GAP_FRAMES] = np.nan  # exactly the limit
    tr = read_trajectories(write_vicon_csv(tmp_path / "g.csv", {"M1": holed}))
    np.testing.assert_allclose(tr.positions_m["M1"], truth, atol=2e-5)  # 0.02 mm on a 0.1 s gap
    (gap,) = tr.gaps
    assert gap.filled and gap.marker == "M1"
    assert (gap.first_frame, gap.last_frame, gap.n_frames) == (
        31,
        30 + MAX_FILL_GAP_FRAMES,
        MAX_FILL_GAP_FRAMES,
    )
    assert gap.first_line == 6 + 30
    assert tr.unfilled_gaps() == []


def test_long_and_edge_gaps_stay_nan_and_are_reported(tmp_path: Path):
    holed = _smooth(80)
    holed[20 : 21 + MAX_FILL_GAP_FRAMES] = np.nan  # one frame over the limit
    holed[:2] = np.nan  # at the start: nothing to interpolate from on one side
    tr = read_trajectories(write_vicon_csv(tmp_path / "g.csv", {"M1": holed}))
    assert np.isnan(tr.positions_m["M1"][20 : 21 + MAX_FILL_GAP_FRAMES]).all()
    assert np.isnan(tr.positions_m["M1"][:2]).all()
    gaps = tr.unfilled_gaps(["M1"])
    assert [(g.first_frame, g.n_frames) for g in gaps] == [(1, 2), (21, MAX_FILL_GAP_FRAMES + 1)]
    assert "not filled" in str(gaps[1]) and "line 26" in str(gaps[1])


def test_a_missing_marker_error_lists_every_missing_one(tmp_path: Path):
    empty = np.full((10, 3), np.nan)
    tr = read_trajectories(write_vicon_csv(tmp_path / "m.csv", {"RSHO1": _smooth(10), "RUAR1": empty}))
    with pytest.raises(MissingMarkersError) as err:
        tr.require(["RSHO1", "RSHO2", "RUAR1", "RFTP"], "the elbow angle")
    e = err.value
    assert e.absent == ["RFTP", "RSHO2"] and e.empty == ["RUAR1"]
    msg = str(e)
    assert "m.csv" in msg and "the elbow angle" in msg and "RSHO2" in msg and "RUAR1" in msg
    tr.require(["RSHO1"], "anything")  # present: no error


def _set_cell(lines: list[str], index: int, column: int, value: str) -> None:
    cells = lines[index].split(",")
    cells[column] = value
    lines[index] = ",".join(cells)


@pytest.mark.parametrize(
    ("edit", "line", "words"),
    [
        (lambda ls: _set_cell(ls, 7, 3, "abc"), 8, "column 4: non-numeric value 'abc'"),
        (lambda ls: ls.__setitem__(8, ",".join(ls[8].split(",")[:5])), 9, "5 cells, the header has 8"),
        (lambda ls: _set_cell(ls, 9, 0, "99"), 10, "frame numbers jump from 4 to 99"),
        (lambda ls: ls.__setitem__(1, "fast"), 2, "frame rate"),
        (lambda ls: ls.__setitem__(4, ls[4].replace("mm", "inch")), 5, "units"),
    ],
    ids=["non-numeric cell", "short line", "frame jump", "bad rate", "unknown unit"],
)
def test_bad_files_name_file_and_line(tmp_path: Path, edit, line, words):
    path = write_vicon_csv(tmp_path / "bad.csv", {"M1": _smooth(10), "M2": _smooth(10, 2.0)})
    lines = path.read_text(encoding="utf-8-sig").splitlines()
    edit(lines)
    path.write_text("\n".join(lines) + "\n", encoding="utf-8")
    with pytest.raises(ViconFormatError) as err:
        read_trajectories(path)
    (problem, *_) = err.value.problems
    assert problem.file == str(path) and problem.line == line and words in problem.message


def test_not_a_trajectories_file(tmp_path: Path):
    (tmp_path / "x.csv").write_text("Devices\n1000\n", encoding="utf-8")
    with pytest.raises(ViconFormatError, match="no 'Trajectories' section"):
        read_trajectories(tmp_path / "x.csv")


def test_folder_reads_the_good_files_reports_the_bad_and_follows_links(tmp_path: Path):
    data = tmp_path / "data"
    write_vicon_csv(data / "S1" / "a.csv", {"M1": _smooth(10)})
    (data / "S1" / "bad.csv").write_text("Trajectories\n100\n", encoding="utf-8")
    write_vicon_csv(tmp_path / "elsewhere" / "S2" / "b.csv", {"M1": _smooth(10)})
    os.symlink(tmp_path / "elsewhere" / "S2", data / "S2")  # a subject folder that is a link
    os.symlink(data, data / "S1" / "loop")  # a link back up: walked once, no endless loop
    result = read_trajectory_folder(data)
    assert result.files_seen == 3
    assert sorted(p.name for p in result.trials) == ["a.csv", "b.csv"]
    (problem,) = result.problems
    assert problem.file.endswith("bad.csv") and "header ends early" in problem.message


def test_a_folder_without_files_is_an_error(tmp_path: Path):
    (tmp_path / "empty" / "S1").mkdir(parents=True)
    with pytest.raises(RealDataImportError, match="no \\*.csv"):
        read_trajectory_folder(tmp_path / "empty")
    assert find_csv_files(tmp_path / "empty") == []


REAL = real_markers_dir()


@pytest.mark.skipif(
    REAL is None, reason="real UE_ADL marker recordings not found (MOTIONSETS_UE_ADL_MARKERS_DIR)"
)
def test_the_real_recordings_all_read_fast():
    t0 = time.perf_counter()
    result = read_trajectory_folder(REAL)
    seconds = time.perf_counter() - t0
    assert result.problems == []
    assert len(result.trials) == result.files_seen == 132
    assert seconds < 10.0, f"132 files took {seconds:.1f} s"
    tr = next(t for p, t in result.trials.items() if p.name == "ADL001FR1.csv")
    assert tr.rate_hz == 100.0 and tr.subject == "ADL001" and tr.unit == "mm"
    # first frame of the file, first marker: 129.567566 mm
    assert tr.positions_m["RSHO1"][0, 0] == pytest.approx(0.129567566)
    # the anatomical markers are in the static trials only
    static = next(t for p, t in result.trials.items() if p.name == "ADL001_static.csv")
    assert not np.isnan(static.positions_m["RLEP"]).any()
    assert np.isnan(tr.positions_m["RLEP"]).all()
