"""The glenohumeral (GH) joint centre: no marker lies on it, so it is estimated.

Primary estimate, functional: SCoRE, the symmetrical centre of rotation estimation (Ehrig, Taylor, Duda &
Heller 2006, "A survey of formal methods for determining the centre of rotation of ball joints", J Biomech
39:2798-2809): the point fixed both in the acromion cluster and in the upper-arm cluster, found by linear least
squares over every frame of the subject's trials (static and reaches). It uses only the subject's own marker
data, so it is computed the same way on a new subject. ISB (Wu et al. 2005) recommends a functional GH centre
when no scapula landmarks are digitised, as here.

Fallback and cross-check, the constant offset of Rab, Petuskey & Bagley (2002, "A method for determination of
upper extremity kinematics", Gait Posture 15:113-119): the GH centre lies below the acromion by 17 % of the
acromion - lateral epicondyle distance, taken in the static trial with the acromion cluster's centroid as the
acromion. It is used when the reaches move the humerus too little relative to the acromion cluster for SCoRE
(:data:`MAX_SCORE_RESIDUAL_M`, :data:`MAX_SCORE_TO_OFFSET_M`). The GH centre is carried by the acromion cluster
(the glenoid is part of the scapula).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import numpy as np

from motionsets.real.markers.clusters import RigidPoses, StaticCalibration
from motionsets.real.markers.model import SHOULDER_CLUSTER

__all__ = [
    "GH_LANDMARK",
    "MAX_SCORE_RESIDUAL_M",
    "MAX_SCORE_TO_OFFSET_M",
    "RAB_OFFSET_FRACTION",
    "GlenohumeralEstimate",
    "estimate_glenohumeral_centre",
    "rab_offset_centre",
    "score_centre",
]

GH_LANDMARK = "glenohumeral_centre"
#: Rab et al. 2002: GH centre below the acromion by this fraction of the acromion - lateral epicondyle distance.
RAB_OFFSET_FRACTION = 0.17
#: SCoRE is refused when the two clusters' estimates of the centre stay farther apart than this (median, m):
#: the joint is then not a ball joint for these markers (too little rotation, or skin motion dominates).
MAX_SCORE_RESIDUAL_M = 0.010
#: ... or when it lands farther than this from the anatomical constant-offset estimate (m).
MAX_SCORE_TO_OFFSET_M = 0.060


@dataclass(frozen=True)
class GlenohumeralEstimate:
    """The GH centre in the static trial's laboratory frame (m), how it was found, and the two estimates."""

    position_m: np.ndarray
    method: Literal["score", "rab_offset"]
    score_position_m: np.ndarray | None
    score_median_residual_m: float | None
    offset_position_m: np.ndarray
    score_to_offset_m: float | None
    frames_used: int
    note: str


def rab_offset_centre(calibration: StaticCalibration, up_lab: np.ndarray) -> np.ndarray:
    """Rab et al. (2002) GH centre (static lab frame, m): below the acromion cluster's centroid, along the
    laboratory vertical ``up_lab``, by 17 % of its distance to the lateral epicondyle."""
    acromion = calibration.cluster_reference_m[SHOULDER_CLUSTER].mean(axis=0)
    lateral_epicondyle = calibration.landmark_static_m["lateral_epicondyle"]
    depth_m = RAB_OFFSET_FRACTION * np.linalg.norm(lateral_epicondyle - acromion)
    return acromion - depth_m * np.asarray(up_lab, dtype=float)


def score_centre(
    shoulder_poses: Sequence[RigidPoses], upper_arm_poses: Sequence[RigidPoses]
) -> tuple[np.ndarray, float, int]:
    """SCoRE (Ehrig et al. 2006): the points ``c_a`` fixed to the acromion cluster and ``c_b`` fixed to the
    upper-arm cluster (both in static-trial coordinates) minimising ``sum |R_a c_a + t_a - R_b c_b - t_b|^2``
    over all frames. Returns (their midpoint, the median distance between the two moved points, frames used)."""
    ra = np.concatenate([p.rotation for p in shoulder_poses])
    ta = np.concatenate([p.translation_m for p in shoulder_poses])
    rb = np.concatenate([p.rotation for p in upper_arm_poses])
    tb = np.concatenate([p.translation_m for p in upper_arm_poses])
    ok = ~(np.isnan(ra).any(axis=(1, 2)) | np.isnan(rb).any(axis=(1, 2)))
    ra, ta, rb, tb = ra[ok], ta[ok], rb[ok], tb[ok]
    design = np.concatenate([ra, -rb], axis=2).reshape(-1, 6)
    x, *_ = np.linalg.lstsq(design, (tb - ta).reshape(-1), rcond=None)
    ca, cb = x[:3], x[3:]
    gap = np.linalg.norm(np.einsum("tij,j->ti", ra, ca) + ta - np.einsum("tij,j->ti", rb, cb) - tb, axis=1)
    return (ca + cb) / 2.0, float(np.median(gap)), int(ok.sum())


def estimate_glenohumeral_centre(
    calibration: StaticCalibration,
    up_lab: np.ndarray,
    shoulder_poses: Sequence[RigidPoses],
    upper_arm_poses: Sequence[RigidPoses],
) -> GlenohumeralEstimate:
    """SCoRE when it is well determined, else the Rab offset (see the module doc)."""
    offset = rab_offset_centre(calibration, up_lab)
    if not shoulder_poses:
        return GlenohumeralEstimate(
            position_m=offset,
            method="rab_offset",
            score_position_m=None,
            score_median_residual_m=None,
            offset_position_m=offset,
            score_to_offset_m=None,
            frames_used=0,
            note="no dynamic trial: constant offset (Rab et al. 2002)",
        )
    score, residual, n = score_centre(shoulder_poses, upper_arm_poses)
    distance = float(np.linalg.norm(score - offset))
    method: Literal["score", "rab_offset"]
    if residual <= MAX_SCORE_RESIDUAL_M and distance <= MAX_SCORE_TO_OFFSET_M:
        method, position = "score", score
        note = f"SCoRE over {n} frames (Ehrig et al. 2006)"
    else:
        method, position = "rab_offset", offset
        note = (
            f"SCoRE refused (median residual {1000 * residual:.1f} mm, {1000 * distance:.0f} mm from the offset "
            f"estimate); constant offset (Rab et al. 2002)"
        )
    return GlenohumeralEstimate(
        position_m=position,
        method=method,
        score_position_m=score,
        score_median_residual_m=residual,
        offset_position_m=offset,
        score_to_offset_m=distance,
        frames_used=n,
        note=note,
    )
