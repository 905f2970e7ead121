"""Benchmark metrics: pure NumPy, arrays in, numbers out.

Shapes: ``y_true`` / ``y_pred`` are (N, J) arrays of joint angles in degrees (J = 2 elbow joints: flexion,
pronation), a (N,) array is read as one joint. Every function raises :class:`MetricInputError` on NaN/inf
predictions or mismatched shapes, so that a broken model fails loudly instead of scoring ``nan``.

Forward kinematics is :func:`motionsets.conventions.fingertip_position` (the convention of DEVELOPERS.md,
right arm, shoulder-centred thorax frame). Forearm pronation is a rotation about the forearm's long axis: with
the wrist straight it does not move the fingertip, so the reaching error is the elbow-flexion error as seen at
the hand (the study's Fig. 9).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from motionsets import correlation
from motionsets.conventions import fingertip_position
from motionsets.store.errors import MotionsetsError

__all__ = [
    "MetricInputError",
    "fingertip_position_m",
    "pearson_r",
    "reaching_error_cm",
    "rmse_deg",
    "summarize",
]


class MetricInputError(MotionsetsError, ValueError):
    """Predictions or targets that cannot be scored (NaN/inf, shapes that do not match, empty)."""


def _pair(y_true, y_pred) -> tuple[np.ndarray, np.ndarray]:
    t = np.asarray(y_true, dtype=float)
    p = np.asarray(y_pred, dtype=float)
    if t.ndim == 1:
        t = t[:, None]
    if p.ndim == 1:
        p = p[:, None]
    if t.shape != p.shape:
        raise MetricInputError(f"y_true has shape {t.shape} but y_pred has shape {p.shape}")
    if t.shape[0] == 0:
        raise MetricInputError("no samples to score (empty arrays)")
    bad = []
    if not np.isfinite(p).all():
        bad.append(f"y_pred has {int((~np.isfinite(p)).sum())} non-finite values (NaN or inf)")
    if not np.isfinite(t).all():
        bad.append(f"y_true has {int((~np.isfinite(t)).sum())} non-finite values (NaN or inf)")
    if bad:
        raise MetricInputError("; ".join(bad))
    return t, p


def rmse_deg(y_true, y_pred) -> np.ndarray:
    """Root mean square error per joint, ``sqrt(mean_n (y_pred - y_true)^2)``, in the units of the input (deg).

    Returns a (J,) array; the benchmark's "overall" elbow RMSE is the mean of the J per-joint values.
    """
    t, p = _pair(y_true, y_pred)
    return np.sqrt(np.mean((p - t) ** 2, axis=0))


def pearson_r(y_true, y_pred) -> np.ndarray:
    """Pearson correlation per joint (:func:`motionsets.correlation.pearson_r` along time), a (J,) array.

    A joint whose prediction or target is constant has no correlation: its entry is ``nan`` (the mean-posture
    baseline, for instance); callers leave such entries out of records.
    """
    t, p = _pair(y_true, y_pred)
    return np.asarray(correlation.pearson_r(t, p, axis=0))


def fingertip_position_m(
    shoulder_deg, elbow_flexion_deg, upper_arm_m: float, forearm_m: float, hand_m: float
) -> np.ndarray:
    """Fingertip position (T, 3) in metres from the shoulder joint centre (:func:`motionsets.conventions.
    fingertip_position` with forearm pronation and the wrist at 0: they do not move the fingertip then).

    ``shoulder_deg`` is (T, 3): flexion, abduction, rotation; ``elbow_flexion_deg`` is (T,).
    """
    sh = np.atleast_2d(np.asarray(shoulder_deg, dtype=float))
    el = np.atleast_1d(np.asarray(elbow_flexion_deg, dtype=float))
    if sh.shape[-1] != 3 or sh.ndim != 2 or sh.shape[0] != el.shape[0]:
        raise MetricInputError(f"shoulder angles {sh.shape} must be (T, 3) and elbow {el.shape} must be (T,)")
    lengths = {"upper_arm_m": upper_arm_m, "forearm_m": forearm_m, "hand_m": hand_m}
    bad = [f"{k}={v}" for k, v in lengths.items() if not (np.isfinite(v) and v >= 0)]
    if bad:
        raise MetricInputError(f"segment lengths must be finite and >= 0: {', '.join(bad)}")
    angles = {
        "shoulder_flexion_deg": sh[:, 0],
        "shoulder_abduction_deg": sh[:, 1],
        "shoulder_rotation_deg": sh[:, 2],
        "elbow_flexion_deg": el,
        "forearm_pronation_deg": np.zeros_like(el),
    }
    return fingertip_position(angles, upper_arm_m, forearm_m, hand_m)


def reaching_error_cm(
    shoulder_deg,
    elbow_flexion_true_deg,
    elbow_flexion_pred_deg,
    upper_arm_m: float,
    forearm_m: float,
    hand_m: float,
) -> float:
    """Target reaching error in cm at the end of one reach:
    ``100 * |fk(s_T, e_pred_T) - fk(s_T, e_true_T)|`` with ``s_T`` the measured shoulder angles at the reach's
    last sample T, ``e`` the elbow flexion (measured vs predicted) and the subject's segment lengths (m).

    ``shoulder_deg`` is (T, 3), the elbow arrays are (T,); the real trials end at movement offset (finger on
    the target), the synthetic reaches at the end of the outward phase.
    """
    t, p = _pair(elbow_flexion_true_deg, elbow_flexion_pred_deg)
    end = np.asarray(shoulder_deg, dtype=float)[-1:]
    a = fingertip_position_m(end, t[-1:, 0], upper_arm_m, forearm_m, hand_m)
    b = fingertip_position_m(end, p[-1:, 0], upper_arm_m, forearm_m, hand_m)
    return float(100.0 * np.linalg.norm(a - b))


def summarize(values: Mapping[tuple[str, int], float]) -> dict[str, float]:
    """Mean and spread of a metric measured per (subject, seed).

    Returns ``mean`` (over all subjects of each subject's mean over seeds), ``std_subjects`` (population std of
    those per-subject means), ``std_seeds`` (std over seeds of the per-seed mean over subjects; 0 with one
    seed) and ``n_subjects``, ``n_seeds``.
    """
    if not values:
        raise MetricInputError("no values to summarize")
    subjects = sorted({s for s, _ in values})
    seeds = sorted({k for _, k in values})
    arr = np.full((len(subjects), len(seeds)), np.nan)
    for (s, k), v in values.items():
        arr[subjects.index(s), seeds.index(k)] = v
    if not np.isfinite(arr).all():
        raise MetricInputError("summarize needs a finite value for every (subject, seed) pair")
    per_subject = arr.mean(axis=1)
    per_seed = arr.mean(axis=0)
    return {
        "mean": float(per_subject.mean()),
        "std_subjects": float(per_subject.std()),
        "std_seeds": float(per_seed.std()),
        "n_subjects": float(len(subjects)),
        "n_seeds": float(len(seeds)),
    }
