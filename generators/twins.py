"""Synthetic twins of the UE_ADL protocol: each real subject's arm reaching forward and across, by the policy.

    python -m generators.twins [--real-dir DIR] [--subjects ADL001,ADL002] [--reps 5] [--out DIR]

For every subject of the real ``ue-adl`` dataset (published first from ``--real-dir`` when the store lacks it):
- the arm: the subject's measured right upper-arm and forearm lengths, hand 0.108 x height (Winter), mass;
- the start: the database's own onset posture (:data:`motionsets.real.protocol.START_POSTURE_DEG`, medians
  of the 12 subjects), so the fingertip starts where that posture puts it with this subject's arm, and the
  table (0.74 m high) lies at the fingertip's height;
- the layout ``ue-adl-<subject>``: from that start to the forward and the across target of
  :func:`motionsets.real.protocol.protocol_targets` on that table;
- the timing: the subject's own mean right-arm movement time of each task (the real trials run onset to offset);
- one episode per repetition and task, holding the moving point's out phase only, as the real trials do.

Targets the simulated arm cannot track (a straight arm is a singular posture) are pulled in along the table to
``TWIN_REACH_FRACTION`` of the reach; the manifest records by how much. Angles stay in the simulator's convention
(``motionsets-arm-v1``); :func:`motionsets.conventions.sim_to_ue_adl` expresses them in the real data's.
Writes ``reaching-ue-adl-<subject>`` datasets (lower-case subject id).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import mujoco
import numpy as np

import motionsets
from generators.arm import JOINT_NAMES, ArmIndex, build_model, fingertip_position
from generators.envs.reaching_v0 import OBSERVATION_SIZE, ReachingEnv
from generators.policy_io import DeterministicActor, load_policy
from generators.rollout import EpisodeRecord, rollout
from generators.policy_io import BUNDLED_POLICY
from generators.trajectory import PHASE_OUT
from motionsets.channels import SYNTHETIC_CHANNELS, specs
from motionsets.episode import Episode
from motionsets.paths import ue_adl_dir
from motionsets.provenance import make_provenance
from motionsets.ids import twin_dataset_id as twin_id
from motionsets.real.protocol import START_POSTURE_DEG, TABLE_HEIGHT_M, protocol_targets
from motionsets.real.ue_adl import DATASET_ID as REAL_ID
from motionsets.real.ue_adl import SubjectInfo, UEADLConfig, read_subjects
from motionsets.real.ue_adl import run as publish_real
from motionsets.publish import publish_dataset
from motionsets.store import DatasetExistsError, DatasetNotFoundError
from schemas import EpisodeMeta
from schemas.layout import ArmGeometry, Target, TargetLayout, Timing
from schemas.task import ReachingTask
from schemas.variation import TwinVariation

TWIN_REACH_FRACTION = 0.965  # just inside the env's own limit (0.97)
TASK_TARGETS = {"reach_forward": 1, "reach_across": 2}
#: 1.1.0: twins start from the database's onset posture (1.0.0 started from the protocol's fitted start point)
TWIN_VERSION = "1.1.0"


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


def start_fingertip_m(arm: ArmGeometry, posture_deg: tuple[float, ...]) -> np.ndarray:
    """Where ``posture_deg`` (one angle per joint of :data:`JOINT_NAMES`) puts the fingertip, relative to the
    shoulder (m), by MuJoCo's forward kinematics of ``arm``."""
    model = build_model(arm)
    data = mujoco.MjData(model)
    index = ArmIndex(model)
    data.qpos[index.qpos_adr] = np.radians(posture_deg)
    mujoco.mj_kinematics(model, data)
    return fingertip_position(data, index).copy()


def subject_layout(info: SubjectInfo) -> tuple[TargetLayout, ArmGeometry, dict]:
    # the start posture is the database's (the protocol's own start azimuth is far more lateral than the
    # recorded angles, see motionsets.real.protocol); the table lies where that posture puts the fingertip
    posture = tuple(float(START_POSTURE_DEG.get(f"{name}_deg", 0.0)) for name in JOINT_NAMES)
    start = start_fingertip_m(subject_arm(info, 0.5), posture)  # relative to the shoulder: its height is moot
    table_below_shoulder = float(-start[2])
    protocol = protocol_targets(info.upper_arm_m("right"), info.forearm_m("right"), info.hand_m,
                                table_below_shoulder, subject=info.subject)
    arm = subject_arm(info, table_below_shoulder)
    limit = TWIN_REACH_FRACTION * arm.reach_m
    pulled = {}
    targets = []
    for task, target_id in TASK_TARGETS.items():
        wanted = np.array(protocol.forward_m if task == "reach_forward" else protocol.across_m)
        point = _pull_in(wanted, limit)
        pulled[task] = round(float(np.linalg.norm(wanted - point)), 4)
        targets.append(Target(id=target_id, offset_m=tuple(float(v) for v in point - start)))
    layout = TargetLayout(
        name=f"ue-adl-{info.subject.lower()}",
        centre_forward_m=float(start[0]),
        centre_left_m=float(start[1]),
        centre_above_desk_m=0.0,
        targets=tuple(targets),
    )
    # protocol_targets' own start point (its azimuth fit) is not used: the start is the posture's fingertip
    targets_only = protocol.model_dump(mode="json", exclude={"start_m", "start_angles_deg", "start_azimuth_deg",
                                                             "start_elbow_flexion_deg"})
    return layout, arm, {"protocol": targets_only, "pulled_in_m": pulled, "start_posture_deg": posture,
                         "start_m": [round(float(v), 4) for v in start]}


def real_durations(real: motionsets.Dataset, subject: str) -> dict[str, float]:
    """Mean right-arm movement time (s) of each reaching task of ``subject`` in the real data."""
    out = {}
    for task in TASK_TARGETS:
        view = real.filter(subject=subject, task=task, side="right")
        lengths = [episode.meta.n_frames for episode in view.episodes]
        if lengths:
            out[task] = float(np.mean(lengths)) / 100.0
    return out


def out_phase_episodes(record: EpisodeRecord, subject: str, task: str, rep: int) -> Episode:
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
            extra={"twin_of": subject, "mean_tracking_error_cm": round(float(error.mean() * 100), 4),
                   "final_tracking_error_cm": round(float(error[-1] * 100), 4)},
        ),
        channels=channels,
    )


def build_twin(info: SubjectInfo, real: motionsets.Dataset, policy, policy_provenance, reps: int, seed: int,
               version: str, root: Path | None) -> Path:
    layout, arm, geometry_notes = subject_layout(info)
    durations = real_durations(real, info.subject)
    episodes, tracking, timings = [], {}, {}
    for task, target_id in TASK_TARGETS.items():
        if task not in durations:
            continue
        timing = Timing(pause_s=0.5, out_s=round(durations[task], 2), hold_s=0.3, back_s=round(durations[task], 2))
        timings[task] = timing
        task_model = ReachingTask(layout=layout, desk_height_m=TABLE_HEIGHT_M, arm=arm, timing=timing)
        envs = [ReachingEnv.from_task(task_model, target_order=[target_id], initial_noise_rad=0.02,
                                      start_posture_deg=geometry_notes["start_posture_deg"]) for _ in range(reps)]
        records = rollout(policy, envs, seeds=[seed * 1000 + r for r in range(reps)])
        task_episodes = [out_phase_episodes(r, info.subject, task, rep) for rep, r in enumerate(records)]
        episodes += task_episodes
        tracking[task] = round(float(np.mean([e.meta.extra["final_tracking_error_cm"] for e in task_episodes])), 4)
    command = f"python -m generators.twins --subjects {info.subject} --reps {reps} --seed {seed}"
    return publish_dataset(
        dataset_id=twin_id(info.subject),
        version=version,
        episodes=episodes,
        channels=specs(SYNTHETIC_CHANNELS),
        provenance=make_provenance(command, {"subject": info.model_dump(mode="json"), "reps": reps,
                                             "durations_s": durations}, [seed], policy=policy_provenance),
        variation=TwinVariation(twin_of=info.subject, desk_height_m=TABLE_HEIGHT_M, layout=layout, arm=arm,
                                timings=timings, geometry=geometry_notes, final_tracking_error_cm=tracking),
        description=(f"Synthetic twin of UE_ADL subject {info.subject}'s right arm: reach forward and reach across "
                     f"from the database's median onset posture, {reps} repetitions each, out phase only, by the SAC "
                     "policy in MuJoCo at 100 Hz; angles in the simulator's convention motionsets-arm-v1."),
        license="MIT",
        root=root,
    )


def load_or_publish_real(real_dir: Path | None, root: Path | None) -> motionsets.Dataset:
    try:
        return motionsets.load(REAL_ID, root=root)
    except DatasetNotFoundError:
        publish_real(UEADLConfig(real_dir=str(real_dir) if real_dir else None,
                                 root=str(root) if root else None))
        return motionsets.load(REAL_ID, root=root)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m generators.twins", description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--real-dir", type=Path, help="UE_ADLdatabase folder (default $MOTIONSETS_UE_ADL_DIR)")
    parser.add_argument("--subjects", help="comma-separated subject ids (default: every subject of the real data)")
    parser.add_argument("--reps", type=int, default=5, help="repetitions per task (the database has 5 trials)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--policy", type=Path, default=BUNDLED_POLICY)
    parser.add_argument("--version", default=TWIN_VERSION)
    parser.add_argument("--out", type=Path, help="data root (default $MOTIONSETS_DATA_ROOT)")
    args = parser.parse_args(argv)
    try:
        if args.reps < 1:
            raise ValueError(f"--reps must be >= 1, got {args.reps}")
        real_dir = ue_adl_dir(args.real_dir)
        subjects = read_subjects(real_dir)
        real = load_or_publish_real(real_dir, args.out)
        wanted = args.subjects.split(",") if args.subjects else sorted({m.subject for m in real.manifest.episodes})
        unknown = [s for s in wanted if s not in subjects]
        if unknown:
            raise ValueError(f"subjects {unknown} are not in {real_dir}/ADLinfo.xlsx; it has {sorted(subjects)}")
        model, provenance = load_policy(args.policy, OBSERVATION_SIZE)
        policy = DeterministicActor(model)
        for subject in wanted:
            try:
                path = build_twin(subjects[subject], real, policy, provenance, args.reps, args.seed, args.version,
                                  args.out)
            except DatasetExistsError as error:
                print(f"{subject}: {error}", file=sys.stderr)
                continue
            manifest = motionsets.load(path).manifest
            print(f"{subject}: {path}  final tracking error (cm) {manifest.variation.final_tracking_error_cm}")
    except (ValueError, FileNotFoundError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
