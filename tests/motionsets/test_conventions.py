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


# --- ue-adl-v2 --------------------------------------------------------------------------------------------

_V2_CHANNELS = (
    "shoulder_abduction_deg",
    "shoulder_flexion_deg",
    "shoulder_rotation_deg",
    "elbow_flexion_deg",
    "forearm_pronation_deg",
    "wrist_flexion_deg",
    "wrist_deviation_deg",
    "scapula_x_deg",
    "scapula_y_deg",
    "scapula_z_deg",
)


def _sim_postures(n: int = 300, seed: int = 0) -> dict[str, np.ndarray]:
    rng = np.random.default_rng(seed)
    bounds = {
        "shoulder_flexion_deg": (0, 100),
        "shoulder_abduction_deg": (-20, 50),
        "shoulder_rotation_deg": (-40, 70),
        "elbow_flexion_deg": (3, 130),
        "forearm_pronation_deg": (-60, 110),
        # within what the population's hand roll allows (the reaches' range); beyond it the round trip is
        # approximate (max 3 deg of pronation at +-40 deg flexion with +-20 deg deviation)
        "wrist_flexion_deg": (-25, 25),
        "wrist_deviation_deg": (-15, 15),
    }
    return {k: rng.uniform(lo, hi, n) for k, (lo, hi) in bounds.items()}


def _v2_files(n: int = 200, seed: int = 1) -> dict[str, np.ndarray]:
    """Angle channels as the UE_ADL files give them (static-relative, scapula included)."""
    rng = np.random.default_rng(seed)
    return {c: rng.uniform(-30, 30, n) for c in _V2_CHANNELS}


def test_v2_round_trip_from_the_simulator_is_exact():
    sim = _sim_postures()
    back = cv.convert(
        cv.convert(sim, cv.SIM_CONVENTION, cv.UE_ADL_V2_CONVENTION),
        cv.UE_ADL_V2_CONVENTION,
        cv.SIM_CONVENTION,
    )
    for c in cv.ANGLE_CHANNELS:
        np.testing.assert_allclose(back[c], sim[c], atol=1e-6, err_msg=c)


def test_v2_to_sim_keeps_the_segments_of_the_files():
    """The simulated arm reproduces the humerus and the hand of v2 angles exactly (its elbow has no carrying
    angle, so only the forearm's axis may differ)."""
    files = _v2_files()
    seg = cv.ue_adl_v2_segments(files)
    sim = cv.ue_adl_v2_to_sim(files)
    H = cv.humerus_orientation(
        sim["shoulder_flexion_deg"], sim["shoulder_abduction_deg"], sim["shoulder_rotation_deg"]
    )
    F = H @ cv.forearm_orientation(sim["elbow_flexion_deg"], sim["forearm_pronation_deg"])
    hand = F @ cv.compose(cv.WRIST_AXES, np.stack([sim["wrist_flexion_deg"], sim["wrist_deviation_deg"]], -1))
    np.testing.assert_allclose(H, seg.humerus, atol=1e-9)
    np.testing.assert_allclose(hand, seg.hand, atol=1e-9)


def test_v2_zero_is_the_static_posture():
    zero = {c: np.zeros(1) for c in _V2_CHANNELS}
    ref = cv.UE_ADL_V2_REFERENCE
    seg = cv.ue_adl_v2_segments(zero)
    np.testing.assert_allclose(seg.humerus[0], ref.humerus_static, atol=1e-12)
    flexion, _, twist = cv.elbow_geometry_deg(seg.humerus, seg.forearm)
    static_flexion, _, static_twist = ref.static_elbow_deg()
    assert flexion[0] == pytest.approx(static_flexion) and twist[0] == pytest.approx(static_twist)


def test_v2_shoulder_is_the_scapula_then_the_humerus_in_the_labs_axes():
    """Scapula and humerus-on-scapula are the same Z-X-Y laboratory sequence (thorax +z, -y, +x): the humerus'
    rotation since the static trial is their product, whichever carries a rotation."""
    files = _v2_files()
    moved = cv.ue_adl_v2_segments(files).humerus @ cv.UE_ADL_V2_REFERENCE.humerus_static.T
    S = cv.compose(
        ("+z", "-y", "+x"),
        np.stack([files[c] for c in ("scapula_x_deg", "scapula_y_deg", "scapula_z_deg")], -1),
    )
    E = cv.compose(
        ("+z", "-y", "+x"),
        np.stack(
            [files[c] for c in ("shoulder_abduction_deg", "shoulder_flexion_deg", "shoulder_rotation_deg")],
            -1,
        ),
    )
    np.testing.assert_allclose(moved, S @ E, atol=1e-12)
    # the elevation rotates the static (forward) arm upward: positive = raising
    up = {**{c: np.zeros(1) for c in _V2_CHANNELS}, "shoulder_flexion_deg": np.array([20.0])}
    elbow = cv.ue_adl_v2_positions(up, 0.3, 0.25, 0.18)["elbow_centre"]
    still = cv.ue_adl_v2_positions({c: np.zeros(1) for c in _V2_CHANNELS}, 0.3, 0.25, 0.18)["elbow_centre"]
    assert elbow[0, 2] > still[0, 2] + 0.05


# the channels a laboratory facing the other way gives with the other sign: every rotation about a horizontal
# laboratory axis, and the pronation
_FLIPPED_FACING = (
    "shoulder_flexion_deg",
    "shoulder_rotation_deg",
    "scapula_y_deg",
    "scapula_z_deg",
    "forearm_pronation_deg",
    "wrist_deviation_deg",
)


def test_v2_subject_facing_the_labs_minus_y_is_the_flipped_channels():
    files = _v2_files()
    turned = cv.ue_adl_v2_segments(files, lab_to_thorax=cv.rot("z", 180.0))
    flipped = {c: (-v if c in _FLIPPED_FACING else v) for c, v in files.items()}
    plain = cv.ue_adl_v2_segments(flipped)
    for name in ("humerus", "forearm", "hand", "fingertip_dir"):
        np.testing.assert_allclose(getattr(turned, name), getattr(plain, name), atol=1e-9, err_msg=name)
    assert set(cv.UE_ADL_V2_FACING_FLIPPED_CHANNELS) == set(_FLIPPED_FACING)


def test_v2_positions_chain_the_segments_with_the_lengths_given():
    files = _v2_files(5)
    seg = cv.ue_adl_v2_segments(files)
    p = cv.ue_adl_v2_positions(files, 0.3, 0.25, 0.18)
    np.testing.assert_allclose(np.linalg.norm(p["elbow_centre"], axis=1), 0.3)
    np.testing.assert_allclose(np.linalg.norm(p["wrist_centre"] - p["elbow_centre"], axis=1), 0.25)
    np.testing.assert_allclose(p["fingertip"] - p["wrist_centre"], 0.18 * seg.fingertip_dir)


def test_v2_needs_the_scapula_channels():
    files = _v2_files()
    del files["scapula_y_deg"]
    with pytest.raises(KeyError, match="scapula_y_deg"):
        cv.convert(files, cv.UE_ADL_V2_CONVENTION, cv.SIM_CONVENTION)


def test_v1_is_still_known_beside_v2():
    with pytest.raises(ValueError, match="ue-adl-v1.*ue-adl-v2|ue-adl-v2.*ue-adl-v1"):
        cv.convert({}, cv.UE_ADL_CONVENTION, cv.UE_ADL_V2_CONVENTION)


def test_mean_reference_of_one_is_itself():
    ref = cv.UE_ADL_V2_REFERENCE
    again = cv.mean_reference([ref, ref])
    np.testing.assert_allclose(again.humerus_static, ref.humerus_static, atol=1e-12)
    assert again.hand_roll_deg == pytest.approx(ref.hand_roll_deg)
    with pytest.raises(ValueError):
        cv.mean_reference([])
