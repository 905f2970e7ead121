"""Human-likeness of the policy's reaches: SPARC and jerk per movement against a minimum-jerk movement.

    python bench/bench_smoothness.py [--policy FILE ...] [--height 0.9]

For every out-reach of circle8 (the moving point's out phase plus its hold, where the fingertip settles) the
fingertip path is compared with a minimum-jerk movement between the same end points over the same duration:
SPARC (spectral arc length, less negative = smoother) and log dimensionless jerk (LDLJ). Also prints the joint
excursions per centre-out-centre movement (real forearm pronation moves about 9 degrees in a reach).
Several policies can be given, to show the effect of a training change side by side.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import torch

from generators.arm import JOINT_NAMES
from generators.envs.reaching_v0 import OBSERVATION_SIZE, ReachingEnv
from generators.policy_io import BUNDLED_POLICY, load_policy
from generators.rollout import EpisodeRecord, rollout
from generators.trajectory import PHASE_HOLD, PHASE_OUT
from motionsets.kinematics import log_dimensionless_jerk, minimum_jerk, sparc, speed

FS = 100.0


def reach_segments(record: EpisodeRecord) -> list[np.ndarray]:
    """Fingertip positions over each out phase plus hold, one array per movement."""
    segments = []
    for movement in np.unique(record.movement_index):
        rows = (record.movement_index == movement) & np.isin(record.phase, [PHASE_OUT, PHASE_HOLD])
        segments.append(record.fingertip_pos_m[rows])
    return segments


def smoothness(record: EpisodeRecord) -> dict[str, float]:
    ours_sparc, mj_sparc, ours_ldlj, mj_ldlj = [], [], [], []
    for segment in reach_segments(record):
        reference = minimum_jerk(segment[0], segment[-1], len(segment))
        ours_sparc.append(sparc(speed(segment, FS), FS))
        mj_sparc.append(sparc(speed(reference, FS), FS))
        ours_ldlj.append(log_dimensionless_jerk(segment, FS))
        mj_ldlj.append(log_dimensionless_jerk(reference, FS))
    excursions = {}
    for j, name in enumerate(JOINT_NAMES):
        per_move = [
            np.ptp(record.joint_angles_deg[record.movement_index == m, j])
            for m in np.unique(record.movement_index)
        ]
        excursions[name] = float(np.mean(per_move))
    return {
        "sparc": float(np.mean(ours_sparc)),
        "sparc_minimum_jerk": float(np.mean(mj_sparc)),
        "sparc_ratio": float(np.mean(ours_sparc) / np.mean(mj_sparc)),
        "ldlj": float(np.mean(ours_ldlj)),
        "ldlj_minimum_jerk": float(np.mean(mj_ldlj)),
        "tracking_error_cm": float(record.tracking_error_m.mean() * 100),
        **{f"excursion_{k}_deg": v for k, v in excursions.items()},
    }


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--policy", type=Path, nargs="+", default=[BUNDLED_POLICY])
    parser.add_argument("--height", type=float, default=0.9)
    args = parser.parse_args()
    torch.set_num_threads(1)
    for path in args.policy:
        policy, _ = load_policy(path, OBSERVATION_SIZE)
        (record,) = rollout(policy, [ReachingEnv(desk_height_m=args.height)], seeds=[0])
        result = smoothness(record)
        print(f"== {path}")
        print(f"  tracking {result['tracking_error_cm']:.3f} cm")
        print(
            f"  SPARC {result['sparc']:.3f} vs minimum-jerk {result['sparc_minimum_jerk']:.3f} "
            f"(ratio {result['sparc_ratio']:.3f}; within 10% means <= 1.10)"
        )
        print(f"  LDLJ  {result['ldlj']:.2f} vs minimum-jerk {result['ldlj_minimum_jerk']:.2f}")
        print(
            "  mean excursion per movement (deg): "
            + ", ".join(f"{name} {result[f'excursion_{name}_deg']:.1f}" for name in JOINT_NAMES)
        )


if __name__ == "__main__":
    main()
