"""Streaming inference of a trained CNN-LSTM: one new 100 Hz shoulder sample in, the elbow out.

The streaming module keeps the last ``kernel`` normalised samples for the causal convolution and carries the
LSTM's hidden and cell state from one sample to the next, so each step costs one convolution column and one
LSTM step instead of re-running a whole window. It is a ``torch.nn.Module`` that TorchScript compiles
(:func:`export_torchscript`); a device loads the file with ``torch.jit.load`` and needs no motionsets.

Call ``reset()`` at movement onset, then ``forward(sample)`` once per sample (shape (3,) or (1, 3), degrees, in
the model's input channel order). On the first sample after a reset the module first feeds ``window - 1``
copies of it (the arm at rest before onset, as the padding of the benchmark's windows), so for the first
``window`` samples the stream returns exactly what the windowed model returns; after that the stream remembers
further back than the window (state carried, never truncated). With ``reference="onset"`` the module
subtracts the first sample from the inputs and returns the change of the elbow since onset; add the elbow
angle the device measured at onset to get the absolute angle.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import numpy as np

from motionsets.bench.models import CNNLSTM, ModelError, _torch

__all__ = ["export_torchscript", "latency_ms", "stream_episode", "streaming_module"]


def streaming_module(model: CNNLSTM, window: int):
    """A TorchScript-compatible streaming form of a fitted :class:`~motionsets.bench.models.CNNLSTM`."""
    torch = _torch()
    if not isinstance(model, CNNLSTM) or not hasattr(model, "net_"):
        raise ModelError("streaming_module needs a fitted CNNLSTM")
    net = model.net_
    reference = model._signature[2]

    class Streaming(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.conv = net.conv
            self.lstm = net.lstm
            self.head = net.head
            self.kernel = int(net.kernel)
            self.warmup = int(window) - 1
            self.onset = reference == "onset"
            f32 = torch.float32
            self.register_buffer("x_mean", torch.tensor(model.xs_.mean, dtype=f32))
            self.register_buffer("x_std", torch.tensor(model.xs_.std, dtype=f32))
            self.register_buffer("y_mean", torch.tensor(model.ys_.mean, dtype=f32))
            self.register_buffer("y_std", torch.tensor(model.ys_.std, dtype=f32))
            n_in = int(net.conv.in_channels)
            layers, hidden = int(net.lstm.num_layers), int(net.lstm.hidden_size)
            self.register_buffer("buf", torch.zeros(self.kernel, n_in))
            self.register_buffer("x0", torch.zeros(n_in))
            self.register_buffer("h", torch.zeros(layers, 1, hidden))
            self.register_buffer("c", torch.zeros(layers, 1, hidden))
            self.register_buffer("started", torch.zeros(1, dtype=torch.bool))

        @torch.jit.export
        def reset(self):
            self.started.fill_(False)
            self.h.zero_()
            self.c.zero_()

        def _conv_step(self, buf: torch.Tensor) -> torch.Tensor:  # (kernel, C_in) -> (1, 1, conv_channels)
            z = torch.relu(self.conv(buf.t().unsqueeze(0)))  # (1, conv, 1)
            return z.transpose(1, 2)

        def forward(self, sample: torch.Tensor) -> torch.Tensor:
            x = sample.reshape(-1).to(torch.float32)
            if not bool(self.started[0]):
                self.x0.copy_(x)
            if self.onset:
                x = x - self.x0
            xn = (x - self.x_mean) / self.x_std
            if not bool(self.started[0]):
                self.started.fill_(True)
                self.buf.copy_(xn.unsqueeze(0).expand(self.kernel, xn.shape[0]))
                if self.warmup > 0:  # the rest before onset, as in the windows' padding
                    z = self._conv_step(self.buf).expand(1, self.warmup, self.conv.out_channels)
                    _, (h, c) = self.lstm(z.contiguous(), (self.h, self.c))
                    self.h.copy_(h)
                    self.c.copy_(c)
            else:
                self.buf.copy_(torch.cat([self.buf[1:], xn.unsqueeze(0)], 0))
            out, (h, c) = self.lstm(self._conv_step(self.buf), (self.h, self.c))
            self.h.copy_(h)
            self.c.copy_(c)
            return self.head(out[0, -1]) * self.y_std + self.y_mean

    m = Streaming()
    m.eval()
    return m


def export_torchscript(model: CNNLSTM, window: int, path: str | Path) -> Path:
    """Compile the streaming form with TorchScript and save it atomically to ``path`` (a ``.pt`` file)."""
    torch = _torch()
    path = Path(path)
    scripted = torch.jit.script(streaming_module(model, window))
    tmp = path.with_name(path.name + ".tmp")
    path.parent.mkdir(parents=True, exist_ok=True)
    scripted.save(str(tmp))
    tmp.replace(path)
    return path


def stream_episode(module, x: np.ndarray) -> np.ndarray:
    """Run a streaming module over one episode's inputs (T, C_in) from a reset; returns (T, C_out)."""
    torch = _torch()
    module.reset()
    out = []
    with torch.inference_mode():
        for row in torch.from_numpy(np.asarray(x, dtype=np.float32)):
            out.append(module(row).numpy().copy())
    return np.stack(out).astype(np.float64)


def latency_ms(module, x: np.ndarray, repeats: int = 1, threads: int = 1) -> dict[str, Any]:
    """Per-sample latency of a streaming module (batch 1, ``threads`` torch threads) over the samples ``x``
    (T, C_in), after the first one (which pays the warm-up), in ms: p50, p90, p99, max, and the first sample."""
    torch = _torch()
    torch.set_num_threads(threads)
    xs = torch.from_numpy(np.asarray(x, dtype=np.float32))
    times, first = [], []
    with torch.inference_mode():
        for _ in range(repeats):
            module.reset()
            for i, row in enumerate(xs):
                t0 = time.perf_counter_ns()
                module(row)
                dt = (time.perf_counter_ns() - t0) / 1e6
                (first if i == 0 else times).append(dt)
    a = np.asarray(times)
    return {"p50_ms": float(np.percentile(a, 50)), "p90_ms": float(np.percentile(a, 90)),
            "p99_ms": float(np.percentile(a, 99)), "max_ms": float(a.max()), "first_sample_ms": float(np.mean(first)),
            "n_samples": int(a.size), "threads": threads}
