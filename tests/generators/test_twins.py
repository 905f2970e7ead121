"""Synthetic twins of UE_ADL subjects (needs the real data: ../shared/realdata/ue_adl and ue_adl_markers, or
MOTIONSETS_UE_ADL_DIR and MOTIONSETS_UE_ADL_MARKERS_DIR)."""

import shutil
from pathlib import Path

import numpy as np
import pytest

import motionsets
from generators.envs.reaching_v0 import OBSERVATION_SIZE
from generators.policy_io import BUNDLED_POLICY, DeterministicActor, load_policy
from generators.twins import (
    TABLE_HEIGHT_M,
    TASK_TARGETS,
    TWIN_REACH_FRACTION,
    TwinInputs,
    TwinsConfig,
    main,
    plan_from_inputs,
    rollout_twin,
    twin_id,
)
from motionsets.paths import RealDataNotFoundError, ue_adl_dir, ue_adl_markers_dir
from motionsets.real.twin_geometry import read_measured_reaches
from motionsets.real.ue_adl import import_ue_adl, read_subjects

SUBJECT = "ADL003"
OTHER = "ADL002"


@pytest.fixture(scope="module")
def real_dirs() -> tuple[Path, Path]:
    try:
        return ue_adl_dir(), ue_adl_markers_dir()
    except RealDataNotFoundError as error:  # absent on a machine without the database
        pytest.skip(f"UE_ADL data not available: {error}")


def _inputs(angles_dir: Path, markers_dir: Path) -> TwinInputs:
    reaches, _, name = read_measured_reaches(markers_dir)
    return TwinInputs(
        subjects=read_subjects(angles_dir),
        reaches=reaches,
        markers_name=name,
        real_episodes=import_ue_adl(angles_dir).episodes,
        real_dataset="ue-adl@test",
    )


@pytest.fixture(scope="module")
def inputs(real_dirs) -> TwinInputs:
    return _inputs(*real_dirs)


@pytest.fixture(scope="module")
def policy():
    model, _ = load_policy(BUNDLED_POLICY, OBSERVATION_SIZE)
    return DeterministicActor(model)


def _with_recordings_replaced(source: Path, target: Path, subject: str, by: str, pattern: str) -> Path:
    """A copy of ``source`` (links to its subject folders) in which ``subject``'s folder holds ``by``'s files
    under ``subject``'s names: the subject's own recordings are changed, everything else is as it was."""
    target.mkdir()
    for entry in source.iterdir():
        if entry.name != subject:
            (target / entry.name).symlink_to(entry)
    (target / subject).mkdir()
    for f in (source / by).glob(pattern):
        shutil.copy(f, target / subject / f.name.replace(by, subject))
    return target


def _starts(inputs: TwinInputs) -> list:
    return [r.start_m.tolist() for r in inputs.reaches if r.subject == SUBJECT] + [
        e.channels["elbow_flexion_deg"][0] for e in inputs.real_episodes if e.meta.subject == SUBJECT
    ]


def test_changing_a_subjects_recordings_leaves_its_twin_unchanged(real_dirs, inputs, tmp_path):
    angles_dir, markers_dir = real_dirs
    changed = _inputs(  # under the same folder names: the manifest names the marker folder
        _with_recordings_replaced(angles_dir, tmp_path / angles_dir.name, SUBJECT, OTHER, "*angles.csv"),
        _with_recordings_replaced(markers_dir, tmp_path / markers_dir.name, SUBJECT, OTHER, "*.csv"),
    )
    # the subject's recordings did change (its marker trials and its angle files)
    assert _starts(changed) and _starts(changed) != _starts(inputs)
    config = TwinsConfig(reps=3)
    plan = plan_from_inputs(inputs, SUBJECT, config)
    assert plan_from_inputs(changed, SUBJECT, config) == plan
    # ... and the test can see a change: another subject's twin takes from SUBJECT, and moves
    assert plan_from_inputs(changed, OTHER, config) != plan_from_inputs(inputs, OTHER, config)


def test_the_twin_takes_its_arm_from_its_subject_and_the_rest_from_the_others(inputs):
    info = inputs.subjects[SUBJECT]
    plan = plan_from_inputs(inputs, SUBJECT, TwinsConfig())
    arm, sources = plan.arm, plan.sources
    assert arm.upper_arm_m == pytest.approx(info.upper_arm_m("right"), abs=1e-4)
    assert arm.forearm_m == pytest.approx(info.forearm_m("right"), abs=1e-4)
    assert arm.hand_m == pytest.approx(0.108 * info.height_m, abs=1e-4)
    others = sorted({r.subject for r in inputs.reaches} - {SUBJECT})
    assert list(sources.donors) == others and SUBJECT not in sources.start_posture_donors
    recorded = {e.meta.subject for e in inputs.real_episodes}
    assert list(sources.start_posture_donors) == sorted(recorded - {SUBJECT})
    # the start: the others' fraction of the arm, times this arm; the table lies under it
    start = np.array(plan.start_m)
    assert start == pytest.approx(np.array(sources.start.start_fraction_of_arm) * arm.reach_m, abs=1e-3)
    assert arm.shoulder_height_m == pytest.approx(TABLE_HEIGHT_M - start[2], abs=1e-3)
    assert (plan.layout.centre_forward_m, plan.layout.centre_left_m) == pytest.approx(
        (start[0], start[1]), abs=1e-4
    )
    for task, target_id in TASK_TARGETS.items():
        target = np.array(plan.targets_m[task])
        assert target[2] == pytest.approx(start[2])  # on the table
        src = sources.tasks[task]
        wanted = src.target_reach_fraction_of_arm * arm.reach_m
        assert np.linalg.norm(target) == pytest.approx(
            min(wanted, TWIN_REACH_FRACTION * arm.reach_m), abs=1e-3
        )
        assert np.degrees(np.arctan2(target[1], target[0])) == pytest.approx(src.target_heading_deg, abs=0.01)
        assert plan.timings[task].out_s == pytest.approx(src.movement_time_s, abs=0.005)
        offset = next(t for t in plan.layout.targets if t.id == target_id).offset_m
        assert np.array(offset) == pytest.approx(target - start, abs=1e-4)
    assert plan.targets_m["reach_across"][1] > plan.targets_m["reach_forward"][1] + 0.1  # across goes left
    assert plan.start_posture_deg[5:] == (0.0, 0.0)  # the wrist starts straight


def test_repetitions_are_drawn_reproducibly_around_the_nominal_twin(inputs):
    plan = plan_from_inputs(inputs, SUBJECT, TwinsConfig(reps=4, seed=1))
    assert plan == plan_from_inputs(inputs, SUBJECT, TwinsConfig(reps=4, seed=1))
    assert plan != plan_from_inputs(inputs, SUBJECT, TwinsConfig(reps=4, seed=2))
    reps = plan.repetitions["reach_forward"]
    assert len({r.out_s for r in reps}) > 1 and len({r.start_offset_m for r in reps}) == 4
    assert all(r.start_offset_m[2] == 0 and r.target_offset_m[2] == 0 for r in reps)  # both stay on the table
    sd = np.array(plan.sources.start.start_sd_fraction_of_arm) * plan.arm.reach_m
    assert all(abs(r.start_offset_m[0]) < 4 * sd[0] for r in reps)
    assert all(r.path_residual_of and not r.path_residual_of.startswith(SUBJECT) for r in reps)
    # the first repetitions do not depend on how many are drawn
    assert (
        plan_from_inputs(inputs, SUBJECT, TwinsConfig(reps=2, seed=1)).repetitions["reach_forward"]
        == reps[:2]
    )


def test_no_variability_gives_identical_repetitions_and_noise_reproducible_ones(inputs, policy):
    still = TwinsConfig(reps=2, start_jitter=0, target_jitter=0, timing_jitter=0, path_jitter=0)
    plan = plan_from_inputs(inputs, SUBJECT, still)
    records = rollout_twin(plan, policy, still)["reach_forward"]
    assert np.array_equal(records[0].joint_angles_deg, records[1].joint_angles_deg)
    noisy = still.model_copy(update={"motor_noise": 0.5})
    first = rollout_twin(plan, policy, noisy)["reach_forward"]
    again = rollout_twin(plan, policy, noisy)["reach_forward"]
    assert np.array_equal(first[0].joint_angles_deg, again[0].joint_angles_deg)
    assert not np.array_equal(first[0].joint_angles_deg, first[1].joint_angles_deg)


def test_twin_dataset_records_what_it_takes_from_where(real_dirs, tmp_path):
    angles_dir, markers_dir = real_dirs
    argv = [
        "--real-dir",
        str(angles_dir),
        "--markers-dir",
        str(markers_dir),
        "--subjects",
        OTHER,
        "--reps",
        "2",
        "--out",
        str(tmp_path),
    ]
    assert main(argv) == 0
    twin = motionsets.load(twin_id(OTHER), root=tmp_path)
    variation = twin.manifest.variation
    assert variation.twin_of == OTHER and OTHER not in variation.sources.donors
    assert variation.sources.point_path == "measured_path" and variation.variability.path_jitter == 1.0
    assert "--markers-dir" not in twin.manifest.provenance.command  # the data are found, not named
    assert {e.meta.task for e in twin.episodes} == set(TASK_TARGETS)
    for episode in twin.episodes:
        assert episode.meta.subject == OTHER and episode.meta.source == "synthetic"
        assert set(np.unique(episode["phase"])) == {1}  # out phase only, like the trimmed real trials
        assert episode.meta.n_frames == round(episode.meta.extra["out_s"] * 100)  # the drawn movement time
        assert episode["elbow_flexion_deg"][-1] < episode["elbow_flexion_deg"][0] - 30  # the arm straightens
        tip = episode["fingertip_pos_m"]
        assert np.linalg.norm(tip[0] - variation.geometry["start_m"]) < 0.05  # starts where the others did
    for task, tracking in variation.tracking.items():
        assert tracking.mean_error_cm < 1.5 and tracking.p95_error_cm < 3.0, task
    # a second run finds the version published and builds nothing
    assert main(argv) == 0


def test_unknown_subject_is_refused(real_dirs, tmp_path, capsys):
    assert main(["--real-dir", str(real_dirs[0]), "--subjects", "ADL999", "--out", str(tmp_path)]) == 2
    assert "ADL999" in capsys.readouterr().err
