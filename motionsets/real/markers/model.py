"""The marker set of the UE_ADLdatabase's upper-limb model (right arm): which markers form each rigid cluster,
which anatomical markers the static trial adds, and which cluster carries each landmark through a trial.

This is the one home of these names; every module of :mod:`motionsets.real.markers` imports them from here.
Names are without the ``Subject:`` prefix (see :mod:`motionsets.real.vicon`).
"""

from __future__ import annotations

__all__ = [
    "ANATOMICAL_MARKERS",
    "CLUSTERS",
    "FINGERTIP_MARKER",
    "FOREARM_CLUSTER",
    "HAND_CLUSTER",
    "LANDMARKS",
    "LEFT_SHOULDER_CLUSTER",
    "SHOULDER_CLUSTER",
    "STATIC_MARKERS",
    "UPPER_ARM_CLUSTER",
]

#: Rigid clusters of four markers: over the acromion, on the upper arm, the forearm and the hand.
CLUSTERS: dict[str, tuple[str, ...]] = {
    "shoulder": ("RSHO1", "RSHO2", "RSHO3", "RSHO4"),
    "upper_arm": ("RUAR1", "RUAR2", "RUAR3", "RUAR4"),
    "forearm": ("RLAR1", "RLAR2", "RLAR3", "RLAR4"),
    "hand": ("RHAN1", "RHAN2", "RHAN3", "RHAN4"),
}
SHOULDER_CLUSTER = "shoulder"
UPPER_ARM_CLUSTER = "upper_arm"
FOREARM_CLUSTER = "forearm"
#: Carries no landmark; its rotation gives the hand's orientation (the wrist angles, the fingertip's place).
HAND_CLUSTER = "hand"
#: The left acromion cluster: with the right one it gives the subject's left-right axis (static trial).
LEFT_SHOULDER_CLUSTER: tuple[str, ...] = ("LSHO1", "LSHO2", "LSHO3", "LSHO4")
#: Tip of the index finger: tracked in every trial, so it is measured, not reconstructed.
FINGERTIP_MARKER = "RFTP"

#: Anatomical markers placed for the static trial only (README of ue_adl_markers).
ANATOMICAL_MARKERS: tuple[str, ...] = ("RGTH", "RLEP", "RMEP", "RSPR", "RSPU")

#: Landmark -> (cluster that carries it, static markers whose mean it is). The glenohumeral centre is not here:
#: no marker lies on it; :mod:`motionsets.real.markers.shoulder` estimates it.
LANDMARKS: dict[str, tuple[str, tuple[str, ...]]] = {
    "greater_tubercle": ("upper_arm", ("RGTH",)),
    "lateral_epicondyle": ("upper_arm", ("RLEP",)),
    "medial_epicondyle": ("upper_arm", ("RMEP",)),
    "elbow_centre": ("upper_arm", ("RLEP", "RMEP")),  # epicondyle midpoint (ISB, Wu et al. 2005)
    "radial_styloid": ("forearm", ("RSPR",)),
    "ulnar_styloid": ("forearm", ("RSPU",)),
    "wrist_centre": ("forearm", ("RSPR", "RSPU")),  # styloid midpoint (ISB, Wu et al. 2005)
}

#: What the static trial must hold for a calibration.
STATIC_MARKERS: tuple[str, ...] = (
    *[m for c in CLUSTERS.values() for m in c],
    *LEFT_SHOULDER_CLUSTER,
    *ANATOMICAL_MARKERS,
    FINGERTIP_MARKER,
)
