"""From the laboratory frame to the project's thorax frame (x forward, y left, z up; DEVELOPERS.md), found from
each subject's own data, never from a table of lab set-ups:

- up: the signed laboratory axis nearest the normal of the table, the plane through the fingertip's resting
  positions at the start and end of the reaches, oriented towards the shoulder (Vicon calibrates its axes to
  the floor, so the axis itself is more level than a plane through finger pads; the tilt between the two is
  reported);
- left: from the right to the left acromion cluster in the static trial, made horizontal;
- forward: left x up. A subject recorded facing the other way (ADL009 in UE_ADL) therefore gets a thorax x
  along the opposite laboratory axis, which :attr:`ThoraxFrame.forward_axis_lab` reports;
- the reaches check it: a forward reach whose horizontal direction is more than
  :data:`MAX_REACH_HEADING_ERROR_DEG` away from the task's expected heading disagrees with the static trial
  and is reported.

The origin (the glenohumeral centre) is given per use: the shoulder moves between and during trials.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from motionsets.real.markers.clusters import StaticCalibration
from motionsets.real.markers.model import LEFT_SHOULDER_CLUSTER, SHOULDER_CLUSTER

__all__ = [
    "EXPECTED_REACH_HEADING_DEG",
    "MAX_REACH_HEADING_ERROR_DEG",
    "MIN_TABLE_SPREAD_M",
    "ThoraxFrame",
    "heading_deg",
    "lab_up_axis",
    "thorax_frame",
]

#: Horizontal direction of each task's reach in the thorax frame, degrees from x (forward) towards y (left):
#: the forward target is straight ahead, the across target ahead and to the left of a right hand (UE_ADL protocol).
EXPECTED_REACH_HEADING_DEG: dict[str, float] = {"reach_forward": 0.0, "reach_across": 60.0}
#: A reach further than this from its task's heading disagrees with the static trial's frame.
MAX_REACH_HEADING_ERROR_DEG = 45.0
#: The fingertip's resting positions must spread at least this far (m) to define the table's plane.
MIN_TABLE_SPREAD_M = 0.05

_AXES = "XYZ"


def _axis_name(v: np.ndarray) -> tuple[str, float]:
    """Signed laboratory axis nearest the unit vector ``v`` ("+Z") and the angle (deg) between them."""
    k = int(np.argmax(np.abs(v)))
    sign = "+" if v[k] > 0 else "-"
    return f"{sign}{_AXES[k]}", float(np.degrees(np.arccos(np.clip(abs(v[k]), -1.0, 1.0))))


def _unit(v: np.ndarray) -> np.ndarray:
    return np.asarray(v, dtype=float) / np.linalg.norm(v)


def lab_up_axis(
    rest_points_lab_m: np.ndarray, shoulder_lab_m: np.ndarray
) -> tuple[np.ndarray, str, float | None]:
    """(up unit vector, its name, table tilt in degrees) from the fingertip's resting positions (N, 3) and a
    point known to be above the table (the shoulder). With too few or too clustered points the laboratory's
    +Z (Vicon's convention) is taken and the tilt is None."""
    pts = np.asarray(rest_points_lab_m, dtype=float)
    pts = pts[~np.isnan(pts).any(axis=1)]
    if len(pts) >= 3:
        centred = pts - pts.mean(axis=0)
        _, sv, vt = np.linalg.svd(centred, full_matrices=False)
        spread = sv[1] / np.sqrt(len(pts))
        if spread >= MIN_TABLE_SPREAD_M / 2:
            normal = vt[2]
            if np.dot(normal, np.asarray(shoulder_lab_m) - pts.mean(axis=0)) < 0:
                normal = -normal
            name, tilt = _axis_name(normal)
            k = _AXES.index(name[1])
            up = np.zeros(3)
            up[k] = 1.0 if name[0] == "+" else -1.0
            return up, name, tilt
    return np.array([0.0, 0.0, 1.0]), "+Z", None


@dataclass(frozen=True)
class ThoraxFrame:
    """``rotation`` (3, 3): rows are the thorax x (forward), y (left), z (up) axes in laboratory coordinates,
    so that ``thorax = rotation @ (lab - origin)``."""

    rotation: np.ndarray
    up_axis_lab: str
    forward_axis_lab: str
    forward_off_axis_deg: float
    table_tilt_deg: float | None

    def to_thorax(self, points_lab_m: np.ndarray, origin_lab_m: np.ndarray) -> np.ndarray:
        """Points (..., 3) in the laboratory frame -> thorax frame, relative to ``origin_lab_m`` ((3,) or
        broadcastable, e.g. (T, 3) for a moving origin)."""
        return np.einsum("ij,...j->...i", self.rotation, np.asarray(points_lab_m) - np.asarray(origin_lab_m))


def thorax_frame(
    calibration: StaticCalibration, up_lab: np.ndarray, up_name: str, tilt_deg: float | None
) -> ThoraxFrame:
    """The subject's thorax frame from its static trial's acromion clusters and the laboratory vertical."""
    right = calibration.cluster_reference_m[SHOULDER_CLUSTER].mean(axis=0)
    left = np.mean([calibration.marker_static_m[m] for m in LEFT_SHOULDER_CLUSTER], axis=0)
    z = _unit(up_lab)
    across = left - right
    y = _unit(across - np.dot(across, z) * z)
    x = np.cross(y, z)
    forward_name, off_axis = _axis_name(x)
    return ThoraxFrame(
        rotation=np.stack([x, y, z]),
        up_axis_lab=up_name,
        forward_axis_lab=forward_name,
        forward_off_axis_deg=off_axis,
        table_tilt_deg=tilt_deg,
    )


def heading_deg(displacement_thorax_m: np.ndarray) -> float:
    """Horizontal direction of a thorax-frame displacement, degrees from x (forward) towards y (left)."""
    d = np.asarray(displacement_thorax_m, dtype=float)
    return float(np.degrees(np.arctan2(d[1], d[0])))
