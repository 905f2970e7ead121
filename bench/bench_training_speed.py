"""Training speed: the project's SAC set-up against stable-baselines3's default set-up, same wall time.

    python bench/bench_training_speed.py [--seconds 90]

Both train on the same env and variation for the same training wall time (evaluation excluded), evaluated every
``--eval-every`` steps on circle8 at a 0.9 m desk with the deterministic policy. Prints the learning curves, the
time each first reaches 1 cm mean tracking error, and the ratio of their training throughputs (env steps/s).
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import torch
from stable_baselines3 import SAC
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.vec_env import DummyVecEnv

from generators.train import build_model, evaluate_policy, make_training_env, make_vec_env
from schemas.policy import TrainConfig


class WallClockEval(BaseCallback):
    def __init__(self, config: TrainConfig, seconds: float, eval_every: int):
        super().__init__()
        self.config, self.seconds, self.eval_every = config, seconds, eval_every
        self.curve: list[dict] = []
        self.eval_s = 0.0
        self.next_eval = eval_every

    def _on_training_start(self) -> None:
        self.start = time.perf_counter()

    def train_seconds(self) -> float:
        return time.perf_counter() - self.start - self.eval_s

    def _on_step(self) -> bool:
        if self.num_timesteps >= self.next_eval:
            self.next_eval += self.eval_every
            t0 = time.perf_counter()
            error = evaluate_policy(self.model, self.config)[0.9]["mean_error_cm"]
            self.eval_s += time.perf_counter() - t0
            self.curve.append(
                {
                    "steps": self.num_timesteps,
                    "train_s": round(self.train_seconds(), 1),
                    "mean_error_cm": round(error, 3),
                }
            )
            print(f"    {self.curve[-1]}", flush=True)
        return self.train_seconds() < self.seconds


def sb3_default(config: TrainConfig) -> SAC:
    """SB3's defaults: one env, train_freq 1, gradient_steps 1, lr 3e-4, gamma 0.99, learning_starts 100."""
    env = DummyVecEnv([lambda: make_training_env(config, 0)])
    return SAC("MlpPolicy", env, seed=config.seed, device="cpu", verbose=0)


def time_to(curve: list[dict], threshold_cm: float) -> float | None:
    return next((row["train_s"] for row in curve if row["mean_error_cm"] < threshold_cm), None)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--seconds", type=float, default=90.0)
    parser.add_argument("--eval-every", type=int, default=4000)
    parser.add_argument("--json", type=Path, help="also write the results here")
    args = parser.parse_args()
    config = TrainConfig()
    torch.set_num_threads(config.torch_threads)
    results = {}
    for name, make in (
        ("motionsets", lambda: build_model(config, make_vec_env(config))),
        ("sb3-default", lambda: sb3_default(config)),
    ):
        print(f"== {name}: {args.seconds:.0f} s of training", flush=True)
        model = make()
        callback = WallClockEval(config, args.seconds, args.eval_every)
        model.learn(10_000_000, callback=callback)
        final = evaluate_policy(model, config)[0.9]["mean_error_cm"]
        results[name] = {
            "steps": model.num_timesteps,
            "train_s": round(callback.train_seconds(), 1),
            "steps_per_s": round(model.num_timesteps / callback.train_seconds(), 1),
            "final_mean_error_cm": round(final, 3),
            "time_to_1cm_s": time_to(callback.curve, 1.0),
            "curve": callback.curve,
        }
    ours, base = results["motionsets"], results["sb3-default"]
    print("\nset-up        steps  steps/s  final error (cm)  time to 1 cm (s)")
    for name, r in results.items():
        print(
            f"{name:12} {r['steps']:6d}  {r['steps_per_s']:7.1f}  {r['final_mean_error_cm']:16.3f}  "
            f"{r['time_to_1cm_s']}"
        )
    print(f"throughput ratio (motionsets / sb3-default): {ours['steps_per_s'] / base['steps_per_s']:.2f}")
    print(
        f"final-error ratio (sb3-default / motionsets): "
        f"{base['final_mean_error_cm'] / ours['final_mean_error_cm']:.2f}"
    )
    if args.json:
        args.json.write_text(json.dumps(results, indent=2))


if __name__ == "__main__":
    main()
