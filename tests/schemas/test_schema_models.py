"""The artifact models: one error listing every problem, format-version rules, units."""

from __future__ import annotations

import json
import warnings
from typing import ClassVar

import pytest

from schemas import (
    Artifact,
    ArtifactValidationError,
    BenchmarkResult,
    CardFrontMatter,
    ChannelSpec,
    DatasetManifest,
    EpisodeMeta,
    SchemaVersionError,
    SchemaVersionWarning,
    load_artifact,
    read_json_artifact,
    size_category,
    unit_from_name,
)


def test_channel_spec_rejects_unknown_unit_and_suffix_mismatch():
    with pytest.raises(ValueError, match="not one of"):
        ChannelSpec(name="elbow_flexion", unit="degrees")
    with pytest.raises(ValueError, match="names unit 'deg' in its suffix but declares 'rad'"):
        ChannelSpec(name="elbow_flexion_deg", unit="rad")
    assert ChannelSpec(name="fingertip_pos_m", unit="m", shape=[3]).shape == [3]


def test_unit_from_name_takes_the_longest_suffix():
    assert unit_from_name("elbow_speed_deg_s") == "deg/s"
    assert unit_from_name("time_s") == "s"
    assert unit_from_name("fingertip_pos_m") == "m"
    assert unit_from_name("phase") is None


def _manifest_dict(manifest: DatasetManifest) -> dict:
    return json.loads(manifest.model_dump_json())


@pytest.fixture
def manifest(make_dataset) -> DatasetManifest:
    from motionsets.store import read_manifest

    return read_manifest(make_dataset())


def test_one_error_lists_every_problem_and_names_the_file(manifest, tmp_path):
    data = _manifest_dict(manifest)
    data["version"] = "one"  # not semver
    data["channels"][1]["unit"] = "degrees"  # unknown unit
    data["episodes"][0]["target_id"] = "centre"  # not an int
    data["license"] = ""  # empty
    path = tmp_path / "manifest.json"
    path.write_text(json.dumps(data))
    with pytest.raises(ArtifactValidationError) as info:
        read_json_artifact(DatasetManifest, path)
    err = info.value
    assert str(path) in str(err)
    assert len(err.problems) == 4, err.problems
    joined = "\n".join(err.problems)
    for field in ("version", "channels.1", "episodes.0.target_id", "license"):
        assert field in joined


def test_manifest_counts_and_splits_are_checked_against_the_episodes(manifest):
    data = _manifest_dict(manifest)
    data["counts"]["n_frames"] += 1
    data["splits"] = {"train": ["ep000", "nope"], "test": ["ep000"]}
    with pytest.raises(ArtifactValidationError) as info:
        load_artifact(DatasetManifest, data, "m.json")
    joined = "\n".join(info.value.problems)
    assert "counts" in joined and "unknown episode ids ['nope']" in joined and "in both" in joined


def test_newer_major_is_refused_with_a_clear_error(manifest):
    data = _manifest_dict(manifest) | {"schema_version": "2.0"}
    with pytest.raises(SchemaVersionError, match="newer than this motionsets reads.*upgrade motionsets"):
        load_artifact(DatasetManifest, data, "m.json")


def test_older_major_is_refused():
    class Future(Artifact):
        SCHEMA_VERSION: ClassVar[str] = "3.0"
        x: int

    with pytest.raises(SchemaVersionError, match="older major"):
        load_artifact(Future, {"schema_version": "2.5", "x": 1}, "f.json")


def test_older_minor_warns_and_reads():
    class Later(Artifact):
        SCHEMA_VERSION: ClassVar[str] = "1.2"
        x: int
        y: int = 7  # added in 1.2

    with pytest.warns(SchemaVersionWarning, match="older than 1.2"):
        obj = load_artifact(Later, {"schema_version": "1.0", "x": 1}, "f.json")
    assert (obj.x, obj.y) == (1, 7)


def test_newer_minor_warns_and_drops_unknown_fields():
    with pytest.warns(SchemaVersionWarning, match="newer than 1.0"):
        meta = load_artifact(
            EpisodeMeta,
            {"schema_version": "1.4", "episode_id": "e1", "task": "t", "source": "real", "new_field": 3},
            "e.json",
        )
    assert meta.episode_id == "e1"


def test_same_version_reads_silently():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        load_artifact(EpisodeMeta, {"episode_id": "e1", "task": "t", "source": "synthetic"}, "e.json")


def test_benchmark_result_rejects_non_finite_metrics():
    base = {
        "model": "cnn_lstm",
        "scenario": "drl",
        "train_data": [{"dataset_id": "a", "version": "1.0.0"}],
        "seeds": [0],
        "metrics": {"elbow_rmse_deg": {"mean": 5.1, "std_subjects": 0, "std_seeds": 0}},
        "created_utc": "2026-01-01T00:00:00Z",
        "duration_s": 3.0,
    }
    assert BenchmarkResult(**base).metrics["elbow_rmse_deg"].mean == 5.1
    nan = {"elbow_rmse_deg": {"mean": float("nan"), "std_subjects": 0, "std_seeds": 0}}
    with pytest.raises(ValueError, match="not finite: mean"):
        BenchmarkResult(**(base | {"metrics": nan}))


@pytest.mark.parametrize(
    ("n", "category"),
    [(0, "n<1K"), (999, "n<1K"), (1000, "1K<n<10K"), (99_999, "10K<n<100K"), (100_000, "100K<n<1M")],
)
def test_size_category(n, category):
    assert size_category(n) == category


def test_card_front_matter_knows_the_hub_size_categories():
    fm = CardFrontMatter(
        license="mit",
        task_categories=["robotics"],
        size_categories=["10K<n<100K"],
        dataset_id="a",
        version="1.0.0",
        configs=[{"config_name": "default", "data_files": [{"split": "train", "path": "x"}]}],
    )
    assert fm.model_dump(mode="json")["configs"][0]["data_files"][0]["split"] == "train"
    with pytest.raises(ValueError, match="unknown size categories"):
        CardFrontMatter(
            license="mit",
            task_categories=["robotics"],
            size_categories=["big"],
            dataset_id="a",
            version="1.0.0",
        )
