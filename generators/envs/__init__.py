"""Gymnasium environments of motionsets, registered on import."""

from gymnasium.envs.registration import register

from generators.envs.reaching_v0 import ReachingEnv

REACHING_ENV_ID = "motionsets/Reaching-v0"

register(id=REACHING_ENV_ID, entry_point="generators.envs.reaching_v0:ReachingEnv")

__all__ = ["REACHING_ENV_ID", "ReachingEnv"]
