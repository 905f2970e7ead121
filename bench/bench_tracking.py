"""Tracking accuracy of a policy on circle8 at three desk heights, beside the IK feed-forward baseline.

    python bench/bench_tracking.py [--policy FILE] [--no-ik]

One deterministic rollout of the whole layout per desk height with the default arm. Prints the mean
fingertip-to-point distance, the worst target's mean, and the palm's angle from straight down, and the ratio of
the policy's mean error to the IK controller's (below 1: the policy tracks better).
"""

from __future__ import annotations

import argparse
from pathlib import Path

import torch

from generators.envs.reaching_v0 import OBSERVATION_SIZE, ReachingEnv
from generators.ik_controller import IKController
from generators.policy_io import BUNDLED_POLICY, load_policy
from generators.rollout import rollout, tracking_summary

HEIGHTS = (0.75, 0.9, 1.05)


def evaluate(controller, heights=HEIGHTS) -> dict[float, dict]:
    records = rollout(controller, [ReachingEnv(desk_height_m=h) for h in heights], seeds=[0] * len(heights))
    return {h: tracking_summary([r]) for h, r in zip(heights, records, strict=True)}


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--policy", type=Path, default=BUNDLED_POLICY)
    parser.add_argument("--no-ik", action="store_true", help="skip the (slow) IK baseline")
    args = parser.parse_args()
    torch.set_num_threads(1)
    policy, _ = load_policy(args.policy, OBSERVATION_SIZE)
    results = {"policy": evaluate(policy)}
    if not args.no_ik:
        results["ik-feedforward"] = evaluate(IKController())
    print("controller      desk (m)  mean (cm)  worst target (cm)  palm (deg)")
    for name, by_height in results.items():
        for height, s in by_height.items():
            print(
                f"{name:15} {height:8.2f}  {s['mean_error_cm']:9.3f}  {s['max_target_mean_error_cm']:17.3f}  "
                f"{s['mean_palm_err_deg']:10.1f}"
            )
    if "ik-feedforward" in results:
        for height in HEIGHTS:
            ratio = (
                results["policy"][height]["mean_error_cm"]
                / results["ik-feedforward"][height]["mean_error_cm"]
            )
            print(f"policy / IK mean error at {height:.2f} m: {ratio:.2f}")


if __name__ == "__main__":
    main()
