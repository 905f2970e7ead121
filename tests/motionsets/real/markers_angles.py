"""Angle files in the UE_ADL format written from known geometry in ``ue-adl-v2``: what the laboratory's model
gives for the postures that :mod:`markers_files` turns into markers."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from markers_files import ACROSS_TARGET, FORWARD_TARGET, START, Arm, minimum_jerk, posture_points
from ue_adl_files import write_table, write_trial

from motionsets import conventions
from motionsets.real.markers.motion import movement_bounds, speed_m_s

#: The lab cuts its files this many frames after our own 3 % onset.
CUT_DELAY_FRAMES = 3
#: The channels a laboratory facing the other way writes with the other sign.
FLIPPED_FACING = conventions.UE_ADL_V2_FACING_FLIPPED_CHANNELS
TRIALS = {"FR1": FORWARD_TARGET, "FR2": FORWARD_TARGET, "AR1": ACROSS_TARGET}


def v2_columns(
    arm: Arm, postures: np.ndarray, reference: conventions.UEADLReference, flipped_lab: bool
) -> dict:
    """ue-adl-v2 channels of the arm's postures (T, 4: shoulder flexion, abduction, rotation, elbow), through
    its segments (the carrying angle included, which the simulator's angles alone would lose)."""
    humerus = conventions.humerus_orientation(postures[:, 0], postures[:, 1], postures[:, 2])
    carrying = np.full(len(postures), arm.carrying_angle_deg)
    elbow = np.stack([postures[:, 3], carrying, np.zeros(len(postures))], -1)
    forearm = humerus @ conventions.compose(conventions.ELBOW_AXES, elbow)
    sim = conventions.sim_angles_of_segments(humerus, forearm, forearm)  # the hand moves with the forearm
    v2 = conventions.sim_to_ue_adl_v2(sim, reference)
    if flipped_lab:
        v2 = {k: (-v if k in FLIPPED_FACING else v) for k, v in v2.items()}
    return v2


def write_v2_angle_files(
    root: Path,
    subject: str,
    arm: Arm,
    reference: conventions.UEADLReference,
    flipped_lab: bool = False,
    table: bool = True,
) -> dict[str, int]:
    """The subject's angle files (the trials of :data:`TRIALS`), cut from our onset + CUT_DELAY_FRAMES to the
    offset; finger velocity in another unit. Returns each file's number of rows."""
    if table:
        root.mkdir(parents=True, exist_ok=True)
        write_table(root / "ADLinfo.xlsx", [subject])
    rows = {}
    for name, target in TRIALS.items():
        postures = minimum_jerk(START, target)
        lm, _ = posture_points(arm, postures)
        speed = speed_m_s(lm["fingertip"], 100.0)
        b = movement_bounds(speed)
        cut = slice(b.onset + CUT_DELAY_FRAMES, b.offset + 1)
        v2 = v2_columns(arm, postures, reference, flipped_lab)
        columns = [
            20.0 * speed,
            v2["scapula_x_deg"],
            v2["scapula_y_deg"],
            v2["scapula_z_deg"],
            v2["shoulder_abduction_deg"],
            v2["shoulder_flexion_deg"],
            v2["shoulder_rotation_deg"],
            v2["elbow_flexion_deg"],
            v2["forearm_pronation_deg"],
            v2["wrist_flexion_deg"],
            v2["wrist_deviation_deg"],
        ]
        path = root / subject / f"{subject}{name}angles.csv"
        write_trial(path, np.stack(columns, 1)[cut])
        rows[path.name] = cut.stop - cut.start
    return rows
