"""The Dataset object: episodes, filters, windows (hand-computed), the PyTorch dataset and loader."""

from __future__ import annotations

import subprocess
import sys

import numpy as np
import pytest

import motionsets
from motionsets.channels import ELBOW_CHANNELS, SHOULDER_CHANNELS
from motionsets.dataset import make_windows


def test_make_windows_by_hand():
    # T = 10, window 4, stride 3: windows start at 0, 3, 6 (6 + 4 = 10 fits), target at the last frame.
    x = np.arange(10.0)[:, None] * np.array([[1.0, 10.0]])  # (10, 2): column 1 is 10x column 0
    y = np.arange(10.0)[:, None] + 100.0  # (10, 1)
    X, Y = make_windows(x, y, window=4, stride=3)
    assert X.shape == (3, 4, 2) and Y.shape == (3, 1)
    np.testing.assert_array_equal(X[1, :, 0], [3, 4, 5, 6])
    np.testing.assert_array_equal(X[1, :, 1], [30, 40, 50, 60])
    np.testing.assert_array_equal(Y[:, 0], [103, 106, 109])


def test_make_windows_onset_subtracts_the_first_frame():
    x = np.array([[5.0], [6.0], [8.0], [11.0]])
    y = np.array([[-1.0], [0.0], [2.0], [4.0]])
    X, Y = make_windows(x, y, window=2, stride=1, reference="onset")
    np.testing.assert_array_equal(X[:, :, 0], [[0, 1], [1, 3], [3, 6]])
    np.testing.assert_array_equal(Y[:, 0], [1, 3, 5])  # y - y[0] = 0, 1, 3, 5 at frames 1..3


def test_short_episode_gives_no_window():
    X, Y = make_windows(np.zeros((3, 2)), np.zeros((3, 1)), window=4, stride=1)
    assert X.shape == (0, 4, 2) and Y.shape == (0, 1)


def test_windows_span_episodes_without_crossing_them(make_dataset):
    ds = motionsets.load(make_dataset())  # 3 episodes of 40, 41, 42 frames
    X, Y, which = ds.windows(window=10, stride=4, return_episode=True)
    per_episode = [(T - 10) // 4 + 1 for T in (40, 41, 42)]
    assert X.shape == (sum(per_episode), 10, 3) and Y.shape == (sum(per_episode), 2)
    assert X.dtype == np.float32 and Y.dtype == np.float32
    np.testing.assert_array_equal(np.bincount(which), per_episode)
    # the second window of episode 1: frames 4..13 of the shoulder angles, target elbow angles at frame 13
    ep = ds.episodes[1]
    k = per_episode[0] + 1
    want_x = np.stack([ep[c] for c in SHOULDER_CHANNELS], axis=1)[4:14]
    want_y = np.array([ep[c][13] for c in ELBOW_CHANNELS])
    np.testing.assert_allclose(X[k], want_x, rtol=1e-6)
    np.testing.assert_allclose(Y[k], want_y, rtol=1e-6)


def test_windows_onset_starts_each_episode_at_zero(make_dataset):
    ds = motionsets.load(make_dataset())
    X, _ = ds.windows(window=5, stride=100, reference="onset")  # one window per episode, from frame 0
    np.testing.assert_allclose(X[:, 0, :], 0.0, atol=1e-6)


def test_multi_column_channels_give_several_features(make_dataset):
    ds = motionsets.load(make_dataset())
    X, Y = ds.windows(
        window=5, stride=5, inputs=["fingertip_pos_m", "shoulder_flexion_deg"], outputs=["phase"]
    )
    assert X.shape[2] == 4 and Y.shape[1] == 1


def test_windows_reject_bad_arguments(make_dataset):
    ds = motionsets.load(make_dataset())
    with pytest.raises(KeyError, match="no channel 'elbow'"):
        ds.windows(window=5, outputs=["elbow"])
    with pytest.raises(ValueError, match="window must be a positive integer"):
        ds.windows(window=0)
    with pytest.raises(ValueError, match="reference must be"):
        ds.windows(window=5, reference="start")


def test_filters_by_metadata_and_split(make_dataset, tiny_episodes):
    ds = motionsets.load(make_dataset(splits={"train": ["ep000", "ep001"], "test": ["ep002"]}))
    assert [e.meta.episode_id for e in ds.filter(target_id=[0, 2])] == ["ep000", "ep002"]
    assert [e.meta.episode_id for e in ds.filter(split="test")] == ["ep002"]
    assert len(ds.filter(split=["train", "test"])) == 3
    assert len(ds.filter(task="circle8", subject=None)) == 3  # None is a value: no subject
    assert len(ds.filter(task="reach_forward")) == 0
    assert len(ds.filter(where=lambda m: m.n_frames > 40)) == 2
    view = ds.filter(target_id=1)
    assert view.n_frames == 41 and view.manifest is ds.manifest
    assert view.windows(window=41)[0].shape == (1, 41, 3)
    with pytest.raises(KeyError, match="no split \\['val'\\]; it has \\['test', 'train'\\]"):
        ds.filter(split="val")


def test_filters_real_data_by_subject_and_side(make_dataset):
    ds = motionsets.load(make_dataset(dataset_id="real-tiny", synthetic=False))
    assert {e.meta.subject for e in ds.filter(subject="s01")} == {"s01"}
    assert len(ds.filter(side="left")) == 0


def test_arrays_are_read_only_and_in_view_order(make_dataset):
    ds = motionsets.load(make_dataset())
    arrays = ds.filter(target_id=[2, 0]).arrays("elbow_flexion_deg")
    assert [len(a) for a in arrays] == [40, 42]
    with pytest.raises(ValueError, match="read-only"):
        arrays[0][0] = 1.0


def test_torch_dataset_gives_pairs_and_whole_batches(make_dataset):
    import torch

    torch.set_num_threads(1)
    ds = motionsets.load(make_dataset())
    X, Y = ds.windows(window=8, stride=2)
    tds = ds.torch_dataset(window=8, stride=2)
    assert len(tds) == len(X)
    x, y = tds[3]
    assert x.shape == (8, 3) and y.shape == (2,)
    xb, yb = tds[[0, 5, 7]]
    np.testing.assert_array_equal(xb.numpy(), X[[0, 5, 7]])
    np.testing.assert_array_equal(yb.numpy(), Y[[0, 5, 7]])


def test_dataloader_covers_every_window_once_per_epoch_reproducibly(make_dataset):
    import torch

    torch.set_num_threads(1)
    ds = motionsets.load(make_dataset())
    X, Y = ds.windows(window=8, stride=2)
    loader = ds.dataloader(window=8, stride=2, batch_size=16, seed=3)
    batches = list(loader)
    assert all(xb.shape[1:] == (8, 3) and xb.dtype == torch.float32 for xb, _ in batches)
    assert sum(len(xb) for xb, _ in batches) == len(X)
    seen = np.concatenate([yb.numpy() for _, yb in batches])
    np.testing.assert_array_equal(np.sort(seen, axis=0), np.sort(Y, axis=0))
    again = [yb for _, yb in ds.dataloader(window=8, stride=2, batch_size=16, seed=3)]
    assert all(torch.equal(a, b) for a, (_, b) in zip(again, batches, strict=True))
    ordered = next(iter(ds.dataloader(window=8, stride=2, batch_size=16, shuffle=False)))[1]
    np.testing.assert_array_equal(ordered.numpy(), Y[:16])


def test_loading_imports_neither_torch_nor_mujoco(make_dataset):
    folder = make_dataset()
    code = (
        "import sys, motionsets; ds = motionsets.load(sys.argv[1]); ds.windows(window=5); "
        "bad = [m for m in ('torch', 'mujoco', 'stable_baselines3', 'generators') if m in sys.modules]; "
        "print(bad); sys.exit(1 if bad else 0)"
    )
    done = subprocess.run(
        [sys.executable, "-c", code, str(folder)], check=False, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stdout + done.stderr


def test_episode_lookup_and_lazy_channels(make_dataset):
    ds = motionsets.load(make_dataset())
    ep = ds.episode("ep001")
    assert ep.n_frames == 41 and "time_s" in ep.channels and "nope" not in ep.channels
    assert ep["target_id"].dtype == np.int64
    with pytest.raises(KeyError, match="no episode 'nope'"):
        ds.episode("nope")


def test_dataloader_with_a_worker_gives_the_same_batches(make_dataset):
    import torch

    torch.set_num_threads(1)
    ds = motionsets.load(make_dataset())
    inline = [y for _, y in ds.dataloader(window=8, stride=2, batch_size=16, seed=1)]
    worker = [y for _, y in ds.dataloader(window=8, stride=2, batch_size=16, seed=1, num_workers=1)]
    assert len(inline) == len(worker) and all(torch.equal(a, b) for a, b in zip(inline, worker, strict=True))
    assert isinstance(ds.dataloader(window=8), torch.utils.data.DataLoader)
