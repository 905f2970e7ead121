"""Build a synthetic reaching dataset: roll the policy out, record at 100 Hz, write a versioned dataset.

    python -m generators.reaching --height 0.9 [--layout circle8] [--reps 4] [--arm FILE|H,M] [--seed 0]
                                  [--out DIR] [--policy FILE | --train-steps N] [--version 2.0.0]

Uses the package's bundled policy unless ``--policy`` or ``--train-steps`` says otherwise. Every check that can
fail (the values, reachability, the layout's size, the id, the version, an existing id, a writable data root, the
policy file's presence) runs before the rollout: a mistake exits 2 within a second, with one message, having
written nothing.
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
import time
from pathlib import Path

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from generators.layouts import resolve_layout
from generators.policy_io import BUNDLED_POLICY, check_policy_file, read_provenance
from generators.quality import PoorQualityError, assess, training_distribution_problems
from motionsets.channels import SYNTHETIC_CHANNELS, specs
from motionsets.commands import command_line
from motionsets.episode import Episode
from motionsets.ids import parse_dataset_id, parse_version
from motionsets.provenance import make_provenance
from motionsets.publish import publish_dataset
from motionsets.store import check_publishable
from motionsets.threads import limit_threads
from schemas import ArtifactValidationError, EpisodeMeta, MotionsetsError
from schemas.layout import ArmGeometry, TargetLayout, Timing
from schemas.policy import TrainConfig
from schemas.quality import QualityThresholds
from schemas.task import ReachingTask
from schemas.variation import ReachingVariation

log = logging.getLogger("generators.reaching")

PROG = "generators.reaching"
#: The version the main command publishes by default: that of the releases shipped in the package, which it
#: rebuilds byte for byte (``python -m generators.release --check``). Bump it with every change of the data.
DATASET_VERSION = "2.0.0"


class ReachingConfig(BaseModel):
    """What ``python -m generators.reaching`` builds: parsed once, from the command line, then trusted."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)

    task: ReachingTask = Field(default_factory=ReachingTask)
    reps: int = Field(4, ge=1, le=100, description="repetitions of the whole layout")
    seed: int = Field(
        0, ge=0, le=2**20, description="seeds the small initial-posture noise of each repetition"
    )
    initial_noise_rad: float = Field(0.02, ge=0.0, le=0.2)
    policy: str | None = Field(None, description="policy zip (default: the bundled policy)")
    train_steps: int | None = Field(None, ge=1, description="train a fresh policy for this many steps first")
    version: str = Field(DATASET_VERSION, description="semantic version of the dataset to write")
    dataset_id: str | None = Field(None, description="default: reaching-<layout>-h<height>[-arm<hash>]")
    thresholds: QualityThresholds = Field(default_factory=QualityThresholds)
    keep_poor_quality: bool = Field(
        False,
        description="publish a dataset below the quality thresholds, marked as such in its manifest and card",
    )

    @field_validator("version")
    @classmethod
    def _semver(cls, version: str) -> str:
        parse_version(version)  # its ValueError says what a version looks like
        return version

    @field_validator("dataset_id")
    @classmethod
    def _id(cls, dataset_id: str | None) -> str | None:
        return None if dataset_id is None else parse_dataset_id(dataset_id)

    @property
    def resolved_dataset_id(self) -> str:
        return self.dataset_id or self.task.dataset_id()

    @property
    def seeds(self) -> list[int]:
        return [self.seed * 1000 + rep for rep in range(self.reps)]


def parse_arm(text: str | None) -> ArmGeometry:
    """``None``: the default arm; ``H,M``: Winter proportions for height H m, mass M kg; else a JSON file."""
    if text is None:
        return ArmGeometry()
    if "," in text and not text.endswith(".json"):
        try:
            height, mass = (float(part) for part in text.split(","))
        except ValueError:
            raise ValueError(
                f"--arm {text!r}: expected HEIGHT_M,MASS_KG such as 1.62,58 or a JSON file"
            ) from None
        return ArmGeometry.from_body(height, mass)
    path = Path(text)
    if not path.is_file():
        raise ValueError(
            f"--arm {text!r}: no such file (expected HEIGHT_M,MASS_KG or an ArmGeometry JSON file)"
        )
    return ArmGeometry.model_validate(json.loads(path.read_text()))


def make_envs(config: ReachingConfig) -> list:
    from generators.envs.reaching_v0 import ReachingEnv

    return [
        ReachingEnv.from_task(config.task, initial_noise_rad=config.initial_noise_rad)
        for _ in range(config.reps)
    ]


def split_movements(record, rep: int, layout: TargetLayout) -> list[Episode]:
    """One dataset episode per centre-out-centre movement (pause, out, hold, back) of a rollout's record."""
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


def policy_path_of(config: ReachingConfig) -> Path:
    return Path(config.policy) if config.policy else BUNDLED_POLICY


def policy_train_config(config: ReachingConfig) -> TrainConfig | None:
    """How the policy the dataset will come from was trained (None: unknown, it has no provenance)."""
    if config.train_steps is not None:
        return train_config_of(config)
    provenance = read_provenance(policy_path_of(config))
    return provenance.config if provenance is not None else None


def train_config_of(config: ReachingConfig) -> TrainConfig:
    return TrainConfig(total_steps=config.train_steps, seed=config.seed)


def preflight(config: ReachingConfig, out: Path | None, trained: TrainConfig | None) -> Path:
    """What the parsed config cannot say by itself, checked before any work: where the dataset goes (a valid,
    unused id and version in a writable root), that the policy file exists, and that the task lies inside the
    distribution the policy was ``trained`` on (unless a poor dataset is to be kept). Returns the dataset's
    folder."""
    folder = check_publishable(config.resolved_dataset_id, config.version, out)
    if config.train_steps is None and config.policy is not None:
        check_policy_file(Path(config.policy))
    if config.thresholds.require_training_distribution and not config.keep_poor_quality:
        outside = training_distribution_problems(config.task, trained)
        if outside:
            lines = "\n".join(f"  - {p}" for p in outside)
            raise PoorQualityError(
                f"the task lies outside the policy's training distribution, nothing written:\n{lines}\n"
                "Use a policy trained for it, or publish anyway, marked as such, with --keep-poor-quality."
            )
    return folder


def run(config: ReachingConfig, out: Path | None = None, command: str | None = None) -> Path:
    """Build the dataset of a parsed config and return its folder."""
    started = time.perf_counter()
    trained = policy_train_config(config)
    preflight(config, out, trained)
    # imported after the checks, not at the top: they load mujoco and torch (seconds), which a mistyped option
    # need not wait for
    from generators.envs.reaching_v0 import OBSERVATION_SIZE
    from generators.policy_io import DeterministicActor, load_policy
    from generators.rollout import rollout, tracking_summary

    if config.train_steps is not None:
        from generators.train import run as train_policy

        policy_path = train_policy(
            train_config_of(config), (out or Path("runs")) / f"policy-{config.train_steps}", progress_bar=True
        )
    else:
        policy_path = policy_path_of(config)
    policy, policy_provenance = load_policy(policy_path, expected_observation_size=OBSERVATION_SIZE)
    task = config.task
    records = rollout(DeterministicActor(policy), make_envs(config), seeds=config.seeds)
    episodes = [ep for rep, record in enumerate(records) for ep in split_movements(record, rep, task.layout)]
    summary = tracking_summary(records)
    quality = assess(
        episodes,
        task,
        trained,
        config.thresholds,
        mean_palm_err_deg=summary["mean_palm_err_deg"],
        keep=config.keep_poor_quality,
    )

    provenance = make_provenance(
        command=command or command_line(PROG, {"--height": f"{task.desk_height_m:.2f}"}),
        config=config.model_dump(mode="json"),
        seeds=config.seeds,
        policy=policy_provenance,
    )
    path = publish_dataset(
        dataset_id=config.resolved_dataset_id,
        version=config.version,
        episodes=episodes,
        channels=specs(SYNTHETIC_CHANNELS),
        provenance=provenance,
        variation=ReachingVariation(**dict(task), quality=quality),
        description=(
            f"Synthetic right-arm reaching, layout {task.layout.name} at a {task.desk_height_m:.2f} m desk, "
            f"{config.reps} repetitions, rolled out deterministically from a SAC policy in MuJoCo at 100 Hz."
        ),
        license="MIT",
        root=out,
    )
    print_summary(
        path, summary, len(episodes), sum(ep.n_frames for ep in episodes), time.perf_counter() - started
    )
    if quality.problems:
        print("  KEPT ALTHOUGH BELOW THE QUALITY THRESHOLDS (its manifest and card say so):")
        for problem in quality.problems:
            print(f"    - {problem}")
    return path


def print_summary(path: Path, summary: dict, n_episodes: int, n_frames: int, seconds: float) -> None:
    print(f"dataset: {path}")
    print(f"  {n_episodes} movements, {n_frames} frames at 100 Hz, built in {seconds:.1f} s")
    print(
        f"  tracking: mean {summary['mean_error_cm']:.3f} cm, 95th percentile {summary['p95_error_cm']:.3f} cm, "
        f"palm {summary['mean_palm_err_deg']:.1f} deg from down"
    )
    print("  target  mean error (cm)")
    for target, error in summary["per_target_mean_error_cm"].items():
        print(f"  {target:>6}  {error:.3f}")


def build_parser() -> argparse.ArgumentParser:
    fields = ReachingConfig.model_fields
    task_fields = ReachingTask.model_fields
    parser = argparse.ArgumentParser(
        prog=f"python -m {PROG}", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    parser.add_argument(
        "--height",
        type=float,
        default=task_fields["desk_height_m"].default,
        help=task_fields["desk_height_m"].description,
    )
    parser.add_argument(
        "--layout", default="circle8", help="circle8, circle<N>, circle<N>-d<diameter>, or a layout JSON file"
    )
    parser.add_argument("--reps", type=int, default=fields["reps"].default, help=fields["reps"].description)
    parser.add_argument("--arm", help="HEIGHT_M,MASS_KG (Winter proportions) or an ArmGeometry JSON file")
    parser.add_argument("--seed", type=int, default=fields["seed"].default, help=fields["seed"].description)
    parser.add_argument("--out", type=Path, help="data root to write into (default: $MOTIONSETS_DATA_ROOT)")
    parser.add_argument("--policy", help=fields["policy"].description)
    parser.add_argument("--train-steps", type=int, help=fields["train_steps"].description)
    parser.add_argument("--version", default=fields["version"].default, help=fields["version"].description)
    parser.add_argument("--dataset-id", help=fields["dataset_id"].description)
    parser.add_argument(
        "--keep-poor-quality", action="store_true", help=fields["keep_poor_quality"].description
    )
    return parser


def parse_config(args: argparse.Namespace) -> ReachingConfig:
    """The command line as a config; raises :class:`schemas.ArtifactValidationError` listing every problem."""
    try:
        return ReachingConfig.model_validate(
            {
                "task": {
                    "desk_height_m": args.height,
                    "layout": resolve_layout(args.layout),
                    "arm": parse_arm(args.arm),
                    "timing": Timing(),
                },
                "reps": args.reps,
                "seed": args.seed,
                "policy": args.policy,
                "train_steps": args.train_steps,
                "version": args.version,
                "dataset_id": args.dataset_id,
                "keep_poor_quality": args.keep_poor_quality,
            }
        )
    except ValidationError as error:
        raise ArtifactValidationError.from_pydantic(error, "the command line", "ReachingConfig") from None


def command_of(args: argparse.Namespace) -> str:
    """The command that remakes this dataset: ``--height`` and every option given another value than its
    default, in the parser's order (``--out`` left out: where it was written is not how it was made)."""
    options: dict[str, object] = {"--height": f"{args.height:.2f}"}
    for action in build_parser()._actions:
        value = getattr(args, action.dest, None)
        if action.dest not in ("help", "height", "out") and value != action.default:
            options[action.option_strings[0]] = value
    return command_line(PROG, options)


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO, format="%(message)s")
    limit_threads()
    try:
        config = parse_config(args)
        log.info("config: %s", config.model_dump_json())
        run(config, out=args.out, command=command_of(args))
    except (MotionsetsError, ValueError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
