"""The main command's rollout with torch's default threads against one thread, idle and beside a CPU-bound job.

    python bench/bench_rollout_threads.py [--reps 4]

The main job's rollout (circle8 at 0.9 m, the bundled policy, 4 repetitions batched into one policy call per
control step) is timed twice in this process, with ``torch.get_num_threads()`` at its default (the cores) and at
1 (:data:`generators.policy_io.ROLLOUT_TORCH_THREADS`), first on an otherwise idle machine, then beside one
busy-looping process. It checks that both give the same arrays and prints each time and the ratio.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import time

import numpy as np
import torch

from generators.envs.reaching_v0 import OBSERVATION_SIZE, ReachingEnv
from generators.policy_io import BUNDLED_POLICY, ROLLOUT_TORCH_THREADS, DeterministicActor, load_policy
from generators.rollout import rollout
from schemas.task import ReachingTask


def timed_rollout(model, threads: int, reps: int) -> tuple[float, np.ndarray]:
    envs = [ReachingEnv.from_task(ReachingTask(), initial_noise_rad=0.02) for _ in range(reps)]
    actor = DeterministicActor(model, torch_threads=threads)
    started = time.perf_counter()
    records = rollout(actor, envs, seeds=list(range(reps)))
    return time.perf_counter() - started, np.concatenate([r.joint_angles_deg for r in records])


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--reps", type=int, default=4)
    args = parser.parse_args()
    default_threads = torch.get_num_threads()
    model, _ = load_policy(BUNDLED_POLICY, OBSERVATION_SIZE)
    timed_rollout(model, ROLLOUT_TORCH_THREADS, 1)  # warm-up: imports, model compile, first allocations
    for label in ("idle", "beside one busy process"):
        busy = None
        if label != "idle":
            busy = subprocess.Popen([sys.executable, "-c", "while True: pass"])
            time.sleep(0.5)
        try:
            t_default, a = timed_rollout(model, default_threads, args.reps)
            t_one, b = timed_rollout(model, ROLLOUT_TORCH_THREADS, args.reps)
        finally:
            if busy is not None:
                busy.kill()
        same = "identical arrays" if np.array_equal(a, b) else f"max difference {np.abs(a - b).max():.2e} deg"
        print(
            f"{label}: torch {default_threads} threads {t_default:.2f} s, {ROLLOUT_TORCH_THREADS} thread "
            f"{t_one:.2f} s, ratio {t_default / t_one:.2f} ({same})"
        )


if __name__ == "__main__":
    main()
