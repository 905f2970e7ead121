"""One CNN-LSTM training epoch over 20k windows of 50 steps: the benchmark's training path vs a naive loop.

    python bench/bench_cnn_lstm_epoch.py [--windows 20000] [--threads 1]

Both run the study's network (Conv1d 64 x 5 -> 2 LSTM layers of 256 -> Linear) over the same 20,000 windows
of 50 samples x 3 shoulder angles, in the same process, and print the time of one epoch and the ratio:

- naive: float32, minibatches of 64, the loss on each window's last step (sequence-to-one), torch's default
  thread count;
- benchmark (``motionsets.bench.models.CNNLSTM.fit`` with one epoch, every window kept): bfloat16 autocast
  where the CPU has AMX/AVX512-BF16 (weights and Adam stay float32), minibatches of 256, the loss on every
  step of each window, ``--threads`` torch threads (1 by default: on 2 shared cores a second thread mostly
  waits).

The target (issue 5): the benchmark epoch under 15 s on this project's 2 cores (a naive version took 35 s).
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch

from motionsets.bench.models import _bf16_available, build_cnn_lstm, get_model
from motionsets.bench.windows import Windows


def synthetic_windows(n: int, w: int, seed: int = 0) -> Windows:
    rng = np.random.default_rng(seed)
    t = np.linspace(0, 1, w)[None, :, None]
    x = (30 * np.sin(2 * np.pi * (t + rng.random((n, 1, 3)))) + rng.normal(0, 1, (n, w, 3))).astype(
        np.float32
    )
    y = np.concatenate([x[..., :1] * 1.5 + x[..., 1:2], 0.3 * x[..., 2:]], axis=-1).astype(np.float32)
    return Windows(
        X=x,
        Y=y,
        episode=np.arange(n) // 100,
        t=np.arange(n) % 100 + w,
        inputs=("a", "b", "c"),
        outputs=("d", "e"),
        reference="absolute",
        episode_ids=tuple(str(i) for i in range(n // 100 + 1)),
        subjects=(None,) * (n // 100 + 1),
    )


def naive_epoch(win: Windows, batch: int = 64) -> float:
    torch.manual_seed(0)
    net = build_cnn_lstm(3, 2, 64, 5, 256, 2)
    opt = torch.optim.Adam(net.parameters(), lr=1e-3)
    X, Y = torch.from_numpy(win.X), torch.from_numpy(win.y_last)
    t0 = time.perf_counter()
    for i in range(0, len(X), batch):
        opt.zero_grad()
        loss = ((net(X[i : i + batch])[:, -1] - Y[i : i + batch]) ** 2).mean()
        loss.backward()
        opt.step()
    return time.perf_counter() - t0


def bench_epoch(win: Windows, threads: int) -> tuple[float, dict]:
    val = win.subset(np.arange(len(win)) < 256)
    m = get_model("cnn_lstm", seed=0, epochs=1, train_stride=1, batch_size=256, threads=threads)
    t0 = time.perf_counter()
    info = m.fit(win, val)
    return time.perf_counter() - t0, info


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--windows", type=int, default=20000)
    p.add_argument("--threads", type=int, default=1)
    p.add_argument(
        "--naive-windows",
        type=int,
        default=None,
        help="time the naive loop on fewer windows and scale (default: all)",
    )
    a = p.parse_args()
    win = synthetic_windows(a.windows, 50)
    default_threads = torch.get_num_threads()
    nn = a.naive_windows or a.windows
    t_naive = naive_epoch(win.subset(np.arange(len(win)) < nn)) * a.windows / nn
    t_fast, info = bench_epoch(win, a.threads)
    print(f"windows {a.windows} x 50 steps; cpu bf16 {_bf16_available()}; default threads {default_threads}")
    print(f"naive epoch     : {t_naive:6.1f} s{f' (scaled from {nn} windows)' if nn != a.windows else ''}")
    print(f"benchmark epoch : {t_fast:6.1f} s  (fit incl. one validation pass; {info})")
    print(
        f"ratio naive / benchmark = {t_naive / t_fast:.2f}x; target < 15 s: {'met' if t_fast < 15 else 'NOT met'}"
    )


if __name__ == "__main__":
    main()
