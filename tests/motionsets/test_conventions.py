"""Known postures give known angles; conversions there and back are the identity."""

import numpy as np
import pytest

from motionsets import conventions as cv


def frame(x_axis, y_axis, z_axis):
    """Orientation whose columns are the segment's x, y, z axes in the parent frame."""
    return np.array([x_axis, y_axis, z_axis], dtype=float).T


HANGING = np.eye(3)
# upper arm raised straight forward: its long axis (+z, proximal) points back, its front (+x) faces up
FORWARD_90 = frame([0, 0, 1], [0, 1, 0], [-1, 0, 0])
# upper arm raised sideways by 60 deg (right arm: towards -y); its front (+x) still faces forward
S60, C60 = np.sin(np.radians(60)), np.cos(np.radians(60))
ABDUCTED_60 = frame([1, 0, 0], [0, C60, -S60], [0, S60, C60])
# elbow at 90 deg, forearm neutral: forearm points forward (proximal axis back), palm (+y) faces the body
ELBOW_90 = frame([0, 0, 1], [0, 1, 0], [-1, 0, 0])
# elbow at 90 deg, palm down (pronated 90): palm normal (+y) points down, thumb side (+x) medial (+y)
ELBOW_90_PALM_DOWN = frame([0, 1, 0], [0, 0, -1], [-1, 0, 0])
ELBOW_90_PALM_UP = frame([0, -1, 0], [0, 0, 1], [-1, 0, 0])


@pytest.mark.parametrize(
    ("R", "expected"),
    [(HANGING, [0, 0, 0]), (FORWARD_90, [90, 0, 0]), (ABDUCTED_60, [0, 60, 0])],
    ids=["hanging", "forward-flexion-90", "abduction-60"],
)
def test_shoulder_angles_of_known_postures(R, expected):
    np.testing.assert_allclose(cv.shoulder_angles(R), expected, atol=1e-9)


def test_internal_rotation_turns_the_front_of_the_arm_medially():
    # hanging arm, internally rotated 30 deg: its front (+x) turns towards +y (the body, right arm)
    R = cv.humerus_orientation(0.0, 0.0, 30.0)
    front = R @ [1, 0, 0]
    assert front[1] > 0.49
    np.testing.assert_allclose(cv.shoulder_angles(R), [0, 0, 30], atol=1e-9)


@pytest.mark.parametrize(
    ("R", "flexion", "pronation"),
    [(np.eye(3), 0, 0), (ELBOW_90, 90, 0), (ELBOW_90_PALM_DOWN, 90, 90), (ELBOW_90_PALM_UP, 90, -90)],
    ids=["straight", "elbow-90", "palm-down", "palm-up"],
)
def test_elbow_angles_of_known_postures(R, flexion, pronation):
    np.testing.assert_allclose(cv.elbow_angles(R), [flexion, 0, pronation], atol=1e-9)


def test_hinge_composition_matches_known_postures():
    np.testing.assert_allclose(cv.humerus_orientation(90, 0, 0), FORWARD_90, atol=1e-12)
    np.testing.assert_allclose(cv.forearm_orientation(90, 90), ELBOW_90_PALM_DOWN, atol=1e-12)


def test_isb_angles_of_forward_flexion_and_abduction():
    # plane of elevation 90 = forward flexion, 0 = abduction; ISB elevation is negative when raised
    np.testing.assert_allclose(cv.isb_thoracohumeral_angles(FORWARD_90), [90, -90, -90], atol=1e-9)
    pe, elev, _ = cv.isb_thoracohumeral_angles(cv.humerus_orientation(0, 60, 0))
    assert pe == pytest.approx(0, abs=1e-9) and elev == pytest.approx(-60)


def test_fingertip_of_known_postures():
    L1, L2, L3 = 0.3, 0.25, 0.19
    ang = {c: np.zeros(3) for c in cv.ANGLE_CHANNELS}
    ang["shoulder_flexion_deg"] = np.array([0.0, 90.0, 0.0])
    ang["elbow_flexion_deg"] = np.array([0.0, 0.0, 90.0])
    tip = cv.fingertip_position(ang, L1, L2, L3)
    np.testing.assert_allclose(tip[0], [0, 0, -(L1 + L2 + L3)], atol=1e-12)  # hanging
    np.testing.assert_allclose(tip[1], [L1 + L2 + L3, 0, 0], atol=1e-12)  # forward horizontal
    np.testing.assert_allclose(tip[2], [L2 + L3, 0, -L1], atol=1e-12)  # elbow at 90


def test_ue_adl_convention_of_known_postures():
    # reference: arm forward horizontal reads 0; 40 deg below horizontal reads -40 "flexion"
    np.testing.assert_allclose(cv.ue_adl_shoulder_angles(FORWARD_90), [0, 0, 0], atol=1e-9)
    R = cv.humerus_orientation(50.0, 0.0, 0.0)
    np.testing.assert_allclose(cv.ue_adl_shoulder_angles(R), [0, -40, 0], atol=1e-9)
    # the arm forward-horizontal turned 30 deg towards the midline (+y for a right arm): horizontal adduction +30
    R = cv.rot("z", 30.0) @ FORWARD_90
    np.testing.assert_allclose(cv.ue_adl_shoulder_angles(R), [30, 0, 0], atol=1e-9)
    # internal rotation in the simulator reads as negative (external-positive) rotation in UE_ADL
    R = cv.humerus_orientation(90.0, 0.0, 20.0)
    np.testing.assert_allclose(cv.ue_adl_shoulder_angles(R), [0, 0, -20], atol=1e-9)


def _random_postures(n, seed=0):
    rng = np.random.default_rng(seed)
    return {
        "shoulder_flexion_deg": rng.uniform(10, 120, n),
        "shoulder_abduction_deg": rng.uniform(-30, 60, n),
        "shoulder_rotation_deg": rng.uniform(-60, 60, n),
        "elbow_flexion_deg": rng.uniform(0, 140, n),
        "forearm_pronation_deg": rng.uniform(-80, 80, n),
        "wrist_flexion_deg": rng.uniform(-30, 30, n),
        "wrist_deviation_deg": rng.uniform(-10, 20, n),
    }


def test_sim_to_ue_adl_and_back_is_the_identity():
    sim = _random_postures(500)
    ue = cv.sim_to_ue_adl(sim)
    # the same physical posture: the humerus orientation is preserved
    H_sim = cv.humerus_orientation(
        sim["shoulder_flexion_deg"], sim["shoulder_abduction_deg"], sim["shoulder_rotation_deg"]
    )
    H_ue = cv.ue_adl_humerus_orientation(
        ue["shoulder_abduction_deg"], ue["shoulder_flexion_deg"], ue["shoulder_rotation_deg"]
    )
    np.testing.assert_allclose(H_ue, H_sim, atol=1e-9)
    back = cv.ue_adl_to_sim(ue)
    for name in cv.ANGLE_CHANNELS:
        np.testing.assert_allclose(back[name], sim[name], atol=1e-8, err_msg=name)


def test_angles_from_orientations_round_trip():
    sim = _random_postures(200, seed=1)
    H = cv.humerus_orientation(
        sim["shoulder_flexion_deg"], sim["shoulder_abduction_deg"], sim["shoulder_rotation_deg"]
    )
    F = cv.forearm_orientation(sim["elbow_flexion_deg"], sim["forearm_pronation_deg"])
    got = cv.anatomical_angles(H, F)
    for name, values in got.items():
        np.testing.assert_allclose(values, sim[name], atol=1e-8, err_msg=name)


def test_missing_channel_is_named():
    with pytest.raises(KeyError, match="elbow_flexion_deg"):
        cv.sim_to_ue_adl(
            {
                "shoulder_flexion_deg": np.zeros(2),
                "shoulder_abduction_deg": np.zeros(2),
                "shoulder_rotation_deg": np.zeros(2),
                "forearm_pronation_deg": np.zeros(2),
            }
        )


def test_convert_dispatches_and_refuses_unknown_conventions():
    sim = _random_postures(5, seed=2)
    ue = cv.convert(sim, cv.SIM_CONVENTION, cv.UE_ADL_CONVENTION)
    np.testing.assert_allclose(ue["forearm_pronation_deg"], -sim["forearm_pronation_deg"])
    assert (
        cv.convert(sim, cv.SIM_CONVENTION, cv.SIM_CONVENTION)["shoulder_flexion_deg"]
        is sim["shoulder_flexion_deg"]
    )
    with pytest.raises(ValueError, match="known conventions"):
        cv.convert(sim, cv.SIM_CONVENTION, "vicon-pig")
