"""Quality of a synthetic dataset, measured on its published channels (pure NumPy): how far the fingertip was
from the moving point, and how often a joint sat at its limit. The generator records these numbers in the
manifest (:class:`schemas.DatasetQuality`) and ``card review`` recomputes them from the data, so a card or a
manifest whose quality was edited is caught."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from motionsets.channels import FINGERTIP_POS, POINT_POS, TARGET_ID

#: A joint within this of a limit of its range counts as at the limit (deg).
JOINT_LIMIT_MARGIN_DEG = 0.5


def tracking_error_m(fingertip_pos_m: np.ndarray, point_pos_m: np.ndarray) -> np.ndarray:
    """Per-frame Euclidean distance between fingertip and point (m), shape (T,)."""
    return np.linalg.norm(np.asarray(fingertip_pos_m, float) - np.asarray(point_pos_m, float), axis=-1)


def tracking_errors_m(episodes: Sequence) -> tuple[np.ndarray, np.ndarray]:
    """The fingertip-to-point distance of every frame (m) and the target of that frame (0: the centre)."""
    errors = [tracking_error_m(e.channels[FINGERTIP_POS], e.channels[POINT_POS]) for e in episodes]
    targets = [np.asarray(e.channels[TARGET_ID]) for e in episodes]
    return np.concatenate(errors), np.concatenate(targets)


def tracking_quality(episodes: Sequence) -> dict[str, float | int | None]:
    """``mean_error_cm``, ``p95_error_cm`` (over every frame), and the target with the largest mean error
    (``worst_target_id``, ``worst_target_mean_error_cm``; frames at the centre, target 0, are not a target)."""
    errors_m, targets = tracking_errors_m(episodes)
    per_target = {int(t): float(errors_m[targets == t].mean()) for t in np.unique(targets) if t != 0}
    worst = max(per_target, key=per_target.__getitem__) if per_target else None
    return {
        "mean_error_cm": round(float(errors_m.mean()) * 100, 4),
        "p95_error_cm": round(float(np.percentile(errors_m, 95)) * 100, 4),
        "worst_target_id": worst,
        "worst_target_mean_error_cm": round(per_target[worst] * 100, 4) if worst is not None else 0.0,
    }


def joint_limit_fractions(
    episodes: Sequence,
    limits_deg: Mapping[str, tuple[float, float]],
    margin_deg: float = JOINT_LIMIT_MARGIN_DEG,
) -> tuple[float, dict[str, float]]:
    """The fraction of frames with any joint within ``margin_deg`` of a limit, and that fraction per joint
    (``limits_deg``: channel name -> (low, high) in degrees)."""
    at_limit = {}
    for name, (low, high) in limits_deg.items():
        angles = np.concatenate([np.asarray(e.channels[name]) for e in episodes])
        at_limit[name] = (angles <= low + margin_deg) | (angles >= high - margin_deg)
    if not at_limit:
        return 0.0, {}
    any_joint = np.logical_or.reduce(list(at_limit.values()))
    return (
        round(float(any_joint.mean()), 4),
        {name: round(float(flags.mean()), 4) for name, flags in at_limit.items()},
    )
