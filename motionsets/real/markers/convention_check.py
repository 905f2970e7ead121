"""``ue-adl-v2`` checked against the markers, leave-subject-out: for each subject, its files' rotation
sequences against the rigid clusters, and forward kinematics of its files' angles with each reference geometry
(:data:`FK_VARIANTS`) against the measured elbow, wrist and fingertip relative to the shoulder centre.

What is fitted, and on what: the sequences, axes and signs of ``ue-adl-v2`` were identified once from the
12 UE_ADL subjects (the same choice is the best for every one of them: :mod:`motionsets.conventions`); the
population reference geometry of a subject is the mean of the *other* subjects' geometries in this run (each
measured from that subject's markers alone); a subject's own geometry comes from its own markers, never from
its angle files. Nothing here reads a table of the 12 subjects: the command runs unchanged on any others.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from motionsets import conventions as cv
from motionsets.channels import SCAPULA_CHANNELS
from motionsets.real.markers.clusters import FINGERTIP, static_landmarks
from motionsets.real.markers.kinematics import forward_kinematics_m
from motionsets.real.markers.model import FOREARM_CLUSTER, HAND_CLUSTER, SHOULDER_CLUSTER, UPPER_ARM_CLUSTER
from motionsets.real.markers.reference import lab_to_thorax, static_reference, subject_reference
from motionsets.real.markers.shoulder import GH_LANDMARK
from motionsets.real.markers.subject import SubjectRecording, TrialLandmarks
from schemas.reach_geometry import ConventionCheck, ForwardKinematicsCheck

__all__ = ["FIT_METHOD", "FK_VARIANTS", "AlignedTrial", "check_convention", "population_references"]

FK_POINTS = ("elbow_centre", "wrist_centre", FINGERTIP)

#: Forward-kinematics variants of the report: what geometry each uses (the report carries this table).
FK_VARIANTS: dict[str, str] = {
    "population": "ue-adl-v2 with the mean geometry of the other subjects of this run (leave-subject-out; "
    "UE_ADL_V2_REFERENCE when the run has one subject): what the angle files give without this subject's markers",
    "shipped": "ue-adl-v2 with UE_ADL_V2_REFERENCE, the mean of ADL001-ADL012 (leave-subject-out only for "
    "other subjects): what motionsets.conventions.convert uses",
    "static": "ue-adl-v2 with the subject's static-trial posture; carrying angle, hand roll and fingertip "
    "direction from the other subjects",
    "subject": "ue-adl-v2 with the subject's geometry from its markers (static posture, carrying-angle line, "
    "hand roll, fingertip on the hand during the reaches); nothing from its angle files",
    "subject_no_scapula": "as 'subject' with the scapula channels set to 0: what the acromion's motion explains",
    "subject_table_lengths": "as 'subject' with ADLinfo.xlsx's tape lengths (upper arm, forearm) and the hand "
    "from height: what the segment-length definitions explain",
    "measured_rotations": "no angle file: the subject's static segments moved by the measured cluster rotations "
    "(upper arm, forearm, hand): what rigid segments allow, the floor of any angle convention",
}
FIT_METHOD = (
    "ue-adl-v2's sequences, axes and signs: identified on ADL001-ADL012 by matching the files' angles with the "
    "rigid-cluster rotations (the same choice is the best for every subject). Reference geometry: measured per "
    "subject from its markers only; the population geometry of each subject is the mean over the other subjects "
    "of this run (leave-subject-out); the subject's angle files are used only to be checked."
)


@dataclass(frozen=True)
class AlignedTrial:
    """A marker trial and its angle file, aligned: ``channels`` (the file's, n frames) and the landmarks and
    cluster rotations of the marker frames ``start .. start + n``."""

    trial: TrialLandmarks
    channels: Mapping[str, np.ndarray]
    start: int

    @property
    def frames(self) -> slice:
        return slice(self.start, self.start + len(self.channels["elbow_flexion_deg"]))

    def landmarks(self) -> dict[str, np.ndarray]:
        return {k: v[self.frames] for k, v in self.trial.thorax_m.items()}

    def rotation(self, cluster: str) -> np.ndarray | None:
        r = self.trial.rotation_thorax.get(cluster)
        return None if r is None else r[self.frames]


Positions = Callable[[AlignedTrial], dict[str, np.ndarray]]


def _angle_deg(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    cos = (np.trace(np.swapaxes(a, -1, -2) @ b, axis1=-2, axis2=-1) - 1.0) / 2.0
    return np.degrees(np.arccos(np.clip(cos, -1.0, 1.0)))


def _nanmedian(parts: list[np.ndarray]) -> float:
    x = np.concatenate(parts) if parts else np.array([np.nan])
    return float(np.nanmedian(x)) if np.isfinite(x).any() else float("nan")


def _fk_medians(
    aligned: Sequence[AlignedTrial], positions: Positions, convention: str
) -> ForwardKinematicsCheck:
    dist: dict[str, list[np.ndarray]] = {p: [] for p in FK_POINTS}
    for a in aligned:
        lm = a.landmarks()
        fk = positions(a)
        for p in FK_POINTS:
            dist[p].append(np.linalg.norm(fk[p] - (lm[p] - lm[GH_LANDMARK]), axis=1))
    cm = {p: round(100 * _nanmedian(dist[p]), 2) for p in FK_POINTS}
    return ForwardKinematicsCheck(
        convention=convention,
        elbow_cm=cm["elbow_centre"],
        wrist_cm=cm["wrist_centre"],
        fingertip_cm=cm[FINGERTIP],
    )


def _rigid_chain(rec: SubjectRecording, tip_dir: np.ndarray, lengths: Mapping[str, float]) -> Positions:
    """Positions from the measured cluster rotations and the static segments (no angle file)."""
    lm = {k: rec.frame.rotation @ np.asarray(v) for k, v in static_landmarks(rec.calibration).items()}
    upper = lm["elbow_centre"] - lm[GH_LANDMARK]
    fore = lm["wrist_centre"] - lm["elbow_centre"]

    def positions(a: AlignedTrial) -> dict[str, np.ndarray]:
        n = len(a.channels["elbow_flexion_deg"])
        nan = np.full((n, 3, 3), np.nan)
        ua, fa = a.rotation(UPPER_ARM_CLUSTER), a.rotation(FOREARM_CLUSTER)
        ha = a.rotation(HAND_CLUSTER)
        elbow = (nan if ua is None else ua) @ upper
        wrist = elbow + (nan if fa is None else fa) @ fore
        return {
            "elbow_centre": elbow,
            "wrist_centre": wrist,
            FINGERTIP: wrist + (nan if ha is None else ha) @ (lengths["hand_m"] * tip_dir),
        }

    return positions


def _v2(reference: cv.UEADLReference, q: np.ndarray, lengths: Mapping[str, float], no_scapula: bool = False):
    def positions(a: AlignedTrial) -> dict[str, np.ndarray]:
        ch = dict(a.channels)
        if no_scapula:
            ch.update({c: np.zeros_like(ch[c]) for c in SCAPULA_CHANNELS})
        return forward_kinematics_m(
            ch,
            cv.UE_ADL_V2_CONVENTION,
            lengths["upper_arm_m"],
            lengths["forearm_m"],
            lengths["hand_m"],
            reference,
            q,
        )

    return positions


def population_references(recordings: Sequence[SubjectRecording]) -> dict[str, cv.UEADLReference]:
    """Each subject's geometry from its own markers (:func:`subject_reference`), by subject."""
    return {r.subject: subject_reference(r) for r in recordings}


def check_convention(
    rec: SubjectRecording,
    aligned: Sequence[AlignedTrial],
    own: cv.UEADLReference,
    others: cv.UEADLReference,
    table_lengths_m: Mapping[str, float] | None = None,
) -> ConventionCheck:
    """``ue-adl-v2`` on one subject (see the module doc); ``others``: the mean geometry of the other subjects."""
    q = lab_to_thorax(rec.frame)
    lengths = rec.segment_lengths_m()
    variants: dict[str, Positions] = {
        "population": _v2(others, q, lengths),
        "shipped": _v2(cv.UE_ADL_V2_REFERENCE, q, lengths),
        "static": _v2(static_reference(rec, others), q, lengths),
        "subject": _v2(own, q, lengths),
        "subject_no_scapula": _v2(own, q, lengths, no_scapula=True),
    }
    if table_lengths_m:
        variants["subject_table_lengths"] = _v2(own, q, {**lengths, **table_lengths_m})
    variants["measured_rotations"] = _rigid_chain(rec, own.fingertip_in_hand, lengths)
    fk = {name: _fk_medians(aligned, fn, cv.UE_ADL_V2_CONVENTION) for name, fn in variants.items()}
    scapula_err, humerus_err = [], []
    for a in aligned:
        sc = a.rotation(SHOULDER_CLUSTER)
        ua = a.rotation(UPPER_ARM_CLUSTER)
        # the segments' rotation since the static trial: scapula x shoulder, and the scapula alone
        humerus = cv.ue_adl_v2_segments(a.channels, own, q).humerus @ own.humerus_static.T
        scapula = cv.ue_adl_v2_segments({**a.channels, **_zero_shoulder(a.channels)}, own, q).humerus
        if sc is not None:
            scapula_err.append(_angle_deg(scapula @ own.humerus_static.T, sc))
        if ua is not None:
            humerus_err.append(_angle_deg(humerus, ua))
    return ConventionCheck(
        convention=cv.UE_ADL_V2_CONVENTION,
        lab_faces_other_way=bool(q[0, 0] < 0),
        scapula_rotation_error_deg=round(_nanmedian(scapula_err), 2),
        humerus_rotation_error_deg=round(_nanmedian(humerus_err), 2),
        reference=own.as_dict(),
        forward_kinematics=fk,
    )


def _zero_shoulder(channels: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The shoulder channels at 0: the segments then carry the scapula's rotation alone."""
    names = ("shoulder_abduction_deg", "shoulder_flexion_deg", "shoulder_rotation_deg")
    return {c: np.zeros_like(np.asarray(channels[c], dtype=float)) for c in names}
