"""The store: round trip, identical bytes on rebuild, immutable versions, atomic writes, bad input.

Each bad-input test shows the clear error AND that nothing on disk changed (a snapshot of every file's bytes
and mtime under the data root before and after).
"""

from __future__ import annotations

import hashlib
import json
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import h5py
import numpy as np
import pytest

import motionsets
from motionsets.channels import SYNTHETIC_CHANNELS, specs
from motionsets.paths import data_root
from motionsets.store import (
    ChecksumError,
    DatasetExistsError,
    DatasetNotFoundError,
    DatasetValidationError,
    read_manifest,
    write_dataset,
)
from schemas import ArtifactValidationError, ChannelSpec, SchemaVersionError


def snapshot(root: Path) -> dict[str, tuple[str, int]]:
    """Every file (and folder) under ``root``: sha256 and mtime_ns."""
    out = {}
    if not root.exists():
        return out
    for p in sorted(root.rglob("*")):
        rel = p.relative_to(root).as_posix()
        if p.is_dir():
            out[rel + "/"] = ("dir", 0)
        else:
            out[rel] = (hashlib.sha256(p.read_bytes()).hexdigest(), p.stat().st_mtime_ns)
    return out


def test_round_trip_keeps_arrays_metadata_units(make_dataset, tiny_episodes):
    folder = make_dataset()
    assert folder == data_root() / "tiny" / "1.0.0"
    assert sorted(p.name for p in folder.iterdir()) == ["data.h5", "manifest.json"]
    ds = motionsets.load("tiny")
    originals = tiny_episodes()
    assert [e.meta.episode_id for e in ds.episodes] == [e.meta.episode_id for e in originals]
    for got, want in zip(ds.episodes, originals, strict=True):
        assert got.meta.target_id == want.meta.target_id and got.meta.n_frames == want.n_frames
        for name, arr in want.channels.items():
            np.testing.assert_array_equal(got.channels[name], arr)
    assert ds.channels["action"].dtype == "float32"
    assert ds.episodes[0]["action"].dtype == np.float32
    assert ds.manifest.counts.n_frames == sum(e.n_frames for e in originals)
    with h5py.File(folder / "data.h5", "r") as f:
        d = f["episodes/ep000/elbow_flexion_deg"]
        assert d.attrs["unit"] == "deg" and d.attrs["convention"] == "motionsets-arm-v1"
        assert d.compression == "gzip" and d.chunks is not None
        assert json.loads(f["episodes/ep000"].attrs["meta"])["task"] == "circle8"


def test_manifest_records_provenance_variation_and_checksums(make_dataset):
    folder = make_dataset(splits={"train": ["ep000", "ep001"], "test": ["ep002"]})
    m = read_manifest(folder)
    assert m.provenance.command == "python -m tests.make_tiny" and m.provenance.seeds == [0]
    assert m.variation == {"desk_height_m": 0.9, "layout": "circle8"}
    assert m.splits == {"train": ["ep000", "ep001"], "test": ["ep002"]}
    assert m.created_utc == m.provenance.created_utc
    entry = m.files["data.h5"]
    data = (folder / "data.h5").read_bytes()
    assert entry.size == len(data) and entry.sha256 == hashlib.sha256(data).hexdigest()


def test_same_inputs_give_identical_bytes(make_dataset, tmp_path):
    a = make_dataset(root=tmp_path / "a")
    b = make_dataset(root=tmp_path / "b")
    files_a = {p.relative_to(a): p.read_bytes() for p in a.rglob("*") if p.is_file()}
    files_b = {p.relative_to(b): p.read_bytes() for p in b.rglob("*") if p.is_file()}
    assert files_a.keys() == files_b.keys()
    for rel, content in files_a.items():
        assert content == files_b[rel], f"{rel} differs between two builds of the same inputs"


def test_other_seed_gives_other_bytes(make_dataset, tiny_episodes, tmp_path):
    a = make_dataset(root=tmp_path / "a")
    b = make_dataset(root=tmp_path / "b", episodes=tiny_episodes(seed=1))
    assert (a / "data.h5").read_bytes() != (b / "data.h5").read_bytes()


def test_existing_version_is_refused_and_untouched(make_dataset):
    make_dataset()
    before = snapshot(data_root())
    with pytest.raises(DatasetExistsError, match="tiny@1.0.0 is published and immutable"):
        make_dataset(description="something else")
    assert snapshot(data_root()) == before
    make_dataset(version="1.0.1")  # a new version is fine
    assert [d.version for d in motionsets.list_datasets() if not d.shipped] == ["1.0.0", "1.0.1"]


def test_missing_channel_is_refused_and_nothing_written(make_dataset, tiny_episodes):
    make_dataset()  # a good version exists
    before = snapshot(data_root())
    episodes = tiny_episodes()
    del episodes[1].channels["elbow_flexion_deg"]
    with pytest.raises(
        DatasetValidationError, match="episode 'ep001': missing channel\\(s\\) \\['elbow_flexion_deg'\\]"
    ):
        make_dataset(version="1.1.0", episodes=episodes)
    assert snapshot(data_root()) == before


def test_wrong_unit_is_refused(make_dataset):
    make_dataset()  # a good version exists
    before = snapshot(data_root())
    with pytest.raises(ValueError, match="names unit 'deg' in its suffix but declares 'm'"):
        channels = [
            c if c.name != "elbow_flexion_deg" else ChannelSpec(name=c.name, unit="m")
            for c in specs(SYNTHETIC_CHANNELS)
        ]
        make_dataset(channels=channels)
    assert snapshot(data_root()) == before


def test_wrong_unit_set_after_validation_is_caught_by_the_writer(make_dataset):
    make_dataset()
    before = snapshot(data_root())
    channels = specs(SYNTHETIC_CHANNELS)
    channels[4] = channels[4].model_copy(update={"unit": "furlong"})  # model_copy does not validate
    with pytest.raises(
        DatasetValidationError, match="channels\\[4\\] \\('elbow_flexion_deg'\\): unit 'furlong'"
    ):
        make_dataset(version="1.0.1", channels=channels)
    assert snapshot(data_root()) == before


def test_wrong_unit_in_a_manifest_on_disk_is_a_clear_error(make_dataset):
    folder = make_dataset()
    path = folder / "manifest.json"
    data = json.loads(path.read_text())
    data["channels"][4]["unit"] = "furlong"
    path.write_text(json.dumps(data, indent=2))
    before = snapshot(data_root())
    with pytest.raises(ArtifactValidationError, match=f"(?s){path}: 1 problem.*unit 'furlong'"):
        motionsets.load("tiny")
    assert snapshot(data_root()) == before


def test_nan_is_refused_with_its_place(make_dataset, tiny_episodes):
    make_dataset()  # a good version exists
    before = snapshot(data_root())
    episodes = tiny_episodes()
    episodes[2].channels["shoulder_rotation_deg"][5] = np.nan
    with pytest.raises(
        DatasetValidationError,
        match="episode 'ep002', channel 'shoulder_rotation_deg': 1 NaN/inf value\\(s\\), first at frame 5",
    ):
        make_dataset(version="1.0.1", episodes=episodes)
    assert snapshot(data_root()) == before


def test_every_problem_is_listed_at_once(make_dataset, tiny_episodes):
    episodes = tiny_episodes()
    episodes[0].channels["time_s"][3] = np.inf  # inf
    episodes[1].channels["fingertip_pos_m"] = np.zeros((41, 2))  # wrong shape
    episodes[2].channels["extra_thing"] = np.zeros(42)  # undeclared
    episodes.append(episodes[0])  # duplicate id
    with pytest.raises(DatasetValidationError) as info:
        make_dataset(episodes=episodes, splits={"train": ["nope"]})
    problems = "\n".join(info.value.problems)
    for needle in (
        "NaN/inf",
        "shape (41, 2), declared ('T', 3)",
        "not declared",
        "duplicate episode_id",
        "unknown episode ids ['nope']",
    ):
        assert needle in problems, needle
    assert snapshot(data_root()) == {}


def test_different_lengths_in_one_episode_are_refused(make_dataset, tiny_episodes):
    episodes = tiny_episodes()
    episodes[0].channels["phase"] = episodes[0].channels["phase"][:-1]
    with pytest.raises(DatasetValidationError, match="channels differ in length"):
        make_dataset(episodes=episodes)


def test_invalid_id_and_version_are_refused():
    with pytest.raises(DatasetValidationError) as info:
        write_dataset(dataset_id="Bad_Id", version="1.0", episodes=[], channels=[], provenance=None)
    assert len(info.value.problems) == 2
    assert snapshot(data_root()) == {}


def test_newer_major_manifest_is_refused_and_untouched(make_dataset):
    folder = make_dataset()
    path = folder / "manifest.json"
    data = json.loads(path.read_text())
    data["schema_version"] = "2.0"
    path.write_text(json.dumps(data, indent=2))
    before = snapshot(data_root())
    with pytest.raises(SchemaVersionError, match=f"{path}: schema_version 2.0 .* upgrade motionsets"):
        motionsets.load("tiny")
    assert snapshot(data_root()) == before


def _flip_one_byte(path: Path, offset: int) -> None:
    data = bytearray(path.read_bytes())
    data[offset] ^= 0xFF
    path.write_bytes(bytes(data))


def test_wrong_checksum_names_the_file_and_changes_nothing(make_dataset):
    folder = make_dataset()
    motionsets.load("tiny")  # fills the checksum cache
    data = folder / "data.h5"
    _flip_one_byte(data, data.stat().st_size // 2)
    before = snapshot(data_root())
    with pytest.raises(ChecksumError, match=f"{data}: sha256 .* differs from the manifest"):
        motionsets.load("tiny")
    assert snapshot(data_root()) == before
    assert motionsets.load("tiny", verify=False).manifest.dataset_id == "tiny"  # still openable, on request


def test_truncated_file_names_the_file(make_dataset):
    folder = make_dataset()
    data = folder / "data.h5"
    with open(data, "r+b") as f:
        f.truncate(data.stat().st_size - 100)
    with pytest.raises(
        ChecksumError, match=f"{data}: .* bytes, the manifest recorded .* \\(truncated or altered\\)"
    ):
        motionsets.load("tiny")


def test_missing_file_is_reported(make_dataset):
    folder = make_dataset()
    (folder / "data.h5").unlink()
    with pytest.raises(ChecksumError, match="data.h5: missing"):
        motionsets.load("tiny")


def test_repeat_open_uses_the_cache_until_the_file_changes(make_dataset, monkeypatch):
    from motionsets.store import checksums

    folder = make_dataset()
    calls = []
    real = checksums.sha256_file
    monkeypatch.setattr(checksums, "sha256_file", lambda p: calls.append(Path(p).name) or real(p))
    motionsets.load("tiny")
    motionsets.load("tiny")
    assert calls == ["data.h5"]  # hashed once, then trusted from the cache (same size, mtime, inode)
    os.utime(folder / "data.h5", ns=(1, 1))  # any write changes the mtime
    motionsets.load("tiny")
    assert calls == ["data.h5", "data.h5"]


def test_full_verify_catches_what_the_cache_cannot(make_dataset):
    folder = make_dataset()
    ds = motionsets.load("tiny")
    data = folder / "data.h5"
    st = data.stat()
    _flip_one_byte(data, st.st_size // 2)
    os.utime(data, ns=(st.st_atime_ns, st.st_mtime_ns))  # same size, same mtime, same inode
    with pytest.raises(ChecksumError, match="data.h5: sha256"):
        ds.verify(full=True)


def test_failed_write_leaves_no_half_dataset_and_older_versions_intact(make_dataset):
    make_dataset()
    before = snapshot(data_root())

    def fail(folder):
        assert (folder / "data.h5").is_file()  # midway: data written, card not yet
        raise RuntimeError("disk on fire")

    with pytest.raises(RuntimeError, match="disk on fire"):
        make_dataset(version="2.0.0", add_files=fail)
    assert snapshot(data_root()) == before


def test_killed_write_leaves_no_version_and_is_cleaned_up_by_the_next(make_dataset, tmp_path):
    make_dataset()
    before = snapshot(data_root())
    script = textwrap.dedent(
        f"""
        import os, sys
        sys.path.insert(0, {str(Path(__file__).parents[1])!r})
        from motionsets.store import write_dataset
        import conftest
        from motionsets.channels import SYNTHETIC_CHANNELS, specs
        write_dataset(dataset_id="tiny", version="2.0.0", episodes=conftest._tiny_episodes(),
                      channels=specs(SYNTHETIC_CHANNELS), provenance=conftest._tiny_provenance(),
                      add_files=lambda folder: os._exit(9))   # killed midway, no cleanup runs
        """
    )
    done = subprocess.run(
        [sys.executable, "-c", script], check=False, env=os.environ.copy(), capture_output=True, text=True
    )
    assert done.returncode == 9, done.stderr
    leftovers = [p.name for p in (data_root() / "tiny").iterdir()]
    assert "2.0.0" not in leftovers and any(n.startswith(".tmp-2.0.0-") for n in leftovers)
    assert [d.version for d in motionsets.list_datasets() if not d.shipped] == ["1.0.0"]
    assert motionsets.load("tiny").version == "1.0.0"
    with pytest.raises(DatasetNotFoundError, match="has no version 2.0.0; it has 1.0.0"):
        motionsets.load("tiny", version="2.0.0")
    make_dataset(version="1.0.1")  # the next write of that id removes the dead build
    assert not [p for p in (data_root() / "tiny").iterdir() if p.name.startswith(".tmp-")]
    assert {k: v for k, v in snapshot(data_root()).items() if k.startswith("tiny/1.0.0")} == {
        k: v for k, v in before.items() if k.startswith("tiny/1.0.0")
    }


def test_files_beside_data_are_checksummed(make_dataset):
    def card(folder):
        (folder / "card.md").write_text("# tiny\n")
        (folder / "figures").mkdir()
        (folder / "figures" / "a.png").write_bytes(b"png")

    folder = make_dataset(add_files=card)
    m = read_manifest(folder)
    assert sorted(m.files) == ["card.md", "data.h5", "figures/a.png"]
    (folder / "figures" / "a.png").write_bytes(b"PNG")
    with pytest.raises(ChecksumError, match="a.png"):
        motionsets.load("tiny")


def test_variation_may_hold_numpy_and_pydantic_values(make_dataset):
    from schemas import SourceInfo

    folder = make_dataset(
        variation={
            "desk_height_m": np.float32(0.75),
            "n": np.int64(8),
            "xy": np.zeros(2),
            "source": SourceInfo(name="x"),
        }
    )
    assert read_manifest(folder).variation == {
        "desk_height_m": 0.75,
        "n": 8,
        "xy": [0.0, 0.0],
        "source": {"name": "x", "url": None, "license": None, "citation": None},
    }


def test_unserialisable_config_is_refused_before_writing(make_dataset, tiny_provenance):
    with pytest.raises(DatasetValidationError, match="cannot be written as JSON"):
        make_dataset(provenance=tiny_provenance(config={"f": object()}))
    with pytest.raises(DatasetValidationError, match="provenance: a schemas.Provenance is needed"):
        make_dataset(provenance={"command": "x"})
    assert snapshot(data_root()) == {}


def test_newer_data_layout_is_refused(make_dataset):
    folder = make_dataset()
    path = folder / "manifest.json"
    data = json.loads(path.read_text())
    data["storage"]["layout"] = "motionsets-hdf5-2.0"
    path.write_text(json.dumps(data, indent=2))
    with pytest.raises(motionsets.MotionsetsError, match="data layout 'motionsets-hdf5-2.0' is not one"):
        motionsets.load("tiny")


GOLDEN = Path(__file__).parent / "test_store_golden"


def test_golden_dataset_of_layout_1_0_still_loads(tiny_episodes):
    """A dataset written by the first store (layout motionsets-hdf5-1.0, manifest 1.0) must stay readable.

    Made once with ``write_dataset(dataset_id="tiny", version="1.0.0", episodes=tiny_episodes(2, 20),
    channels=specs(SYNTHETIC_CHANNELS), provenance=tiny_provenance(), ...)``. Never regenerate it: a change
    that breaks this test breaks every published dataset (bump the layout or schema version instead).
    """
    ds = motionsets.load(GOLDEN / "tiny" / "1.0.0")
    assert ds.manifest.schema_version == "1.0" and ds.manifest.storage.layout == "motionsets-hdf5-1.0"
    assert ds.manifest.splits == {"train": ["ep000"], "test": ["ep001"]}
    for got, want in zip(ds.episodes, tiny_episodes(2, 20), strict=True):
        assert got.meta.episode_id == want.meta.episode_id
        for name, arr in want.channels.items():
            np.testing.assert_array_equal(got[name], arr)


def test_same_inputs_give_identical_bytes_card_and_figures_included(make_dataset, tiny_episodes, tmp_path):
    folders = [make_dataset(root=tmp_path / k, episodes=tiny_episodes(2, 30), card=True) for k in "ab"]
    files = [{p.relative_to(f): p.read_bytes() for p in f.rglob("*") if p.is_file()} for f in folders]
    assert "card.md" in {str(k) for k in files[0]} and files[0] == files[1]
