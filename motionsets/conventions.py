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
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from scipy.spatial.transform import Rotation

from motionsets.channels import ANGLE_CONVENTION, JOINT_ANGLE_CHANNELS, UE_ADL_CONVENTION

__all__ = [
    "ANGLE_CHANNELS",
    "SIM_CONVENTION",
    "UE_ADL_CONVENTION",
    "anatomical_angles",
    "compose",
    "convert",
    "decompose",
    "elbow_angles",
    "fingertip_position",
    "forearm_orientation",
    "humerus_orientation",
    "isb_thoracohumeral_angles",
    "rot",
    "shoulder_angles",
    "sim_to_ue_adl",
    "ue_adl_humerus_orientation",
    "ue_adl_shoulder_angles",
    "ue_adl_to_sim",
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
    R = np.zeros(th.shape + (3, 3))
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
    return ang.reshape(M.shape[:-2] + (3,))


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


_CONVERTERS = {
    (SIM_CONVENTION, UE_ADL_CONVENTION): sim_to_ue_adl,
    (UE_ADL_CONVENTION, SIM_CONVENTION): ue_adl_to_sim,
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
