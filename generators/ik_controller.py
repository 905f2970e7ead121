"""An inverse-kinematics feed-forward controller: the baseline a learned policy must match.

It reads the same observation as the policy, solves IK for where the point will be ``lead_s`` ahead (0.06 s:
the servos lag; tuned on circle8 at 0.9 m among 0.01, 0.03 and 0.06 s), warm-started from the current posture,
and moves the servo set-points there, within the action limit. It has
no learned parameters; it shows what the arm and the task allow, and it is a real (not mocked) controller for
tests that must not depend on a trained policy.
"""

from __future__ import annotations

import numpy as np

from generators.arm import build_model, solve_ik
from generators.envs.reaching_v0 import ReachingEnv
from schemas.layout import ArmGeometry

Q = slice(0, 7)
SETPOINT = slice(14, 21)
POINT = slice(24, 27)
POINT_VELOCITY = slice(27, 30)


class IKController:
    """``predict(observations, deterministic=True) -> (actions, None)`` like an SB3 policy."""

    def __init__(
        self,
        arm: ArmGeometry | None = None,
        action_scale_rad: float = 0.05,
        lead_s: float = 0.06,
        iterations: int = 20,
        palm_weight: float = 0.05,
    ):
        self.model = build_model(arm or ArmGeometry())
        self.action_scale_rad = action_scale_rad
        self.lead_s = lead_s
        self.iterations = iterations
        self.palm_weight = palm_weight

    @classmethod
    def for_env(cls, env: ReachingEnv) -> IKController:
        return cls(env._geometry, env.action_scale_rad)

    def predict(self, observations: np.ndarray, deterministic: bool = True):
        observations = np.atleast_2d(observations)
        actions = np.empty((len(observations), 7), dtype=np.float32)
        for row, obs in enumerate(observations):
            target = obs[POINT] + self.lead_s * obs[POINT_VELOCITY]
            q, _ = solve_ik(
                self.model, target, q_init=obs[Q], palm_weight=self.palm_weight, iterations=self.iterations
            )
            actions[row] = np.clip((q - obs[SETPOINT]) / self.action_scale_rad, -1.0, 1.0)
        return actions, None
