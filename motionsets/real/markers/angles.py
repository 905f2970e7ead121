"""Joint angles from the landmarks, and the alignment of a marker trial (rest to rest) with the database's
angle file (cut from onset to offset by the lab)."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from numpy.lib.stride_tricks import sliding_window_view

from motionsets.real.markers.shoulder import GH_LANDMARK

__all__ = ["MIN_ALIGNMENT_R", "align_to_angle_file", "elbow_flexion_deg", "pearson_r"]

#: An angle file whose finger velocity correlates less than this with the marker speed at the best lag is
#: not taken as the same movement.
MIN_ALIGNMENT_R = 0.9


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def elbow_flexion_deg(landmarks_m: Mapping[str, np.ndarray]) -> np.ndarray:
    """Elbow flexion (deg, (T,)) about the humerus' epicondyle axis, as the first rotation of the ISB elbow
    joint coordinate system (Wu et al. 2005): humerus y = elbow centre -> glenohumeral centre, z = the lateral -
    medial epicondyle line made normal to y (lateral for a right arm), x = y x z (anterior); flexion = the angle
    from the humerus' distal axis (-y) to the forearm's (elbow -> wrist centre) in the humerus' x-y plane,
    positive when the forearm swings anteriorly, 0 with the arm straight. Projecting onto that plane keeps the
    carrying angle (valgus, 10-20 deg at full extension) out of the flexion, which a plain angle between the two
    long axes would add."""
    ejc = np.asarray(landmarks_m["elbow_centre"], dtype=float)
    y = _unit(np.asarray(landmarks_m[GH_LANDMARK]) - ejc)
    e = np.asarray(landmarks_m["lateral_epicondyle"]) - np.asarray(landmarks_m["medial_epicondyle"])
    z = _unit(e - np.sum(e * y, axis=-1, keepdims=True) * y)
    x = np.cross(y, z)
    forearm = np.asarray(landmarks_m["wrist_centre"]) - ejc
    return np.degrees(np.arctan2(np.sum(forearm * x, axis=-1), -np.sum(forearm * y, axis=-1)))


def pearson_r(a: np.ndarray, b: np.ndarray) -> float:
    """Pearson correlation of two equally long 1-D arrays (0 when either is constant)."""
    da, db = a - a.mean(), b - b.mean()
    den = float(np.sqrt(np.sum(da**2) * np.sum(db**2)))
    return float(np.sum(da * db) / den) if den > 0 else 0.0


def align_to_angle_file(marker_speed_m_s: np.ndarray, file_finger_velocity: np.ndarray) -> tuple[int, float]:
    """(index of the marker frame matching the angle file's first row, Pearson r there): the lag that best
    correlates the file's "Finger Velocity" (unit not stated: a scale-free match) with the marker fingertip
    speed. Returns (-1, nan) when the marker trial is shorter than the file."""
    s = np.asarray(marker_speed_m_s, dtype=float)
    v = np.asarray(file_finger_velocity, dtype=float)
    n = len(v)
    if len(s) < n or n < 3 or np.isnan(v).any():
        return -1, float("nan")
    w = sliding_window_view(np.nan_to_num(s), n)  # (lags, n)
    wc = w - w.mean(axis=1, keepdims=True)
    vc = v - v.mean()
    den = np.sqrt((wc**2).sum(axis=1) * (vc**2).sum())
    r = np.where(den > 0, wc @ vc / np.where(den > 0, den, 1.0), -1.0)
    best = int(np.argmax(r))
    return best, float(r[best])
