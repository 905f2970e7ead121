"""The arm model: named elements, joint conventions at known postures, scaling, inverse kinematics."""

import mujoco
import numpy as np
import pytest

from generators.arm import JOINT_NAMES, ArmIndex, build_model, fingertip_position, palm_normal, solve_ik
from schemas.layout import ArmGeometry


def _pose(model, degrees):
    data = mujoco.MjData(model)
    index = ArmIndex(model)
    data.qpos[index.qpos_adr] = np.radians(degrees)
    mujoco.mj_kinematics(model, data)
    return fingertip_position(data, index), palm_normal(data, index)


def test_every_element_is_named():
    model = build_model()
    for kind, count in (
        ("body", model.nbody),
        ("joint", model.njnt),
        ("site", model.nsite),
        ("actuator", model.nu),
        ("geom", model.ngeom),
    ):
        names = [
            mujoco.mj_id2name(model, getattr(mujoco.mjtObj, f"mjOBJ_{kind.upper()}"), i) for i in range(count)
        ]
        assert all(names), f"unnamed {kind}: {names}"
    assert [model.joint(i).name for i in range(model.njnt)] == list(JOINT_NAMES)


def test_joint_ranges_are_compiled_to_radians():
    model = build_model()
    index = ArmIndex(model)
    assert np.degrees(index.joint_high[JOINT_NAMES.index("elbow_flexion")]) == pytest.approx(145)
    assert np.degrees(index.joint_low[JOINT_NAMES.index("shoulder_flexion")]) == pytest.approx(-60)


@pytest.mark.parametrize(
    ("angles", "tip", "normal"),
    [
        ([0, 0, 0, 0, 0, 0, 0], [0, 0, -0.77], [0, 1, 0]),  # hanging, palm facing the body
        ([90, 0, 0, 0, 0, 0, 0], [0.77, 0, 0], [0, 1, 0]),  # forward flexion points the arm forward
        ([0, 90, 0, 0, 0, 0, 0], [0, -0.77, 0], [0, 0, -1]),  # abduction lifts the right arm to the right
        ([0, 0, 0, 90, 0, 0, 0], [0.4445, 0, -0.3255], [0, 1, 0]),  # elbow at 90: forearm forward
        ([0, 0, 0, 90, 90, 0, 0], [0.4445, 0, -0.3255], [0, 0, -1]),  # + pronation 90: palm down
        ([0, 0, 0, 90, -90, 0, 0], [0.4445, 0, -0.3255], [0, 0, 1]),  # supination 90: palm up
    ],
)
def test_known_postures(angles, tip, normal):
    fingertip, palm = _pose(build_model(), angles)
    np.testing.assert_allclose(fingertip, tip, atol=1e-3)
    np.testing.assert_allclose(palm, normal, atol=1e-6)


def test_internal_rotation_swings_the_forearm_toward_the_body():
    fingertip, _ = _pose(build_model(), [0, 0, 60, 90, 0, 0, 0])
    assert fingertip[1] > 0.3  # toward +y, the body's midline for a right arm


def test_geometry_scales_lengths_and_masses():
    small = ArmGeometry(upper_arm_m=0.28, forearm_m=0.22, hand_m=0.17, body_mass_kg=55)
    fingertip, _ = _pose(build_model(small), [0] * 7)
    assert fingertip[2] == pytest.approx(-(0.28 + 0.22 + 0.17), abs=1e-6)
    masses = build_model(small).body_mass
    default_masses = build_model().body_mass
    assert masses.sum() < default_masses.sum()
    assert build_model(small).body("upper_arm").mass[0] == pytest.approx(0.028 * 55)


def test_from_body_uses_winter_proportions():
    arm = ArmGeometry.from_body(1.60, 60)
    assert arm.upper_arm_m == pytest.approx(0.186 * 1.6, abs=1e-4)
    assert arm.reach_m == pytest.approx((0.186 + 0.146 + 0.108) * 1.6, abs=1e-3)


def test_ik_reaches_a_point_palm_down_when_possible():
    model = build_model()
    q, error = solve_ik(model, np.array([0.32, 0.0, -0.3]))
    assert error < 1e-4
    data = mujoco.MjData(model)
    index = ArmIndex(model)
    data.qpos[index.qpos_adr] = q
    mujoco.mj_kinematics(model, data)
    assert palm_normal(data, index)[2] < -0.99
