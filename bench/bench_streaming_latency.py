"""Latency of streaming elbow prediction, one 100 Hz sample in, batch 1, one thread: carried-state TorchScript
module vs the naive way (re-run the whole 50-sample window through the eager network at every sample).

    python bench/bench_streaming_latency.py [--samples 3000]

Both use the study's CNN-LSTM (Conv1d 64 x 5 -> 2 LSTM layers of 256 -> Linear) with the same weights (a
briefly fitted model), measured in the same process. Target (issue 5): p99 under 0.5 ms per sample.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from motionsets.bench.models import get_model
from motionsets.bench.streaming import export_torchscript, latency_ms
from motionsets.bench.windows import Windows

W = 50


def _fitted():
    rng = np.random.default_rng(0)
    x = rng.normal(0, 20, (512, W, 3)).astype(np.float32)
    y = np.concatenate([x[..., :1], x[..., 1:2] * 0.5], -1).astype(np.float32)
    win = Windows(
        X=x,
        Y=y,
        episode=np.zeros(512, int),
        t=np.arange(512),
        inputs=("a", "b", "c"),
        outputs=("d", "e"),
        reference="onset",
        episode_ids=("e",),
        subjects=(None,),
    )
    m = get_model("cnn_lstm", seed=0, epochs=1, threads=1)
    m.fit(win, win)
    return m


def naive_latency(m, x: np.ndarray) -> np.ndarray:
    """Per sample: keep the last W samples, normalise, run the eager network over the window."""
    torch.set_num_threads(1)
    buf = np.repeat(x[:1], W, axis=0)
    out = []
    with torch.no_grad():
        for row in x:
            t0 = time.perf_counter_ns()
            buf = np.concatenate([buf[1:], row[None]])
            xn = torch.from_numpy(m._inputs((buf - x[0])[None]))
            m.net_(xn)[:, -1]
            out.append((time.perf_counter_ns() - t0) / 1e6)
    return np.asarray(out[1:])


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--samples", type=int, default=3000)
    a = p.parse_args()
    torch.set_num_threads(1)
    m = _fitted()
    rng = np.random.default_rng(1)
    x = np.cumsum(rng.normal(0, 0.5, (a.samples, 3)), 0).astype(np.float32)
    naive = naive_latency(m, x)
    with tempfile.TemporaryDirectory() as d:
        path = export_torchscript(m, W, Path(d) / "elbow.pt")
        module = torch.jit.load(str(path))
        latency_ms(module, x[:200])  # warm the JIT
        lat = latency_ms(module, x, repeats=1, threads=1)
    print(f"samples {a.samples}, batch 1, 1 thread")
    print(
        f"naive (window re-run, eager): p50 {np.percentile(naive, 50):.3f} ms  p99 {np.percentile(naive, 99):.3f} ms"
    )
    print(
        f"streaming (TorchScript, state carried): p50 {lat['p50_ms']:.3f} ms  p99 {lat['p99_ms']:.3f} ms  "
        f"max {lat['max_ms']:.3f} ms  first sample after reset {lat['first_sample_ms']:.3f} ms"
    )
    print(
        f"ratio naive / streaming p50 = {np.percentile(naive, 50) / lat['p50_ms']:.1f}x; "
        f"p99 < 0.5 ms: {'met' if lat['p99_ms'] < 0.5 else 'NOT met'}"
    )


if __name__ == "__main__":
    main()
