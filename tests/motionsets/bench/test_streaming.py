"""Streaming CNN-LSTM: sample-by-sample output equals the windowed model, survives TorchScript export."""

import numpy as np
import pytest

from motionsets.bench.models import get_model
from motionsets.bench.streaming import export_torchscript, latency_ms, stream_episode, streaming_module
from motionsets.bench.windows import make_windows
from motionsets.channels import ELBOW_CHANNELS, SHOULDER_CHANNELS

W = 20


@pytest.fixture(scope="module")
def fitted(episode_factory):
    make_episode = episode_factory
    eps = [
        make_episode(s, r, t, seed=i)
        for i, (s, r, t) in enumerate(
            [(s, r, t) for s in ("A", "B") for r in (1, 2) for t in ("reach_forward", "reach_across")]
        )
    ]
    out = {}
    for ref in ("onset", "absolute"):
        w = make_windows(eps, W, 1, SHOULDER_CHANNELS, ELBOW_CHANNELS, ref)
        m = get_model("cnn_lstm", seed=0, hidden=16, conv_channels=8, epochs=2, threads=1, bf16=False)
        m.fit(w, w)
        out[ref] = (m, eps[0], make_windows([eps[0]], W, 1, SHOULDER_CHANNELS, ELBOW_CHANNELS, ref))
    return out


@pytest.mark.parametrize("ref", ["onset", "absolute"])
def test_stream_equals_windowed_prediction_for_the_first_window(fitted, ref):
    m, ep, w = fitted[ref]
    x = np.stack([ep.channels[c] for c in SHOULDER_CHANNELS], 1)
    windowed = m.predict_windows(w)
    streamed = stream_episode(streaming_module(m, W), x)
    np.testing.assert_allclose(streamed[:W], windowed[:W], atol=5e-3)  # float32 step vs batch kernels
    # after the window is full the stream remembers further back: close, not equal
    assert np.abs(streamed[W:] - windowed[W:]).max() < 5.0


def test_torchscript_export_roundtrip(fitted, tmp_path):
    import torch

    m, ep, _ = fitted["onset"]
    x = np.stack([ep.channels[c] for c in SHOULDER_CHANNELS], 1)
    path = export_torchscript(m, W, tmp_path / "elbow.pt")
    loaded = torch.jit.load(str(path))
    np.testing.assert_allclose(
        stream_episode(loaded, x), stream_episode(streaming_module(m, W), x), atol=1e-5
    )
    lat = latency_ms(loaded, x)
    assert lat["n_samples"] == len(x) - 1 and lat["p99_ms"] > 0
