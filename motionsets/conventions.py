"""Joint-angle conventions: rotation helpers, anatomical angles from segment orientations, forward kinematics,
and the converter between the simulated arm's convention and the UE_ADL database's.

Frames (right arm, as DEVELOPERS.md declares): thorax x forward, y left, z up; a segment's frame coincides with
the thorax frame in the zero posture (arm hanging, elbow straight, forearm neutral = palm facing the body, wrist
straight); each segment's +z points proximally along its long axis. ``R_thorax_humerus`` maps humerus-frame
vectors to thorax coordinates; ``R_humerus_forearm`` maps forearm-frame vectors to humerus coordinates.

``motionsets-arm-v1`` (the simulator's convention, :data:`SIM_CONVENTION`): intrinsic Cardan sequences with signed
axes, which are exactly the hinge chain of ``generators/assets/arm.xml``:

| joint | sequence (intrinsic) | positive |
| --- | --- | --- |
| shoulder (thorax -> humerus) | flexion about -y, abduction about -x', rotation about +z'' | forward flexion, abduction, internal rotation |
| elbow (humerus -> forearm) | flexion about -y, pronation about +z' | flexion, pronation |
| wrist (forearm -> hand) | flexion about +x, deviation about +y' | flexion (palm-ward), ulnar deviation |

The ISB recommendation (Wu et al. 2005) describes the thoraco-humeral joint with Y-X-Y (plane of elevation,
elevation, axial rotation); the study cloned here and its simulator use flexion-abduction-rotation, so that is
the primary convention; :func:`isb_thoracohumeral_angles` gives the ISB angles of the same orientation.

``ue-adl-v1`` (:data:`UE_ADL_CONVENTION`): the UE_ADLdatabase (Huang, SFSU) files do not state their convention;
it is estimated here from the data of its 12 subjects (see ``motionsets.real.ue_adl`` and the dataset card):

- reference (zero) posture: the upper arm pointing straight forward, horizontal (presumably the lab's static
  calibration posture). Every reaching posture reads negative "flexion" (the arm is below that reference:
  about -40 deg with the hands on the table, about -10 deg at the forward target), and the value *increases* as
  the arm is raised (reach forward: +27 deg from start to target; comb hair: up to +24 deg, arm above horizontal);
- ``Shoulder horiz abd-adduction`` = angle in the horizontal plane, about the vertical, positive towards the
  midline (horizontal adduction): the reach-across target reads +8..+24 deg, the forward target about -5 deg;
- ``Shoulder flexion-extension`` = elevation above the horizontal plane (second rotation);
- ``Shoulder internal-external rotation`` = about the humerus long axis, positive = external (it is most negative
  with the hands on the table in front of the body, positive when combing the hair behind the head);
- ``elbow flexion-extension``: positive flexion, zero = straight (target of the reaches reads 0..10 deg);
- ``forearm pronation-supination``: positive supination (hands flat on the table read -20..-60 deg);
- wrist: kept with the simulator's signs (not verifiable from these tasks).
Sequence: ``R_thorax_humerus = Rz(h) Ry(-e) Rx(r) R_ref``, ``R_ref`` = the forward-horizontal arm. This
sequence is singular with the arm hanging (e = -90 deg), a posture these tasks never reach (e >= -57 deg).
How sure each part is: elbow flexion (sign and zero), shoulder "flexion" (sign: it rises in every reach and in
combing; the zero is not the hanging arm), horizontal ab-adduction (sign: the across target reads ~22 deg more
than the forward one in all 12 subjects) and forearm pronation-supination (sign: flat hands on the table are
the most negative, palm-to-forehead and cup-holding postures read higher) are well supported. The rotation sign
is the least certain: the anatomy of the comb-hair task (the hand moving back over the head) supports
external-positive, while forward kinematics weakly prefers internal-positive (its fingertip speed correlates
with the measured finger velocity at r = 0.80 vs 0.77). Zero offsets are not identifiable; forward kinematics
under this convention does not reproduce straight reaches (median path/chord 1.5), so positions computed from
UE_ADL angles are estimates. Pearson correlations (the human-likeness report) are offset-free, and the
benchmark's elbow outputs do not depend on the rotation sign. Left-arm trials in UE_ADL follow the same anatomical signs
as right-arm ones (the lab mirrored them), so the same convention holds for both sides.

``ue-adl-v2`` (:data:`UE_ADL_V2_CONVENTION`): the same files' convention as fitted against the database's marker
recordings (``python -m motionsets.real.markers check``): every angle relative to the subject's static trial,
in the laboratory's axes; the shoulder angles are the humerus relative to the acromion cluster, so the scapula
channels are part of it. See the section "UE_ADL convention, version 2" below; what the files leave open (the
static posture, the carrying angle, the hand's roll, the fingertip on the hand) is a :class:`UEADLReference`,
the population's by default. ``ue-adl-v1`` stays as it was, for the datasets published with it.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from motionsets.channels import (
    ANGLE_CONVENTION,
    JOINT_ANGLE_CHANNELS,
    SCAPULA_CHANNELS,
    UE_ADL_CONVENTION,
    UE_ADL_V2_CONVENTION,
)

__all__ = [
    "ANGLE_CHANNELS",
    "SIM_CONVENTION",
    "UE_ADL_CONVENTION",
    "UE_ADL_V2_CONVENTION",
    "UE_ADL_V2_FACING_FLIPPED_CHANNELS",
    "UE_ADL_V2_LAB_AXES",
    "UE_ADL_V2_REFERENCE",
    "ArmSegments",
    "UEADLReference",
    "anatomical_angles",
    "compose",
    "convert",
    "decompose",
    "elbow_angles",
    "elbow_geometry_deg",
    "fingertip_position",
    "forearm_orientation",
    "humerus_orientation",
    "isb_thoracohumeral_angles",
    "mean_reference",
    "rot",
    "shoulder_angles",
    "sim_angles_of_segments",
    "sim_to_ue_adl",
    "sim_to_ue_adl_v2",
    "ue_adl_humerus_orientation",
    "ue_adl_shoulder_angles",
    "ue_adl_to_sim",
    "ue_adl_v2_positions",
    "ue_adl_v2_segments",
    "ue_adl_v2_to_sim",
]

#: The convention names and the seven angle channels in chain order: the contract of ``motionsets.channels``.
SIM_CONVENTION = ANGLE_CONVENTION
ANGLE_CHANNELS = JOINT_ANGLE_CHANNELS

SHOULDER_AXES = ("-y", "-x", "+z")
ELBOW_AXES = ("-y", "+x", "+z")  # flexion, carrying angle (varus-valgus, 0 for the hinge arm), pronation
WRIST_AXES = ("+x", "+y")

_AXIS = {"x": 0, "y": 1, "z": 2}


def _parse(axis: str) -> tuple[int, float]:
    a = axis.strip().lower()
    sign = -1.0 if a.startswith("-") else 1.0
    name = a.lstrip("+-")
    if name not in _AXIS:
        raise ValueError(f"axis {axis!r} must be x, y or z with an optional sign (e.g. '-y')")
    return _AXIS[name], sign


def rot(axis: str, angle_deg) -> np.ndarray:
    """Rotation matrix (right-hand rule) about a signed axis ('x', '-y', ...), shape (..., 3, 3)."""
    i, sign = _parse(axis)
    th = np.radians(np.asarray(angle_deg, dtype=float)) * sign
    c, s = np.cos(th), np.sin(th)
    R = np.zeros((*th.shape, 3, 3))
    j, k = (i + 1) % 3, (i + 2) % 3
    R[..., i, i] = 1.0
    R[..., j, j] = c
    R[..., k, k] = c
    R[..., k, j] = s
    R[..., j, k] = -s
    return R


def compose(axes: tuple[str, ...], angles_deg) -> np.ndarray:
    """Intrinsic composition ``R = R(axes[0], a0) @ R(axes[1], a1) @ ...``; ``angles_deg`` shape (..., len(axes))."""
    a = np.asarray(angles_deg, dtype=float)
    if a.shape[-1] != len(axes):
        raise ValueError(f"{len(axes)} axes need {len(axes)} angles per frame, got shape {a.shape}")
    R = rot(axes[0], a[..., 0])
    for n, ax in enumerate(axes[1:], start=1):
        R = R @ rot(ax, a[..., n])
    return R


def decompose(R: np.ndarray, axes: tuple[str, str, str]) -> np.ndarray:
    """Angles (deg), shape (..., 3), of the intrinsic sequence ``axes`` (three signed axes, Cardan or Euler)
    such that ``compose(axes, angles) == R``. Near a gimbal lock the split between the first and third angle is
    arbitrary (scipy sets the third to zero and warns)."""
    idx_sign = [_parse(a) for a in axes]
    seq = "".join("XYZ"[i] for i, _ in idx_sign)  # uppercase = intrinsic in scipy
    M = np.asarray(R, dtype=float)
    flat = M.reshape(-1, 3, 3)
    # Flip the frame of each signed axis: a rotation about -a by t is a rotation about a by -t.
    ang = Rotation.from_matrix(flat).as_euler(seq, degrees=True)
    ang = ang * np.array([s for _, s in idx_sign])
    return ang.reshape((*M.shape[:-2], 3))


# --- simulator convention --------------------------------------------------------------------------------


def humerus_orientation(flexion_deg, abduction_deg, rotation_deg) -> np.ndarray:
    """``R_thorax_humerus`` of the simulator's shoulder angles, shape (..., 3, 3)."""
    return compose(SHOULDER_AXES, np.stack(np.broadcast_arrays(flexion_deg, abduction_deg, rotation_deg), -1))


def forearm_orientation(elbow_flexion_deg, pronation_deg) -> np.ndarray:
    """``R_humerus_forearm`` of the elbow hinge angles (carrying angle 0), shape (..., 3, 3)."""
    e, p = np.broadcast_arrays(elbow_flexion_deg, pronation_deg)
    return compose(ELBOW_AXES, np.stack([e, np.zeros_like(e, dtype=float), p], -1))


def shoulder_angles(R_thorax_humerus: np.ndarray) -> np.ndarray:
    """(flexion, abduction, internal rotation) in degrees, shape (..., 3), of a thorax->humerus orientation."""
    return decompose(R_thorax_humerus, SHOULDER_AXES)


def elbow_angles(R_humerus_forearm: np.ndarray) -> np.ndarray:
    """(flexion, carrying angle, pronation) in degrees, shape (..., 3), of a humerus->forearm orientation.

    The carrying angle (rotation about the flexed frame's x) is 0 for a pure hinge-pivot elbow."""
    return decompose(R_humerus_forearm, ELBOW_AXES)


def anatomical_angles(R_thorax_humerus: np.ndarray, R_humerus_forearm: np.ndarray) -> dict[str, np.ndarray]:
    """The five arm angles (deg) of segment orientations, in the simulator's convention, keyed by channel."""
    sh = shoulder_angles(R_thorax_humerus)
    el = elbow_angles(R_humerus_forearm)
    return {
        "shoulder_flexion_deg": sh[..., 0],
        "shoulder_abduction_deg": sh[..., 1],
        "shoulder_rotation_deg": sh[..., 2],
        "elbow_flexion_deg": el[..., 0],
        "forearm_pronation_deg": el[..., 2],
    }


def _wrap180(a: np.ndarray) -> np.ndarray:
    """Angles (deg) wrapped to (-180, 180]."""
    w = (np.asarray(a) + 180.0) % 360.0 - 180.0
    return np.where(w == -180.0, 180.0, w)


def isb_thoracohumeral_angles(R_thorax_humerus: np.ndarray) -> np.ndarray:
    """ISB (Wu et al. 2005) thoraco-humeral Y-X-Y angles (deg), shape (..., 3): plane of elevation (0 =
    abduction, 90 = forward flexion), elevation (ISB sign: negative when the arm is raised), axial rotation
    (internal positive). ISB's Y (up) is our +z, X (forward) our +x."""
    a = decompose(R_thorax_humerus, ("+z", "+x", "+z"))
    # a proper Euler sequence has two solutions; ISB's is the one with elevation <= 0
    flip = a[..., 1] > 0
    a[..., 0] = np.where(flip, a[..., 0] + 180.0, a[..., 0])
    a[..., 1] = np.where(flip, -a[..., 1], a[..., 1])
    a[..., 2] = np.where(flip, a[..., 2] + 180.0, a[..., 2])
    return _wrap180(a)


def fingertip_position(
    angles: Mapping[str, np.ndarray],
    upper_arm_m: float,
    forearm_m: float,
    hand_m: float = 0.189,
) -> np.ndarray:
    """Fingertip position (m) relative to the shoulder joint centre, shape (T, 3), thorax frame, right arm,
    from the simulator-convention angles (deg; missing wrist angles are taken as 0) and segment lengths (m:
    shoulder->elbow, elbow->wrist, wrist->fingertip; the simulated arm's hand is 0.189 m)."""
    f = np.asarray(angles["shoulder_flexion_deg"], dtype=float)
    zeros = np.zeros_like(f)
    H = humerus_orientation(f, angles["shoulder_abduction_deg"], angles["shoulder_rotation_deg"])
    F = H @ forearm_orientation(angles["elbow_flexion_deg"], angles["forearm_pronation_deg"])
    W = F @ compose(
        WRIST_AXES,
        np.stack(
            [
                np.asarray(angles.get("wrist_flexion_deg", zeros)),
                np.asarray(angles.get("wrist_deviation_deg", zeros)),
            ],
            -1,
        ),
    )
    down = np.array([0.0, 0.0, -1.0])
    return upper_arm_m * (H @ down) + forearm_m * (F @ down) + hand_m * (W @ down)


# --- UE_ADL convention -----------------------------------------------------------------------------------

_R_REF_UE = humerus_orientation(90.0, 0.0, 0.0)  # upper arm forward, horizontal, neutral rotation
_UE_SEQ = (
    "+z",
    "-y",
    "+x",
)  # horizontal adduction, elevation, external rotation (about the distal long axis)


def ue_adl_humerus_orientation(horizontal_adduction_deg, elevation_deg, external_rotation_deg) -> np.ndarray:
    """``R_thorax_humerus`` of UE_ADL shoulder angles: ``Rz(h) Ry(-e) Rx(r) R_ref`` (see the module doc)."""
    a = np.stack(np.broadcast_arrays(horizontal_adduction_deg, elevation_deg, external_rotation_deg), -1)
    return compose(_UE_SEQ, a) @ _R_REF_UE


def ue_adl_shoulder_angles(R_thorax_humerus: np.ndarray) -> np.ndarray:
    """(horizontal adduction, elevation, external rotation) in degrees, shape (..., 3), UE_ADL convention."""
    return decompose(np.asarray(R_thorax_humerus) @ _R_REF_UE.T, _UE_SEQ)


def _check_angles(channels: Mapping[str, np.ndarray]) -> None:
    missing = [c for c in ANGLE_CHANNELS[:5] if c not in channels]
    if missing:
        raise KeyError(f"angle channels missing: {missing}")


def sim_to_ue_adl(channels: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Express simulator-convention angle channels in the UE_ADL convention (same channel names; see the module
    doc for what each then means: ``shoulder_abduction_deg`` holds the horizontal ab-adduction, adduction
    positive; ``shoulder_flexion_deg`` the elevation above horizontal; ``shoulder_rotation_deg`` external
    rotation positive; ``forearm_pronation_deg`` supination positive). Other channels are passed through."""
    _check_angles(channels)
    out = dict(channels)
    H = humerus_orientation(
        channels["shoulder_flexion_deg"],
        channels["shoulder_abduction_deg"],
        channels["shoulder_rotation_deg"],
    )
    ue = ue_adl_shoulder_angles(H)
    out["shoulder_abduction_deg"] = ue[..., 0]
    out["shoulder_flexion_deg"] = ue[..., 1]
    out["shoulder_rotation_deg"] = ue[..., 2]
    out["elbow_flexion_deg"] = np.asarray(channels["elbow_flexion_deg"], dtype=float)
    out["forearm_pronation_deg"] = -np.asarray(channels["forearm_pronation_deg"], dtype=float)
    return out


def ue_adl_to_sim(channels: Mapping[str, np.ndarray]) -> dict[str, np.ndarray]:
    """Inverse of :func:`sim_to_ue_adl`: UE_ADL-convention angle channels to the simulator's convention."""
    _check_angles(channels)
    out = dict(channels)
    H = ue_adl_humerus_orientation(
        channels["shoulder_abduction_deg"],
        channels["shoulder_flexion_deg"],
        channels["shoulder_rotation_deg"],
    )
    sh = shoulder_angles(H)
    out["shoulder_flexion_deg"] = sh[..., 0]
    out["shoulder_abduction_deg"] = sh[..., 1]
    out["shoulder_rotation_deg"] = sh[..., 2]
    out["elbow_flexion_deg"] = np.asarray(channels["elbow_flexion_deg"], dtype=float)
    out["forearm_pronation_deg"] = -np.asarray(channels["forearm_pronation_deg"], dtype=float)
    return out


# --- UE_ADL convention, version 2: fitted against the database's marker recordings ------------------------
#
# What the angle files are, found by matching them with the rigid-cluster rotations of the markers behind them
# (``motionsets.real.markers``, ``python -m motionsets.real.markers check``): every angle is relative to the
# subject's static calibration trial (arm forward, about horizontal) and the rotations are in the laboratory's
# axes. In the thorax axes of a subject who faces the laboratory's +Y (11 of the 12 UE_ADL subjects):
#
# | files' columns | what | sequence (intrinsic, thorax axes) |
# | --- | --- | --- |
# | Scap_X, Scap_Y, Scap_Z | acromion cluster (scapula) relative to its static orientation | +z, -y, +x |
# | Shoulder horiz abd-adduction, flexion-extension, internal-external rotation | upper-arm cluster relative to the acromion cluster, both relative to the static | +z, -y, +x |
# | elbow flexion-extension | the forearm's flexion about the humeral epicondyle axis, minus the static's | (landmarks) |
# | forearm pronation-supination | the styloid line's twist about the forearm axis against the epicondyle line, static minus now (supination +) | (landmarks) |
# | wrist flexion-extension, radial-ulnar deviation | hand cluster relative to the forearm cluster, relative to the static | +z, (+x not exported), -y |
#
# Median rotation error against the clusters over the frames of the files, per subject: scapula 0.1-0.4 deg,
# scapula x shoulder 0.2-1.7 deg. Elbow flexion follows the landmarks at r > 0.998 (0 = the static posture's
# 13-37 deg of flexion); the pronation follows the styloid twist at r 0.96-0.99 (0.70 in ADL005) and, as the
# forearm cluster it is measured with, misses most of the radius' rotation: the hand cluster turns ~50 deg
# further (the roll), which :func:`ue_adl_v2_to_sim` gives to the simulated pronation. A subject facing the laboratory's -Y (ADL009) has every
# rotation about a horizontal laboratory axis, and its pronation, negated: pass ``lab_to_thorax``.
# What the files leave open, and :class:`UEADLReference` holds: the static posture (the orientation of the
# humerus and the forearm in the static trial), the forearm's carrying angle, the hand's roll about the forearm
# axis (the wrist sequence's middle angle, not exported) and the fingertip's place on the hand.

#: The laboratory's axes seen from the thorax of a subject facing the laboratory's +Y (rows: thorax x, y, z in
#: laboratory coordinates): the frame the ``ue-adl-v2`` rotations are written in.
UE_ADL_V2_LAB_AXES = np.array([[0.0, 1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
#: The channels whose sign a subject facing the laboratory's -Y has the other way round (every rotation about a
#: horizontal laboratory axis, and the pronation): negating them is the same as passing ``lab_to_thorax`` =
#: Rz(180) (tested). The ``ue-adl`` importer's anomaly correction should negate this set, in every task.
UE_ADL_V2_FACING_FLIPPED_CHANNELS: tuple[str, ...] = (
    "shoulder_flexion_deg",
    "shoulder_rotation_deg",
    "scapula_y_deg",
    "scapula_z_deg",
    "forearm_pronation_deg",
    "wrist_deviation_deg",
)
_V2_SEQ = ("+z", "-y", "+x")  # laboratory Z, X, Y
_V2_WRIST_SEQ = ("+z", "+x", "-y")  # laboratory Z, Y, X
#: Flexion (deg) at which :attr:`UEADLReference.carrying_deg` is given (the middle of a reach's range).
CARRYING_AT_FLEXION_DEG = 45.0
#: Bisection steps of :func:`sim_to_ue_adl_v2`'s search for the forearm twist (10 deg / 2**40: exact).
_BISECTION_STEPS = 40
_V2_SHOULDER = ("shoulder_abduction_deg", "shoulder_flexion_deg", "shoulder_rotation_deg")  # sequence order


def _unit_rows(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _rotate_about(axis: np.ndarray, v: np.ndarray, angle_deg) -> np.ndarray:
    """``v`` (..., 3) rotated about the unit ``axis`` (..., 3) by ``angle_deg`` (Rodrigues)."""
    th = np.radians(np.asarray(angle_deg, dtype=float))[..., None]
    return (
        v * np.cos(th)
        + np.cross(axis, v) * np.sin(th)
        + axis * np.sum(axis * v, axis=-1, keepdims=True) * (1 - np.cos(th))
    )


def elbow_geometry_deg(humerus: np.ndarray, forearm: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(flexion, carrying, twist) in degrees of simulator-convention humerus and forearm frames (..., 3, 3):
    flexion = the forearm's angle in the humerus' sagittal plane (ISB elbow, Wu et al. 2005: 0 = straight),
    carrying = its angle out of that plane (lateral +), twist = the angle about the forearm axis from the
    lateral epicondyle direction to the radial styloid direction (90 = neutral, more = pronated)."""
    x, up, lateral = humerus[..., 0], humerus[..., 2], -humerus[..., 1]
    axis = forearm[..., 2]  # proximal along the forearm
    f = -axis
    flexion = np.degrees(np.arctan2(np.sum(f * x, -1), -np.sum(f * up, -1)))
    carrying = np.degrees(np.arcsin(np.clip(np.sum(f * lateral, -1), -1.0, 1.0)))
    b = _unit_rows(lateral - np.sum(lateral * axis, -1, keepdims=True) * axis)
    a = forearm[..., 0]
    twist = np.degrees(np.arctan2(np.sum(np.cross(b, a) * axis, -1), np.sum(a * b, -1)))
    return flexion, carrying, twist


@dataclass(frozen=True)
class UEADLReference:
    """What ``ue-adl-v2`` angles are relative to and what they leave out (thorax frame of the static trial).

    ``humerus_static``, ``forearm_static``: simulator-convention segment frames (columns x, y, z; z proximal
    along the segment; forearm x towards the radial styloid) in the static posture; ``fingertip_in_hand``: unit
    wrist -> fingertip direction in the hand's coordinates, aligned with the thorax in the static posture;
    ``carrying_deg`` + ``carrying_slope`` x (flexion - 45 deg): the forearm's angle out of the flexion plane;
    ``hand_roll_deg``: the hand cluster's roll about the forearm axis against the forearm cluster (the wrist
    sequence's middle angle). :data:`UE_ADL_V2_REFERENCE` is the UE_ADL population's; a subject's own comes
    from its markers (:func:`motionsets.real.markers.reference.subject_reference`)."""

    humerus_static: np.ndarray
    forearm_static: np.ndarray
    fingertip_in_hand: np.ndarray
    carrying_deg: float
    carrying_slope: float
    hand_roll_deg: float

    def static_elbow_deg(self) -> tuple[float, float, float]:
        """(flexion, carrying, twist) of the static posture."""
        f, c, t = elbow_geometry_deg(self.humerus_static, self.forearm_static)
        return float(f), float(c), float(t)

    def as_dict(self) -> dict[str, object]:
        """JSON-ready: matrices as nested lists (rows), rounded to 6 decimals."""
        out: dict[str, object] = {}
        for k, v in self.__dict__.items():
            out[k] = np.round(v, 6).tolist() if isinstance(v, np.ndarray) else round(float(v), 6)
        return out


def _rotation_mean(rotations: np.ndarray) -> np.ndarray:
    return Rotation.from_matrix(np.asarray(rotations, dtype=float)).mean().as_matrix()


def mean_reference(references: list[UEADLReference]) -> UEADLReference:
    """The population's reference: chordal mean of the frames, mean of the directions and the numbers."""
    if not references:
        raise ValueError("mean_reference needs at least one reference")
    tip = np.mean([r.fingertip_in_hand for r in references], axis=0)
    return UEADLReference(
        humerus_static=_rotation_mean(np.stack([r.humerus_static for r in references])),
        forearm_static=_rotation_mean(np.stack([r.forearm_static for r in references])),
        fingertip_in_hand=tip / np.linalg.norm(tip),
        carrying_deg=float(np.mean([r.carrying_deg for r in references])),
        carrying_slope=float(np.mean([r.carrying_slope for r in references])),
        hand_roll_deg=float(np.mean([r.hand_roll_deg for r in references])),
    )


# Generated by ``python -m motionsets.real.markers reference`` from the 12 UE_ADL subjects' markers.
_V2_REFERENCE_NUMBERS: dict = {
    "humerus_static": [
        [0.249084, -0.07439, -0.965621],
        [0.603409, 0.791795, 0.094652],
        [0.757532, -0.60624, 0.242111],
    ],
    "forearm_static": [
        [-0.153638, 0.21874, -0.963612],
        [0.485486, 0.866081, 0.119195],
        [0.860639, -0.449507, -0.239258],
    ],
    "fingertip_in_hand": [0.948665, 0.102444, 0.299232],
    "carrying_deg": 8.108275,
    "carrying_slope": -0.044586,
    "hand_roll_deg": -51.407388,
}
#: The reference of the 12 UE_ADL subjects (mean of each one's from its markers): what ``convert`` uses.
#: Remade by ``python -m motionsets.real.markers reference``; a test compares it with the data.
UE_ADL_V2_REFERENCE = UEADLReference(
    # the nearest rotations to the rounded matrices
    humerus_static=Rotation.from_matrix(_V2_REFERENCE_NUMBERS["humerus_static"]).as_matrix(),
    forearm_static=Rotation.from_matrix(_V2_REFERENCE_NUMBERS["forearm_static"]).as_matrix(),
    fingertip_in_hand=np.array(_V2_REFERENCE_NUMBERS["fingertip_in_hand"]),
    carrying_deg=_V2_REFERENCE_NUMBERS["carrying_deg"],
    carrying_slope=_V2_REFERENCE_NUMBERS["carrying_slope"],
    hand_roll_deg=_V2_REFERENCE_NUMBERS["hand_roll_deg"],
)


@dataclass(frozen=True)
class ArmSegments:
    """Simulator-convention segment frames (T, 3, 3) in the thorax frame, and the wrist -> fingertip
    direction (T, 3)."""

    humerus: np.ndarray
    forearm: np.ndarray
    hand: np.ndarray
    fingertip_dir: np.ndarray


def _lab(axes: tuple[str, ...], angles: np.ndarray, lab_to_thorax: np.ndarray | None) -> np.ndarray:
    """A laboratory-axes rotation (written for a subject facing +Y) in the subject's thorax axes."""
    R = compose(axes, angles)
    if lab_to_thorax is None:
        return R
    Q = np.asarray(lab_to_thorax, dtype=float)
    return Q @ R @ Q.T


def _pronation_sign(lab_to_thorax: np.ndarray | None) -> float:
    """+1, or -1 for a subject facing the laboratory's -Y: its files' pronation has the other sign, and so has
    an anatomical rotation about the thorax x written in the laboratory's axes."""
    return 1.0 if lab_to_thorax is None or np.asarray(lab_to_thorax)[0, 0] >= 0 else -1.0


def _v2_columns(channels: Mapping[str, np.ndarray], names: tuple[str, ...]) -> np.ndarray:
    missing = [c for c in names if c not in channels]
    if missing:
        raise KeyError(f"{UE_ADL_V2_CONVENTION} needs the channels {missing}")
    return np.stack(np.broadcast_arrays(*[np.asarray(channels[c], dtype=float) for c in names]), -1)


def _v2_forearm(humerus: np.ndarray, flexion_deg, twist_deg, ref: UEADLReference) -> np.ndarray:
    """The forearm frame of a total flexion and twist (deg) on a humerus frame, with the reference's carrying
    angle: the inverse of :func:`elbow_geometry_deg` at that carrying angle."""
    x, up, lateral = humerus[..., 0], humerus[..., 2], -humerus[..., 1]
    flexion = np.asarray(flexion_deg, dtype=float)
    phi = np.radians(flexion)[..., None]
    beta = np.radians(ref.carrying_deg + ref.carrying_slope * (flexion - CARRYING_AT_FLEXION_DEG))[..., None]
    axis = -(np.cos(beta) * (np.sin(phi) * x - np.cos(phi) * up) + np.sin(beta) * lateral)
    b = _unit_rows(lateral - np.sum(lateral * axis, -1, keepdims=True) * axis)
    radial = _rotate_about(axis, b, twist_deg)
    axis, radial = np.broadcast_arrays(axis, radial)
    return np.stack([radial, np.cross(axis, radial), axis], -1)


def _v2_wrist(wf, roll, wd, lab_to_thorax: np.ndarray | None) -> np.ndarray:
    """The hand cluster's rotation against the forearm cluster's (thorax axes). The roll is anatomical (thorax
    axes); in the laboratory's axes it changes sign for a subject facing -Y."""
    sign = _pronation_sign(lab_to_thorax)
    return _lab(_V2_WRIST_SEQ, np.stack(np.broadcast_arrays(wf, sign * roll, wd), -1), lab_to_thorax)


def ue_adl_v2_segments(
    channels: Mapping[str, np.ndarray],
    reference: UEADLReference | None = None,
    lab_to_thorax: np.ndarray | None = None,
) -> ArmSegments:
    """The segments of ``ue-adl-v2`` angle channels (deg; the three scapula channels included; missing wrist
    channels are 0). ``lab_to_thorax`` (3, 3): the rotation from the thorax axes of a subject facing the
    laboratory's +Y to this subject's (default identity; about Rz(180) for a subject facing -Y).

    The forearm frame follows the forearm cluster, as the files' pronation does; the hand frame (the forearm's
    frame in the static posture, moved with the hand) carries the rest of the radius' rotation, the roll."""
    ref = reference or UE_ADL_V2_REFERENCE
    scapula = _lab(_V2_SEQ, _v2_columns(channels, SCAPULA_CHANNELS), lab_to_thorax)
    shoulder = _lab(_V2_SEQ, _v2_columns(channels, _V2_SHOULDER), lab_to_thorax)
    humerus = scapula @ shoulder @ ref.humerus_static
    elbow = _v2_columns(channels, ("elbow_flexion_deg", "forearm_pronation_deg"))
    flex0, _, twist0 = ref.static_elbow_deg()
    twist = twist0 - _pronation_sign(lab_to_thorax) * elbow[..., 1]
    forearm = _v2_forearm(humerus, elbow[..., 0] + flex0, twist, ref)
    moved = forearm @ ref.forearm_static.T  # the forearm's rotation since the static trial
    zeros = np.zeros(elbow.shape[:-1])
    wf = np.asarray(channels.get("wrist_flexion_deg", zeros), dtype=float)
    wd = np.asarray(channels.get("wrist_deviation_deg", zeros), dtype=float)
    hand_moved = moved @ _v2_wrist(wf, ref.hand_roll_deg, wd, lab_to_thorax)
    return ArmSegments(
        humerus=humerus,
        forearm=forearm,
        hand=hand_moved @ ref.forearm_static,  # the hand's frame is the forearm's in the static posture
        fingertip_dir=hand_moved @ ref.fingertip_in_hand,
    )


def ue_adl_v2_positions(
    channels: Mapping[str, np.ndarray],
    upper_arm_m: float,
    forearm_m: float,
    hand_m: float,
    reference: UEADLReference | None = None,
    lab_to_thorax: np.ndarray | None = None,
) -> dict[str, np.ndarray]:
    """Forward kinematics of ``ue-adl-v2`` channels: {"elbow_centre", "wrist_centre", "fingertip"} -> (T, 3)
    metres from the shoulder centre, thorax frame, with the segment lengths given (m)."""
    seg = ue_adl_v2_segments(channels, reference, lab_to_thorax)
    elbow = -upper_arm_m * seg.humerus[..., 2]
    wrist = elbow - forearm_m * seg.forearm[..., 2]
    return {"elbow_centre": elbow, "wrist_centre": wrist, "fingertip": wrist + hand_m * seg.fingertip_dir}


def sim_angles_of_segments(
    humerus: np.ndarray, forearm: np.ndarray, hand: np.ndarray
) -> dict[str, np.ndarray]:
    """The seven simulator-convention angles (deg) that put the simulated arm's humerus and hand where these
    simulator-convention frames (..., 3, 3) are: shoulder from the humerus; elbow flexion = the forearm axis'
    angle in the humerus' sagittal plane (:func:`elbow_geometry_deg`); pronation and the wrist from the hand:
    ``R(-y, flexion)^T humerus^T hand = Rz(pronation) Rx(wrist flexion) Ry(wrist deviation)``, exactly the
    simulated chain (whose elbow has no carrying angle, so its wrist centre is not this forearm's)."""
    flexion, _, _ = elbow_geometry_deg(humerus, forearm)
    rest = np.swapaxes(rot("-y", flexion), -1, -2) @ np.swapaxes(humerus, -1, -2) @ hand
    pron_wrist = decompose(rest, ("+z", "+x", "+y"))
    sh = shoulder_angles(humerus)
    return {
        "shoulder_flexion_deg": sh[..., 0],
        "shoulder_abduction_deg": sh[..., 1],
        "shoulder_rotation_deg": sh[..., 2],
        "elbow_flexion_deg": flexion,
        "forearm_pronation_deg": pron_wrist[..., 0],
        "wrist_flexion_deg": pron_wrist[..., 1],
        "wrist_deviation_deg": pron_wrist[..., 2],
    }


def ue_adl_v2_to_sim(
    channels: Mapping[str, np.ndarray], reference: UEADLReference | None = None
) -> dict[str, np.ndarray]:
    """``ue-adl-v2`` channels (with the scapula's) in the simulator's convention (:func:`sim_angles_of_segments`
    of :func:`ue_adl_v2_segments`, population reference by default): the simulated forearm pronation is the
    hand's, as the simulated arm's pronation joint turns the hand. Other channels are passed through."""
    seg = ue_adl_v2_segments(channels, reference)
    out = dict(channels)
    out.update(sim_angles_of_segments(seg.humerus, seg.forearm, seg.hand))
    return out


def _middle_wrist_angle(humerus, flexion, twist, target_moved, ref):
    forearm = _v2_forearm(humerus, flexion, twist, ref)
    w = decompose(np.swapaxes(forearm @ ref.forearm_static.T, -1, -2) @ target_moved, _V2_WRIST_SEQ)
    return w


def _twist_for_roll(humerus, flexion, hand_moved, ref: UEADLReference, near_deg) -> np.ndarray:
    """Per frame, the forearm twist (deg) at which the wrist sequence's middle angle is the reference's hand
    roll: the crossing nearest ``near_deg`` on a 10-degree grid, refined by bisection. A hand turned beyond
    what that roll allows (large wrist flexion and deviation together) gets the twist that comes closest."""
    grid = np.arange(-180.0, 180.0, 10.0)
    g = (
        _middle_wrist_angle(
            humerus[..., None, :, :], flexion[..., None], grid, hand_moved[..., None, :, :], ref
        )[..., 1]
        - ref.hand_roll_deg
    )
    lo, hi = grid, np.roll(grid, -1) + np.where(np.arange(len(grid)) == len(grid) - 1, 360.0, 0.0)
    crossing = np.sign(g) * np.roll(np.sign(g), -1, axis=-1) <= 0
    distance = np.abs(_wrap180((lo + 5.0) - np.asarray(near_deg)[..., None]))
    score = np.where(crossing, distance, 1e3 + np.abs(g))  # no crossing: the grid point closest to the roll
    k = np.argmin(score, axis=-1)
    a, b = lo[k], hi[k]
    fa = np.take_along_axis(g, k[..., None], -1)[..., 0]
    has = np.take_along_axis(crossing, k[..., None], -1)[..., 0]
    for _ in range(_BISECTION_STEPS):
        mid = (a + b) / 2.0
        fm = _middle_wrist_angle(humerus, flexion, mid, hand_moved, ref)[..., 1] - ref.hand_roll_deg
        left = np.sign(fm) == np.sign(fa)
        a, fa, b = np.where(left, mid, a), np.where(left, fm, fa), np.where(left, b, mid)
    return np.where(has, (a + b) / 2.0, lo[k])


def sim_to_ue_adl_v2(
    channels: Mapping[str, np.ndarray], reference: UEADLReference | None = None
) -> dict[str, np.ndarray]:
    """Simulator-convention angle channels in ``ue-adl-v2``, the inverse of :func:`ue_adl_v2_to_sim`: the
    simulated arm has no scapula, so the scapula channels are 0 and the shoulder channels hold all of the
    humerus' motion; the forearm's twist is the one whose roll against the hand is the reference's (solved per
    frame). Exact while the wrist is within what that roll allows (the reaching tasks' range)."""
    _check_angles(channels)
    ref = reference or UE_ADL_V2_REFERENCE
    zeros = np.zeros_like(np.asarray(channels["shoulder_flexion_deg"], dtype=float))
    H = humerus_orientation(
        channels["shoulder_flexion_deg"],
        channels["shoulder_abduction_deg"],
        channels["shoulder_rotation_deg"],
    )
    F = H @ forearm_orientation(channels["elbow_flexion_deg"], channels["forearm_pronation_deg"])
    wrist = np.stack(
        np.broadcast_arrays(
            np.asarray(channels.get("wrist_flexion_deg", zeros), dtype=float),
            np.asarray(channels.get("wrist_deviation_deg", zeros), dtype=float),
        ),
        -1,
    )
    hand_moved = F @ compose(WRIST_AXES, wrist) @ ref.forearm_static.T
    flexion, _, twist = elbow_geometry_deg(H, F)
    best = _twist_for_roll(H, flexion, hand_moved, ref, near_deg=twist + ref.hand_roll_deg)
    w = _middle_wrist_angle(H, flexion, best, hand_moved, ref)
    flex0, _, twist0 = ref.static_elbow_deg()
    sh = decompose(H @ ref.humerus_static.T, _V2_SEQ)
    out = dict(channels)
    out.update({name: sh[..., k] for k, name in enumerate(_V2_SHOULDER)})
    out.update({name: zeros.copy() for name in SCAPULA_CHANNELS})
    out["elbow_flexion_deg"] = flexion - flex0
    out["forearm_pronation_deg"] = _wrap180(twist0 - best)
    out["wrist_flexion_deg"] = w[..., 0]
    out["wrist_deviation_deg"] = w[..., 2]
    return out


_CONVERTERS = {
    (SIM_CONVENTION, UE_ADL_CONVENTION): sim_to_ue_adl,
    (UE_ADL_CONVENTION, SIM_CONVENTION): ue_adl_to_sim,
    (SIM_CONVENTION, UE_ADL_V2_CONVENTION): sim_to_ue_adl_v2,
    (UE_ADL_V2_CONVENTION, SIM_CONVENTION): ue_adl_v2_to_sim,
}


def convert(
    channels: Mapping[str, np.ndarray], from_convention: str, to_convention: str
) -> dict[str, np.ndarray]:
    """Angle channels expressed in ``to_convention`` (identity when the two are the same); ValueError naming
    the known conventions otherwise."""
    if from_convention == to_convention:
        return dict(channels)
    try:
        fn = _CONVERTERS[(from_convention, to_convention)]
    except KeyError:
        known = sorted({c for pair in _CONVERTERS for c in pair})
        raise ValueError(
            f"no converter from {from_convention!r} to {to_convention!r}; known conventions: {known}"
        ) from None
    return fn(channels)
