"""Shared test fixtures.

Every test gets its own data root and checksum cache (as Minari's conftest points its datasets path at a
temporary folder), so no test reads or writes ``~/.motionsets``. ``make_dataset`` writes a tiny dataset.
"""

from __future__ import annotations

import os

# 2 CPU cores are shared by everyone: keep BLAS/torch to one thread (set before numpy/torch are imported).
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("MKL_NUM_THREADS", "1")

from collections.abc import Callable
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import pytest

from motionsets.paths import CACHE_DIR_ENV, DATA_ROOT_ENV


@pytest.fixture(autouse=True)
def _isolated_data_root(tmp_path_factory, monkeypatch):
    """Point ``MOTIONSETS_DATA_ROOT`` and ``MOTIONSETS_CACHE_DIR`` at fresh temporary folders."""
    base = tmp_path_factory.mktemp("motionsets")
    monkeypatch.setenv(DATA_ROOT_ENV, str(base / "datasets"))
    monkeypatch.setenv(CACHE_DIR_ENV, str(base / "cache"))
    yield


def _tiny_episodes(n_episodes: int = 3, n_frames: int = 40, seed: int = 0, synthetic: bool = True):
    """Small, deterministic episodes with every standard channel (synthetic) or the common ones (real)."""
    from motionsets.channels import COMMON_CHANNELS, JOINT_ANGLE_CHANNELS
    from motionsets.episode import Episode
    from schemas import EpisodeMeta

    rng = np.random.default_rng(seed)
    episodes = []
    for i in range(n_episodes):
        T = n_frames + i
        t = np.arange(T) / 100.0
        ch: dict[str, np.ndarray] = {"time_s": t}
        for k, name in enumerate(JOINT_ANGLE_CHANNELS):
            ch[name] = 10.0 * (k + 1) * np.sin(2 * np.pi * t + i) + rng.normal(0, 0.1, T)
        if synthetic:
            ch["fingertip_pos_m"] = rng.normal(0, 0.1, (T, 3))
            ch["point_pos_m"] = rng.normal(0, 0.1, (T, 3))
            ch["target_id"] = np.full(T, i % 9, dtype=np.int64)
            ch["phase"] = (np.arange(T) * 3 // T).astype(np.int64)
            ch["action"] = rng.uniform(-1, 1, (T, 7)).astype(np.float32)
            meta = EpisodeMeta(episode_id=f"ep{i:03d}", task="circle8", target_id=i % 9, source="synthetic")
        else:
            ch = {c: ch[c] for c in COMMON_CHANNELS}
            meta = EpisodeMeta(
                episode_id=f"s{i % 2 + 1:02d}-t{i:02d}",
                task="reach_forward",
                subject=f"s{i % 2 + 1:02d}",
                side="right",
                trial=i,
                source="real",
            )
        episodes.append(Episode(meta=meta, channels=ch))
    return episodes


FIXED_TIME = datetime(2026, 1, 2, 3, 4, 5, tzinfo=UTC)


def _tiny_provenance(**overrides):
    from schemas import Provenance

    values = {
        "command": "python -m tests.make_tiny",
        "config": {"n": 3},
        "seeds": [0],
        "package_versions": {"numpy": "2"},
        "code_revision": "abc123",
        "created_utc": FIXED_TIME,
    }
    values.update(overrides)
    return Provenance(**values)


@pytest.fixture
def make_dataset() -> Callable[..., Path]:
    """``make_dataset(dataset_id="tiny", version="1.0.0", card=False, **write_dataset_kwargs) -> folder``
    (``card=True``: published with its card, :func:`motionsets.publish.publish_dataset`)."""
    from motionsets.channels import COMMON_CHANNELS, SYNTHETIC_CHANNELS, specs
    from motionsets.publish import publish_dataset
    from motionsets.store import write_dataset

    def make(dataset_id: str = "tiny", version: str = "1.0.0", *, synthetic: bool = True, **kwargs) -> Path:
        episodes = kwargs.pop("episodes", None) or _tiny_episodes(synthetic=synthetic)
        channels = kwargs.pop("channels", None) or specs(SYNTHETIC_CHANNELS if synthetic else COMMON_CHANNELS)
        kwargs.setdefault("provenance", _tiny_provenance())
        kwargs.setdefault("variation", {"desk_height_m": 0.9, "layout": "circle8"})
        kwargs.setdefault("description", "tiny test dataset")
        write = publish_dataset if kwargs.pop("card", False) else write_dataset
        return write(dataset_id=dataset_id, version=version, episodes=episodes, channels=channels, **kwargs)

    return make


@pytest.fixture
def tiny_episodes() -> Callable[..., list]:
    """``tiny_episodes(n_episodes=3, n_frames=40, seed=0, synthetic=True) -> list[Episode]``."""
    return _tiny_episodes


@pytest.fixture
def tiny_provenance() -> Callable[..., object]:
    """``tiny_provenance(**overrides) -> Provenance`` with a fixed creation time."""
    return _tiny_provenance
