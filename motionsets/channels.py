"""The channel names of motionsets datasets (the contract, see DEVELOPERS.md) and their descriptions.

Every angle is in degrees and follows :data:`ANGLE_CONVENTION` (right arm; world/thorax frame x forward,
y left, z up; shoulder chain flexion -> abduction -> rotation, intrinsic Cardan angles; positive = forward
flexion, abduction, internal rotation, elbow flexion, pronation, wrist flexion, ulnar deviation; zero posture:
arm hanging, elbow straight, palm facing the body). Positions are in metres relative to the shoulder joint
centre in the same frame.
"""

from __future__ import annotations

from collections.abc import Iterable

from schemas import ChannelSpec

#: Name of the joint-angle convention every angle channel follows (written into each manifest).
ANGLE_CONVENTION = "motionsets-arm-v1"
#: Name of the convention of the UE_ADLdatabase's angle files, as estimated by ``motionsets.conventions``.
UE_ADL_CONVENTION = "ue-adl-v1"
#: The UE_ADLdatabase's convention as fitted against its marker recordings (``motionsets.conventions``): each
#: angle relative to the subject's static calibration posture, the humerus relative to the acromion cluster.
UE_ADL_V2_CONVENTION = "ue-adl-v2"
#: Convention of the position channels.
POSITION_CONVENTION = "shoulder-centred thorax frame: x forward, y left, z up (m)"
#: Convention of measured landmark positions (``ue-adl-markers``): the subject's thorax frame, origin at the
#: shoulder centre at rest before the movement, so that the shoulder centre's own motion is visible.
RESTING_SHOULDER_POSITION_CONVENTION = (
    "thorax frame: x forward, y left, z up (m), origin: the shoulder centre at rest before the movement"
)

TIME = "time_s"
SHOULDER_FLEXION = "shoulder_flexion_deg"
SHOULDER_ABDUCTION = "shoulder_abduction_deg"
SHOULDER_ROTATION = "shoulder_rotation_deg"
ELBOW_FLEXION = "elbow_flexion_deg"
FOREARM_PRONATION = "forearm_pronation_deg"
WRIST_FLEXION = "wrist_flexion_deg"
WRIST_DEVIATION = "wrist_deviation_deg"
FINGERTIP_POS = "fingertip_pos_m"
POINT_POS = "point_pos_m"
TARGET_ID = "target_id"
PHASE = "phase"
ACTION = "action"
#: Measured landmark trajectories (real marker data): joint centres and the index fingertip marker.
SHOULDER_CENTRE_POS = "shoulder_centre_pos_m"
ELBOW_CENTRE_POS = "elbow_centre_pos_m"
WRIST_CENTRE_POS = "wrist_centre_pos_m"
INDEX_FINGERTIP_POS = "index_fingertip_pos_m"
#: The UE_ADLdatabase's scapula angles ('Scap_X', 'Scap_Y', 'Scap_Z'): the acromion cluster relative to its
#: static-trial orientation; ``ue-adl-v2`` needs them to place the humerus in the thorax.
SCAPULA_X = "scapula_x_deg"
SCAPULA_Y = "scapula_y_deg"
SCAPULA_Z = "scapula_z_deg"
SCAPULA_CHANNELS: tuple[str, ...] = (SCAPULA_X, SCAPULA_Y, SCAPULA_Z)

#: Benchmark inputs: the shoulder's 3 angles.
SHOULDER_CHANNELS: tuple[str, ...] = (SHOULDER_FLEXION, SHOULDER_ABDUCTION, SHOULDER_ROTATION)
#: Benchmark outputs: the elbow's 2 angles.
ELBOW_CHANNELS: tuple[str, ...] = (ELBOW_FLEXION, FOREARM_PRONATION)
WRIST_CHANNELS: tuple[str, ...] = (WRIST_FLEXION, WRIST_DEVIATION)
#: The 7 joint angles, proximal to distal.
JOINT_ANGLE_CHANNELS: tuple[str, ...] = SHOULDER_CHANNELS + ELBOW_CHANNELS + WRIST_CHANNELS
#: Channels every dataset (synthetic or real) has.
COMMON_CHANNELS: tuple[str, ...] = (TIME, *JOINT_ANGLE_CHANNELS)
#: Landmark trajectories of the ``ue-adl-markers`` dataset, proximal to distal.
LANDMARK_POSITION_CHANNELS: tuple[str, ...] = (
    SHOULDER_CENTRE_POS,
    ELBOW_CENTRE_POS,
    WRIST_CENTRE_POS,
    INDEX_FINGERTIP_POS,
)
#: Channels synthetic data adds.
SYNTHETIC_EXTRA_CHANNELS: tuple[str, ...] = (FINGERTIP_POS, POINT_POS, TARGET_ID, PHASE, ACTION)
SYNTHETIC_CHANNELS: tuple[str, ...] = COMMON_CHANNELS + SYNTHETIC_EXTRA_CHANNELS

#: Codes of the ``phase`` channel: what the moving point does in that frame. The channel's description is made
#: from this table, and a test checks that every code a generator writes is in it.
PHASE_PAUSE, PHASE_OUT, PHASE_BACK, PHASE_HOLD = 0, 1, 2, 3
PHASE_NAMES: dict[int, str] = {
    PHASE_PAUSE: "pause at the centre",
    PHASE_OUT: "out to the target",
    PHASE_BACK: "back to the centre",
    PHASE_HOLD: "hold at the target",
}


def _angle(name: str, what: str) -> ChannelSpec:
    return ChannelSpec(name=name, unit="deg", description=what, convention=ANGLE_CONVENTION)


#: Description of every standard channel, by name.
STANDARD_CHANNELS: dict[str, ChannelSpec] = {
    c.name: c
    for c in (
        ChannelSpec(name=TIME, unit="s", description="time since the episode's first frame"),
        _angle(SHOULDER_FLEXION, "shoulder flexion (+) / extension (-)"),
        _angle(SHOULDER_ABDUCTION, "shoulder abduction (+, arm away from the body) / adduction (-)"),
        _angle(SHOULDER_ROTATION, "shoulder internal (+) / external (-) rotation"),
        _angle(ELBOW_FLEXION, "elbow flexion (+), 0 = straight"),
        _angle(FOREARM_PRONATION, "forearm pronation (+) / supination (-), 0 = palm facing the body"),
        _angle(WRIST_FLEXION, "wrist flexion (+, palm-ward) / extension (-)"),
        _angle(WRIST_DEVIATION, "wrist ulnar (+) / radial (-) deviation"),
        ChannelSpec(
            name=FINGERTIP_POS,
            unit="m",
            shape=[3],
            description="middle fingertip position",
            convention=POSITION_CONVENTION,
        ),
        ChannelSpec(
            name=POINT_POS,
            unit="m",
            shape=[3],
            description="position of the moving point the arm tracks",
            convention=POSITION_CONVENTION,
        ),
        *(
            ChannelSpec(
                name=name,
                unit="m",
                shape=[3],
                description=what,
                convention=RESTING_SHOULDER_POSITION_CONVENTION,
            )
            for name, what in (
                (SHOULDER_CENTRE_POS, "glenohumeral joint centre (functional, SCoRE), measured"),
                (ELBOW_CENTRE_POS, "elbow joint centre (midpoint of the humeral epicondyles), measured"),
                (
                    WRIST_CENTRE_POS,
                    "wrist joint centre (midpoint of the radial and ulnar styloids), measured",
                ),
                (INDEX_FINGERTIP_POS, "tip of the index finger (marker), measured"),
            )
        ),
        ChannelSpec(name=TARGET_ID, unit="1", dtype="int64", description="target being reached, 0 = centre"),
        ChannelSpec(
            name=PHASE,
            unit="1",
            dtype="int64",
            description=", ".join(f"{code} {name}" for code, name in sorted(PHASE_NAMES.items())),
        ),
        ChannelSpec(
            name=ACTION,
            unit="1",
            shape=[7],
            dtype="float32",
            description="policy action (normalised actuator controls in [-1, 1]), joints proximal to distal",
        ),
    )
}


def spec(name: str) -> ChannelSpec:
    """The standard description of channel ``name`` (KeyError listing the known names otherwise)."""
    try:
        return STANDARD_CHANNELS[name]
    except KeyError:
        raise KeyError(f"{name!r} is not a standard channel; known: {', '.join(STANDARD_CHANNELS)}") from None


def specs(names: Iterable[str]) -> list[ChannelSpec]:
    """Standard descriptions of ``names``, in that order."""
    return [spec(n) for n in names]
