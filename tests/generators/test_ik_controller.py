"""The IK feed-forward baseline tracks an easy movement (a real controller, no learning)."""

from generators.envs.reaching_v0 import ReachingEnv
from generators.ik_controller import IKController
from generators.rollout import rollout, tracking_summary


def test_ik_baseline_tracks_the_forward_target():
    (record,) = rollout(IKController(), [ReachingEnv(target_order=[1])], seeds=[0])
    assert tracking_summary([record])["mean_error_cm"] < 1.0
