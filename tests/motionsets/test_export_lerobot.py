"""LeRobot v3.0 export, loaded back offline by lerobot's ``LeRobotDataset(repo_id, root=...)``.

Runs only in the lerobot venv (lerobot needs torch<2.11): ``bash .ci/lerobot.sh``, which runs
``pytest -m lerobot tests/motionsets/test_export_lerobot.py``.
"""

from __future__ import annotations

from datetime import UTC, datetime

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
from motionsets.export import ExportExistsError, export
from schemas import EpisodeMeta, Provenance

pytestmark = [
    pytest.mark.lerobot,
    # lerobot stores its (1,)-shaped int features through `datasets`, which warns on int(array of 1 element)
    pytest.mark.filterwarnings("ignore:Conversion of an array with ndim > 0 to a scalar:DeprecationWarning"),
]

REPO_ID = "motionsets/reaching-circle8-h0.90"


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
    ch["action"] = rng.uniform(-1, 1, (T, 7)).astype(np.float32)
    meta = EpisodeMeta(episode_id=f"ep{i:03d}", task="circle8", source="synthetic", side="right")
    return Episode(meta=meta, channels=ch)


def real_episode(i: int, T: int) -> Episode:
    rng = np.random.default_rng(50 + i)
    t = np.arange(T) / 100.0
    ch = {"time_s": t}
    for k, name in enumerate(JOINT_ANGLE_CHANNELS):
        ch[name] = 15.0 * np.cos(2 * np.pi * t + k) + 5.0 * k + rng.normal(0, 0.2, T)
    meta = EpisodeMeta(episode_id=f"S0{i}_drink", task="drink", subject=f"S0{i}", source="real")
    return Episode(meta=meta, channels=ch)


def provenance() -> Provenance:
    return Provenance(
        command="python -m generators.reaching --height 0.9",
        seeds=[0],
        created_utc=datetime(2026, 1, 1, tzinfo=UTC),
        code_revision="0123abc",
    )


@pytest.fixture(scope="module")
def lerobot_dataset_cls():
    mp = pytest.MonkeyPatch()
    mp.setenv("HF_HUB_OFFLINE", "1")  # everything is read from root: nothing may come from the Hub
    pytest.importorskip("lerobot", reason="the lerobot extra lives in its own venv: bash .ci/lerobot.sh")
    import torch

    torch.set_num_threads(1)
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    yield LeRobotDataset
    mp.undo()


@pytest.fixture(scope="module")
def synthetic_ds(tmp_path_factory):
    eps = [synthetic_episode(0, 60), synthetic_episode(1, 40)]
    path = motionsets.write_dataset(
        "reaching-circle8-h0.90",
        "1.0.0",
        eps,
        specs(SYNTHETIC_CHANNELS),
        provenance(),
        root=tmp_path_factory.mktemp("data"),
    )
    return motionsets.load(path)


def test_lerobot_export_round_trips_frames_and_values(lerobot_dataset_cls, synthetic_ds, tmp_path):
    out = export(synthetic_ds, "lerobot", tmp_path / "lerobot")
    lr = lerobot_dataset_cls(REPO_ID, root=out)
    assert lr.meta.info["codebase_version"] == "v3.0"
    assert (lr.num_episodes, lr.num_frames, lr.fps) == (2, 100, 100)
    assert lr.features["observation.state"]["names"] == list(JOINT_ANGLE_CHANNELS)
    offset = 0
    for e, ep in enumerate(synthetic_ds.episodes):
        q = np.stack([ep[c] for c in JOINT_ANGLE_CHANNELS], axis=1).astype(np.float32)
        env = np.concatenate([ep["point_pos_m"], ep["fingertip_pos_m"]], axis=1).astype(np.float32)
        for t in (0, ep.n_frames // 2, ep.n_frames - 1):
            item = lr[offset + t]
            assert int(item["episode_index"]) == e and int(item["frame_index"]) == t
            assert item["task"] == "circle8"
            assert float(item["timestamp"]) == pytest.approx(t / 100.0)
            np.testing.assert_array_equal(item["observation.state"].numpy(), q[t])
            np.testing.assert_array_equal(item["action"].numpy(), ep["action"][t])
            np.testing.assert_array_equal(item["observation.environment_state"].numpy(), env[t])
            assert int(item["target_id"]) == int(ep["target_id"][t])
        offset += ep.n_frames
    assert cards.review(out / "README.md", dataset=synthetic_ds) == []


def test_lerobot_export_of_real_data_maps_elbow_angles_to_the_action(lerobot_dataset_cls, tmp_path):
    eps = [real_episode(0, 30), real_episode(1, 20)]
    path = motionsets.write_dataset(
        "ue-adl-test", "1.0.0", eps, specs(COMMON_CHANNELS), provenance(), root=tmp_path / "data"
    )
    ds = motionsets.load(path)
    out = export(ds, "lerobot", tmp_path / "lerobot", repo_id="me/ue-adl", card=False)
    lr = lerobot_dataset_cls("me/ue-adl", root=out)
    assert (lr.num_episodes, lr.num_frames) == (2, 50)
    state_names = [c for c in JOINT_ANGLE_CHANNELS if c not in ELBOW_CHANNELS]
    assert lr.features["observation.state"]["names"] == state_names
    assert lr.features["action"]["names"] == list(ELBOW_CHANNELS)
    assert "observation.environment_state" not in lr.features
    item = lr[30 + 7]  # frame 7 of the second episode
    ep = ds.episodes[1]
    np.testing.assert_array_equal(
        item["action"].numpy(), np.array([ep[c][7] for c in ELBOW_CHANNELS], np.float32)
    )
    np.testing.assert_array_equal(
        item["observation.state"].numpy(), np.array([ep[c][7] for c in state_names], np.float32)
    )


def test_lerobot_export_refuses_an_existing_folder(lerobot_dataset_cls, synthetic_ds, tmp_path):
    out = tmp_path / "lerobot"
    out.mkdir()
    (out / "keep.txt").write_text("mine")
    with pytest.raises(ExportExistsError):
        export(synthetic_ds, "lerobot", out)
    assert [p.name for p in out.iterdir()] == ["keep.txt"]
