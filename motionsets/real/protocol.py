"""Geometry of the UE_ADL protocol for one arm: where the start posture, the forward target and the across target
lie, as points relative to the shoulder joint centre in the simulator's frame (x forward, y left, z up, right
arm; metres). Pure geometry: no mujoco; the generator turns these points into a layout.

The protocol (database README, after Roy, Moffet and McFadyen 2008), seated at a table:
- start: "hands on the table near the body" (its Figure 3, not reproduced in text);
- forward: "reach forward as far as possible ... without moving the trunk", index finger on the table;
- across: "towards the front of the contralateral foot on the table until the elbow was extended".

Where the text is vague the numbers come from the database's own angles (12 subjects, right arm, medians of
the subject means; recomputed by :func:`estimate_from_real`):
- the elbow at the start is flexed :data:`START_ELBOW_DEG` = 70 deg, the fingertip on the table;
- the start lies :data:`START_AZIMUTH_DEG` = -55 deg (lateral) of straight ahead: the azimuth that makes the
  straight distances start->forward and start->across equal to the measured fingertip paths (the integral of
  'Finger Velocity', medians 0.53 m forward and 0.84 m across, over a straightness of 1.05), fitted per subject
  with that subject's arm and the default table height (median of 12 fits, range -70..-45 deg; RMS fit
  residuals 1-14 cm, median 7 cm). The database's angles agree: the upper arm is horizontally
  abducted about 25 deg at the start. :func:`fit_start_azimuth` redoes the fit;
- at the forward target the elbow is at :data:`FORWARD_ELBOW_DEG` = 4 deg, at the across target at
  :data:`ACROSS_ELBOW_DEG` = 7 deg;
- the across target lies :data:`ACROSS_AZIMUTH_DEG` = 22 deg medial of the forward one (difference of the
  horizontal ab-adduction at the two targets, 9..28 deg across subjects).
- the start *posture* is the database's own onset posture in the simulator's convention, computed at run
  time from whatever real dataset is given by :func:`estimate_start_posture` (medians of the subject means;
  ``exclude=`` leaves subjects out, as a synthetic twin leaves out its own subject). On the 12 subjects of
  UE_ADL: humerus flexed 44 deg, abducted 17 deg, unrotated, elbow 70 deg, forearm 28 deg pronated. No
  constant holds it: it shifts when subjects are added. The synthetic twins take their start *point* from the
  other subjects' markers (:mod:`motionsets.real.twin_geometry`) and this posture only as the seed of the
  inverse kinematics that puts the fingertip there.
The table height is not recorded: :func:`default_table_below_shoulder_m` estimates it from body height
(seated acromion height 0.34 x H above a 0.45 m seat, a 0.74 m table), or pass your own.

The fingertip-reach "arm" is shoulder->elbow (upper arm), elbow->wrist (forearm), wrist->fingertip (hand, 0.108
x height when not measured, Winter 2009), with the wrist straight.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from motionsets.conventions import humerus_orientation, rot, shoulder_angles, ue_adl_to_sim

__all__ = [
    "ACROSS_AZIMUTH_DEG",
    "ACROSS_ELBOW_DEG",
    "FORWARD_ELBOW_DEG",
    "START_AZIMUTH_DEG",
    "START_ELBOW_DEG",
    "START_POSTURE_CHANNELS",
    "ProtocolEstimates",
    "ProtocolTargets",
    "default_table_below_shoulder_m",
    "estimate_from_real",
    "estimate_start_posture",
    "fit_start_azimuth",
    "protocol_targets",
    "targets_for_subject",
]

START_ELBOW_DEG = 70.0
#: The channels of :func:`estimate_start_posture` (the arm's five angles; the wrist is left straight).
START_POSTURE_CHANNELS: tuple[str, ...] = (
    "shoulder_flexion_deg",
    "shoulder_abduction_deg",
    "shoulder_rotation_deg",
    "elbow_flexion_deg",
    "forearm_pronation_deg",
)
START_AZIMUTH_DEG = -55.0
FORWARD_ELBOW_DEG = 4.0
ACROSS_ELBOW_DEG = 7.0
ACROSS_AZIMUTH_DEG = 22.0


class ProtocolTargets(BaseModel):
    """The three points of the protocol for one arm (m, shoulder-centred, x forward, y left, z up)."""

    model_config = ConfigDict(extra="forbid")

    subject: str | None = None
    upper_arm_m: float = Field(gt=0)
    forearm_m: float = Field(gt=0)
    hand_m: float = Field(gt=0)
    table_below_shoulder_m: float = Field(
        gt=0, description="vertical distance from the shoulder centre down to the table"
    )
    start_m: tuple[float, float, float]
    forward_m: tuple[float, float, float]
    across_m: tuple[float, float, float]
    start_angles_deg: dict[str, float] = Field(
        description="a start posture in the simulator's convention reaching start_m (upper arm and forearm in "
        "the vertical plane through the start point, forearm neutral)"
    )
    start_azimuth_deg: float = Field(description="horizontal angle of the start point, + medial, - lateral")
    start_elbow_flexion_deg: float
    forward_elbow_flexion_deg: float
    across_elbow_flexion_deg: float
    across_azimuth_deg: float = Field(
        description="horizontal angle of the across target, medial (+y) of forward"
    )

    def as_array(self) -> np.ndarray:
        """(3, 3): start, forward, across."""
        return np.array([self.start_m, self.forward_m, self.across_m])


#: Height of the protocol's table above the floor (m): a standard desk; the twins' table is at this height too.
TABLE_HEIGHT_M = 0.74


def default_table_below_shoulder_m(
    height_m: float, seat_m: float = 0.45, table_m: float = TABLE_HEIGHT_M
) -> float:
    """Shoulder centre above the table (m) for a seated subject of ``height_m``: ``0.34 H + seat - table``
    (seated acromion height about 0.34 x stature above the seat; a 0.45 m seat, a 0.74 m table)."""
    return 0.34 * float(height_m) + seat_m - table_m


def _reach(l1: float, l2: float, elbow_deg: float) -> float:
    """Shoulder-to-fingertip distance of a two-link arm with the elbow flexed ``elbow_deg``."""
    e = np.radians(elbow_deg)
    return float(np.sqrt(l1**2 + l2**2 + 2 * l1 * l2 * np.cos(e)))


def protocol_targets(
    upper_arm_m: float,
    forearm_m: float,
    hand_m: float,
    table_below_shoulder_m: float,
    *,
    start_elbow_deg: float = START_ELBOW_DEG,
    start_azimuth_deg: float = START_AZIMUTH_DEG,
    forward_elbow_deg: float = FORWARD_ELBOW_DEG,
    across_elbow_deg: float = ACROSS_ELBOW_DEG,
    across_azimuth_deg: float = ACROSS_AZIMUTH_DEG,
    subject: str | None = None,
) -> ProtocolTargets:
    """Start, forward and across points for an arm of the given lengths (m) and table height below the shoulder.

    - forward: on the table, straight ahead, at the arm's reach with the elbow at ``forward_elbow_deg``:
      ``(sqrt(R^2 - h^2), 0, -h)``;
    - across: on the table at the reach with the elbow at ``across_elbow_deg``, ``across_azimuth_deg`` medial;
    - start: fingertip on the table at ``start_azimuth_deg`` with the elbow at ``start_elbow_deg``.
    Raises ValueError when the table is out of reach.
    """
    h = float(table_below_shoulder_m)
    l1, l2 = float(upper_arm_m), float(forearm_m) + float(hand_m)
    r_fwd = _reach(l1, l2, forward_elbow_deg)
    r_acr = _reach(l1, l2, across_elbow_deg)
    r_start = _reach(l1, l2, start_elbow_deg)
    problems = [
        f"{what}: the table {h:.3f} m below the shoulder is beyond the reach {r:.3f} m"
        for what, r in (("forward", r_fwd), ("across", r_acr), ("start", r_start))
        if r <= h
    ]
    if problems:
        raise ValueError("; ".join(problems))
    d_fwd = np.sqrt(r_fwd**2 - h**2)
    d_acr = np.sqrt(r_acr**2 - h**2)
    az = np.radians(across_azimuth_deg)
    # start: the chain's direction from the shoulder makes angle delta with the upper arm, where
    # tan(delta) = l2 sin(e) / (l1 + l2 cos(e)); flexion f puts the fingertip at angle f + delta from straight down.
    e = np.radians(start_elbow_deg)
    delta = np.arctan2(l2 * np.sin(e), l1 + l2 * np.cos(e))
    below = np.arccos(h / r_start)  # angle of the shoulder->fingertip line from straight down
    flex = below - delta
    psi = np.radians(start_azimuth_deg)
    rho = r_start * np.sin(below)
    start = (float(rho * np.cos(psi)), float(rho * np.sin(psi)), -h)
    # the arm's plane turned about the vertical by psi: shoulder angles of rot_z(psi) @ flexion(flex)
    sh = shoulder_angles(rot("z", start_azimuth_deg) @ humerus_orientation(np.degrees(flex), 0.0, 0.0))
    start_angles = {
        "shoulder_flexion_deg": float(sh[0]),
        "shoulder_abduction_deg": float(sh[1]),
        "shoulder_rotation_deg": float(sh[2]),
        "elbow_flexion_deg": float(start_elbow_deg),
        "forearm_pronation_deg": 0.0,
        "wrist_flexion_deg": 0.0,
        "wrist_deviation_deg": 0.0,
    }
    return ProtocolTargets(
        subject=subject,
        upper_arm_m=upper_arm_m,
        forearm_m=forearm_m,
        hand_m=hand_m,
        table_below_shoulder_m=h,
        start_m=start,
        forward_m=(float(d_fwd), 0.0, -h),
        across_m=(float(d_acr * np.cos(az)), float(d_acr * np.sin(az)), -h),
        start_angles_deg=start_angles,
        start_azimuth_deg=start_azimuth_deg,
        start_elbow_flexion_deg=start_elbow_deg,
        forward_elbow_flexion_deg=forward_elbow_deg,
        across_elbow_flexion_deg=across_elbow_deg,
        across_azimuth_deg=across_azimuth_deg,
    )


def targets_for_subject(
    info, side: str = "right", table_below_shoulder_m: float | None = None, **kwargs
) -> ProtocolTargets:
    """:func:`protocol_targets` for a :class:`motionsets.real.ue_adl.SubjectInfo` (its measured arm of ``side``,
    expressed as a right arm; hand 0.108 x height; table from :func:`default_table_below_shoulder_m`)."""
    h = (
        default_table_below_shoulder_m(info.height_m)
        if table_below_shoulder_m is None
        else table_below_shoulder_m
    )
    return protocol_targets(
        info.upper_arm_m(side), info.forearm_m(side), info.hand_m, h, subject=info.subject, **kwargs
    )


class ProtocolEstimates(BaseModel):
    """Protocol numbers measured from a real dataset's angles (medians of subject means, degrees)."""

    model_config = ConfigDict(extra="forbid")

    n_subjects: int
    start_elbow_deg: float
    forward_elbow_deg: float
    across_elbow_deg: float
    across_azimuth_deg: float
    across_azimuth_range_deg: tuple[float, float]


def estimate_from_real(episodes: Sequence, side: str = "right") -> ProtocolEstimates:
    """Recompute the module's constants from ``ue-adl`` episodes (``ds.episodes`` or a list of Episodes)."""
    per: dict[tuple[str, str], list[tuple[float, float, float]]] = {}
    for ep in episodes:
        m = ep.meta
        if m.side != side or m.task not in ("reach_forward", "reach_across"):
            continue
        el = np.asarray(ep.channels["elbow_flexion_deg"])
        hab = np.asarray(ep.channels["shoulder_abduction_deg"])
        per.setdefault((m.subject, m.task), []).append((el[0], el[-1], hab[-1]))
    subjects = sorted({s for s, t in per if (s, "reach_forward") in per and (s, "reach_across") in per})
    if not subjects:
        raise ValueError(f"no subject with both reach_forward and reach_across trials of side {side!r}")
    f = np.array([np.mean(per[(s, "reach_forward")], axis=0) for s in subjects])
    a = np.array([np.mean(per[(s, "reach_across")], axis=0) for s in subjects])
    diff = a[:, 2] - f[:, 2]
    return ProtocolEstimates(
        n_subjects=len(subjects),
        start_elbow_deg=round(float(np.median(np.r_[f[:, 0], a[:, 0]])), 2),
        forward_elbow_deg=round(float(np.median(f[:, 1])), 2),
        across_elbow_deg=round(float(np.median(a[:, 1])), 2),
        across_azimuth_deg=round(float(np.median(diff)), 2),
        across_azimuth_range_deg=(round(float(diff.min()), 2), round(float(diff.max()), 2)),
    )


def estimate_start_posture(
    episodes: Sequence, side: str = "right", exclude: Sequence[str] = ()
) -> tuple[dict[str, float], tuple[str, ...]]:
    """The database's onset posture, computed from ``ue-adl`` episodes (in the database's convention, as the
    importer keeps them): per subject not in ``exclude``, the mean first sample of its reach_forward and
    reach_across trials of ``side``, converted to the simulator's convention; then the median over those
    subjects (deg, 1 decimal) of each of :data:`START_POSTURE_CHANNELS`. Returns (posture, the subjects used)."""
    names = START_POSTURE_CHANNELS
    left_out = set(exclude)
    per: dict[str, list[list[float]]] = {}
    for ep in episodes:
        m = ep.meta
        if m.side != side or m.task not in ("reach_forward", "reach_across") or m.subject in left_out:
            continue
        first = {k: np.asarray(v)[:1] for k, v in ep.channels.items() if k.endswith("_deg")}
        sim = ue_adl_to_sim(first)
        per.setdefault(m.subject, []).append([float(sim[n][0]) for n in names])
    if not per:
        but = f" outside {sorted(left_out)}" if left_out else ""
        raise ValueError(f"no reach_forward or reach_across trial of side {side!r}{but}")
    subjects = tuple(sorted(per))
    med = np.median([np.mean(per[s], axis=0) for s in subjects], axis=0)
    return {n: round(float(v), 1) for n, v in zip(names, med, strict=True)}, subjects


def fit_start_azimuth(
    episodes: Sequence,
    subjects: dict,
    side: str = "right",
    straightness: float = 1.05,
    finger_speed_to_m_s: float = 0.1,
) -> dict[str, tuple[float, float]]:
    """Per subject: the start azimuth (deg) whose straight distances to the forward and across targets best
    match the measured fingertip paths (median of the trials' integral of ``finger_speed`` x
    ``finger_speed_to_m_s``, divided by ``straightness``), and the RMS residual (m) of that fit."""
    from scipy.optimize import minimize_scalar

    paths: dict[tuple[str, str], list[float]] = {}
    for ep in episodes:
        m = ep.meta
        if m.side != side or m.task not in ("reach_forward", "reach_across") or m.subject not in subjects:
            continue
        v = np.asarray(ep.channels["finger_speed"], dtype=float) * finger_speed_to_m_s
        fs = 1.0 / float(np.median(np.diff(np.asarray(ep.channels["time_s"]))))
        paths.setdefault((m.subject, m.task), []).append(float(np.trapezoid(v, dx=1.0 / fs)))
    out = {}
    for s, info in sorted(subjects.items()):
        if (s, "reach_forward") not in paths or (s, "reach_across") not in paths:
            continue
        d_f = np.median(paths[(s, "reach_forward")]) / straightness
        d_a = np.median(paths[(s, "reach_across")]) / straightness

        def cost(az, info=info, d_f=d_f, d_a=d_a):
            t = targets_for_subject(info, side, start_azimuth_deg=float(az))
            e_f = np.linalg.norm(np.subtract(t.start_m, t.forward_m)) - d_f
            e_a = np.linalg.norm(np.subtract(t.start_m, t.across_m)) - d_a
            return e_f**2 + e_a**2

        best = minimize_scalar(cost, bounds=(-150.0, 60.0), method="bounded")
        out[s] = (round(float(best.x), 2), round(float(np.sqrt(best.fun / 2)), 4))
    return out
