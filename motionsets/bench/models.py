"""Elbow-from-shoulder predictors of the benchmark, behind a registry.

A model is one class registered with :func:`register_model`::

    @register_model("my_model")
    class MyModel(BenchModel):
        def fit(self, train: Windows, val: Windows) -> dict: ...      # returns fit info (epochs, val loss)
        def predict(self, X: np.ndarray) -> np.ndarray: ...            # (N, W, C_in) -> (N, C_out)

``fit`` gets causal windows (see :mod:`motionsets.bench.windows`) and a validation part of the *training*
data (the benchmark never shows a model its test subjects); ``predict`` gets windows and returns the elbow at
each window's last sample, in degrees. Constructors take ``seed`` plus keyword settings; every normalisation
is fitted on the training windows only.

Registered: ``mean_posture`` (sanity floor), ``ridge``, ``mlp``, ``rbf`` (radial basis function network, the
earlier literature's model) and ``cnn_lstm`` (the study's: one Conv1d, two LSTM layers of 256 units, a dense
output, Adam, early stopping). torch is imported inside the models that use it.
"""

from __future__ import annotations

import copy
import time
from collections.abc import Callable
from typing import Any, ClassVar

import numpy as np

from motionsets.bench.windows import Windows
from motionsets.store.errors import MotionsetsError

__all__ = [
    "CNNLSTM",
    "MLP",
    "MODELS",
    "BenchModel",
    "MeanPosture",
    "ModelError",
    "RBFNetwork",
    "Ridge",
    "get_model",
    "hop_plan",
    "register_model",
    "window_features",
]

MODELS: dict[str, type[BenchModel]] = {}


class ModelError(MotionsetsError, ValueError):
    """A model refused its input (channels that differ from training, empty windows) or produced NaN."""


def register_model(name: str) -> Callable[[type], type]:
    """Class decorator: make ``cls`` available to the benchmark as ``name``."""

    def deco(cls: type) -> type:
        if name in MODELS and MODELS[name] is not cls:
            raise ValueError(f"a model named {name!r} is already registered ({MODELS[name].__qualname__})")
        cls.name = name
        MODELS[name] = cls
        return cls

    return deco


def get_model(name: str, seed: int = 0, **settings: Any) -> BenchModel:
    if name not in MODELS:
        raise ModelError(f"unknown model {name!r}; registered: {', '.join(sorted(MODELS))}")
    return MODELS[name](seed=seed, **settings)


class BenchModel:
    """Base class: stores the settings, checks channels between fit and predict, refuses NaN output."""

    name: ClassVar[str] = "base"
    defaults: ClassVar[dict[str, Any]] = {}
    #: True when the fit does not depend on the seed: the benchmark fits it once and reports it for every seed.
    deterministic: ClassVar[bool] = False

    def __init__(self, seed: int = 0, **settings: Any):
        unknown = set(settings) - set(self.defaults)
        if unknown:
            raise ModelError(
                f"{type(self).__name__} has no setting {', '.join(sorted(unknown))}; "
                f"settings: {', '.join(sorted(self.defaults)) or 'none'}"
            )
        self.seed = int(seed)
        self.settings = {**self.defaults, **settings}
        self._signature: tuple | None = None

    # --- the interface -------------------------------------------------------------------------------------
    def fit(self, train: Windows, val: Windows) -> dict[str, Any]:
        raise NotImplementedError

    def predict(self, X: np.ndarray) -> np.ndarray:
        raise NotImplementedError

    @classmethod
    def member_specs(cls, settings: dict[str, Any]) -> list[tuple[str, dict[str, Any]]]:
        """A model built from other registered models returns their (name, settings), and a ``combine``
        static method; the benchmark then averages predictions it already has instead of refitting."""
        return []

    # --- helpers for subclasses and the benchmark ----------------------------------------------------------
    def check_fit_input(self, train: Windows, val: Windows) -> None:
        if len(train) == 0:
            raise ModelError(f"{self.name}: no training windows (empty split)")
        if len(val) == 0:
            raise ModelError(f"{self.name}: no validation windows (empty split)")
        if (train.inputs, train.outputs) != (val.inputs, val.outputs) or train.X.shape[1] != val.X.shape[1]:
            raise ModelError(
                f"{self.name}: validation channels/window {val.inputs}->{val.outputs} "
                f"(W={val.X.shape[1]}) differ from training {train.inputs}->{train.outputs} "
                f"(W={train.X.shape[1]})"
            )
        self._signature = (train.inputs, train.outputs, train.reference, train.X.shape[1])

    def check_test(self, test: Windows) -> None:
        """Refuse test windows whose channels, reference or window length differ from training."""
        if self._signature is None:
            raise ModelError(f"{self.name}: predict before fit")
        got = (test.inputs, test.outputs, test.reference, test.X.shape[1])
        if got != self._signature:
            raise ModelError(
                f"{self.name}: test windows (inputs {got[0]}, outputs {got[1]}, reference {got[2]!r}, W={got[3]}) "
                f"do not match training (inputs {self._signature[0]}, outputs {self._signature[1]}, "
                f"reference {self._signature[2]!r}, W={self._signature[3]})"
            )
        if len(test) == 0:
            raise ModelError(f"{self.name}: no test windows (empty split)")

    def predict_windows(self, test: Windows) -> np.ndarray:
        """``predict`` with the channel check before and a NaN check after."""
        self.check_test(test)
        y = np.asarray(self._predict_test(test), dtype=np.float64)
        if y.shape != (len(test), len(test.outputs)):
            raise ModelError(
                f"{self.name}: predict returned shape {y.shape}, expected {(len(test), len(test.outputs))}"
            )
        if not np.isfinite(y).all():
            raise ModelError(
                f"{self.name}: predictions contain {int((~np.isfinite(y)).sum())} NaN/inf values "
                "(diverged training?)"
            )
        return y

    def _predict_test(self, test: Windows) -> np.ndarray:
        """The predictions of ``predict_windows`` (a model that can use the windows' episode/sample map to
        predict faster overrides this; the default is ``predict(test.X)``)."""
        return self.predict(test.X)


def hop_plan(episode: np.ndarray, t: np.ndarray, hop: int) -> tuple[np.ndarray, np.ndarray]:
    """Which window's outputs predict each window, for a sequence model evaluated every ``hop`` samples.

    Per episode, from its last window backwards: a window becomes an *anchor* when no anchor lies within
    ``hop - 1`` samples after it; every window is predicted by the first anchor at or after it, at the step
    ``back`` samples before that anchor's end. The prediction of sample ``t`` then sees the last ``W - back``
    samples of its window (``back < hop``). Returns ``(anchor, back)``, both (N,) int.
    """
    if hop < 1:
        raise ModelError(f"predict_hop must be >= 1, got {hop}")
    anchor = np.arange(len(t))
    back = np.zeros(len(t), dtype=np.int64)
    if hop == 1:
        return anchor, back
    for e in np.unique(episode):
        idx = np.flatnonzero(episode == e)
        order = idx[np.argsort(-t[idx], kind="stable")]
        a = order[0]
        for i in order:
            if t[a] - t[i] >= hop:
                a = i
            anchor[i] = a
            back[i] = t[a] - t[i]
    return anchor, back


# --------------------------------------------------------------------------------------------------------------
# Baselines
# --------------------------------------------------------------------------------------------------------------

#: Lags (samples at 100 Hz) of the change features: x_t - x_{t-lag}.
FEATURE_LAGS = (5, 10, 20)


def window_features(X: np.ndarray, lags: tuple[int, ...] = FEATURE_LAGS) -> np.ndarray:
    """Hand-made features of each window for the non-recurrent baselines: the current sample, its change over
    each lag, and its change since the window's first sample (the movement onset in short trials, thanks to
    the padding). (N, W, C) -> (N, C * (2 + len(lags)))."""
    last = X[:, -1]
    w = X.shape[1]
    parts = [last] + [last - X[:, max(w - 1 - lag, 0)] for lag in lags] + [last - X[:, 0]]
    return np.concatenate(parts, axis=1).astype(np.float64)


class _Standardizer:
    def __init__(self, a: np.ndarray):
        self.mean = a.mean(axis=0)
        self.std = a.std(axis=0)
        self.std[self.std < 1e-8] = 1.0

    def __call__(self, a: np.ndarray) -> np.ndarray:
        return (a - self.mean) / self.std

    def inverse(self, a: np.ndarray) -> np.ndarray:
        return a * self.std + self.mean


@register_model("mean_posture")
class MeanPosture(BenchModel):
    """Predicts the mean elbow posture of the training windows, whatever the shoulder does (sanity floor)."""

    deterministic: ClassVar[bool] = True

    def fit(self, train: Windows, val: Windows) -> dict[str, Any]:
        self.check_fit_input(train, val)
        self.mean_ = train.y_last.astype(np.float64).mean(axis=0)
        return {}

    def predict(self, X: np.ndarray) -> np.ndarray:
        return np.repeat(self.mean_[None, :], X.shape[0], axis=0)


def _ridge_solve(F: np.ndarray, Y: np.ndarray, alpha: float) -> np.ndarray:
    A = F.T @ F + alpha * np.eye(F.shape[1])
    A[-1, -1] -= alpha  # bias column (last) is not penalised
    return np.linalg.solve(A, F.T @ Y)


def _fit_per_output(F, Fv, Y, Yv, alphas) -> tuple[list[float], np.ndarray, float]:
    """Ridge weights with the penalty chosen on the validation windows separately for each output joint
    (forearm pronation, barely predictable, wants far more shrinkage than elbow flexion)."""
    Y, Yv = np.asarray(Y, dtype=np.float64), np.asarray(Yv, dtype=np.float64)
    W = np.zeros((F.shape[1], Y.shape[1]))
    chosen, errs = [], []
    sols = {a: _ridge_solve(F, Y, a) for a in alphas}
    for j in range(Y.shape[1]):
        err, a = min((float(np.mean((Fv @ sols[a][:, j] - Yv[:, j]) ** 2)), a) for a in alphas)
        W[:, j] = sols[a][:, j]
        chosen.append(float(a))
        errs.append(err)
    return chosen, W, float(np.mean(errs))


@register_model("ridge")
class Ridge(BenchModel):
    """Ridge regression on :func:`window_features` (standardised); alpha picked on the validation windows."""

    defaults: ClassVar[dict[str, Any]] = {"alphas": (0.01, 0.1, 1.0, 10.0, 100.0, 1e3, 1e4, 1e5)}
    deterministic: ClassVar[bool] = True

    def _design(self, X: np.ndarray) -> np.ndarray:
        F = self.fs_(window_features(X))
        return np.concatenate([F, np.ones((F.shape[0], 1))], axis=1)

    def fit(self, train: Windows, val: Windows) -> dict[str, Any]:
        self.check_fit_input(train, val)
        self.fs_ = _Standardizer(window_features(train.X))
        F, Fv = self._design(train.X), self._design(val.X)
        self.alpha_, self.W_, val_mse = _fit_per_output(
            F, Fv, train.y_last, val.y_last, self.settings["alphas"]
        )
        return {"alpha": self.alpha_, "val_mse": val_mse}

    def predict(self, X: np.ndarray) -> np.ndarray:
        return self._design(X) @ self.W_


@register_model("rbf")
class RBFNetwork(BenchModel):
    """Radial basis function network: Gaussian units on k-means centres of the standardised features, width
    the median distance between centres, linear (ridge) read-out with alpha picked on validation."""

    defaults: ClassVar[dict[str, Any]] = {
        "n_centres": 64,
        "kmeans_iters": 25,
        "alphas": (1e-3, 1e-2, 0.1, 1.0, 10.0, 100.0, 1e3),
    }

    def _hidden(self, X: np.ndarray) -> np.ndarray:
        F = self.fs_(window_features(X))
        d2 = ((F[:, None, :] - self.centres_[None]) ** 2).sum(-1)
        H = np.exp(-d2 / (2 * self.width_**2))
        return np.concatenate([H, F, np.ones((F.shape[0], 1))], axis=1)

    def fit(self, train: Windows, val: Windows) -> dict[str, Any]:
        self.check_fit_input(train, val)
        rng = np.random.default_rng(self.seed)
        F0 = window_features(train.X)
        self.fs_ = _Standardizer(F0)
        F = self.fs_(F0)
        k = min(self.settings["n_centres"], len(F))
        Fk = F[rng.choice(len(F), min(len(F), 3000), replace=False)]  # k-means on a subsample (speed)
        C = Fk[rng.choice(len(Fk), k, replace=False)].copy()
        for _ in range(self.settings["kmeans_iters"]):
            lab = ((Fk[:, None, :] - C[None]) ** 2).sum(-1).argmin(1)
            for j in range(k):
                if (lab == j).any():
                    C[j] = Fk[lab == j].mean(0)
        self.centres_ = C
        dc = np.sqrt(((C[:, None] - C[None]) ** 2).sum(-1))
        self.width_ = float(np.median(dc[np.triu_indices(k, 1)])) if k > 1 else 1.0
        H, Hv = self._hidden(train.X), self._hidden(val.X)
        self.alpha_, self.W_, val_mse = _fit_per_output(
            H, Hv, train.y_last, val.y_last, self.settings["alphas"]
        )
        return {"alpha": self.alpha_, "val_mse": val_mse, "n_centres": k}

    def predict(self, X: np.ndarray) -> np.ndarray:
        return self._hidden(X) @ self.W_


# --------------------------------------------------------------------------------------------------------------
# torch models
# --------------------------------------------------------------------------------------------------------------


def _torch():
    try:
        import torch
    except ImportError as err:  # pragma: no cover - torch is a core dependency
        raise ImportError("the neural benchmark models need torch: pip install 'torch==2.13.0'") from err
    return torch


def _bf16_available() -> bool:
    """bfloat16 autocast pays on CPUs with AMX/AVX512-BF16 (3x faster LSTM training here); else fp32."""
    return _cpu_has("amx_bf16") or _cpu_has("avx512_bf16")


def _cpu_has(flag: str) -> bool:
    try:
        with open("/proc/cpuinfo") as f:
            return flag in f.read()
    except OSError:
        return False


class _TorchModel(BenchModel):
    """Shared training loop: Adam, minibatches, early stopping on validation loss, best weights restored."""

    defaults: ClassVar[dict[str, Any]] = {
        "epochs": 60,
        "patience": 6,
        "batch_size": 256,
        "lr": 1e-3,
        "weight_decay": 0.0,
        "threads": None,
        "bf16": None,
        "time_budget_s": None,
    }

    def _build(self, n_in: int, n_out: int):
        raise NotImplementedError

    def _fit_input_norm(self, train: Windows) -> None:
        """Fit the input normalisation on the training windows (default: per channel over all samples)."""
        self.xs_ = _Standardizer(train.X.reshape(-1, train.X.shape[-1]).astype(np.float64))

    def _inputs(self, X: np.ndarray) -> np.ndarray:
        """Windows in degrees -> the normalised network input (float32)."""
        return self.xs_(X).astype(np.float32)

    def _train_arrays(self, train: Windows) -> tuple[np.ndarray, np.ndarray]:
        raise NotImplementedError

    def _loss(self, torch, net, xb, yb):
        raise NotImplementedError

    def _forward_last(self, net, xb):
        raise NotImplementedError

    def fit(self, train: Windows, val: Windows) -> dict[str, Any]:
        torch = _torch()
        self.check_fit_input(train, val)
        s = self.settings
        if s["threads"]:
            torch.set_num_threads(int(s["threads"]))
        torch.manual_seed(self.seed)
        rng = np.random.default_rng(self.seed)
        self._fit_input_norm(train)
        self.ys_ = _Standardizer(train.Y.reshape(-1, train.Y.shape[-1]).astype(np.float64))
        Xtr, Ytr = self._train_arrays(train)
        Xtr = torch.from_numpy(self._inputs(Xtr))
        Ytr = torch.from_numpy(self.ys_(Ytr).astype(np.float32))
        Xv = torch.from_numpy(self._inputs(val.X))
        Yv = torch.from_numpy(self.ys_(val.y_last).astype(np.float32))
        val_plan = self._plan(val)
        self.net_ = self._build(Xtr.shape[-1], train.Y.shape[-1])
        opt = torch.optim.Adam(self.net_.parameters(), lr=s["lr"], weight_decay=s["weight_decay"])
        bf16 = _bf16_available() if s["bf16"] is None else bool(s["bf16"])
        best, best_state, bad, history = np.inf, None, 0, []
        t0 = time.perf_counter()
        n = Xtr.shape[0]
        bs = int(s["batch_size"])
        for epoch in range(int(s["epochs"])):
            self.net_.train()
            perm = torch.from_numpy(rng.permutation(n))
            for i in range(0, n, bs):
                idx = perm[i : i + bs]
                opt.zero_grad(set_to_none=True)
                with torch.autocast("cpu", dtype=torch.bfloat16, enabled=bf16):
                    loss = self._loss(torch, self.net_, Xtr[idx], Ytr[idx])
                loss.backward()
                opt.step()
            val_mse = float(((self._predict_norm(Xv, val_plan) - Yv) ** 2).mean())
            history.append(val_mse)
            if not np.isfinite(val_mse):
                raise ModelError(
                    f"{self.name}: validation loss became {val_mse} at epoch {epoch + 1} (training diverged)"
                )
            if val_mse < best - 1e-6:
                best, best_state, bad = val_mse, copy.deepcopy(self.net_.state_dict()), 0
            else:
                bad += 1
                if bad >= int(s["patience"]):
                    break
            if s["time_budget_s"] and time.perf_counter() - t0 > float(s["time_budget_s"]):
                break
        if best_state is not None:
            self.net_.load_state_dict(best_state)
        self.net_.eval()
        return {
            "epochs": len(history),
            "best_epoch": int(np.argmin(history)) + 1,
            "train_windows": int(n),
            "val_mse_norm": float(best),
            "fit_s": time.perf_counter() - t0,
            "bf16": bf16,
        }

    def _plan(self, windows: Windows) -> tuple[np.ndarray, np.ndarray] | None:
        """How ``windows`` are evaluated: None, each window on its own (models without a hop)."""
        return None

    def _predict_norm(self, Xn, plan: tuple[np.ndarray, np.ndarray] | None = None, batch: int = 2048):
        """Normalised predictions of normalised windows; with a :func:`hop_plan`, only the anchors run."""
        torch = _torch()
        self.net_.eval()
        out = []
        if plan is None:
            with torch.no_grad():
                for i in range(0, Xn.shape[0], batch):
                    out.append(self._forward_last(self.net_, Xn[i : i + batch]))
            return torch.cat(out)
        anchor, back = plan
        uniq, inv = np.unique(anchor, return_inverse=True)
        with torch.no_grad():
            for i in range(0, len(uniq), batch):
                out.append(self.net_(Xn[torch.from_numpy(uniq[i : i + batch])]))
        full = torch.cat(out)  # (anchors, W, C_out)
        step = Xn.shape[1] - 1 - back
        return full[torch.from_numpy(inv.reshape(-1)), torch.from_numpy(step)]

    def predict(self, X: np.ndarray) -> np.ndarray:
        torch = _torch()
        Xn = torch.from_numpy(self._inputs(X))
        return self.ys_.inverse(self._predict_norm(Xn).numpy().astype(np.float64))

    def _predict_test(self, test: Windows) -> np.ndarray:
        torch = _torch()
        Xn = torch.from_numpy(self._inputs(test.X))
        return self.ys_.inverse(self._predict_norm(Xn, self._plan(test)).numpy().astype(np.float64))


@register_model("mlp")
class MLP(_TorchModel):
    """Multilayer perceptron on :func:`window_features`: two hidden layers (ReLU), Adam, early stopping."""

    defaults: ClassVar[dict[str, Any]] = {
        **_TorchModel.defaults,
        "hidden": 128,
        "epochs": 200,
        "patience": 15,
        "weight_decay": 1e-4,
    }

    def _fit_input_norm(self, train: Windows) -> None:
        self.xs_ = _Standardizer(window_features(train.X))

    def _inputs(self, X: np.ndarray) -> np.ndarray:
        return self.xs_(window_features(X)).astype(np.float32)

    def _build(self, n_in: int, n_out: int):
        torch = _torch()
        h = int(self.settings["hidden"])
        return torch.nn.Sequential(
            torch.nn.Linear(n_in, h),
            torch.nn.ReLU(),
            torch.nn.Linear(h, h),
            torch.nn.ReLU(),
            torch.nn.Linear(h, n_out),
        )

    def _train_arrays(self, train: Windows):
        return train.X, train.y_last

    def _loss(self, torch, net, xb, yb):
        return ((net(xb).float() - yb) ** 2).mean()

    def _forward_last(self, net, xb):
        return net(xb)


def build_cnn_lstm(n_in: int, n_out: int, conv_channels: int, kernel: int, hidden: int, layers: int):
    """The study's network: causal Conv1d (replicate padding on the left) + ReLU -> LSTM x layers -> Linear,
    an output at every time step."""
    torch = _torch()

    class Net(torch.nn.Module):
        def __init__(self):
            super().__init__()
            self.kernel = kernel
            self.conv = torch.nn.Conv1d(n_in, conv_channels, kernel)
            self.lstm = torch.nn.LSTM(conv_channels, hidden, num_layers=layers, batch_first=True)
            self.head = torch.nn.Linear(hidden, n_out)

        def forward(self, x):  # (B, T, C_in) -> (B, T, C_out)
            z = x.transpose(1, 2)
            z = torch.nn.functional.pad(z, (self.kernel - 1, 0), mode="replicate")
            z = torch.relu(self.conv(z)).transpose(1, 2)
            h, _ = self.lstm(z)
            return self.head(h)

    return Net()


@register_model("cnn_lstm")
class CNNLSTM(_TorchModel):
    """The study's CNN-LSTM: Conv1d (64 filters, kernel 5, causal) -> 2 LSTM layers of 256 -> Linear.

    Trained sequence-to-sequence: the loss is the MSE at every step of a window (the network is causal, so
    each step is a prediction from the samples up to it), which gives each window W targets instead of one;
    the training windows are thinned to one every ``train_stride`` samples (overlapping windows repeat the same
    targets); by default the stride is the smallest that keeps at most ``max_train_windows`` windows per epoch,
    capped at the window length so that every sample is still a target. ``predict`` returns the output at each
    window's last step, which is also what the streaming form (:mod:`motionsets.bench.streaming`) gives after
    reading the window's samples one at a time.

    ``predict_hop`` > 1 makes scoring (``predict_windows``, and the validation loss of early stopping) run
    the network on one window every ``predict_hop`` samples of an episode and read each sample's prediction at
    its step inside that window (:func:`hop_plan`): the prediction of a sample then sees its last
    ``W - predict_hop + 1`` to ``W`` samples instead of exactly ``W``, for ``predict_hop`` times less
    computation. The network is trained to predict at every step of a window, so these are predictions it was
    trained for; the leaderboard uses 10 (41 to 50 samples of context, 0.41-0.5 s).
    Inputs and outputs are standardised per channel with training statistics; bfloat16 autocast is used on
    CPUs with AMX/AVX512-BF16 (weights and optimiser stay float32).
    """

    defaults: ClassVar[dict[str, Any]] = {
        **_TorchModel.defaults,
        "conv_channels": 64,
        "kernel": 5,
        "hidden": 256,
        "layers": 2,
        "train_stride": None,
        "max_train_windows": 400,
        "predict_hop": 1,
    }

    def _plan(self, windows: Windows) -> tuple[np.ndarray, np.ndarray] | None:
        hop = int(self.settings["predict_hop"])
        if hop > windows.X.shape[1]:
            raise ModelError(f"cnn_lstm: predict_hop {hop} exceeds the window ({windows.X.shape[1]} samples)")
        return None if hop == 1 else hop_plan(windows.episode, windows.t, hop)

    def _build(self, n_in: int, n_out: int):
        s = self.settings
        return build_cnn_lstm(
            n_in, n_out, int(s["conv_channels"]), int(s["kernel"]), int(s["hidden"]), int(s["layers"])
        )

    def _train_arrays(self, train: Windows):
        stride = self.settings["train_stride"]
        if stride is None:  # the smallest stride that keeps at most max_train_windows, at most the window
            per = max(1, int(np.ceil(len(train) / int(self.settings["max_train_windows"]))))
            stride = min(per, train.X.shape[1])
        stride = int(stride)
        self.train_stride_ = stride
        # keep windows ending every `stride` samples of each episode, counted from its end
        last = np.zeros(len(train), dtype=bool)
        for e in np.unique(train.episode):
            idx = np.flatnonzero(train.episode == e)
            tmax = train.t[idx].max()
            last[idx] = (tmax - train.t[idx]) % stride == 0
        return train.X[last], train.Y[last]

    def _loss(self, torch, net, xb, yb):
        return ((net(xb).float() - yb) ** 2).mean()

    def _forward_last(self, net, xb):
        return net(xb)[:, -1]
