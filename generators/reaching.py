"""Build a synthetic reaching dataset: roll the policy out, record at 100 Hz, write a versioned dataset.

    python -m generators.reaching --height 0.9 [--layout circle8] [--reps 4] [--arm FILE|H,M] [--seed 0]
                                  [--out DIR] [--policy FILE | --train-steps N] [--version 1.0.0]

Uses the package's bundled policy unless ``--policy`` or ``--train-steps`` says otherwise.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import logging
import sys
import time
from pathlib import Path

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError

from generators.envs.reaching_v0 import OBSERVATION_SIZE, ReachingEnv
from generators.layouts import LayoutError, resolve_layout
from generators.policy_io import DeterministicActor, PolicyError, load_policy
from generators.rollout import EpisodeRecord, rollout, tracking_summary
from generators.train import BUNDLED_POLICY
from generators.train import run as train_policy
from generators.trajectory import UnreachableLayoutError, check_reachable, reachable_desk_heights
from motionsets.channels import SYNTHETIC_CHANNELS, specs
from motionsets.episode import Episode
from motionsets.provenance import make_provenance
from motionsets.store import DatasetExistsError, write_dataset
from schemas import EpisodeMeta
from schemas.layout import ArmGeometry, TargetLayout, Timing
from schemas.policy import TrainConfig

log = logging.getLogger("generators.reaching")


class ReachingConfig(BaseModel):
    """What ``python -m generators.reaching`` builds. Field descriptions are the CLI help."""

    model_config = ConfigDict(extra="forbid")

    desk_height_m: float = Field(0.9, description="desk height above the floor (m)")
    layout: str = Field("circle8", description="circle8, circle<N>, circle<N>-d<diameter>, or a layout JSON file")
    reps: int = Field(4, ge=1, le=100, description="repetitions of the whole layout")
    arm: ArmGeometry = Field(default_factory=ArmGeometry)
    timing: Timing = Field(default_factory=Timing)
    seed: int = Field(0, ge=0, description="seeds the small initial-posture noise of each repetition")
    initial_noise_rad: float = Field(0.02, ge=0.0, le=0.2)
    policy: str | None = Field(None, description="policy zip (default: the bundled policy)")
    train_steps: int | None = Field(None, ge=1, description="train a fresh policy for this many steps first")
    version: str = Field("1.0.0", description="semantic version of the dataset to write")
    dataset_id: str | None = Field(None, description="default: reaching-<layout>-h<height>[-arm<hash>]")


def parse_arm(text: str | None) -> ArmGeometry:
    """``None``: the default arm; ``H,M``: Winter proportions for height H m, mass M kg; else a JSON file."""
    if text is None:
        return ArmGeometry()
    if "," in text and not text.endswith(".json"):
        try:
            height, mass = (float(part) for part in text.split(","))
        except ValueError:
            raise ValueError(f"--arm {text!r}: expected HEIGHT_M,MASS_KG such as 1.62,58 or a JSON file") from None
        return ArmGeometry.from_body(height, mass)
    path = Path(text)
    if not path.is_file():
        raise ValueError(f"--arm {text!r}: no such file (expected HEIGHT_M,MASS_KG or an ArmGeometry JSON file)")
    return ArmGeometry.model_validate(json.loads(path.read_text()))


def default_dataset_id(layout: TargetLayout, config: ReachingConfig) -> str:
    dataset_id = f"reaching-{layout.name}-h{config.desk_height_m:.2f}"
    if config.arm != ArmGeometry():
        digest = hashlib.sha256(config.arm.model_dump_json().encode()).hexdigest()[:6]
        dataset_id += f"-arm{digest}"
    return dataset_id


def make_envs(config: ReachingConfig, layout: TargetLayout) -> list[ReachingEnv]:
    return [
        ReachingEnv(layout=layout, desk_height_m=config.desk_height_m, arm=config.arm, timing=config.timing,
                    initial_noise_rad=config.initial_noise_rad)
        for _ in range(config.reps)
    ]


def split_movements(record: EpisodeRecord, rep: int, layout: TargetLayout) -> list[Episode]:
    """One dataset episode per centre-out-centre movement (pause, out, hold, back)."""
    episodes = []
    for movement in np.unique(record.movement_index):
        rows = record.movement_index == movement
        target_id = int(record.target_id[rows].max())
        channels = record.channels(rows)
        error = record.tracking_error_m[rows]
        episodes.append(
            Episode(
                meta=EpisodeMeta(
                    episode_id=f"rep{rep:02d}-move{int(movement):02d}-target{target_id}",
                    task=layout.name,
                    target_id=target_id,
                    rep=rep,
                    side="right",
                    source="synthetic",
                    extra={"mean_tracking_error_cm": round(float(error.mean() * 100), 4)},
                ),
                channels=channels,
            )
        )
    return episodes


def validate(config: ReachingConfig) -> TargetLayout:
    """Everything that can be checked before any work; raises ValueError with what is allowed."""
    layout = resolve_layout(config.layout)
    try:
        check_reachable(layout, config.desk_height_m, config.arm)
    except UnreachableLayoutError as error:
        low, high = reachable_desk_heights(layout, config.arm)
        raise UnreachableLayoutError(f"{error}. Reachable desk heights for this layout and arm: "
                                     f"{low:.2f} m to {high:.2f} m") from None
    return layout


def run(config: ReachingConfig, out: Path | None = None, command: str | None = None) -> Path:
    """Build the dataset and return its folder."""
    started = time.perf_counter()
    layout = validate(config)
    dataset_id = config.dataset_id or default_dataset_id(layout, config)
    if config.train_steps is not None:
        policy_path = train_policy(TrainConfig(total_steps=config.train_steps, seed=config.seed),
                            (out or Path("runs")) / f"policy-{config.train_steps}", progress_bar=True)
    else:
        policy_path = Path(config.policy) if config.policy else BUNDLED_POLICY
    policy, policy_provenance = load_policy(policy_path, expected_observation_size=OBSERVATION_SIZE)

    envs = make_envs(config, layout)
    seeds = [config.seed * 1000 + rep for rep in range(config.reps)]
    records = rollout(DeterministicActor(policy), envs, seeds=seeds)
    episodes = [ep for rep, record in enumerate(records) for ep in split_movements(record, rep, layout)]
    summary = tracking_summary(records)

    provenance = make_provenance(
        command=command or "python -m generators.reaching " + " ".join(sys.argv[1:]),
        config=config.model_dump(mode="json"),
        seeds=seeds,
        policy=policy_provenance,
    )
    path = write_dataset(
        dataset_id=dataset_id,
        version=config.version,
        episodes=episodes,
        channels=specs(SYNTHETIC_CHANNELS),
        provenance=provenance,
        variation={
            "desk_height_m": config.desk_height_m,
            "layout": layout.model_dump(mode="json"),
            "arm": config.arm.model_dump(mode="json"),
            "timing": config.timing.model_dump(mode="json"),
            "tracking": {k: round(v, 4) for k, v in summary.items() if k != "per_target_mean_error_cm"},
        },
        description=(
            f"Synthetic right-arm reaching, layout {layout.name} at a {config.desk_height_m:.2f} m desk, "
            f"{config.reps} repetitions, rolled out deterministically from a SAC policy in MuJoCo at 100 Hz."
        ),
        license="MIT",
        root=out,
    )
    print_summary(path, summary, len(episodes), sum(ep.n_frames for ep in episodes), time.perf_counter() - started)
    return path


def print_summary(path: Path, summary: dict, n_episodes: int, n_frames: int, seconds: float) -> None:
    print(f"dataset: {path}")
    print(f"  {n_episodes} movements, {n_frames} frames at 100 Hz, built in {seconds:.1f} s")
    print(f"  tracking: mean {summary['mean_error_cm']:.3f} cm, 95th percentile {summary['p95_error_cm']:.3f} cm, "
          f"palm {summary['mean_palm_err_deg']:.1f} deg from down")
    print("  target  mean error (cm)")
    for target, error in summary["per_target_mean_error_cm"].items():
        print(f"  {target:>6}  {error:.3f}")


def build_parser() -> argparse.ArgumentParser:
    fields = ReachingConfig.model_fields
    parser = argparse.ArgumentParser(prog="python -m generators.reaching", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--height", type=float, default=fields["desk_height_m"].default,
                        help=fields["desk_height_m"].description)
    parser.add_argument("--layout", default=fields["layout"].default, help=fields["layout"].description)
    parser.add_argument("--reps", type=int, default=fields["reps"].default, help=fields["reps"].description)
    parser.add_argument("--arm", help="HEIGHT_M,MASS_KG (Winter proportions) or an ArmGeometry JSON file")
    parser.add_argument("--seed", type=int, default=fields["seed"].default, help=fields["seed"].description)
    parser.add_argument("--out", type=Path, help="data root to write into (default: $MOTIONSETS_DATA_ROOT)")
    parser.add_argument("--policy", help=fields["policy"].description)
    parser.add_argument("--train-steps", type=int, help=fields["train_steps"].description)
    parser.add_argument("--version", default=fields["version"].default, help=fields["version"].description)
    parser.add_argument("--dataset-id", help=fields["dataset_id"].description)
    return parser


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    try:
        config = ReachingConfig(
            desk_height_m=args.height, layout=args.layout, reps=args.reps, arm=parse_arm(args.arm),
            seed=args.seed, policy=args.policy, train_steps=args.train_steps, version=args.version,
            dataset_id=args.dataset_id,
        )
        log.info("config: %s", config.model_dump_json())
        run(config, out=args.out)
    except (ValidationError, ValueError, LayoutError, PolicyError, DatasetExistsError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
