"""Loading speed: opening a 100k-frame dataset with checksum verification, and a DataLoader over windows.

    python bench/bench_loading.py [--frames 100000] [--window 50] [--stride 1] [--batch-size 256]

1. Writes a synthetic dataset of about ``--frames`` frames (every standard channel, episodes of 2210 frames as
   circle8) to a temporary root, then opens it with ``motionsets.load`` (SHA-256 verification): the first open
   hashes ``data.h5``, repeat opens use the checksum cache. Target: a repeat open under 1 s.
2. Builds the benchmark's windows (shoulder -> elbow) and compares the rate (windows/s) of iterating
   ``ds.dataloader(...)`` for an epoch with the rate of slicing the same NumPy arrays in memory in shuffled
   batches of the same size (the baseline, measured in this process). Target: ratio >= 0.80.
"""

from __future__ import annotations

import argparse
import os
import statistics
import tempfile
import time
from pathlib import Path

import numpy as np

EPISODE_FRAMES = 2210  # one circle8 episode at the generator's rate


def build(root: Path, frames: int) -> Path:
    from motionsets.channels import JOINT_ANGLE_CHANNELS, SYNTHETIC_CHANNELS, specs
    from motionsets.episode import Episode
    from motionsets.provenance import make_provenance
    from motionsets.store import write_dataset
    from schemas import EpisodeMeta

    rng = np.random.default_rng(0)
    n_episodes = max(1, -(-frames // EPISODE_FRAMES))  # enough episodes for at least `frames`
    episodes = []
    for i in range(n_episodes):
        T = EPISODE_FRAMES
        t = np.arange(T) / 100.0
        ch = {"time_s": t}
        for k, name in enumerate(JOINT_ANGLE_CHANNELS):
            ch[name] = 20.0 * np.sin(2 * np.pi * t / (k + 2) + i) + rng.normal(0, 0.5, T)
        ch["fingertip_pos_m"] = rng.normal(0, 0.1, (T, 3))
        ch["point_pos_m"] = rng.normal(0, 0.1, (T, 3))
        ch["target_id"] = np.repeat(np.arange(T) // 276 % 9, 1)
        ch["phase"] = np.arange(T) // 92 % 3
        ch["action"] = rng.uniform(-1, 1, (T, 7)).astype(np.float32)
        meta = EpisodeMeta(episode_id=f"ep{i:04d}", task="circle8", source="synthetic")
        episodes.append(Episode(meta=meta, channels=ch))
    return write_dataset(
        dataset_id="bench-loading",
        version="1.0.0",
        episodes=episodes,
        channels=specs(SYNTHETIC_CHANNELS),
        provenance=make_provenance("python bench/bench_loading.py", {"frames": frames}, [0]),
        root=root,
    )


def numpy_epoch(X: np.ndarray, Y: np.ndarray, batch_size: int, rng: np.random.Generator) -> float:
    """Windows/s of one epoch of shuffled batches sliced from the in-memory arrays (the baseline)."""
    n = len(X)
    perm = rng.permutation(n)
    start = time.perf_counter()
    for i in range(0, n, batch_size):
        idx = perm[i : i + batch_size]
        xb, yb = X[idx], Y[idx]
    elapsed = time.perf_counter() - start
    del xb, yb
    return n / elapsed


def loader_epoch(loader, n: int) -> float:
    """Windows/s of one epoch of the DataLoader."""
    start = time.perf_counter()
    for _xb, _yb in loader:
        pass
    return n / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=100_000)
    parser.add_argument("--window", type=int, default=50)
    parser.add_argument("--stride", type=int, default=1)
    parser.add_argument("--batch-size", type=int, default=256)
    parser.add_argument("--epochs", type=int, default=7)
    parser.add_argument("--opens", type=int, default=5)
    args = parser.parse_args()

    import torch

    torch.set_num_threads(1)
    import motionsets
    from motionsets.channels import ELBOW_CHANNELS, SHOULDER_CHANNELS

    with tempfile.TemporaryDirectory() as tmp:
        os.environ["MOTIONSETS_CACHE_DIR"] = str(Path(tmp) / "cache")
        t0 = time.perf_counter()
        folder = build(Path(tmp) / "datasets", args.frames)
        t_write = time.perf_counter() - t0
        size_mb = (folder / "data.h5").stat().st_size / 1e6

        t0 = time.perf_counter()
        ds = motionsets.load(folder)
        t_first = time.perf_counter() - t0
        repeats = []
        for _ in range(args.opens):
            t0 = time.perf_counter()
            motionsets.load(folder)
            repeats.append(time.perf_counter() - t0)
        t_repeat = statistics.median(repeats)
        t0 = time.perf_counter()
        ds.verify(full=True)
        t_full = time.perf_counter() - t0

        t0 = time.perf_counter()
        X, Y = ds.windows(args.window, args.stride, SHOULDER_CHANNELS, ELBOW_CHANNELS)
        t_windows = time.perf_counter() - t0
        loader = ds.dataloader(
            args.window,
            args.stride,
            SHOULDER_CHANNELS,
            ELBOW_CHANNELS,
            batch_size=args.batch_size,
            shuffle=True,
        )
        # Epochs alternate between the two so that load from other processes hits both alike; best epoch each.
        # For information: the same dataset and sampler through DataLoader's generic iterator.
        stock = torch.utils.data.DataLoader(loader.dataset, batch_size=None, sampler=loader.sampler)
        rng = np.random.default_rng(0)
        base = rate = stock_rate = 0.0
        for _ in range(args.epochs):
            base = max(base, numpy_epoch(X, Y, args.batch_size, rng))
            rate = max(rate, loader_epoch(loader, len(X)))
            stock_rate = max(stock_rate, loader_epoch(stock, len(X)))

    print(
        f"dataset: {ds.n_frames} frames, {len(ds)} episodes, {len(ds.channels)} channels, "
        f"data.h5 {size_mb:.1f} MB (written in {t_write:.2f} s)"
    )
    print(f"open + verify, first (hashes data.h5):   {t_first * 1e3:8.1f} ms")
    print(
        f"open + verify, repeat (checksum cache):  {t_repeat * 1e3:8.1f} ms  (median of {args.opens}; "
        f"target < 1000 ms: {'OK' if t_repeat < 1.0 else 'MISSED'})"
    )
    print(f"full verify (no cache):                  {t_full * 1e3:8.1f} ms")
    print(f"windows: {X.shape} -> {Y.shape} built in {t_windows * 1e3:.1f} ms")
    print(f"numpy slicing (baseline): {base:12,.0f} windows/s  (shuffled batches of {args.batch_size})")
    print(f"DataLoader:               {rate:12,.0f} windows/s  (ds.dataloader: one index_select per batch)")
    print(
        f"  generic DataLoader iterator, same dataset and sampler: {stock_rate:,.0f} windows/s "
        f"({stock_rate / base:.2f} x numpy)"
    )
    print(
        f"ratio DataLoader / numpy: {rate / base:.2f}  (target >= 0.80: {'OK' if rate / base >= 0.8 else 'MISSED'})"
    )


if __name__ == "__main__":
    main()
