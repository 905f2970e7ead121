"""Reaching-v0: the env checkers, determinism, the reward against hand-computed values, variation."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

from generators.envs import REACHING_ENV_ID, ReachingEnv
from generators.envs.reaching_v0 import reward_terms
from schemas.layout import RewardWeights
from schemas.task import TaskVariation


@pytest.mark.filterwarnings("ignore")
def test_passes_gymnasium_and_sb3_checkers():
    env = gym.make(REACHING_ENV_ID)
    check_env(env.unwrapped, skip_render_check=True)
    sb3_check_env(ReachingEnv(), warn=False)


def _run(env, seed, steps=200):
    obs, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    out = [obs]
    for _ in range(steps):
        obs, reward, *_ = env.step(rng.uniform(-1, 1, 7))
        out.append(np.append(obs, reward))
    return out


def test_same_seed_same_arrays():
    variation = TaskVariation()
    a = _run(ReachingEnv(variation=variation, initial_noise_rad=0.05), seed=3)
    b = _run(ReachingEnv(variation=variation, initial_noise_rad=0.05), seed=3)
    c = _run(ReachingEnv(variation=variation, initial_noise_rad=0.05), seed=4)
    assert all(np.array_equal(x, y) for x, y in zip(a, b, strict=True))
    assert not all(np.array_equal(x, y) for x, y in zip(a[1:], c[1:], strict=True))


def test_reward_terms_against_hand_computed_values():
    weights = RewardWeights(b_position=10, c_action=0.5, d_palm=2, e_action_change=1)
    action = np.array([1.0, 0, 0, 0, 0, 0, -1.0])
    previous = np.array([0.5, 0, 0, 0, 0, 0, 0.0])
    terms = reward_terms(0.02, action, 0.1, previous, weights)
    assert terms["reward_position"] == pytest.approx(-0.2)
    assert terms["reward_action"] == pytest.approx(-1.0)  # 0.5 * (1 + 1)
    assert terms["reward_palm"] == pytest.approx(-0.2)
    assert terms["reward_action_change"] == pytest.approx(-1.25)  # 0.25 + 1


def test_step_reward_is_the_sum_of_its_terms_in_info():
    env = ReachingEnv()
    env.reset(seed=0)
    _, reward, terminated, truncated, info = env.step(np.full(7, 0.3))
    parts = [v for k, v in info.items() if k.startswith("reward_")]
    assert reward == pytest.approx(sum(parts))
    assert not terminated and not truncated
    assert info["pos_err_m"] >= 0


def test_reset_puts_the_fingertip_on_the_centre_and_episode_truncates():
    env = ReachingEnv(target_order=[1])
    env.reset(seed=0)
    assert np.linalg.norm(env.fingertip_m() - env.point_m()) < 1e-3
    steps, truncated = 0, False
    while not truncated:
        *_, truncated, _ = env.step(np.zeros(7))
        steps += 1
    assert steps == len(env.schedule) - 1


def test_observation_carries_the_point_and_where_it_goes():
    env = ReachingEnv()
    obs, _ = env.reset(seed=0)
    np.testing.assert_allclose(obs[24:27], env.point_m())
    for _ in range(60):  # into the out phase
        obs, *_ = env.step(np.zeros(7))
    assert np.linalg.norm(obs[27:30]) > 0  # moving
    assert np.linalg.norm(obs[30:33]) > 0  # and it shows where it will be


def test_variation_changes_height_layout_and_arm():
    env = ReachingEnv(variation=TaskVariation(base_layout_probability=0.0))
    seen = set()
    for seed in range(6):
        env.reset(seed=seed)
        seen.add((round(env.desk_height_m, 3), env.layout.name, env._geometry.upper_arm_m))
    assert len({s[0] for s in seen}) > 3 and len({s[2] for s in seen}) > 1
