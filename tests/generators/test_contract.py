"""The two kinematic models and the data contract agree: MuJoCo's arm and the analytic convention, and every
generated channel's values and the description the dataset gives of them."""

import xml.etree.ElementTree as ET

import mujoco
import numpy as np
import pytest

import motionsets
from generators.arm import ARM_XML, JOINT_NAMES, ArmIndex, build_model, fingertip_position
from generators.reaching import main
from motionsets import conventions
from motionsets.channels import ANGLE_CONVENTION, JOINT_ANGLE_CHANNELS, PHASE, PHASE_NAMES, TARGET_ID
from schemas.layout import ArmGeometry


def test_analytic_forward_kinematics_equals_mujoco_at_random_postures():
    arm = ArmGeometry.from_body(1.68, 64)
    model = build_model(arm)
    data, index = mujoco.MjData(model), ArmIndex(model)
    rng = np.random.default_rng(0)
    postures_rad = rng.uniform(index.joint_low, index.joint_high, size=(300, len(JOINT_NAMES)))
    measured = []
    for q in postures_rad:
        data.qpos[index.qpos_adr] = q
        mujoco.mj_kinematics(model, data)
        measured.append(fingertip_position(data, index))
    angles = {f"{name}_deg": np.degrees(postures_rad[:, j]) for j, name in enumerate(JOINT_NAMES)}
    analytic = conventions.fingertip_position(angles, arm.upper_arm_m, arm.forearm_m, arm.hand_m)
    assert np.abs(np.array(measured) - analytic).max() < 1e-6


def test_arm_xml_joint_axes_are_the_conventions_axes():
    joints = {j.get("name"): j.get("axis") for j in ET.parse(ARM_XML).iter("joint") if j.get("name")}
    signed = {"1 0 0": "+x", "-1 0 0": "-x", "0 1 0": "+y", "0 -1 0": "-y", "0 0 1": "+z", "0 0 -1": "-z"}
    convention = [
        *conventions.SHOULDER_AXES,
        conventions.ELBOW_AXES[0],
        conventions.ELBOW_AXES[2],
        *conventions.WRIST_AXES,
    ]
    assert [signed[joints[name]] for name in JOINT_NAMES] == convention
    assert tuple(f"{name}_deg" for name in JOINT_NAMES) == JOINT_ANGLE_CHANNELS == conventions.ANGLE_CHANNELS


@pytest.fixture(scope="module")
def generated(tmp_path_factory):
    root = tmp_path_factory.mktemp("data")
    assert main(["--height", "0.9", "--reps", "1", "--out", str(root)]) == 0
    return motionsets.load("reaching-circle8-h0.90", root=root)


def test_every_generated_channel_value_is_covered_by_its_description(generated):
    manifest = generated.manifest
    phases = np.unique(np.concatenate([e.channels[PHASE] for e in generated.episodes]))
    description = manifest.channel(PHASE).description
    assert set(phases.tolist()) <= set(PHASE_NAMES), f"phase codes {phases} vs {PHASE_NAMES}"
    for code in phases:
        assert f"{code} {PHASE_NAMES[int(code)]}" in description
    targets = np.unique(np.concatenate([e.channels[TARGET_ID] for e in generated.episodes]))
    layout_ids = {t.id for t in manifest.variation.layout.targets}
    assert set(targets.tolist()) <= {0} | layout_ids
    assert "0 = centre" in manifest.channel(TARGET_ID).description
    for name in JOINT_ANGLE_CHANNELS:
        assert manifest.channel(name).convention == ANGLE_CONVENTION == manifest.angle_convention
