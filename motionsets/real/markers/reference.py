"""The geometry ``ue-adl-v2`` angles leave to the subject (:class:`motionsets.conventions.UEADLReference`),
measured from its marker recordings only, never from its angle files:

- the static posture: the humerus and forearm frames of the static trial (glenohumeral centre, epicondyles,
  styloids), the frame the files' angles are zeroed on;
- the carrying angle: a line through the forearm's angle out of the flexion plane against the flexion, over
  the frames of the reaches (onset to offset): the files give the flexion only;
- the hand roll: the hand cluster's rotation about the forearm axis against the forearm cluster (the middle
  angle of the files' wrist sequence, which they do not export), median over the reaches;
- the fingertip's place on the hand: the wrist -> fingertip direction in the hand cluster's coordinates,
  median over the reaches (the fingers are more flexed than in the static trial).

A subject without a hand cluster in its trials takes the roll and the fingertip from ``fallback``.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np

from motionsets.conventions import (
    CARRYING_AT_FLEXION_DEG,
    UE_ADL_V2_LAB_AXES,
    UE_ADL_V2_REFERENCE,
    UEADLReference,
    decompose,
    elbow_geometry_deg,
)
from motionsets.real.markers.clusters import FINGERTIP, static_landmarks
from motionsets.real.markers.frames import ThoraxFrame
from motionsets.real.markers.model import FOREARM_CLUSTER, HAND_CLUSTER
from motionsets.real.markers.shoulder import GH_LANDMARK
from motionsets.real.markers.subject import SubjectRecording, TrialLandmarks

__all__ = [
    "WRIST_SEQUENCE",
    "forearm_frames",
    "humerus_frames",
    "lab_to_thorax",
    "reach_frames",
    "static_landmarks_thorax",
    "static_reference",
    "subject_reference",
]

#: The files' wrist sequence in the thorax axes of a subject facing the laboratory's +Y (``ue-adl-v2``).
WRIST_SEQUENCE = ("+z", "+x", "-y")


def _unit(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def humerus_frames(landmarks: Mapping[str, np.ndarray]) -> np.ndarray:
    """Simulator-convention humerus frames (..., 3, 3) from landmarks (..., 3): z from the elbow centre to the
    glenohumeral centre, y medial (lateral -> medial epicondyle, made normal to z), x = y x z (anterior)."""
    z = _unit(np.asarray(landmarks[GH_LANDMARK]) - np.asarray(landmarks["elbow_centre"]))
    m = np.asarray(landmarks["medial_epicondyle"]) - np.asarray(landmarks["lateral_epicondyle"])
    y = _unit(m - np.sum(m * z, -1, keepdims=True) * z)
    return np.stack([np.cross(y, z), y, z], -1)


def forearm_frames(landmarks: Mapping[str, np.ndarray]) -> np.ndarray:
    """Simulator-convention forearm frames (..., 3, 3): z from the wrist centre to the elbow centre, x towards
    the radial styloid (ulnar -> radial, made normal to z; anterior with the palm facing the body)."""
    z = _unit(np.asarray(landmarks["elbow_centre"]) - np.asarray(landmarks["wrist_centre"]))
    r = np.asarray(landmarks["radial_styloid"]) - np.asarray(landmarks["ulnar_styloid"])
    x = _unit(r - np.sum(r * z, -1, keepdims=True) * z)
    return np.stack([x, np.cross(z, x), z], -1)


def lab_to_thorax(frame: ThoraxFrame) -> np.ndarray:
    """The rotation from the thorax axes of a subject facing the laboratory's +Y (``ue-adl-v2``'s) to this
    subject's: about the identity for most UE_ADL subjects, about Rz(180) for one facing -Y (ADL009)."""
    return frame.rotation @ UE_ADL_V2_LAB_AXES.T


def static_landmarks_thorax(rec: SubjectRecording) -> dict[str, np.ndarray]:
    """The static trial's landmarks (and fingertip) in the thorax frame, from its glenohumeral centre (m)."""
    lm = static_landmarks(rec.calibration)
    origin = lm[GH_LANDMARK]
    return {k: rec.frame.rotation @ (np.asarray(v) - origin) for k, v in lm.items()}


def static_reference(rec: SubjectRecording, others: UEADLReference = UE_ADL_V2_REFERENCE) -> UEADLReference:
    """The subject's static posture; the carrying angle, hand roll and fingertip direction from ``others``."""
    st = static_landmarks_thorax(rec)
    return UEADLReference(
        humerus_static=humerus_frames(st),
        forearm_static=forearm_frames(st),
        fingertip_in_hand=others.fingertip_in_hand,
        carrying_deg=others.carrying_deg,
        carrying_slope=others.carrying_slope,
        hand_roll_deg=others.hand_roll_deg,
    )


def reach_frames(trial: TrialLandmarks) -> slice | None:
    """The frames of a trial's movement (onset to offset), None for a trial without one or the wrong way."""
    if trial.bounds is None or not trial.direction_ok:
        return None
    return slice(trial.bounds.onset, trial.bounds.offset + 1)


def _finite(*arrays: np.ndarray) -> np.ndarray:
    ok = np.ones(len(arrays[0]), dtype=bool)
    for a in arrays:
        ok &= np.isfinite(a.reshape(len(a), -1)).all(axis=1)
    return ok


def subject_reference(
    rec: SubjectRecording,
    fallback: UEADLReference = UE_ADL_V2_REFERENCE,
    trials: Iterable[TrialLandmarks] | None = None,
) -> UEADLReference:
    """The subject's whole ``ue-adl-v2`` geometry from its markers (see the module doc), over ``trials``
    (default: all of the subject's)."""
    static = static_reference(rec, fallback)
    q = lab_to_thorax(rec.frame)
    flexion, carrying, roll, tip = [], [], [], []
    for t in rec.trials if trials is None else trials:
        seg = reach_frames(t)
        if seg is None:
            continue
        lm = {k: v[seg] for k, v in t.thorax_m.items()}
        f, c, _ = elbow_geometry_deg(humerus_frames(lm), forearm_frames(lm))
        ok = _finite(f, c)
        flexion.append(f[ok])
        carrying.append(c[ok])
        if HAND_CLUSTER in t.rotation_thorax and FOREARM_CLUSTER in t.rotation_thorax:
            fa, ha = t.rotation_thorax[FOREARM_CLUSTER][seg], t.rotation_thorax[HAND_CLUSTER][seg]
            wrist_tip = lm[FINGERTIP] - lm["wrist_centre"]
            ok = _finite(fa, ha, wrist_tip)
            relative = np.swapaxes(fa[ok], 1, 2) @ ha[ok]
            # the files' wrist sequence is in the laboratory's axes; the roll is kept in the thorax's (anatomical:
            # the same sign for a subject facing the other way, whose laboratory x runs backwards)
            roll.append(np.sign(q[0, 0]) * decompose(q.T @ relative @ q, WRIST_SEQUENCE)[:, 1])
            tip.append(np.einsum("tji,tj->ti", ha[ok], wrist_tip[ok]))
    if not flexion or not len(np.concatenate(flexion)):
        return static
    x, y = np.concatenate(flexion), np.concatenate(carrying)
    slope, at_45 = np.polyfit(x - CARRYING_AT_FLEXION_DEG, y, 1)
    tip_dir = np.median(np.concatenate(tip), axis=0) if tip else static.fingertip_in_hand
    return UEADLReference(
        humerus_static=static.humerus_static,
        forearm_static=static.forearm_static,
        fingertip_in_hand=tip_dir / np.linalg.norm(tip_dir),
        carrying_deg=float(at_45),
        carrying_slope=float(slope),
        hand_roll_deg=float(np.median(np.concatenate(roll))) if roll else static.hand_roll_deg,
    )
