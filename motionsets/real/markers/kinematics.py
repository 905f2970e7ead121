"""Forward kinematics of angle channels (any convention :func:`motionsets.conventions.convert` knows) to the
elbow, wrist and fingertip relative to the shoulder centre, thorax frame: what the angle files say the markers
should show."""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from motionsets import conventions

__all__ = ["forward_kinematics_m"]

_DOWN = np.array([0.0, 0.0, -1.0])  # every segment hangs along -z in the zero posture (DEVELOPERS.md)


def forward_kinematics_m(
    angles_deg: Mapping[str, np.ndarray],
    convention: str,
    upper_arm_m: float,
    forearm_m: float,
    hand_m: float,
    reference: conventions.UEADLReference | None = None,
    lab_to_thorax: np.ndarray | None = None,
) -> dict[str, np.ndarray]:
    """{"elbow_centre", "wrist_centre", "fingertip"} -> (T, 3) metres relative to the shoulder centre, from the
    angle channels (deg) in ``convention`` and the segment lengths (missing wrist angles are 0).

    ``ue-adl-v2`` is computed by its own chain (:func:`motionsets.conventions.ue_adl_v2_positions`, with
    ``reference`` and ``lab_to_thorax``): its forearm has a carrying angle the simulated arm lacks. Other
    conventions go through the simulator's."""
    if convention == conventions.UE_ADL_V2_CONVENTION:
        return conventions.ue_adl_v2_positions(
            angles_deg, upper_arm_m, forearm_m, hand_m, reference, lab_to_thorax
        )
    sim = conventions.convert(angles_deg, convention, conventions.SIM_CONVENTION)
    zeros = np.zeros_like(np.asarray(sim["shoulder_flexion_deg"], dtype=float))
    humerus = conventions.humerus_orientation(
        sim["shoulder_flexion_deg"], sim["shoulder_abduction_deg"], sim["shoulder_rotation_deg"]
    )
    forearm = humerus @ conventions.forearm_orientation(
        sim["elbow_flexion_deg"], sim["forearm_pronation_deg"]
    )
    wrist = np.stack([sim.get("wrist_flexion_deg", zeros), sim.get("wrist_deviation_deg", zeros)], axis=-1)
    hand = forearm @ conventions.compose(conventions.WRIST_AXES, wrist)
    elbow = upper_arm_m * (humerus @ _DOWN)
    wrist_centre = elbow + forearm_m * (forearm @ _DOWN)
    return {
        "elbow_centre": elbow,
        "wrist_centre": wrist_centre,
        "fingertip": wrist_centre + hand_m * (hand @ _DOWN),
    }
