"""Marker recordings written by the tests from known geometry: a right arm of known segment lengths moving
through known postures (simulator convention), markers rigidly attached to its segments, expressed in a
laboratory frame of known heading, written as Vicon Nexus Trajectories CSV files."""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from motionsets import conventions

RATE_HZ = 100.0
REPO = Path(__file__).resolve().parents[3]
_DOWN = np.array([0.0, 0.0, -1.0])

#: Postures (shoulder flexion, abduction, rotation, elbow flexion; deg): hands on the table in front, the
#: forward target, the across target (found by a grid search so that the fingertip stays near table height).
START = (20.0, 40.0, 35.0, 85.0)
FORWARD_TARGET = (65.0, 5.0, 40.0, 10.0)
ACROSS_TARGET = (60.0, -25.0, 5.0, 10.0)
STATIC = (90.0, 0.0, 0.0, 5.0)  # the arm held straight forward, horizontal

# Marker offsets (m) in each segment's frame (x forward, y left, z up in the zero posture), irregular on
# purpose: a symmetric cluster has an ambiguous fit.
_SQUARE = np.array([[0.02, 0.01, 0.0], [-0.015, 0.02, 0.005], [-0.02, -0.015, 0.0], [0.01, -0.02, 0.01]])


def real_markers_dir() -> Path | None:
    """The real marker recordings when present (env MOTIONSETS_UE_ADL_MARKERS_DIR or
    ../shared/realdata/ue_adl_markers), else None."""
    env = os.environ.get("MOTIONSETS_UE_ADL_MARKERS_DIR")
    p = Path(env) if env else REPO.parent / "shared" / "realdata" / "ue_adl_markers"
    return p if (p / "ADL001").is_dir() else None


@dataclass(frozen=True)
class Arm:
    upper_arm_m: float = 0.28
    forearm_m: float = 0.25
    hand_m: float = 0.17
    heading_deg: float = 90.0  # thorax x along lab +Y (most UE_ADL subjects); 270: along -Y (ADL009)
    origin_lab_m: tuple[float, float, float] = (0.15, -0.30, 0.35)
    carrying_angle_deg: float = 0.0

    def lab_rotation(self) -> np.ndarray:
        return conventions.rot("z", self.heading_deg)

    def to_lab(self, p_thorax: np.ndarray) -> np.ndarray:
        return np.einsum("ij,...j->...i", self.lab_rotation(), p_thorax) + np.asarray(self.origin_lab_m)


def posture_points(arm: Arm, angles_deg: np.ndarray) -> tuple[dict[str, np.ndarray], dict[str, np.ndarray]]:
    """(landmarks, markers), thorax frame (m), shape (T, 3) each, of postures (T, 4) (see START)."""
    a = np.atleast_2d(np.asarray(angles_deg, dtype=float))
    humerus = conventions.humerus_orientation(a[:, 0], a[:, 1], a[:, 2])
    elbow_rot = conventions.compose(
        conventions.ELBOW_AXES,
        np.stack([a[:, 3], np.full(len(a), arm.carrying_angle_deg), np.zeros(len(a))], -1),
    )
    forearm = humerus @ elbow_rot
    hand = forearm
    gh = np.zeros((len(a), 3))
    ejc = arm.upper_arm_m * (humerus @ _DOWN)
    wjc = ejc + arm.forearm_m * (forearm @ _DOWN)
    tip = wjc + arm.hand_m * (hand @ _DOWN)

    def on(rotation, origin, local):
        return origin + np.einsum("tij,j->ti", rotation, np.asarray(local, dtype=float))

    eye = np.broadcast_to(np.eye(3), (len(a), 3, 3))
    markers: dict[str, np.ndarray] = {}
    for k, off in enumerate(_SQUARE, start=1):
        markers[f"RSHO{k}"] = on(eye, gh, off + [0.0, 0.0, 0.05])
        markers[f"LSHO{k}"] = on(eye, gh, off * [1, -1, 1] + [0.0, 0.34, 0.05])
        markers[f"RUAR{k}"] = on(humerus, gh, off + [0.01, -0.05, -0.12])
        markers[f"RLAR{k}"] = on(forearm, ejc, off + [0.0, -0.04, -0.12])
        markers[f"RHAN{k}"] = on(hand, wjc, off + [0.0, -0.03, -0.06])
    markers["STRN"] = on(eye, gh, [0.08, 0.17, -0.05])
    markers["RGTH"] = on(humerus, gh, [0.02, -0.035, -0.01])
    markers["RLEP"] = on(humerus, ejc, [0.0, -0.03, 0.0])  # lateral of a right arm = -y
    markers["RMEP"] = on(humerus, ejc, [0.0, 0.03, 0.0])
    markers["RSPR"] = on(forearm, wjc, [0.02, -0.015, 0.0])
    markers["RSPU"] = on(forearm, wjc, [-0.02, 0.015, 0.0])
    markers["RFTP"] = tip
    landmarks = {"glenohumeral_centre": gh, "elbow_centre": ejc, "wrist_centre": wjc, "fingertip": tip}
    return landmarks, markers


def minimum_jerk(start, end, rest_frames: int = 50, move_frames: int = 100) -> np.ndarray:
    """Postures (T, 4): rest at ``start``, a minimum-jerk move to ``end``, rest there."""
    tau = np.linspace(0.0, 1.0, move_frames)
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    move = start + s[:, None] * (end - start)
    return np.concatenate(
        [np.repeat(start[None], rest_frames, 0), move, np.repeat(end[None], rest_frames, 0)]
    )


def write_vicon_csv(
    path: Path,
    markers_m: dict[str, np.ndarray],
    subject: str | None = "XYZ901",
    rate_hz: float = RATE_HZ,
    first_frame: int = 1,
    unit: str = "mm",
) -> Path:
    """A Nexus Trajectories export (byte-order mark, trailing commas); NaN -> empty cell."""
    scale = {"mm": 1000.0, "cm": 100.0, "m": 1.0}[unit]
    names = list(markers_m)
    n = len(next(iter(markers_m.values())))
    head = ["Trajectories", f"{rate_hz:g}"]
    head.append(",," + ",".join(f"{subject}:{m},," if subject else f"{m},," for m in names))
    head.append("Frame,Sub Frame," + ",".join("X,Y,Z" for _ in names) + ",")
    head.append(",," + ",".join(f"{unit},{unit},{unit}" for _ in names) + ",")
    values = np.concatenate([markers_m[m] for m in names], axis=1) * scale
    rows = []
    for i in range(n):
        cells = ["" if np.isnan(v) else f"{v:.6f}" for v in values[i]]
        rows.append(f"{first_frame + i},0," + ",".join(cells) + ",")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text("\ufeff" + "\n".join(head + rows) + "\n", encoding="utf-8")
    return path


def write_subject(
    root: Path,
    subject: str = "XYZ901",
    arm: Arm | None = None,
    trials: dict[str, tuple] | None = None,
    static: bool = True,
) -> dict[str, dict[str, np.ndarray]]:
    """A subject folder: its static trial and reaching trials (default FR1, FR2, AR1), in the lab frame.
    Returns the true thorax-frame landmarks of each written file (by file name)."""
    arm = arm or Arm()
    trials = (
        trials if trials is not None else {"FR1": FORWARD_TARGET, "FR2": FORWARD_TARGET, "AR1": ACROSS_TARGET}
    )
    truth = {}
    folder = root / subject
    if static:
        lm, mk = posture_points(arm, np.repeat(np.asarray(STATIC)[None], 30, 0))
        write_vicon_csv(folder / f"{subject}_static.csv", {k: arm.to_lab(v) for k, v in mk.items()}, subject)
        truth[f"{subject}_static.csv"] = lm
    for name, target in trials.items():
        lm, mk = posture_points(arm, minimum_jerk(START, target))
        write_vicon_csv(folder / f"{subject}{name}.csv", {k: arm.to_lab(v) for k, v in mk.items()}, subject)
        truth[f"{subject}{name}.csv"] = lm
    return truth
