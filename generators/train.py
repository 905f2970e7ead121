"""Train a goal-conditioned reaching policy with stable-baselines3 SAC.

    python -m generators.train --out runs/sac-v0 --bundle      # remakes the bundled policy

Writes ``<out>/checkpoints/`` (policy + replay buffer, for ``--resume``), ``<out>/learning_curve.csv`` (tracking
error of the deterministic policy on circle8 against steps and wall time), ``<out>/policy.zip`` and
``<out>/policy.provenance.json``. ``--bundle`` then copies the policy into the package as the default policy.
"""

from __future__ import annotations

import argparse
import csv
import json
import logging
import os
import shutil
import sys
import time
from datetime import UTC, datetime
from pathlib import Path

import numpy as np
import torch
from stable_baselines3 import SAC
from stable_baselines3.common.callbacks import BaseCallback
from stable_baselines3.common.utils import FloatSchedule
from stable_baselines3.common.vec_env import DummyVecEnv

from generators.envs.reaching_v0 import ReachingEnv
from generators.policy_io import BUNDLED_POLICY, BUNDLED_PROVENANCE, POLICY_DIR
from generators.rollout import rollout, tracking_summary
from motionsets.commands import add_config_arguments, config_from_arguments
from motionsets.store import sha256_file
from schemas import MotionsetsError
from schemas.layout import ArmGeometry
from schemas.policy import PolicyProvenance, TrainConfig

log = logging.getLogger(__name__)


def make_training_env(config: TrainConfig, rank: int) -> ReachingEnv:
    return ReachingEnv(
        layout=config.layout,
        desk_height_m=config.desk_height_m,
        arm=config.arm,
        timing=config.timing,
        reward_weights=config.reward_weights,
        variation=config.variation,
        action_scale_rad=config.action_scale_rad,
        initial_noise_rad=config.initial_noise_rad,
    )


def make_vec_env(config: TrainConfig) -> DummyVecEnv:
    # DummyVecEnv, not SubprocVecEnv: on 2 cores the physics is cheap next to the network, and one process
    # keeps torch's 2 threads busy instead of fighting worker processes.
    vec = DummyVecEnv([lambda rank=rank: make_training_env(config, rank) for rank in range(config.n_envs)])
    vec.seed(config.seed)
    return vec


def evaluate_policy(policy, config: TrainConfig, desk_heights_m=(0.9,), seed: int = 0) -> dict:
    """Deterministic tracking on the config's layout (circle8) at each desk height, default arm."""
    envs = [
        ReachingEnv(
            layout=config.layout,
            desk_height_m=h,
            arm=ArmGeometry(),
            timing=config.timing,
            reward_weights=config.reward_weights,
            action_scale_rad=config.action_scale_rad,
        )
        for h in desk_heights_m
    ]
    records = rollout(policy, envs, seeds=[seed] * len(envs))
    summaries = {h: tracking_summary([r]) for h, r in zip(desk_heights_m, records, strict=True)}
    return summaries


class TrackingLog(BaseCallback):
    """Every ``every`` steps: evaluate on circle8 at 0.9 m, log a row, save a checkpoint when due."""

    def __init__(self, config: TrainConfig, out_dir: Path, start_time: float):
        super().__init__()
        self.config = config
        self.out_dir = out_dir
        self.start_time = start_time
        self.next_eval = 0
        self.next_checkpoint = config.checkpoint_every_steps
        self.curve: list[dict[str, float]] = []
        self.csv_path = out_dir / "learning_curve.csv"
        self.eval_seconds = 0.0
        self.best_error_cm = float("inf")
        self.best_steps = 0
        self.best_path = out_dir / "checkpoints" / "best.zip"

    def _on_training_start(self) -> None:
        self.next_eval = self.num_timesteps + self.config.eval_every_steps

    def _on_step(self) -> bool:
        self._apply_learning_rate()
        if self.num_timesteps >= self.next_eval:
            self.next_eval += self.config.eval_every_steps
            self.evaluate()
        if self.num_timesteps >= self.next_checkpoint:
            self.next_checkpoint += self.config.checkpoint_every_steps
            save_checkpoint(self.model, self.out_dir)
        return True

    def _apply_learning_rate(self) -> None:
        rate = learning_rate_at(self.config, self.num_timesteps)
        if rate != self.model.learning_rate:
            log.info("steps %d: learning rate %g", self.num_timesteps, rate)
            self.model.learning_rate = rate
            self.model.lr_schedule = FloatSchedule(rate)

    def evaluate(self) -> dict[str, float]:
        t0 = time.perf_counter()
        summary = evaluate_policy(self.model, self.config)[0.9]
        self.eval_seconds += time.perf_counter() - t0
        # training wall time excludes evaluation, so learning curves of different set-ups compare fairly
        row = {
            "steps": float(self.num_timesteps),
            "train_wall_s": round(time.perf_counter() - self.start_time - self.eval_seconds, 2),
            "mean_error_cm": round(summary["mean_error_cm"], 4),
            "max_target_mean_error_cm": round(summary["max_target_mean_error_cm"], 4),
            "mean_palm_err_deg": round(summary["mean_palm_err_deg"], 3),
        }
        self.curve.append(row)
        if row["mean_error_cm"] < self.best_error_cm:
            # model selection on this evaluation (circle8 at 0.9 m): SAC's policy wanders between updates, and
            # the best evaluated policy is the one worth shipping; final_evaluation reports the other heights
            self.best_error_cm, self.best_steps = row["mean_error_cm"], int(self.num_timesteps)
            self.best_path.parent.mkdir(parents=True, exist_ok=True)
            self.model.save(self.best_path)
        new = not self.csv_path.exists()
        with self.csv_path.open("a", newline="") as handle:
            writer = csv.DictWriter(handle, fieldnames=list(row))
            if new:
                writer.writeheader()
            writer.writerow(row)
        for key in ("mean_error_cm", "mean_palm_err_deg"):
            self.logger.record(f"tracking/{key}", row[key])
        log.info(
            "steps %d  train %.0fs  tracking %.3f cm  palm %.1f deg",
            *[row[k] for k in ("steps", "train_wall_s", "mean_error_cm", "mean_palm_err_deg")],
        )
        return row


def learning_rate_at(config: TrainConfig, steps: int) -> float:
    """The piecewise-constant learning rate of ``config`` at ``steps``."""
    rate = config.learning_rate
    for start, value in sorted(config.learning_rate_steps):
        if steps >= start:
            rate = value
    return rate


def save_checkpoint(model: SAC, out_dir: Path) -> None:
    checkpoint = out_dir / "checkpoints"
    checkpoint.mkdir(parents=True, exist_ok=True)
    # write aside, then rename: a run killed while saving keeps the previous checkpoint
    model.save(checkpoint / "latest.tmp.zip")
    model.save_replay_buffer(checkpoint / "replay_buffer.tmp.pkl")
    os.replace(checkpoint / "latest.tmp.zip", checkpoint / "latest.zip")
    os.replace(checkpoint / "replay_buffer.tmp.pkl", checkpoint / "replay_buffer.pkl")


def build_model(config: TrainConfig, env: DummyVecEnv) -> SAC:
    return SAC(
        "MlpPolicy",
        env,
        learning_rate=config.learning_rate,
        buffer_size=config.buffer_size,
        learning_starts=config.learning_starts,
        batch_size=config.batch_size,
        tau=config.tau,
        gamma=config.gamma,
        train_freq=config.train_freq,
        gradient_steps=config.gradient_steps,
        policy_kwargs={"net_arch": list(config.net_arch)},
        seed=config.seed,
        device="cpu",
        verbose=0,
    )


def write_policy_provenance(
    policy_path: Path,
    config: TrainConfig,
    steps: int,
    wall_s: float,
    evaluation: dict,
    curve: list,
    command: str,
) -> Path:
    from motionsets.provenance import code_revision, package_versions

    provenance = PolicyProvenance(
        policy_file=policy_path.name,
        policy_sha256=sha256_file(policy_path),
        command=command,
        config=config,
        steps_trained=steps,
        wall_time_s=round(wall_s, 1),
        package_versions=package_versions(),
        code_revision=code_revision(),
        created_utc=datetime.now(UTC).strftime("%Y-%m-%dT%H:%M:%SZ"),
        evaluation=evaluation,
        learning_curve=curve,
    )
    path = policy_path.with_suffix(".provenance.json")
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(provenance.model_dump(mode="json"), indent=2) + "\n")
    os.replace(tmp, path)
    return path


def final_evaluation(policy, config: TrainConfig) -> dict[str, float]:
    summaries = evaluate_policy(policy, config, desk_heights_m=(0.75, 0.9, 1.05))
    figures = {}
    for height, summary in summaries.items():
        tag = f"h{height:.2f}"
        figures[f"{tag}_mean_error_cm"] = round(summary["mean_error_cm"], 4)
        figures[f"{tag}_max_target_mean_error_cm"] = round(summary["max_target_mean_error_cm"], 4)
        figures[f"{tag}_mean_palm_err_deg"] = round(summary["mean_palm_err_deg"], 3)
    return figures


def run(
    config: TrainConfig,
    out_dir: Path,
    resume: bool = False,
    progress_bar: bool = True,
    command: str | None = None,
) -> Path:
    """Train (or resume), save ``policy.zip`` + provenance in ``out_dir``; returns the policy path."""
    torch.set_num_threads(config.torch_threads)
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "train_config.json").write_text(json.dumps(config.model_dump(mode="json"), indent=2))
    env = make_vec_env(config)
    checkpoint = out_dir / "checkpoints" / "latest.zip"
    if resume and checkpoint.exists():
        model = SAC.load(checkpoint, env=env, device="cpu")
        model.load_replay_buffer(out_dir / "checkpoints" / "replay_buffer.pkl")
        # the schedule of this config from the checkpoint's step on (TrackingLog applies later changes)
        model.learning_rate = learning_rate_at(config, model.num_timesteps)
        model.lr_schedule = FloatSchedule(model.learning_rate)
        log.info("resumed from %s at %d steps", checkpoint, model.num_timesteps)
    else:
        if resume:
            log.warning("no checkpoint in %s: training from scratch", out_dir)
        (out_dir / "learning_curve.csv").unlink(missing_ok=True)
        model = build_model(config, env)
    start = time.perf_counter()
    callback = TrackingLog(config, out_dir, start)
    if resume and callback.csv_path.exists():  # keep the whole learning curve in the provenance
        with callback.csv_path.open() as handle:
            callback.curve = [{k: float(v) for k, v in row.items()} for row in csv.DictReader(handle)]
    remaining = max(config.total_steps - model.num_timesteps, 0)
    model.learn(remaining, callback=callback, progress_bar=progress_bar, reset_num_timesteps=not resume)
    wall = time.perf_counter() - start - callback.eval_seconds
    save_checkpoint(model, out_dir)
    policy_path = out_dir / "policy.zip"
    trained_steps = int(model.num_timesteps)
    final_error = callback.evaluate()["mean_error_cm"]
    if callback.best_path.exists() and callback.best_error_cm < final_error:
        log.info(
            "shipping the best evaluated policy (%d steps, %.3f cm), not the last (%.3f cm)",
            callback.best_steps,
            callback.best_error_cm,
            final_error,
        )
        model = SAC.load(callback.best_path, device="cpu")
    model.save(policy_path)
    evaluation = final_evaluation(model, config)
    evaluation["selected_at_steps"] = float(model.num_timesteps)
    log.info("final evaluation: %s", evaluation)
    write_policy_provenance(
        policy_path,
        config,
        trained_steps,
        wall,
        evaluation,
        callback.curve,
        command or " ".join(["python -m generators.train", *sys.argv[1:]]),
    )
    return policy_path


def bundle(policy_path: Path) -> None:
    """Copy a trained policy and its provenance into the package as the default policy."""
    POLICY_DIR.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(policy_path, BUNDLED_POLICY)
    provenance = json.loads(policy_path.with_suffix(".provenance.json").read_text())
    provenance["policy_file"] = BUNDLED_POLICY.name
    BUNDLED_PROVENANCE.write_text(json.dumps(provenance, indent=2) + "\n")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m generators.train",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_config_arguments(
        parser,
        TrainConfig,
        defaults=False,
        skip=("learning_rate_steps", "net_arch", "arm", "timing", "reward_weights", "variation"),
    )
    parser.add_argument("--config", type=Path, help="a TrainConfig JSON file (flags override it)")
    parser.add_argument("--out", type=Path, default=Path("runs/sac"), help="run folder")
    parser.add_argument("--resume", action="store_true", help="continue from <out>/checkpoints/latest.zip")
    parser.add_argument("--bundle", action="store_true", help="make the result the package's default policy")
    parser.add_argument("--no-progress", action="store_true")
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(asctime)s %(message)s")
    try:
        base = json.loads(args.config.read_text()) if args.config else {}
        config = config_from_arguments(TrainConfig, args, base)
    except (OSError, json.JSONDecodeError, MotionsetsError) as error:  # a user's mistake: no traceback
        print(f"error: {error}", file=sys.stderr)
        return 2
    log.info("config: %s", json.dumps(config.model_dump(mode="json")))
    np.set_printoptions(precision=4)
    policy = run(config, args.out, resume=args.resume, progress_bar=not args.no_progress)
    if args.bundle:
        bundle(policy)
        log.info("bundled as %s", BUNDLED_POLICY)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
