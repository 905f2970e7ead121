"""Curve arithmetic of the report (pure NumPy): time normalisation and Pearson correlation."""

from __future__ import annotations

import numpy as np

from motionsets.correlation import pearson_r


def time_normalise(x: np.ndarray, n_points: int = 101) -> np.ndarray:
    """Resample ``x`` (T, ...) linearly onto ``n_points`` equally spaced samples from first to last frame."""
    x = np.asarray(x, dtype=float)
    if len(x) < 2:
        raise ValueError("time_normalise needs at least 2 samples")
    src = np.linspace(0.0, 1.0, len(x))
    dst = np.linspace(0.0, 1.0, n_points)
    flat = x.reshape(len(x), -1)
    out = np.stack([np.interp(dst, src, flat[:, j]) for j in range(flat.shape[1])], axis=1)
    return out.reshape((n_points, *x.shape[1:]))


def pearson(a: np.ndarray, b: np.ndarray) -> float:
    """Pearson correlation of two curves; NaN when either is constant (:func:`motionsets.correlation.pearson_r`)."""
    return float(pearson_r(a, b))
