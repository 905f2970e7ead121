"""Curve arithmetic of the report (pure NumPy): time normalisation and Pearson correlation."""

from __future__ import annotations

import numpy as np


def time_normalise(x: np.ndarray, n_points: int = 101) -> np.ndarray:
    """Resample ``x`` (T, ...) linearly onto ``n_points`` equally spaced samples from first to last frame."""
    x = np.asarray(x, dtype=float)
    if len(x) < 2:
        raise ValueError("time_normalise needs at least 2 samples")
    src = np.linspace(0.0, 1.0, len(x))
    dst = np.linspace(0.0, 1.0, n_points)
    flat = x.reshape(len(x), -1)
    out = np.stack([np.interp(dst, src, flat[:, j]) for j in range(flat.shape[1])], axis=1)
    return out.reshape((n_points,) + x.shape[1:])


def pearson(a: np.ndarray, b: np.ndarray) -> float:
    """Pearson correlation of two curves; NaN when either is constant."""
    a = np.asarray(a, dtype=float).ravel()
    b = np.asarray(b, dtype=float).ravel()
    da, db = a - a.mean(), b - b.mean()
    den = np.sqrt(np.sum(da**2) * np.sum(db**2))
    return float(np.sum(da * db) / den) if den > 0 else float("nan")
