"""Synthetic twins of the UE_ADL protocol: each real subject's arm reaching forward and across, by the policy.

    python -m generators.twins [--real-dir DIR] [--markers-dir DIR] [--subjects ADL001,ADL002] [--reps 5]
                               [--point-path measured_path] [--motor-noise K] [--out DIR]

The twin of subject S takes S's anthropometrics and nothing else of S: everything that comes from recordings
is computed at run time, leave-subject-out, from the *other* subjects of the data given
(:mod:`motionsets.real.twin_geometry`), scaled to S's arm (lengths as fractions of the arm):

- the arm: S's upper-arm and forearm lengths (``ADLinfo.xlsx``), hand 0.108 x S's height (Winter), S's mass;
- the start: the other subjects' fingertip at movement onset (markers), pooled over both tasks; the table
  (0.74 m high) lies under it, so the shoulder sits that far above the table;
- the targets: on the table, in the other subjects' direction from the shoulder, at their reach (fingertip to
  the moving shoulder / arm), pulled in along the table to ``TWIN_REACH_FRACTION`` of the reach where the
  simulated arm (fixed shoulder, singular when straight) cannot follow; the manifest says by how much;
- the timing and the path: the other subjects' movement time; the moving point goes out along their mean
  fingertip path (``--point-path measured_path``: progress along the chord, i.e. the speed profile, and the
  lift off the table, as fractions of the chord), or along a straight line at their speed profile
  (``measured_profile``), or a straight minimum-jerk line (``minimum_jerk``). The policy never sees a human
  joint angle: only the hand's path is cloned;
- the start posture that seeds the inverse kinematics of the start: the other subjects' onset posture in the
  real angle dataset (``ue-adl``, published first from ``--real-dir`` when the store lacks it); the out phase
  starts from it (``--pause-s 0``), as a real trial starts at its onset;
- variability (``--start-jitter``, ``--target-jitter``, ``--timing-jitter``, ``--path-jitter``,
  ``--motor-noise``): each repetition's start, target and movement time drawn around the nominal ones with the
  other subjects' within-subject spread, and its path deviating from the nominal one as a randomly drawn trial
  of another subject deviates from that subject's mean path (each times the factor given); signal-dependent
  motor noise in the env's actions. Seeded (per subject, task and repetition) and reproducible; all zero gives
  identical repetitions (but for ``--initial-noise-rad``).

One episode per repetition and task, holding the moving point's out phase only, as the real trials do. The
manifest's ``variation`` (:class:`schemas.variation.TwinVariation`) records the sources (which subjects,
which statistics) and the variability. Angles stay in the simulator's convention (``motionsets-arm-v1``);
:func:`motionsets.conventions.sim_to_ue_adl` expresses them in the real data's. Writes
``reaching-ue-adl-<subject>`` datasets (lower-case subject id).
"""

from __future__ import annotations

import argparse
import json
import sys
import zlib
from dataclasses import dataclass
from pathlib import Path
from typing import Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

import motionsets
from generators.arm import JOINT_NAMES
from generators.envs.reaching_v0 import OBSERVATION_SIZE, ReachingEnv
from generators.policy_io import BUNDLED_POLICY, DeterministicActor, load_policy
from generators.quality import training_distribution_problems
from generators.rollout import EpisodeRecord, rollout
from generators.trajectory import PHASE_OUT
from motionsets.channels import SYNTHETIC_CHANNELS, specs
from motionsets.commands import add_config_arguments, command_line, config_from_arguments
from motionsets.episode import Episode
from motionsets.ids import twin_dataset_id as twin_id
from motionsets.paths import ue_adl_dir
from motionsets.provenance import make_provenance
from motionsets.publish import publish_dataset
from motionsets.real.protocol import TABLE_HEIGHT_M, estimate_start_posture
from motionsets.real.twin_geometry import (
    LeaveSubjectOut,
    MeasuredReach,
    leave_subject_out,
    read_measured_reaches,
)
from motionsets.real.ue_adl import DATASET_ID as REAL_ID
from motionsets.real.ue_adl import SubjectInfo, UEADLConfig, read_subjects
from motionsets.real.ue_adl import run as publish_real
from motionsets.store import DatasetExistsError, DatasetNotFoundError, check_publishable, read_manifest
from schemas import ArtifactValidationError, EpisodeMeta, MotionsetsError
from schemas.layout import ArmGeometry, Target, TargetLayout, Timing
from schemas.policy import TrainConfig
from schemas.task import ReachingTask
from schemas.variation import TwinSources, TwinTracking, TwinVariability, TwinVariation

TWIN_REACH_FRACTION = 0.965  # just inside the env's own limit (0.97)
TASK_TARGETS = {"reach_forward": 1, "reach_across": 2}
#: 2.0.0: start, table, targets, timing and path from the other subjects' markers (leave-subject-out),
#: repetitions that vary; 1.1.0: start from the database's onset posture; 1.0.0: the protocol's fitted start
TWIN_VERSION = "2.0.0"
ANTHROPOMETRICS = (
    "ADLinfo.xlsx of the subject itself: right upper-arm and forearm lengths, body mass; hand = 0.108 x height "
    "(Winter 2009); nothing of its recordings"
)
PointPath = Literal["minimum_jerk", "measured_profile", "measured_path"]


class TwinsConfig(BaseModel):
    """Configuration of ``python -m generators.twins`` (field descriptions are the command's help)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    real_dir: str | None = Field(
        default=None, description="UE_ADLdatabase folder (default $MOTIONSETS_UE_ADL_DIR)"
    )
    markers_dir: str | None = Field(
        default=None, description="UE_ADL marker recordings (default $MOTIONSETS_UE_ADL_MARKERS_DIR)"
    )
    subjects: str | None = Field(
        default=None, description="comma-separated subject ids (default: every subject of the real data)"
    )
    reps: int = Field(default=5, ge=1, le=100, description="repetitions per task (the database has 5 trials)")
    seed: int = Field(default=0, ge=0, description="seed of the rollouts and of the repetitions' draws")
    policy: str = Field(default=str(BUNDLED_POLICY), description="the SAC policy (.zip)")
    version: str = Field(default=TWIN_VERSION, description="version of the datasets written")
    out: str | None = Field(default=None, description="data root (default $MOTIONSETS_DATA_ROOT)")
    point_path: PointPath = Field(
        default="measured_path", description="how the moving point goes out (see the module doc)"
    )
    pause_s: float = Field(
        default=0.0,
        ge=0.0,
        le=5.0,
        description="rest before the out phase (s); 0: the out phase starts from the start posture itself, as a "
        "real trial starts at its onset (during a rest the policy turns the palm down)",
    )
    motor_noise: float = Field(
        default=0.0, ge=0.0, le=2.0, description="signal-dependent motor noise: sd = k |action|"
    )
    start_jitter: float = Field(default=1.0, ge=0.0, le=5.0, description="x the other subjects' start spread")
    target_jitter: float = Field(
        default=1.0, ge=0.0, le=5.0, description="x the other subjects' target spread"
    )
    timing_jitter: float = Field(
        default=1.0, ge=0.0, le=5.0, description="x the other subjects' movement-time cv"
    )
    path_jitter: float = Field(
        default=1.0, ge=0.0, le=5.0, description="x one other subject's trial-to-trial path deviation (drawn)"
    )
    initial_noise_rad: float = Field(
        default=0.0,
        ge=0.0,
        le=0.5,
        description="sd of noise added to the start posture's joint angles (rad; 1.x twins used 0.02): it moves the "
        "fingertip off the measured start, whose spread start_jitter draws instead",
    )

    def variability(self) -> TwinVariability:
        return TwinVariability(
            motor_noise=self.motor_noise,
            start_jitter=self.start_jitter,
            target_jitter=self.target_jitter,
            timing_jitter=self.timing_jitter,
            path_jitter=self.path_jitter,
            initial_noise_rad=self.initial_noise_rad,
            seed=self.seed,
        )


# -- the plan of one twin: pure geometry, no physics ----------------------------------------------------------
def subject_arm(info: SubjectInfo, table_below_shoulder_m: float) -> ArmGeometry:
    return ArmGeometry(
        upper_arm_m=round(info.upper_arm_m("right"), 4),
        forearm_m=round(info.forearm_m("right"), 4),
        hand_m=round(info.hand_m, 4),
        body_mass_kg=info.mass_kg,
        shoulder_height_m=round(TABLE_HEIGHT_M + table_below_shoulder_m, 4),
    )


def _pull_in(point: np.ndarray, limit_m: float) -> np.ndarray:
    """Move a point on the table toward the shoulder (horizontally) until it lies within ``limit_m``."""
    if np.linalg.norm(point) <= limit_m:
        return point
    horizontal = np.sqrt(max(limit_m**2 - point[2] ** 2, 0.0))
    direction = point[:2] / np.linalg.norm(point[:2])
    return np.array([*(direction * horizontal), point[2]])


def measured_target_m(
    heading_deg: float, reach_fraction: float, table_below_m: float, reach_m: float
) -> np.ndarray:
    """The point on the table ``table_below_m`` under the shoulder, ``reach_fraction`` x ``reach_m`` from it, in
    the horizontal direction ``heading_deg`` (from x forward towards y left)."""
    distance = reach_fraction * reach_m
    horizontal = np.sqrt(max(distance**2 - table_below_m**2, 0.0))
    heading = np.radians(heading_deg)
    return np.array([horizontal * np.cos(heading), horizontal * np.sin(heading), -table_below_m])


@dataclass(frozen=True)
class RepetitionPlan:
    """One repetition of one task: the task the env runs and what was drawn for it."""

    task: ReachingTask
    start_offset_m: tuple[float, float, float]
    target_offset_m: tuple[float, float, float]
    pulled_in_m: float
    out_s: float
    #: the moving point's out path (None: the straight minimum-jerk line) and the donor trial whose deviation
    #: from its donor's mean path it adds (None: none)
    out_path_shape: tuple[tuple[float, float, float], ...] | None
    path_residual_of: str | None


@dataclass(frozen=True)
class TwinPlan:
    """Everything a twin is made of, before any physics: what the test of leave-subject-out compares."""

    subject: str
    arm: ArmGeometry
    layout: TargetLayout
    sources: TwinSources
    start_m: tuple[float, float, float]
    targets_m: dict[str, tuple[float, float, float]]
    pulled_in_m: dict[str, float]
    timings: dict[str, Timing]
    repetitions: dict[str, tuple[RepetitionPlan, ...]]

    @property
    def start_posture_deg(self) -> tuple[float, ...]:
        """The inverse kinematics' seed, one angle per joint of :data:`JOINT_NAMES` (the wrist straight)."""
        posture = self.sources.start_posture_deg
        return tuple(float(posture.get(f"{name}_deg", 0.0)) for name in JOINT_NAMES)


def _point_shape(
    shape: np.ndarray | None, point_path: PointPath
) -> tuple[tuple[float, float, float], ...] | None:
    """The out path the env follows: None for the straight minimum-jerk line; ``measured_profile`` keeps only
    the progress along the chord (the speed profile) of ``shape``."""
    if point_path == "minimum_jerk" or shape is None:
        return None
    if point_path == "measured_profile":
        shape = np.column_stack([shape[:, 0], np.zeros(len(shape)), np.zeros(len(shape))])
    return tuple((round(float(a), 5), round(float(b), 5), round(float(c), 5)) for a, b, c in shape)


def _rep_rng(seed: int, subject: str, task: str) -> np.random.Generator:
    """The draws of one (subject, task): independent of which other subjects or tasks are built."""
    return np.random.default_rng([seed, zlib.crc32(subject.encode()), zlib.crc32(task.encode())])


def _layout(subject: str, start: np.ndarray, targets: dict[int, np.ndarray]) -> TargetLayout:
    """The layout of a twin: centre = the start (on the table), targets relative to it."""
    return TargetLayout(
        name=f"ue-adl-{subject.lower()}",
        centre_forward_m=float(start[0]),
        centre_left_m=float(start[1]),
        centre_above_desk_m=0.0,
        targets=tuple(
            Target(id=i, offset_m=tuple(float(v) for v in point - start)) for i, point in targets.items()
        ),
    )


def _draw_repetition(
    rng: np.random.Generator,
    subject: str,
    task: str,
    geometry: LeaveSubjectOut,
    nominal: tuple[np.ndarray, np.ndarray, Timing],
    arm: ArmGeometry,
    config: TwinsConfig,
) -> RepetitionPlan:
    """One repetition around the ``nominal`` (start, target, timing): start and target drawn with the donors'
    within-subject sd (horizontally: both stay on the table), movement time log-normally with their cv, and the
    path's deviation of one donor trial drawn at random. Every number is drawn whatever the factors, in a fixed
    order, so that changing one factor leaves the others' draws as they were."""
    start, target, timing = nominal
    src, reach = geometry.tasks[task], arm.reach_m
    z_start, z_target, z_time = rng.standard_normal(2), rng.standard_normal(2), float(rng.standard_normal())
    residuals = geometry.path_residuals[task]
    residual_index = int(rng.integers(len(residuals))) if residuals else None
    shape, residual_of = np.array(src.path_shape), None
    if residual_index is not None and config.path_jitter > 0 and config.point_path != "minimum_jerk":
        residual_of, residual = residuals[residual_index]
        shape = shape + config.path_jitter * np.array(residual)
    start_offset = np.zeros(3)
    start_offset[:2] = (
        config.start_jitter * np.array(geometry.start.start_sd_fraction_of_arm[:2]) * reach * z_start
    )
    wanted = target.copy()
    wanted[:2] += config.target_jitter * np.array(src.target_sd_fraction_of_arm[:2]) * reach * z_target
    rep_target = _pull_in(wanted, TWIN_REACH_FRACTION * reach)
    out_s = round(float(timing.out_s * np.exp(config.timing_jitter * src.movement_time_cv * z_time)), 2)
    layout = _layout(subject, start + start_offset, {TASK_TARGETS[task]: rep_target})
    return RepetitionPlan(
        task=ReachingTask(
            layout=layout,
            desk_height_m=TABLE_HEIGHT_M,
            arm=arm,
            timing=timing.model_copy(update={"out_s": out_s, "back_s": out_s}),
        ),
        start_offset_m=tuple(round(float(v), 5) for v in start_offset),
        target_offset_m=tuple(round(float(v), 5) for v in rep_target - target),
        pulled_in_m=round(float(np.linalg.norm(wanted - rep_target)), 5),
        out_s=out_s,
        out_path_shape=_point_shape(shape, config.point_path),
        path_residual_of=residual_of,
    )


def plan_twin(
    info: SubjectInfo,
    geometry: LeaveSubjectOut,
    start_posture: tuple[dict[str, float], tuple[str, ...]],
    config: TwinsConfig,
    markers_name: str,
    real_dataset: str,
) -> TwinPlan:
    """The twin of ``info.subject``: its arm from ``info``; start, table, targets, timing and path from the other
    subjects' statistics ``geometry`` scaled to that arm; the start posture ``start_posture`` (posture, donors)
    as the seed of the start's inverse kinematics. Raises ValueError when either comes from the subject itself."""
    if info.subject in geometry.donors or info.subject in start_posture[1]:
        raise ValueError(
            f"the twin of {info.subject} must not take anything from {info.subject}'s recordings"
        )
    # the reach depends on the lengths alone, not on the shoulder's height above the table
    reach = subject_arm(info, 0.5).reach_m
    table_below = round(geometry.start.table_below_shoulder_fraction_of_arm * reach, 4)
    arm = subject_arm(info, table_below)
    start = np.array(geometry.start.start_fraction_of_arm) * reach
    start[2] = -table_below  # on the table (the same number, rounded)
    targets, pulled, timings, repetitions = {}, {}, {}, {}
    for task in TASK_TARGETS:
        src = geometry.tasks[task]
        wanted = measured_target_m(
            src.target_heading_deg, src.target_reach_fraction_of_arm, table_below, reach
        )
        target = _pull_in(wanted, TWIN_REACH_FRACTION * reach)
        targets[task] = target
        pulled[task] = round(float(np.linalg.norm(wanted - target)), 4)
        timings[task] = Timing(
            pause_s=config.pause_s,
            out_s=round(src.movement_time_s, 2),
            hold_s=0.3,
            back_s=round(src.movement_time_s, 2),
        )
        rng = _rep_rng(config.seed, info.subject, task)
        repetitions[task] = tuple(
            _draw_repetition(rng, info.subject, task, geometry, (start, target, timings[task]), arm, config)
            for _ in range(config.reps)
        )
    posture, posture_donors = start_posture
    sources = TwinSources(
        anthropometrics=ANTHROPOMETRICS,
        markers=markers_name,
        donors=geometry.donors,
        start=geometry.start,
        tasks=dict(geometry.tasks),
        start_posture_deg=posture,
        start_posture_donors=posture_donors,
        real_dataset=real_dataset,
        point_path=config.point_path,
    )
    return TwinPlan(
        subject=info.subject,
        arm=arm,
        layout=_layout(info.subject, start, {TASK_TARGETS[t]: p for t, p in targets.items()}),
        sources=sources,
        start_m=tuple(round(float(v), 4) for v in start),
        targets_m={t: tuple(round(float(v), 4) for v in p) for t, p in targets.items()},
        pulled_in_m=pulled,
        timings=timings,
        repetitions=repetitions,
    )


# -- building: rollouts and the dataset ------------------------------------------------------------------------
def out_phase_episode(
    record: EpisodeRecord, subject: str, task: str, rep: int, plan: RepetitionPlan
) -> Episode:
    rows = record.phase == PHASE_OUT
    channels = record.channels(rows)
    error = record.tracking_error_m[rows]
    return Episode(
        meta=EpisodeMeta(
            episode_id=f"{task}-rep{rep:02d}",
            task=task,
            target_id=TASK_TARGETS[task],
            subject=subject,
            side="right",
            trial=rep + 1,
            rep=rep,
            source="synthetic",
            extra={
                "twin_of": subject,
                "mean_tracking_error_cm": round(float(error.mean() * 100), 4),
                "final_tracking_error_cm": round(float(error[-1] * 100), 4),
                "start_offset_x_cm": round(100 * plan.start_offset_m[0], 3),
                "start_offset_y_cm": round(100 * plan.start_offset_m[1], 3),
                "target_offset_x_cm": round(100 * plan.target_offset_m[0], 3),
                "target_offset_y_cm": round(100 * plan.target_offset_m[1], 3),
                "out_s": plan.out_s,
                "path_residual_of": plan.path_residual_of or "none",
            },
        ),
        channels=channels,
    )


def out_phase_tracking(
    records: list[EpisodeRecord], tasks: list[ReachingTask], train_config: TrainConfig | None
) -> TwinTracking:
    """Tracking of the out phase (what the twin keeps) over the repetitions of one task, and whether each
    repetition's task lies inside what the policy was trained on (its provenance's training config)."""
    rows = [r.phase == PHASE_OUT for r in records]
    per_rep = [r.tracking_error_m[m] * 100 for r, m in zip(records, rows, strict=True)]
    errors = np.concatenate(per_rep)
    palm = np.concatenate([r.palm_err_deg[m] for r, m in zip(records, rows, strict=True)])
    outside = sorted(
        {problem for task in tasks for problem in training_distribution_problems(task, train_config)}
    )
    return TwinTracking(
        mean_error_cm=round(float(errors.mean()), 4),
        p95_error_cm=round(float(np.percentile(errors, 95)), 4),
        final_error_cm=round(float(np.mean([e[-1] for e in per_rep])), 4),
        worst_repetition_mean_error_cm=round(float(max(e.mean() for e in per_rep)), 4),
        mean_palm_err_deg=round(float(palm.mean()), 4),
        outside_training_distribution=outside,
    )


def rollout_twin(plan: TwinPlan, policy, config: TwinsConfig) -> dict[str, list[EpisodeRecord]]:
    """Every repetition of every task, one batched rollout per task."""
    out = {}
    for task, target_id in TASK_TARGETS.items():
        envs = [
            ReachingEnv.from_task(
                rep.task,
                target_order=[target_id],
                initial_noise_rad=config.initial_noise_rad,
                start_posture_deg=plan.start_posture_deg,
                motor_noise=config.motor_noise,
                out_path_shape=None if rep.out_path_shape is None else np.array(rep.out_path_shape),
            )
            for rep in plan.repetitions[task]
        ]
        out[task] = rollout(policy, envs, seeds=[config.seed * 1000 + r for r in range(len(envs))])
    return out


def _twin_command(config: TwinsConfig, subject: str) -> str:
    options = {
        "--subjects": subject,
        "--reps": config.reps,
        "--seed": config.seed,
        "--point-path": config.point_path,
        "--pause-s": config.pause_s,
        "--motor-noise": config.motor_noise,
        "--start-jitter": config.start_jitter,
        "--target-jitter": config.target_jitter,
        "--timing-jitter": config.timing_jitter,
        "--path-jitter": config.path_jitter,
        "--initial-noise-rad": config.initial_noise_rad,
        "--policy": None if config.policy == str(BUNDLED_POLICY) else config.policy,
        "--version": None if config.version == TWIN_VERSION else config.version,
    }
    return command_line("generators.twins", options)


def build_twin(
    plan: TwinPlan,
    info: SubjectInfo,
    policy,
    policy_provenance,
    config: TwinsConfig,
    train_config: TrainConfig | None,
) -> Path:
    records = rollout_twin(plan, policy, config)
    episodes, tracking, final = [], {}, {}
    for task, task_records in records.items():
        task_episodes = [
            out_phase_episode(r, plan.subject, task, rep, plan.repetitions[task][rep])
            for rep, r in enumerate(task_records)
        ]
        episodes += task_episodes
        tracking[task] = out_phase_tracking(
            task_records, [rep.task for rep in plan.repetitions[task]], train_config
        )
        final[task] = tracking[task].final_error_cm
    geometry_notes = {
        "start_m": list(plan.start_m),
        "targets_m": {t: list(v) for t, v in plan.targets_m.items()},
        "pulled_in_m": plan.pulled_in_m,
        "table_below_shoulder_m": round(-plan.start_m[2], 4),
        "reach_m": round(plan.arm.reach_m, 4),
        "reach_fraction_limit": TWIN_REACH_FRACTION,
    }
    donors = ", ".join(plan.sources.donors)
    return publish_dataset(
        dataset_id=twin_id(plan.subject),
        version=config.version,
        episodes=episodes,
        channels=specs(SYNTHETIC_CHANNELS),
        provenance=make_provenance(
            _twin_command(config, plan.subject),
            {"config": config.model_dump(mode="json"), "subject": info.model_dump(mode="json")},
            [config.seed],
            policy=policy_provenance,
        ),
        variation=TwinVariation(
            twin_of=plan.subject,
            desk_height_m=TABLE_HEIGHT_M,
            layout=plan.layout,
            arm=plan.arm,
            timings=plan.timings,
            geometry=geometry_notes,
            final_tracking_error_cm=final,
            sources=plan.sources,
            variability=config.variability(),
            tracking=tracking,
        ),
        description=(
            f"Synthetic twin of UE_ADL subject {plan.subject}'s right arm: reach forward and reach across, "
            f"{config.reps} repetitions each, out phase only, by the SAC policy in MuJoCo at 100 Hz; the subject's "
            f"own arm lengths and mass; start, table, targets, movement time and the moving point's path "
            f"({config.point_path}) from the marker recordings of the other subjects ({donors}), scaled to this "
            f"arm, never from {plan.subject}'s own; angles in the simulator's convention motionsets-arm-v1."
        ),
        license="MIT",
        root=Path(config.out) if config.out else None,
    )


def load_or_publish_real(real_dir: Path | None, root: Path | None) -> motionsets.Dataset:
    try:
        return motionsets.load(REAL_ID, root=root)
    except DatasetNotFoundError:
        publish_real(
            UEADLConfig(real_dir=str(real_dir) if real_dir else None, root=str(root) if root else None)
        )
        return motionsets.load(REAL_ID, root=root)


@dataclass(frozen=True)
class TwinInputs:
    """What every twin of a run is planned from (read once): the subjects' table, the marker trials, the real
    angle dataset's episodes."""

    subjects: dict[str, SubjectInfo]
    reaches: list[MeasuredReach]
    markers_name: str
    real_episodes: list
    real_dataset: str


def read_inputs(config: TwinsConfig) -> TwinInputs:
    """The subjects' table, the marker trials (their problems printed) and the real angle dataset (published
    into the store first when it lacks it), read in the order of their cost, so a missing folder costs nothing."""
    real_dir = ue_adl_dir(config.real_dir)
    subjects = read_subjects(real_dir)
    reaches, problems, markers_name = read_measured_reaches(config.markers_dir)
    for problem in problems:
        print(f"markers: {problem}", file=sys.stderr)
    real = load_or_publish_real(real_dir, Path(config.out) if config.out else None)
    view = real.filter(side="right")
    episodes = [e for e in view.episodes if e.meta.task in TASK_TARGETS]
    return TwinInputs(
        subjects=subjects,
        reaches=reaches,
        markers_name=markers_name,
        real_episodes=episodes,
        real_dataset=f"{real.dataset_id}@{real.version}",
    )


def plan_from_inputs(inputs: TwinInputs, subject: str, config: TwinsConfig) -> TwinPlan:
    """The plan of ``subject``'s twin: leave-subject-out statistics of the markers and the start posture."""
    geometry = leave_subject_out(inputs.reaches, subject, TASK_TARGETS)
    posture = estimate_start_posture(inputs.real_episodes, side="right", exclude=(subject,))
    return plan_twin(
        inputs.subjects[subject], geometry, posture, config, inputs.markers_name, inputs.real_dataset
    )


def run(config: TwinsConfig) -> list[Path]:
    """Build the twin of every subject asked for (every subject of the real data by default). Every check runs
    before the rollouts: a twin whose version is already published is reported and skipped."""
    inputs = read_inputs(config)
    wanted = (
        config.subjects.split(",")
        if config.subjects
        else sorted({e.meta.subject for e in inputs.real_episodes})
    )
    unknown = [s for s in wanted if s not in inputs.subjects]
    if unknown:
        raise ValueError(
            f"subjects {unknown} are not in the real data's ADLinfo.xlsx; it has {sorted(inputs.subjects)}"
        )
    root = Path(config.out) if config.out else None
    todo = []
    for subject in wanted:
        try:
            check_publishable(str(twin_id(subject)), config.version, root)
        except DatasetExistsError as error:
            print(f"{subject}: {error}", file=sys.stderr)
            continue
        todo.append(subject)
    plans = {s: plan_from_inputs(inputs, s, config) for s in todo}
    model, provenance = load_policy(Path(config.policy), OBSERVATION_SIZE)
    # load_policy hands the provenance back as JSON: its training config, parsed, says what the policy covers
    train_config = TrainConfig.model_validate(provenance["config"]) if provenance is not None else None
    policy = DeterministicActor(model)
    paths = []
    for subject, plan in plans.items():
        path = build_twin(plan, inputs.subjects[subject], policy, provenance, config, train_config)
        variation = read_manifest(path).variation  # written just now: its files need no second hashing
        tracking = {t: f"{s.mean_error_cm:.2f}/{s.p95_error_cm:.2f}" for t, s in variation.tracking.items()}
        print(
            f"{subject}: {path}  out-phase tracking error mean/p95 (cm) {tracking}  pulled in (m) "
            f"{plan.pulled_in_m}"
        )
        for task, summary in variation.tracking.items():
            for problem in summary.outside_training_distribution:
                print(
                    f"{subject} {task}: outside the policy's training distribution: {problem}",
                    file=sys.stderr,
                )
        paths.append(path)
    return paths


def parser() -> argparse.ArgumentParser:
    out = argparse.ArgumentParser(
        prog="python -m generators.twins",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    add_config_arguments(out, TwinsConfig)
    return out


def main(argv: list[str] | None = None) -> int:
    try:
        config = config_from_arguments(TwinsConfig, parser().parse_args(argv))
        print(json.dumps({"config": config.model_dump(mode="json")}), flush=True)
        run(config)
    except (ValueError, FileNotFoundError, MotionsetsError, ArtifactValidationError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
