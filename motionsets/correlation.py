"""Pearson's correlation, the one definition every report of the package uses (pure NumPy)."""

from __future__ import annotations

import numpy as np

#: A series whose standard deviation is below this fraction of (1 + its largest magnitude) counts as constant:
#: exact zero would miss a constant series that float rounding left a few ulps off.
CONSTANT_TOLERANCE = 1e-9


def pearson_r(a, b, axis: int | None = None) -> np.ndarray | float:
    """``cov(a, b) / (std(a) std(b))``; with ``axis`` None over the flattened arrays (a float), else along
    ``axis`` (an array, e.g. one r per joint of (T, J) arrays with ``axis=0``).

    A constant series has no correlation with anything: its r is NaN, never 0 (a caller that wants to read
    "no evidence" as 0 says so where it calls).
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if axis is None:
        a, b, axis = a.ravel(), b.ravel(), 0
    da = a - a.mean(axis=axis, keepdims=True)
    db = b - b.mean(axis=axis, keepdims=True)
    den = np.sqrt((da**2).sum(axis=axis) * (db**2).sum(axis=axis))
    with np.errstate(invalid="ignore", divide="ignore"):
        r = (da * db).sum(axis=axis) / den
    constant = (da.std(axis=axis) <= CONSTANT_TOLERANCE * (1.0 + np.abs(a).max(axis=axis))) | (
        db.std(axis=axis) <= CONSTANT_TOLERANCE * (1.0 + np.abs(b).max(axis=axis))
    )
    r = np.where(constant, np.nan, r)
    return float(r) if r.ndim == 0 else r
