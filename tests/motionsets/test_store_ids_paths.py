"""Dataset ids, versions, the path resolvers, and where load() looks."""

from __future__ import annotations

from pathlib import Path

import pytest

import motionsets
from motionsets import ids, paths
from motionsets.store import DatasetNotFoundError, reader


@pytest.mark.parametrize("good", ["reaching-circle8-h0.90", "ue-adl", "a", "x1.2-b"])
def test_valid_ids_parse_to_themselves(good):
    assert ids.parse_dataset_id(good) == good


@pytest.mark.parametrize("bad", ["Reaching", "a_b", "-a", "a-", "a/b", "", "a" * 101, "a@1.0.0"])
def test_invalid_ids_are_refused_with_the_rule(bad):
    with pytest.raises(ValueError, match="lowercase letters, digits, dots and dashes"):
        ids.parse_dataset_id(bad)


def test_ref_parse_format_round_trip():
    ref = ids.parse_ref("reaching-circle8-h0.90@1.2.3")
    assert ref == ("reaching-circle8-h0.90", "1.2.3")
    assert ids.format_ref(*ref) == "reaching-circle8-h0.90@1.2.3"
    assert ids.parse_ref("ue-adl") == ("ue-adl", None)
    with pytest.raises(ValueError, match="MAJOR.MINOR.PATCH"):
        ids.parse_ref("ue-adl@1.0")


def test_versions_sort_numerically_and_bump_by_the_tfds_rule():
    assert ids.parse_version("1.10.0") > ids.parse_version("1.9.9")
    assert ids.next_version("1.2.3", "patch") == "1.2.4"
    assert ids.next_version("1.2.3", "minor") == "1.3.0"
    assert ids.next_version("1.2.3", "major") == "2.0.0"


def test_data_root_comes_from_one_env_var(monkeypatch, tmp_path):
    monkeypatch.setenv("MOTIONSETS_DATA_ROOT", str(tmp_path))
    assert paths.data_root() == tmp_path
    monkeypatch.delenv("MOTIONSETS_DATA_ROOT")
    assert paths.data_root() == Path("~/.motionsets/datasets").expanduser()
    assert paths.dataset_dir("a", "1.0.0", tmp_path) == tmp_path / "a" / "1.0.0"


def test_ue_adl_dir_resolution(monkeypatch, tmp_path):
    assert paths.ue_adl_dir(tmp_path) == tmp_path
    monkeypatch.setenv("MOTIONSETS_UE_ADL_DIR", str(tmp_path))
    assert paths.ue_adl_dir() == tmp_path
    monkeypatch.setenv("MOTIONSETS_UE_ADL_DIR", str(tmp_path / "absent"))
    with pytest.raises(paths.RealDataNotFoundError, match="github.com/MiaH-kin/UE_ADLdatabase"):
        paths.ue_adl_dir()


def test_newest_version_is_loaded_by_default(make_dataset):
    make_dataset(version="1.2.0")
    make_dataset(version="1.10.0")
    make_dataset(version="1.9.0")
    assert motionsets.load("tiny").version == "1.10.0"
    assert motionsets.load("tiny@1.9.0").version == "1.9.0"
    assert motionsets.load("tiny", version="1.2.0").version == "1.2.0"
    with pytest.raises(DatasetNotFoundError, match="has no version 3.0.0; it has 1.2.0, 1.9.0, 1.10.0"):
        motionsets.load("tiny", version="3.0.0")


def test_load_by_folder_path(make_dataset):
    folder = make_dataset()
    assert motionsets.load(folder).version == "1.0.0"
    assert motionsets.load(str(folder / "manifest.json")).version == "1.0.0"
    assert motionsets.load(folder.parent).version == "1.0.0"  # the <root>/<id> folder: newest


def test_unknown_id_says_where_it_looked():
    with pytest.raises(DatasetNotFoundError, match="no dataset 'nope' in .*motionsets list"):
        motionsets.load("nope")


def test_shipped_releases_are_found_after_the_data_root(make_dataset, monkeypatch, tmp_path):
    shipped = tmp_path / "releases"
    make_dataset(root=shipped, version="1.0.0")
    make_dataset(root=shipped, version="0.9.0", dataset_id="only-shipped")
    monkeypatch.setattr(reader, "releases_dir", lambda: shipped)
    assert motionsets.load("only-shipped").path == shipped / "only-shipped" / "0.9.0"
    assert motionsets.load("tiny").path == shipped / "tiny" / "1.0.0"
    make_dataset(version="1.0.0")  # same version in the data root hides the shipped one
    assert motionsets.load("tiny").path == paths.data_root() / "tiny" / "1.0.0"
    listing = {(d.dataset_id, d.version): d.shipped for d in motionsets.list_datasets()}
    assert listing == {("only-shipped", "0.9.0"): True, ("tiny", "1.0.0"): False}


def test_a_folder_name_in_the_working_directory_is_a_path(make_dataset, monkeypatch):
    folder = make_dataset()
    monkeypatch.chdir(folder.parent)
    assert motionsets.load("1.0.0").path == Path("1.0.0")


def test_a_local_build_that_differs_from_the_shipped_release_of_its_name_is_said(
    make_dataset, tiny_episodes, monkeypatch, tmp_path
):
    import warnings

    shipped = tmp_path / "releases"
    make_dataset(root=shipped, version="1.0.0")
    monkeypatch.setattr(reader, "releases_dir", lambda: shipped)
    make_dataset(version="1.0.0")  # the same inputs: the same bytes, nothing to say
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert motionsets.load("tiny").path == paths.data_root() / "tiny" / "1.0.0"
    make_dataset(version="2.0.0", root=shipped)
    make_dataset(version="2.0.0", episodes=tiny_episodes(seed=5))  # other data under the shipped id@version
    with pytest.warns(reader.ShadowedReleaseWarning, match=r"tiny@2.0.0: loading the copy in the data root"):
        assert motionsets.load("tiny").path == paths.data_root() / "tiny" / "2.0.0"
    with warnings.catch_warnings():  # an explicit root or path is what the caller asked for
        warnings.simplefilter("error")
        assert motionsets.load("tiny", root=shipped).path == shipped / "tiny" / "2.0.0"
