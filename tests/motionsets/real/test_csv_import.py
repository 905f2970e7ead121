"""Generic CSV importer: mapping, scaling, vector channels, bad files reported with file and line."""

from __future__ import annotations

import numpy as np
import pytest
from pydantic import ValidationError

import motionsets
from motionsets.provenance import make_provenance
from motionsets.real import RealDataImportError
from motionsets.real.csv_import import CSVColumnMapping, channel_specs, import_csv_files, read_csv_episode
from schemas import EpisodeMeta

MAPPING = CSVColumnMapping(
    columns={
        "elbow_flexion_deg": "Elbow (rad)",
        "shoulder_flexion_deg": "Sh Flex",
        "fingertip_pos_m[0]": "tip x",
        "fingertip_pos_m[1]": "tip y",
        "fingertip_pos_m[2]": "tip z",
    },
    time_column="t_ms",
    time_scale=0.001,
    scale={"elbow_flexion_deg": 180 / np.pi},
    offset={"shoulder_flexion_deg": 90.0},
)
HEADER = "t_ms,Sh Flex,Elbow (rad),tip x,tip y,tip z,ignored"


def write(path, rows, header=HEADER):
    path.write_text(header + "\n" + "\n".join(rows) + "\n")
    return path


def good_rows(n=5):
    return [f"{10 * i},{-90 + i},{np.pi / 2},0.1,{0.01 * i},-0.3,x" for i in range(n)]


def test_mapped_columns_become_scaled_channels(tmp_path):
    p = write(tmp_path / "P01_trial.csv", good_rows())
    meta = EpisodeMeta(episode_id="a", task="reach", source="real")
    ep = read_csv_episode(p, MAPPING, meta)
    np.testing.assert_allclose(ep["time_s"], [0, 0.01, 0.02, 0.03, 0.04])
    np.testing.assert_allclose(ep["elbow_flexion_deg"], 90.0)
    np.testing.assert_allclose(ep["shoulder_flexion_deg"], [0, 1, 2, 3, 4])
    assert ep["fingertip_pos_m"].shape == (5, 3)
    np.testing.assert_allclose(ep["fingertip_pos_m"][:, 1], [0, 0.01, 0.02, 0.03, 0.04])


def test_imported_files_can_be_published(tmp_path):
    for k in range(2):
        write(tmp_path / f"rec{k}.csv", good_rows(4 + k))
    result = import_csv_files(
        sorted(tmp_path.glob("*.csv")), MAPPING, task="reach", subject="P01", side="right"
    )
    assert result.problems == [] and [e.meta.trial for e in result.episodes] == [1, 2]
    specs = channel_specs(MAPPING)
    assert [s.name for s in specs] == [
        "time_s",
        "elbow_flexion_deg",
        "shoulder_flexion_deg",
        "fingertip_pos_m",
    ]
    assert specs[3].shape == [3] and specs[1].convention == "motionsets-arm-v1"
    path = motionsets.write_dataset(
        "my-recordings",
        "1.0.0",
        result.episodes,
        specs,
        make_provenance("test"),
        root=tmp_path / "data",
    )
    assert len(motionsets.load(path).filter(subject="P01")) == 2


def test_bad_files_name_file_and_line_and_the_rest_is_imported(tmp_path):
    write(tmp_path / "a_good.csv", good_rows())
    write(
        tmp_path / "b_missing.csv",
        [r.replace(",x", "") for r in good_rows()],
        header=HEADER.replace(",tip z", ""),
    )
    rows = good_rows()
    rows[2] = rows[2].replace(str(np.pi / 2), "abc")
    write(tmp_path / "c_text.csv", rows)
    write(tmp_path / "d_empty.csv", [])
    result = import_csv_files(sorted(tmp_path.glob("*.csv")), MAPPING)
    assert [e.meta.episode_id for e in result.episodes] == ["a_good"]
    msgs = [str(p) for p in result.problems]
    assert any("b_missing.csv:1: missing column(s) ['tip z']" in m for m in msgs)
    assert any("c_text.csv:4: column 'Elbow (rad)': non-numeric value 'abc'" in m for m in msgs)
    assert any("d_empty.csv: empty recording" in m for m in msgs)
    with pytest.raises(RealDataImportError, match="c_text.csv:4"):
        read_csv_episode(
            tmp_path / "c_text.csv", MAPPING, EpisodeMeta(episode_id="c", task="t", source="real")
        )


def test_mapping_errors_are_listed_together():
    with pytest.raises(ValidationError) as err:
        CSVColumnMapping(columns={"Bad Name": "x", "pos_m[1]": "y"}, scale={"nope": 2.0})
    text = str(err.value)
    assert "exactly one of time_column and sampling_rate_hz" in text
    assert "'Bad Name' is not a channel name" in text
    assert "components of 'pos_m' must be 0..n-1" in text
    assert "'nope' is not a mapped channel" in text
