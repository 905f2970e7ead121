"""Reaching-v0's options for the twins: the out phase along a path shape, signal-dependent motor noise; their
defaults (and zero noise) give the env's episodes bit for bit."""

import hashlib

import numpy as np
import pytest

from generators.envs.reaching_v0 import OBSERVATION_SIZE, ReachingEnv
from generators.policy_io import BUNDLED_POLICY, DeterministicActor, load_policy
from generators.rollout import rollout
from generators.task_paths import check_shape, with_out_path
from generators.trajectory import build_schedule
from motionsets.channels import PHASE_OUT
from motionsets.reach_paths import minimum_jerk_shape
from schemas.layout import ArmGeometry, TargetLayout, Timing
from schemas.task import ReachingTask

#: sha256 of the arrays of the rollout in ``_golden_rollout``, recorded with the env before these options existed
GOLDEN_ROLLOUT_SHA256 = "8dc3cfd978cb3600d29521b20db3722d92b6c8ae66ea47b2d05bf370ae01b424"
SHORT = Timing(pause_s=0.2, out_s=0.6, hold_s=0.1, back_s=0.6)


@pytest.fixture(scope="module")
def policy():
    model, _ = load_policy(BUNDLED_POLICY, OBSERVATION_SIZE)
    return DeterministicActor(model)


def _digest(records) -> str:
    h = hashlib.sha256()
    for r in records:
        for a in (r.joint_angles_deg, r.fingertip_pos_m, r.point_pos_m, r.action):
            h.update(np.ascontiguousarray(a).tobytes())
    return h.hexdigest()


def _golden_rollout(policy, **options):
    task = ReachingTask(timing=SHORT)
    envs = [
        ReachingEnv.from_task(task, target_order=[1, 4], initial_noise_rad=0.02, **options) for _ in range(2)
    ]
    return rollout(policy, envs, seeds=[3, 4])


def test_zero_motor_noise_and_no_path_give_the_envs_episodes_bit_for_bit(policy):
    default = _golden_rollout(policy)
    assert _digest(default) == GOLDEN_ROLLOUT_SHA256
    assert _digest(_golden_rollout(policy, motor_noise=0.0, out_path_shape=None)) == GOLDEN_ROLLOUT_SHA256


def test_motor_noise_is_seeded_reproducible_and_changes_the_motion(policy):
    noisy = _golden_rollout(policy, motor_noise=0.3)
    again = _golden_rollout(policy, motor_noise=0.3)
    assert _digest(noisy) == _digest(again)
    quiet = _golden_rollout(policy)
    assert not np.array_equal(noisy[0].joint_angles_deg, quiet[0].joint_angles_deg)
    # the moving point is the task: noise never changes it
    assert np.array_equal(noisy[0].point_pos_m, quiet[0].point_pos_m)


def test_motor_noise_grows_with_the_command():
    env = ReachingEnv(timing=Timing(pause_s=5.0, out_s=1.0, hold_s=0.2, back_s=1.0), motor_noise=0.2)
    env.reset(seed=0)
    commands = np.array([0.0, 0.1, 0.2, 0.3, 0.4, -0.4, 0.0])
    deviations = []
    for _ in range(400):
        _, _, _, _, info = env.step(commands)
        deviations.append(info["executed_action"] - commands)
    sd = np.std(deviations, axis=0)
    assert sd[0] == 0.0 and sd[-1] == 0.0  # no command, no noise
    assert sd[1:6] == pytest.approx(0.2 * np.abs(commands[1:6]), rel=0.15)  # sd = k |a|
    with pytest.raises(ValueError, match="motor_noise"):
        ReachingEnv(motor_noise=-0.1)


def _one_target():
    layout = TargetLayout(
        name="one", centre_forward_m=0.4, centre_left_m=-0.05, targets=[{"id": 1, "offset_m": (0.2, 0, 0)}]
    )
    return layout, 0.9, ArmGeometry()


def test_a_minimum_jerk_shape_reproduces_the_straight_schedule():
    layout, height, arm = _one_target()
    schedule = build_schedule(layout, height, arm, SHORT, dt=0.01)
    n_out = int(np.sum(schedule.phase == PHASE_OUT))
    shaped = with_out_path(schedule, minimum_jerk_shape(n_out + 1), layout, height, arm)
    assert np.allclose(shaped.point_pos_m, schedule.point_pos_m, atol=1e-12)
    assert np.allclose(shaped.point_vel_m_s, schedule.point_vel_m_s, atol=1e-9)


def test_the_out_phase_follows_a_lifted_shape_and_nothing_else_changes():
    layout, height, arm = _one_target()
    s = np.linspace(0, 1, 101)
    shape = np.column_stack([s, np.zeros_like(s), 0.25 * np.sin(np.pi * s)])  # lifted a quarter of the chord
    env = ReachingEnv.from_task(
        ReachingTask(layout=layout, desk_height_m=height, arm=arm, timing=SHORT), out_path_shape=shape
    )
    plain = ReachingEnv.from_task(ReachingTask(layout=layout, desk_height_m=height, arm=arm, timing=SHORT))
    env.reset(seed=0)
    plain.reset(seed=0)
    out = env.schedule.phase == PHASE_OUT
    assert np.array_equal(env.schedule.point_pos_m[~out], plain.schedule.point_pos_m[~out])
    rows = np.flatnonzero(out)
    middle = rows[len(rows) // 2 - 1]  # normalised time (k + 1) / n = 0.5
    start = plain.schedule.point_pos_m[rows[0] - 1]
    assert env.schedule.point_pos_m[middle] == pytest.approx(start + np.array([0.1, 0.0, 0.05]))
    assert env.schedule.point_pos_m[rows[-1]] == pytest.approx(start + np.array([0.2, 0.0, 0.0]))
    assert np.abs(env.schedule.point_vel_m_s[out, 2]).max() > 0.1  # the observed velocity follows the lift


def test_a_shape_must_run_from_the_start_to_the_goal():
    check_shape(minimum_jerk_shape(5))
    with pytest.raises(ValueError, match="runs from"):
        check_shape([[0, 0, 0], [0.9, 0, 0]])
    with pytest.raises(ValueError, match="K >= 2"):
        check_shape([[0, 0, 0]])
    with pytest.raises(ValueError, match="finite"):
        check_shape([[0, 0, 0], [np.nan, 0, 0], [1, 0, 0]])
