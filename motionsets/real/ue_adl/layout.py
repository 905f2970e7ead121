"""What the UE_ADLdatabase holds and what it becomes: its file names, columns, sampling rate and source, and
the channels of the ``ue-adl`` dataset made from them."""

from __future__ import annotations

import re
from typing import Literal

from motionsets.channels import (
    JOINT_ANGLE_CHANNELS,
    SCAPULA_CHANNELS,
    SCAPULA_X,
    SCAPULA_Y,
    SCAPULA_Z,
    TIME,
    UE_ADL_CONVENTION,
)
from schemas import ChannelSpec, SourceInfo

DATASET_ID = "ue-adl"
FS_HZ = 100.0
SUBJECT_TABLE = "ADLinfo.xlsx"
TASKS: dict[str, str] = {"F": "reach_forward", "A": "reach_across", "D": "drink", "C": "comb_hair"}
SIDES: dict[str, Literal["right", "left"]] = {"R": "right", "L": "left"}
TRIAL_FILE_RE = re.compile(
    r"^(?P<subject>[A-Za-z]+\d+)(?P<task>[FADC])(?P<side>[LR])(?P<trial>\d+)angles\.csv$"
)

#: Database column -> channel. Values stay in the database's convention (``ue-adl-v1``).
ANGLE_COLUMNS: dict[str, str] = {
    "Shoulder flexion-extension": "shoulder_flexion_deg",
    "Shoulder horiz abd-adduction": "shoulder_abduction_deg",
    "Shoulder internal-external rotation": "shoulder_rotation_deg",
    "elbow flexion-extension": "elbow_flexion_deg",
    "forearm pronation-supination": "forearm_pronation_deg",
    "wrist flexion-extension": "wrist_flexion_deg",
    "wrist radial-ulnar deviation": "wrist_deviation_deg",
}
EXTRA_COLUMNS: dict[str, str] = {
    "Finger Velocity": "finger_speed",
    "Scap_X": SCAPULA_X,
    "Scap_Y": SCAPULA_Y,
    "Scap_Z": SCAPULA_Z,
}
#: 'Finger Velocity' units -> m/s. The database does not state the unit; its integral matches mm per frame
#: (at 100 Hz, 1 mm/frame = 0.1 m/s).
FINGER_SPEED_TO_M_S = 0.1

SOURCE = SourceInfo(
    name="UE_ADLdatabase",
    url="https://github.com/MiaH-kin/UE_ADLdatabase",
    license="MIT",
    citation=(
        "Huang M. (2021) UE_ADLdatabase: an open-access upper limb kinematic database of activities of daily "
        "living. San Francisco State University. https://github.com/MiaH-kin/UE_ADLdatabase"
    ),
)

_DESCRIPTIONS = {
    "shoulder_flexion_deg": "UE_ADL 'Shoulder flexion-extension': elevation above the horizontal (arm forward "
    "horizontal = 0, raising = +; reaching postures read negative)",
    "shoulder_abduction_deg": "UE_ADL 'Shoulder horiz abd-adduction': horizontal plane, adduction (towards the "
    "midline) +",
    "shoulder_rotation_deg": "UE_ADL 'Shoulder internal-external rotation': external + (estimated)",
    "elbow_flexion_deg": "UE_ADL 'elbow flexion-extension': flexion +, 0 = straight",
    "forearm_pronation_deg": "UE_ADL 'forearm pronation-supination': supination + (hands flat on the table read "
    "negative)",
    "wrist_flexion_deg": "UE_ADL 'wrist flexion-extension' as given",
    "wrist_deviation_deg": "UE_ADL 'wrist radial-ulnar deviation' as given",
    SCAPULA_X: "UE_ADL 'Scap_X' as given",
    SCAPULA_Y: "UE_ADL 'Scap_Y' as given",
    SCAPULA_Z: "UE_ADL 'Scap_Z' as given",
}


def channel_specs() -> list[ChannelSpec]:
    """The channels of the ``ue-adl`` dataset, in order."""
    out = [ChannelSpec(name=TIME, unit="s", description="time since the trial's onset (100 Hz)")]
    for name in JOINT_ANGLE_CHANNELS + SCAPULA_CHANNELS:
        out.append(
            ChannelSpec(name=name, unit="deg", description=_DESCRIPTIONS[name], convention=UE_ADL_CONVENTION)
        )
    out.append(
        ChannelSpec(
            name="finger_speed",
            unit="1",
            description="UE_ADL 'Finger Velocity' as given; unit not stated by the database (its integral matches "
            f"mm per frame, i.e. {FINGER_SPEED_TO_M_S} m/s per unit)",
        )
    )
    return out
