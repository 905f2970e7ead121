"""Generation speed: rollout + writing a dataset, against raw ``mj_step`` at the same frame skip.

    python bench/bench_generation.py [--policy FILE] [--reps 12] [--heights 0.8 0.9 1.0 1.05]

A sweep of desk heights x repetitions of circle8 (12 x 4 x 2210 = 106k frames by default) is rolled out with the
policy batched over all envs of a height, then written through the store. The baseline is the same number of
frames of bare physics (``mj_step`` with nstep = frame_skip on the same model) in the same process.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import mujoco
import torch

from generators.arm import build_model
from generators.envs.reaching_v0 import OBSERVATION_SIZE
from generators.policy_io import BUNDLED_POLICY, DeterministicActor, load_policy
from generators.reaching import ReachingConfig, make_envs, split_movements
from generators.rollout import rollout
from motionsets.channels import SYNTHETIC_CHANNELS, specs
from motionsets.provenance import make_provenance
from motionsets.store import write_dataset
from schemas.task import ReachingTask


def raw_physics_rate(frames: int, frame_skip: int = 5) -> float:
    model = build_model()
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    start = time.perf_counter()
    for _ in range(frames):
        mujoco.mj_step(model, data, nstep=frame_skip)
    return frames / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--policy", type=Path, default=BUNDLED_POLICY)
    parser.add_argument("--reps", type=int, default=12)
    parser.add_argument("--heights", type=float, nargs="+", default=[0.8, 0.9, 1.0, 1.05])
    args = parser.parse_args()
    torch.set_num_threads(1)
    model, provenance = load_policy(args.policy, OBSERVATION_SIZE)
    policy = DeterministicActor(model)
    configs = [ReachingConfig(task=ReachingTask(desk_height_m=h), reps=args.reps) for h in args.heights]
    layout = configs[0].task.layout
    envs = [env for config in configs for env in make_envs(config)]
    t0 = time.perf_counter()
    # one rollout over every env of the sweep: one policy query per control step for all of them
    records = rollout(policy, envs, seeds=list(range(len(envs))))
    rollout_s = time.perf_counter() - t0
    frames = sum(len(r.time_s) for r in records)
    t1 = time.perf_counter()
    with tempfile.TemporaryDirectory() as root:
        for i, config in enumerate(configs):
            chunk = records[i * args.reps : (i + 1) * args.reps]
            episodes = [e for rep, r in enumerate(chunk) for e in split_movements(r, rep, layout)]
            write_dataset(
                f"bench-h{config.task.desk_height_m:.2f}",
                "1.0.0",
                episodes,
                specs(SYNTHETIC_CHANNELS),
                make_provenance(
                    "bench/bench_generation.py", config.model_dump(mode="json"), [0], policy=provenance
                ),
                root=root,
            )
    write_s = time.perf_counter() - t1
    generation_rate = frames / (rollout_s + write_s)
    physics_rate = raw_physics_rate(frames)
    print(f"frames: {frames}  rollout {rollout_s:.1f} s  write {write_s:.1f} s")
    print(f"generation: {generation_rate:,.0f} frames/s   raw mj_step x5: {physics_rate:,.0f} frames/s")
    print(f"ratio generation / physics: {generation_rate / physics_rate:.2f} (target >= 0.5)")
    print(f"policy queried once per control step for all {len(envs)} envs; one process, torch 1 thread")


if __name__ == "__main__":
    main()
