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
        # The step is written out as matrix-vector products (the conv column, then per LSTM layer one product
        # for the 4 gates) rather than calling nn.Conv1d / nn.LSTM: for batch 1 and one time step the
        # per-call overhead of those modules dominates (0.8 ms vs 0.1 ms of arithmetic here).
        def __init__(self):
            super().__init__()
            f32 = torch.float32
            self.kernel = int(net.kernel)
            self.warmup = int(window) - 1
            self.onset = reference == "onset"
            n_in = int(net.conv.in_channels)
            self.n_layers = int(net.lstm.num_layers)
            hidden = int(net.lstm.hidden_size)
            with torch.no_grad():
                self.register_buffer(
                    "conv_w", net.conv.weight.detach().reshape(net.conv.out_channels, -1).clone()
                )
                self.register_buffer("conv_b", net.conv.bias.detach().clone())
                w_ih, w_hh, b = [], [], []
                for k in range(self.n_layers):
                    w_ih.append(getattr(net.lstm, f"weight_ih_l{k}").detach().clone())
                    w_hh.append(getattr(net.lstm, f"weight_hh_l{k}").detach().clone())
                    b.append(
                        (getattr(net.lstm, f"bias_ih_l{k}") + getattr(net.lstm, f"bias_hh_l{k}")).detach()
                    )
                self.w_ih = w_ih
                self.w_hh = w_hh
                self.b = b
                self.register_buffer("head_w", net.head.weight.detach().clone())
                self.register_buffer("head_b", net.head.bias.detach().clone())
            self.register_buffer("x_mean", torch.tensor(model.xs_.mean, dtype=f32))
            self.register_buffer("x_std", torch.tensor(model.xs_.std, dtype=f32))
            self.register_buffer("y_mean", torch.tensor(model.ys_.mean, dtype=f32))
            self.register_buffer("y_std", torch.tensor(model.ys_.std, dtype=f32))
            self.register_buffer("buf", torch.zeros(n_in, self.kernel))  # channels x time, newest last
            self.register_buffer("x0", torch.zeros(n_in))
            self.register_buffer("h", torch.zeros(self.n_layers, hidden))
            self.register_buffer("c", torch.zeros(self.n_layers, hidden))
            self.register_buffer("started", torch.zeros(1, dtype=torch.bool))

        @torch.jit.export
        def reset(self):
            self.started.fill_(False)
            self.h.zero_()
            self.c.zero_()

        def _step(self) -> torch.Tensor:
            z = torch.relu(torch.addmv(self.conv_b, self.conv_w, self.buf.reshape(-1)))
            k = 0
            for w_ih, w_hh, b in zip(self.w_ih, self.w_hh, self.b, strict=True):
                gates = torch.addmv(torch.addmv(b, w_ih, z), w_hh, self.h[k])
                i, f, g, o = gates.chunk(4)
                c = torch.sigmoid(f) * self.c[k] + torch.sigmoid(i) * torch.tanh(g)
                h = torch.sigmoid(o) * torch.tanh(c)
                self.c[k] = c
                self.h[k] = h
                z = h
                k += 1  # noqa: SIM113 - TorchScript cannot enumerate a zip of lists
            return z

        def forward(self, sample: torch.Tensor) -> torch.Tensor:
            x = sample.reshape(-1).to(torch.float32)
            first = not bool(self.started[0])
            if first:
                self.x0.copy_(x)
                self.started.fill_(True)
            if self.onset:
                x = x - self.x0
            xn = (x - self.x_mean) / self.x_std
            if first:
                self.buf.copy_(xn.unsqueeze(1).expand(xn.shape[0], self.kernel))
                for _ in range(self.warmup):  # the rest before onset, as in the windows' padding
                    self._step()
            else:
                self.buf.copy_(torch.cat([self.buf[:, 1:], xn.unsqueeze(1)], 1))
            h = self._step()
            return torch.addmv(self.head_b, self.head_w, h) * self.y_std + self.y_mean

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
    return {
        "p50_ms": float(np.percentile(a, 50)),
        "p90_ms": float(np.percentile(a, 90)),
        "p99_ms": float(np.percentile(a, 99)),
        "max_ms": float(a.max()),
        "first_sample_ms": float(np.mean(first)),
        "n_samples": int(a.size),
        "threads": threads,
    }
