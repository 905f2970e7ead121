"""Exports read back by the real libraries: Hugging Face ``datasets`` and Minari; the registry; atomicity."""

from __future__ import annotations

from datetime import UTC, datetime

import datasets
import minari
import numpy as np
import pytest

import motionsets
from motionsets import cards
from motionsets.channels import (
    COMMON_CHANNELS,
    ELBOW_CHANNELS,
    JOINT_ANGLE_CHANNELS,
    SYNTHETIC_CHANNELS,
    specs,
)
from motionsets.episode import Episode
from motionsets.export import ExportError, ExportExistsError, export, formats
from schemas import CardFrontMatter, EpisodeMeta, Provenance


def synthetic_episode(i: int, T: int) -> Episode:
    rng = np.random.default_rng(i)
    t = np.arange(T) / 100.0
    ch: dict[str, np.ndarray] = {"time_s": t}
    for k, name in enumerate(JOINT_ANGLE_CHANNELS):
        ch[name] = 20.0 * np.sin(2 * np.pi * t + k) + 10.0 * k + rng.normal(0, 0.3, T)
    target = np.zeros(T, np.int64)
    target[T // 4 : 3 * T // 4] = 1 + i
    ch["target_id"] = target
    ch["phase"] = np.where(target > 0, 1, 0).astype(np.int64)
    ch["point_pos_m"] = np.stack([0.3 + 0.1 * np.cos(t), 0.1 * np.sin(t), np.full(T, -0.2)], axis=1)
    ch["fingertip_pos_m"] = ch["point_pos_m"] + rng.normal(0, 0.01, (T, 3))
    action = rng.uniform(-1, 1, (T, 7)).astype(np.float32)
    action[-1] = 0  # as the generator records it: no action after the last state
    ch["action"] = action
    meta = EpisodeMeta(episode_id=f"ep{i:03d}", task="circle8", source="synthetic", side="right")
    return Episode(meta=meta, channels=ch)


def real_episode(i: int, T: int) -> Episode:
    rng = np.random.default_rng(50 + i)
    t = np.arange(T) / 100.0
    ch = {"time_s": t}
    for k, name in enumerate(JOINT_ANGLE_CHANNELS):
        ch[name] = 15.0 * np.cos(2 * np.pi * t + k) + 5.0 * k + rng.normal(0, 0.2, T)
    meta = EpisodeMeta(
        episode_id=f"S0{i}_drink",
        task="drink",
        subject=f"S0{i}",
        side="right",
        trial=1,
        target_id=i + 1,
        source="real",
        extra={"hand": "right"},
    )
    return Episode(meta=meta, channels=ch)


def provenance() -> Provenance:
    return Provenance(
        command="python -m generators.reaching --height 0.9",
        seeds=[0],
        created_utc=datetime(2026, 1, 1, tzinfo=UTC),
        code_revision="0123abc",
    )


@pytest.fixture(scope="module")
def synthetic_ds(tmp_path_factory):
    eps = [synthetic_episode(0, 120), synthetic_episode(1, 80), synthetic_episode(2, 100)]
    path = motionsets.write_dataset(
        "reaching-circle8-h0.90",
        "1.2.0",
        eps,
        specs(SYNTHETIC_CHANNELS),
        provenance(),
        splits={"train": ["ep000", "ep001"], "test": ["ep002"]},
        root=tmp_path_factory.mktemp("data"),
    )
    return motionsets.load(path)


@pytest.fixture(scope="module")
def real_ds(tmp_path_factory):
    eps = [real_episode(0, 60), real_episode(1, 90)]
    path = motionsets.write_dataset(
        "ue-adl-test",
        "1.0.0",
        eps,
        specs(COMMON_CHANNELS),
        provenance(),
        root=tmp_path_factory.mktemp("data"),
    )
    return motionsets.load(path)


def test_registry_lists_formats_and_refuses_unknown(synthetic_ds, tmp_path):
    assert formats() == ["hf", "lerobot", "minari"]
    with pytest.raises(ExportError, match="unknown export format 'tfds'; known: hf, lerobot, minari"):
        export(synthetic_ds, "tfds", tmp_path / "x")
    assert not (tmp_path / "x").exists()


# ------------------------------------------------------------------------------------------ Hugging Face


@pytest.fixture(scope="module")
def hf_export(synthetic_ds, tmp_path_factory):
    return export(synthetic_ds, "hf", tmp_path_factory.mktemp("hf") / "reaching")


def test_hf_export_loads_with_datasets_rows_and_values(synthetic_ds, hf_export, tmp_path):
    d = datasets.load_dataset(str(hf_export), cache_dir=str(tmp_path / "cache"))
    assert sorted(d) == ["test", "train"]
    assert d["train"].num_rows == 120 + 80 and d["test"].num_rows == 100
    test = d["test"].with_format("numpy")
    ep = synthetic_ds.episode("ep002")
    assert set(test["episode_id"]) == {"ep002"}
    np.testing.assert_array_equal(test["frame_index"], np.arange(100))
    for name in (*JOINT_ANGLE_CHANNELS, "time_s", "target_id", "phase"):
        np.testing.assert_array_equal(test[name], ep[name])
    # (the numpy formatter of datasets casts list columns to float32: read them as Python floats)
    np.testing.assert_array_equal(np.array(d["test"]["point_pos_m"]), ep["point_pos_m"])
    np.testing.assert_array_equal(np.array(d["test"]["action"], np.float32), ep["action"])
    row = d["train"][120]  # first frame of ep001
    assert (row["episode_id"], row["frame_index"], row["task"], row["source"], row["side"]) == (
        "ep001",
        0,
        "circle8",
        "synthetic",
        "right",
    )
    assert row["episode_target_id"] is None and row["subject"] is None


def test_hf_readme_has_hub_front_matter_and_reviews_clean(synthetic_ds, hf_export):
    text = (hf_export / "README.md").read_text()
    fm = CardFrontMatter.model_validate(cards.split_front_matter(text)[0])
    assert fm.license == "mit" and "robotics" in fm.task_categories and fm.size_categories == ["n<1K"]
    assert "synthetic" in fm.tags
    (config,) = fm.configs
    assert [(f.split, f.path) for f in config.data_files] == [
        ("train", "data/train-*.parquet"),
        ("test", "data/test-*.parquet"),
    ]
    assert (hf_export / "figures" / "joint_angles_target-1.png").is_file()
    assert cards.review(hf_export / "README.md", dataset=synthetic_ds) == []


def test_hf_export_without_splits_is_train_and_keeps_episode_metadata(real_ds, tmp_path):
    out = export(real_ds, "hf", tmp_path / "real", card=False)
    assert not (out / "README.md").exists()
    d = datasets.load_dataset(str(out), cache_dir=str(tmp_path / "cache"))
    assert list(d) == ["train"] and d["train"].num_rows == 150
    r = d["train"][60]
    assert (r["episode_id"], r["subject"], r["episode_target_id"], r["trial"], r["extra"]) == (
        "S01_drink",
        "S01",
        2,
        1,
        '{"hand": "right"}',
    )


def test_existing_export_is_not_overwritten_without_being_told(synthetic_ds, hf_export):
    before = {p: p.stat().st_mtime_ns for p in hf_export.rglob("*")}
    with pytest.raises(ExportExistsError, match="exists; pass overwrite=True"):
        export(synthetic_ds, "hf", hf_export)
    assert {p: p.stat().st_mtime_ns for p in hf_export.rglob("*")} == before


def test_failed_overwrite_leaves_the_old_export_intact(synthetic_ds, real_ds, tmp_path, monkeypatch):
    out = export(real_ds, "hf", tmp_path / "out", card=False)
    files = sorted(p.relative_to(out) for p in out.rglob("*"))

    def broken(*args, **kwargs):  # the card step fails after the parquet files were written
        raise OSError("disk full")

    monkeypatch.setattr(cards, "render_parts", broken)
    with pytest.raises(OSError, match="disk full"):
        export(synthetic_ds, "hf", out, overwrite=True)
    assert sorted(p.relative_to(out) for p in out.rglob("*")) == files
    assert [p.name for p in tmp_path.iterdir()] == ["out"]  # no staging folder left behind
    monkeypatch.undo()
    export(synthetic_ds, "hf", out, overwrite=True, card=False)  # told to: replaced
    assert sorted(p.name for p in (out / "data").iterdir()) == [
        "test-00000-of-00001.parquet",
        "train-00000-of-00001.parquet",
    ]


# ------------------------------------------------------------------------------------------ Minari


@pytest.fixture
def minari_root(tmp_path, monkeypatch):
    root = tmp_path / "minari"
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(root))
    return root


def test_minari_export_loads_with_observations_actions_rewards(synthetic_ds, minari_root):
    out = export(synthetic_ds, "minari", minari_root)
    assert out == minari_root / "motionsets" / "reaching-circle8-h0_90-v1"
    d = minari.load_dataset("motionsets/reaching-circle8-h0_90-v1")
    assert d.total_episodes == 3 and d.total_steps == 119 + 79 + 99
    assert d.action_space.shape == (7,) and d.observation_space["observation"].shape == (7,)
    assert "Mapping: observations" in d.storage.metadata["description"]
    for ep_data, ep in zip(d.iterate_episodes(), synthetic_ds.episodes, strict=True):
        T = ep.n_frames
        q = np.stack([ep[c] for c in JOINT_ANGLE_CHANNELS], axis=1)
        np.testing.assert_array_equal(ep_data.observations["observation"], q)
        np.testing.assert_array_equal(ep_data.observations["desired_goal"], ep["point_pos_m"])
        np.testing.assert_array_equal(ep_data.actions, ep["action"][: T - 1])
        err = np.linalg.norm(ep["fingertip_pos_m"][1:] - ep["point_pos_m"][1:], axis=1)
        np.testing.assert_allclose(ep_data.rewards, -err)
        assert not ep_data.terminations.any()
        assert ep_data.truncations[-1] and not ep_data.truncations[:-1].any()
    assert list(minari.list_local_datasets()) == ["motionsets/reaching-circle8-h0_90-v1"]


def test_minari_export_of_real_data_uses_next_elbow_angles_and_zero_reward(real_ds, minari_root):
    export(real_ds, "minari", minari_root, dataset_id="motionsets/ue-adl-test-v1")
    d = minari.load_dataset("motionsets/ue-adl-test-v1")
    assert d.total_steps == 59 + 89 and set(d.observation_space.keys()) == {"observation"}
    ep_data = next(d.iterate_episodes())
    ep = real_ds.episodes[0]
    np.testing.assert_array_equal(ep_data.actions, np.stack([ep[c][1:] for c in ELBOW_CHANNELS], axis=1))
    assert not ep_data.rewards.any()


def test_minari_export_never_overwrites_an_id_without_being_told(synthetic_ds, minari_root):
    out = export(synthetic_ds, "minari", minari_root)
    stamp = (out / "data" / "metadata.json").stat().st_mtime_ns
    with pytest.raises(ExportExistsError, match="already in"):
        export(synthetic_ds, "minari", minari_root)
    assert (out / "data" / "metadata.json").stat().st_mtime_ns == stamp
    export(synthetic_ds, "minari", minari_root, overwrite=True)
    assert minari.load_dataset("motionsets/reaching-circle8-h0_90-v1").total_episodes == 3
    assert sorted(p.name for p in minari_root.iterdir()) == ["motionsets"]  # no staging folder left


def test_lerobot_export_without_lerobot_names_the_venv_to_install(synthetic_ds, tmp_path):
    try:
        import lerobot  # noqa: F401
    except ImportError:
        pass
    else:
        pytest.skip("lerobot is installed here: tests/motionsets/test_export_lerobot.py covers it")
    with pytest.raises(ExportError, match="lerobot.*venv of its own"):
        export(synthetic_ds, "lerobot", tmp_path / "lr")
    assert not (tmp_path / "lr").exists()


def test_a_filtered_view_exports_only_its_episodes(synthetic_ds, minari_root, tmp_path):
    view = synthetic_ds.filter(episode_id=["ep001", "ep002"])
    out = export(view, "hf", tmp_path / "view")
    d = datasets.load_dataset(str(out), cache_dir=str(tmp_path / "cache"))
    assert (d["train"].num_rows, d["test"].num_rows) == (80, 100)
    assert set(d["train"]["episode_id"]) == {"ep001"}
    assert cards.review(out / "README.md", dataset=view) == []
    assert "| train | 1 |" in (out / "README.md").read_text()
    export(view, "minari", minari_root, dataset_id="motionsets/view-v1")
    assert minari.load_dataset("motionsets/view-v1").total_steps == 79 + 99
