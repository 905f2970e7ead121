"""BVH: a file written here from known angles reads back as those angles; bad files name file and line."""

from __future__ import annotations

import numpy as np
import pytest

from motionsets import conventions as cv
from motionsets.real import RealDataImportError, bvh

ROT = ["Yrotation", "Xrotation", "Zrotation"]  # Axis Neuron's default order
C = bvh.BVH_TO_SIM
R_T = cv.humerus_orientation(0.0, 90.0, 0.0)


def hierarchy(arm: str = "Arm"):
    j = [
        ("Hips", None, (0, 90, 0), ["Xposition", "Yposition", "Zposition", *ROT]),
        ("Spine", "Hips", (0, 10, 0), ROT),
        ("Spine3", "Spine", (0, 30, 0), ROT),
    ]
    for side, sx in (("Right", -1), ("Left", 1)):
        j += [
            (f"{side}Shoulder", "Spine3", (sx * 5, 10, 0), ROT),
            (f"{side}{arm}", f"{side}Shoulder", (sx * 12, 0, 0), ROT),
            (f"{side}ForeArm", f"{side}{arm}", (sx * 30, 0, 0), ROT),
            (f"{side}Hand", f"{side}ForeArm", (sx * 25, 0, 0), ROT),
        ]
    return j


def known_angles(n: int = 7) -> dict[str, np.ndarray]:
    t = np.linspace(0, 1, n)
    return {
        "shoulder_flexion_deg": 20 + 60 * t,
        "shoulder_abduction_deg": 10 + 15 * t,
        "shoulder_rotation_deg": -20 + 40 * t,
        "elbow_flexion_deg": 80 - 70 * t,
        "forearm_pronation_deg": 60 - 50 * t,
        "wrist_flexion_deg": 10 - 20 * t,
        "wrist_deviation_deg": 5 + 5 * t,
    }


def local_channels(ang: dict[str, np.ndarray], mirror: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """BVH local rotations (YXZ degrees) of Arm, ForeArm, Hand for the given simulator angles."""
    H = cv.humerus_orientation(
        ang["shoulder_flexion_deg"], ang["shoulder_abduction_deg"], ang["shoulder_rotation_deg"]
    )
    F = H @ cv.forearm_orientation(ang["elbow_flexion_deg"], ang["forearm_pronation_deg"])
    W = F @ cv.compose(cv.WRIST_AXES, np.stack([ang["wrist_flexion_deg"], ang["wrist_deviation_deg"]], -1))
    M = np.diag([1.0, -1.0, 1.0])
    rel = []
    for R in (H, F, W):
        r = R @ R_T.T
        if mirror:
            r = M @ r @ M
        rel.append(C.T @ r @ C)
    local = [rel[0], np.swapaxes(rel[0], -1, -2) @ rel[1], np.swapaxes(rel[1], -1, -2) @ rel[2]]
    return tuple(cv.decompose(L, ("+y", "+x", "+z")) for L in local)


def write_known(path, turn_deg: float = 30.0, arm: str = "Arm"):
    ang = known_angles()
    n = len(ang["shoulder_flexion_deg"])
    cols = []
    for _name, _, _, chans in hierarchy(arm):
        cols.append(np.zeros((n, len(chans))))
    cols[0][:, 1] = 90.0
    cols[0][:, 3] = turn_deg  # the whole body turned about the vertical: angles are relative to the thorax
    order = [h[0] for h in hierarchy(arm)]
    for side in ("Right", "Left"):
        a, f, h = local_channels(ang, mirror=(side == "Left"))
        cols[order.index(f"{side}{arm}")] = a
        cols[order.index(f"{side}ForeArm")] = f
        cols[order.index(f"{side}Hand")] = h
    path.write_text(bvh.format_bvh(hierarchy(arm), np.concatenate(cols, axis=1), 1 / 60))
    return ang


def test_bvh_written_from_known_angles_reads_back_as_those_angles(tmp_path):
    path = tmp_path / "take.bvh"
    ang = write_known(path)
    data = bvh.read_bvh(path)
    assert data.n_frames == 7 and data.frame_time_s == pytest.approx(1 / 60, abs=1e-7)
    assert data.joints["RightForeArm"].parent == "RightArm"
    for side in ("right", "left"):
        got = bvh.arm_angles(data, side)
        for name in cv.ANGLE_CHANNELS:
            np.testing.assert_allclose(got[name], ang[name], atol=1e-4, err_msg=f"{side} {name}")
    np.testing.assert_allclose(bvh.arm_angles(data)["time_s"][:2], [0, 1 / 60], atol=1e-7)


@pytest.mark.filterwarnings(
    "ignore:Gimbal lock"
)  # the T-pose is the lock of the flexion-abduction-rotation sequence
def test_t_pose_and_arm_down_are_known_postures(tmp_path):
    n_ch = sum(len(h[3]) for h in hierarchy())
    motion = np.zeros((2, n_ch))
    arm_col = next(
        b.channel_start
        for b in bvh.read_bvh(_write(tmp_path, motion)).joints.values()
        if b.name == "RightArm"
    )
    motion[1, arm_col + 2] = 90.0  # Zrotation +90 about the forward axis brings the right arm down
    data = bvh.read_bvh(_write(tmp_path, motion))
    got = bvh.arm_angles(data, "right")
    # frame 0: T-pose = shoulder abducted 90 deg, palm down = neutral forearm
    assert got["shoulder_abduction_deg"][0] == pytest.approx(90.0)
    assert got["elbow_flexion_deg"][0] == pytest.approx(0.0, abs=1e-9)
    # frame 1: arm hanging, palm facing the body = the zero posture
    for name in cv.ANGLE_CHANNELS:
        assert got[name][1] == pytest.approx(0.0, abs=1e-9), name


def _write(tmp_path, motion):
    p = tmp_path / "pose.bvh"
    p.write_text(bvh.format_bvh(hierarchy(), motion, 0.01))
    return p


def test_unknown_joint_names_the_file_and_the_joints_it_has(tmp_path):
    path = tmp_path / "renamed.bvh"
    write_known(path, arm="UpperArm")
    data = bvh.read_bvh(path)
    with pytest.raises(RealDataImportError) as err:
        bvh.arm_angles(data, "right")
    msg = str(err.value)
    shoulder_line = data.joints["RightShoulder"].line
    assert f"renamed.bvh:{shoulder_line}: unknown arm joint: no 'RightArm'" in msg
    assert f"under RightShoulder the file has RightUpperArm (line {data.joints['RightUpperArm'].line})" in msg
    with pytest.raises(KeyError, match="unknown joint 'Elbow'"):
        data.joint("Elbow")


def test_malformed_bvh_names_the_line(tmp_path):
    path = tmp_path / "take.bvh"
    write_known(path)
    lines = path.read_text().splitlines()
    last = len(lines)
    lines[-1] = " ".join(lines[-1].split()[:-1])  # one value short on the last row
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(
        RealDataImportError, match=rf"take.bvh:{last}: \d+ values, the hierarchy declares \d+ channels"
    ):
        bvh.read_bvh(path)
    text = "\n".join(lines).replace(
        "CHANNELS 3 Yrotation Xrotation Zrotation", "CHANNELS 3 Yrotation Xrotation Wrotation", 1
    )
    path.write_text(text)
    with pytest.raises(RealDataImportError, match=r"take.bvh:\d+: unknown channel\(s\) \['Wrotation'\]"):
        bvh.read_bvh(path)


def test_bvh_files_become_a_publishable_dataset_and_bad_ones_are_reported(tmp_path):
    import motionsets
    from motionsets.provenance import make_provenance

    ang = write_known(tmp_path / "take1.bvh")
    write_known(tmp_path / "take2.bvh", arm="UpperArm")  # no RightArm: reported, skipped
    episodes, problems = bvh.import_bvh_files(sorted(tmp_path.glob("*.bvh")), subject="P1")
    assert [e.meta.episode_id for e in episodes] == ["take1"]
    assert len(problems) == 1 and "take2.bvh" in str(problems[0])
    np.testing.assert_allclose(episodes[0]["elbow_flexion_deg"], ang["elbow_flexion_deg"], atol=1e-4)
    path = motionsets.write_dataset(
        "my-bvh",
        "1.0.0",
        episodes,
        bvh.channel_specs(),
        make_provenance("test"),
        root=tmp_path / "data",
    )
    assert motionsets.load(path).manifest.angle_convention == "motionsets-arm-v1"
