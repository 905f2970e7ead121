"""The main command: a dataset from the bundled policy, and every bad input refused with nothing written."""

import os
import shutil
import subprocess
import sys
import time
import zipfile

import numpy as np
import pytest

import motionsets
from generators.policy_io import BUNDLED_POLICY
from generators.reaching import main
from motionsets.channels import ELBOW_CHANNELS, SHOULDER_CHANNELS, SYNTHETIC_CHANNELS
from schemas.task import ReachingTask


def _files(root):
    return sorted(p.relative_to(root) for p in root.rglob("*")) if root.exists() else []


@pytest.fixture(scope="module")
def built(tmp_path_factory):
    root = tmp_path_factory.mktemp("data")
    code = main(["--height", "0.9", "--reps", "2", "--out", str(root)])
    assert code == 0
    return root


def test_main_command_builds_a_dataset_that_loads(built):
    ds = motionsets.load("reaching-circle8-h0.90", root=built)
    assert len(ds.episodes) == 16  # 8 targets x 2 repetitions, one episode per movement
    assert {e.target_id for e in ds.manifest.episodes} == set(range(1, 9))
    episode = ds.episode(ds.manifest.episodes[0].episode_id)
    for channel in SYNTHETIC_CHANNELS:
        assert channel in episode.channels
    assert episode["fingertip_pos_m"].shape[1] == 3 and episode["action"].shape[1] == 7
    assert np.allclose(np.diff(episode["time_s"]), 0.01)  # 100 Hz
    X, Y = ds.windows(window=50, stride=10)
    assert X.shape[1:] == (50, len(SHOULDER_CHANNELS)) and Y.shape[1] == len(ELBOW_CHANNELS)


def test_bundled_policy_tracks_circle8(built):
    ds = motionsets.load("reaching-circle8-h0.90", root=built)
    errors = []
    for meta in ds.manifest.episodes:
        episode = ds.episode(meta.episode_id)
        errors.append(np.linalg.norm(episode["fingertip_pos_m"] - episode["point_pos_m"], axis=1))
    mean_cm = np.concatenate(errors).mean() * 100
    assert mean_cm < 1.0, f"bundled policy tracks circle8 at 0.9 m to {mean_cm:.3f} cm"


def test_same_seed_rebuilds_identical_arrays(built, tmp_path):
    assert main(["--height", "0.9", "--reps", "2", "--out", str(tmp_path)]) == 0
    a = motionsets.load("reaching-circle8-h0.90", root=built)
    b = motionsets.load("reaching-circle8-h0.90", root=tmp_path)
    for meta in a.manifest.episodes:
        for channel in ("shoulder_flexion_deg", "elbow_flexion_deg", "action"):
            np.testing.assert_array_equal(
                a.episode(meta.episode_id)[channel], b.episode(meta.episode_id)[channel]
            )


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--height", "0.3"], "Reachable desk heights"),
        (["--layout", "hexagon"], "unknown layout"),
        (["--reps", "0"], "reps"),
        (["--arm", "tall"], "HEIGHT_M,MASS_KG"),
    ],
)
def test_bad_input_exits_nonzero_and_writes_nothing(tmp_path, capsys, args, message):
    assert main([*args, "--out", str(tmp_path)]) == 2
    assert message in capsys.readouterr().err
    assert _files(tmp_path) == []


def _run_cli(*args, env=None):
    started = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "generators.reaching", *args],
        capture_output=True,
        text=True,
        check=False,
        env=env,
    )
    return done, time.perf_counter() - started


@pytest.mark.parametrize(
    ("args", "message"),
    [
        (["--height", "nan"], "finite number"),
        (["--height", "inf"], "finite number"),
        (["--height", "1.3"], "Reachable desk heights"),
        (["--version", "x"], "MAJOR.MINOR.PATCH"),
        (["--dataset-id", "Not An Id"], "invalid dataset id"),
        (["--layout", "circle100000"], "1 to 64 targets"),
        (["--policy", "no-such-policy.zip"], "does not exist"),
    ],
)
def test_user_mistakes_exit_2_fast_with_one_message_and_no_traceback(tmp_path, args, message):
    done, seconds = _run_cli(*args, "--out", str(tmp_path / "root"))
    assert done.returncode == 2, done.stderr
    assert message in done.stderr and "Traceback" not in done.stderr
    assert seconds < 2.0, f"refused after {seconds:.1f} s: the check must run before any rollout"
    assert _files(tmp_path) == []


def test_the_stated_reachable_heights_are_the_accepted_ones(tmp_path):
    done, _ = _run_cli("--height", "1.3", "--out", str(tmp_path))
    stated = [
        tuple(float(x) for x in part.split(" m to "))
        for part in done.stderr.split("Reachable desk heights for this layout and arm: ")[1]
        .strip()
        .rstrip("m")
        .split(" m, or ")
    ]
    assert not any(lo <= 1.3 <= hi for lo, hi in stated), stated
    for lo, hi in stated:  # every end of a stated interval is accepted, a millimetre beyond it is not
        for height in (lo, hi):
            ReachingTask(desk_height_m=height)
        for height in (lo - 0.002, hi + 0.002):
            with pytest.raises(ValueError):
                ReachingTask(desk_height_m=height)


def test_an_out_that_is_a_file_or_unwritable_is_refused_before_the_rollout(tmp_path):
    a_file = tmp_path / "file"
    a_file.write_text("not a folder")
    done, seconds = _run_cli("--out", str(a_file / "root"))
    assert done.returncode == 2 and "is a file, not a folder" in done.stderr and seconds < 2.0
    if os.geteuid() != 0:  # root writes into a read-only folder anyway
        read_only = tmp_path / "ro"
        read_only.mkdir(mode=0o555)
        done, seconds = _run_cli("--out", str(read_only))
        assert done.returncode == 2 and "not writable" in done.stderr and seconds < 2.0
        assert list(read_only.iterdir()) == []


def test_an_existing_id_is_refused_before_the_rollout(built):
    before = _files(built)
    done, seconds = _run_cli("--height", "0.9", "--reps", "2", "--out", str(built))
    assert done.returncode == 2 and "exists" in done.stderr and seconds < 2.0
    assert _files(built) == before


def test_provenance_command_remakes_the_dataset_in_canonical_form(built):
    manifest = motionsets.load("reaching-circle8-h0.90", root=built).manifest
    assert manifest.provenance.command == "python -m generators.reaching --height 0.90 --reps 2"


def test_corrupt_policy_is_refused(tmp_path, capsys):
    broken = tmp_path / "policy.zip"
    broken.write_bytes(b"not a zip at all")
    out = tmp_path / "out"
    assert main(["--policy", str(broken), "--out", str(out)]) == 2
    assert "not a stable-baselines3 zip" in capsys.readouterr().err
    assert _files(out) == []


def test_policy_changed_after_its_provenance_is_refused(tmp_path, capsys):
    copy = tmp_path / "policy.zip"
    shutil.copyfile(BUNDLED_POLICY, copy)
    shutil.copyfile(BUNDLED_POLICY.with_suffix(".provenance.json"), tmp_path / "policy.provenance.json")
    with zipfile.ZipFile(copy, "a") as archive:
        archive.writestr("extra.txt", "tampered")
    assert main(["--policy", str(copy), "--out", str(tmp_path / "out")]) == 2
    assert "does not match its provenance" in capsys.readouterr().err


def test_existing_version_is_refused(built, capsys):
    before = _files(built)
    assert main(["--height", "0.9", "--reps", "2", "--out", str(built)]) == 2
    assert "exists" in capsys.readouterr().err
    assert _files(built) == before


def test_module_entry_point_help():
    done = subprocess.run(
        [sys.executable, "-m", "generators.reaching", "--help"], capture_output=True, text=True, check=False
    )
    assert done.returncode == 0 and "--height" in done.stdout
