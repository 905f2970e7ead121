"""Registry and models: every registered model learns a known shoulder->elbow map and refuses bad input."""

import numpy as np
import pytest

import motionsets.bench.ensemble  # noqa: F401 - registers "ensemble"
from motionsets.bench.models import MODELS, BenchModel, ModelError, get_model, register_model
from motionsets.bench.windows import WindowsError, make_windows
from motionsets.channels import ELBOW_CHANNELS, SHOULDER_CHANNELS

FAST = {
    "cnn_lstm": {
        "hidden": 16,
        "conv_channels": 8,
        "epochs": 40,
        "threads": 1,
        "train_stride": 5,
        "batch_size": 16,
        "lr": 3e-3,
    },
    "mlp": {"hidden": 32, "epochs": 80, "threads": 1},
    "rbf": {"n_centres": 16},
}
FAST["ensemble"] = {"member_settings": {k: FAST[k] for k in ("mlp", "cnn_lstm")}}


def _split(eps):
    tr = [e for e in eps if e.meta.subject != "S03" and e.meta.rep != 3]
    va = [e for e in eps if e.meta.subject != "S03" and e.meta.rep == 3]
    te = [e for e in eps if e.meta.subject == "S03"]

    def w(E):
        return make_windows(E, 20, 1, SHOULDER_CHANNELS, ELBOW_CHANNELS, "onset")

    return w(tr), w(va), w(te)


def test_windows_are_causal_padded_and_end_at_the_reach_end(tiny_episodes):
    ep = tiny_episodes[0]
    w = make_windows([ep], 20, 7, SHOULDER_CHANNELS, ELBOW_CHANNELS, "absolute")
    assert w.t[-1] == ep.n_frames - 1  # the reach end is always a window end
    assert np.all(np.diff(w.t) == 7)
    flex = ep.channels["shoulder_flexion_deg"]
    first = w.X[0, :, 0]  # window ending at t[0]: padded with the first sample
    assert np.allclose(first[: 20 - 1 - w.t[0]], flex[0])
    assert np.allclose(w.X[-1, :, 0], flex[-20:])
    on = make_windows([ep], 20, 7, SHOULDER_CHANNELS, ELBOW_CHANNELS, "onset")
    assert np.allclose(on.X[-1, -1], w.X[-1, -1] - w.X[0, 0])


def test_windows_refuse_missing_channel_and_empty_split(tiny_episodes):
    with pytest.raises(WindowsError, match="no channel wrist_flexion_deg"):
        make_windows(tiny_episodes, 10, 1, ["wrist_flexion_deg"], ELBOW_CHANNELS)
    with pytest.raises(WindowsError, match="empty split"):
        make_windows([], 10, 1, SHOULDER_CHANNELS, ELBOW_CHANNELS)


@pytest.mark.parametrize("name", sorted(MODELS))
def test_every_model_beats_mean_posture_on_a_learnable_map(name, tiny_episodes):
    tr, va, te = _split(tiny_episodes)
    base = get_model("mean_posture")
    base.fit(tr, va)
    base_err = np.sqrt(np.mean((base.predict_windows(te) - te.y_last) ** 2))
    m = get_model(name, seed=0, **FAST.get(name, {}))
    m.fit(tr, va)
    y = m.predict_windows(te)
    err = np.sqrt(np.mean((y - te.y_last) ** 2))
    assert y.shape == (len(te), 2)
    if name != "mean_posture":
        assert err < 0.5 * base_err, (name, err, base_err)


def test_mismatched_channels_between_train_and_test_are_refused(tiny_episodes):
    tr, va, _ = _split(tiny_episodes)
    m = get_model("ridge")
    m.fit(tr, va)
    other = make_windows(
        tiny_episodes,
        20,
        1,
        ("shoulder_flexion_deg", "shoulder_rotation_deg", "shoulder_abduction_deg"),
        ELBOW_CHANNELS,
        "onset",
    )
    with pytest.raises(ModelError, match="do not match training"):
        m.predict_windows(other)
    absolute = make_windows(tiny_episodes, 20, 1, SHOULDER_CHANNELS, ELBOW_CHANNELS, "absolute")
    with pytest.raises(ModelError, match="reference"):
        m.predict_windows(absolute)


def test_a_model_producing_nan_is_refused_by_name(tiny_episodes):
    @register_model("test_nan_model")
    class NaNModel(BenchModel):
        def fit(self, train, val):
            self.check_fit_input(train, val)
            return {}

        def predict(self, X):
            return np.full((X.shape[0], 2), np.nan)

    try:
        tr, va, te = _split(tiny_episodes)
        m = get_model("test_nan_model")
        m.fit(tr, va)
        with pytest.raises(ModelError, match="test_nan_model: predictions contain .* NaN"):
            m.predict_windows(te)
    finally:
        MODELS.pop("test_nan_model")


def test_unknown_model_and_setting_are_named():
    with pytest.raises(ModelError, match="unknown model 'nope'.*ridge"):
        get_model("nope")
    with pytest.raises(ModelError, match="no setting hiden"):
        get_model("cnn_lstm", hiden=3)


def test_cnn_lstm_is_deterministic_for_a_seed(tiny_episodes):
    tr, va, te = _split(tiny_episodes)
    kw = {**FAST["cnn_lstm"], "epochs": 3, "bf16": False}
    a, b = get_model("cnn_lstm", seed=3, **kw), get_model("cnn_lstm", seed=3, **kw)
    a.fit(tr, va)
    b.fit(tr, va)
    np.testing.assert_array_equal(a.predict_windows(te), b.predict_windows(te))


def test_hop_plan_maps_every_window_to_an_anchor_within_the_hop(tiny_episodes):
    from motionsets.bench.models import hop_plan

    w = make_windows(tiny_episodes[:3], 20, 1, SHOULDER_CHANNELS, ELBOW_CHANNELS, "onset")
    anchor, back = hop_plan(w.episode, w.t, 7)
    assert np.all(w.episode[anchor] == w.episode)  # never another episode's window
    assert np.all(w.t[anchor] - w.t == back) and np.all((back >= 0) & (back < 7))
    assert np.all(back[anchor] == 0)  # an anchor predicts itself
    for e in np.unique(w.episode):  # the reach end is an anchor; anchors lie 7 samples apart
        ts = np.sort(np.unique(w.t[anchor[w.episode == e]]))
        assert ts[-1] == w.t[w.episode == e].max() and np.all(np.diff(ts) == 7)
    assert np.array_equal(hop_plan(w.episode, w.t, 1)[0], np.arange(len(w)))


def test_cnn_lstm_predict_hop_reads_the_same_network_inside_anchor_windows(tiny_episodes):
    from motionsets.bench.models import hop_plan

    tr, va, te = _split(tiny_episodes)
    m = get_model("cnn_lstm", seed=0, **{**FAST["cnn_lstm"], "epochs": 3, "predict_hop": 5})
    m.fit(tr, va)
    hopped, exact = m.predict_windows(te), m.predict(te.X)
    anchor, back = hop_plan(te.episode, te.t, 5)
    np.testing.assert_allclose(hopped[back == 0], exact[back == 0], atol=1e-4)  # anchors: the window itself
    # elsewhere: the same window shortened by `back` oldest samples; a step inside the anchor's output
    import torch

    Xn = torch.from_numpy(m._inputs(te.X))
    i = int(np.flatnonzero(back == 3)[0])
    with torch.no_grad():
        step = m.net_(Xn[anchor[i] : anchor[i] + 1])[0, -1 - 3].numpy()
    np.testing.assert_allclose(hopped[i], m.ys_.inverse(step[None].astype(np.float64))[0], atol=1e-4)
    with pytest.raises(ModelError, match="exceeds the window"):
        get_model("cnn_lstm", seed=0, **{**FAST["cnn_lstm"], "epochs": 1, "predict_hop": 99}).fit(tr, va)
