"""The quality gate: a dataset below the thresholds, or outside the policy's training distribution, is refused
with nothing written, unless kept on request, and then its manifest and card say so; card review catches edits."""

import re
import subprocess
import sys
import time

import pytest

import motionsets
from generators.policy_io import BUNDLED_POLICY, read_provenance
from generators.quality import training_distribution_problems
from generators.reaching import main
from motionsets.cards import review
from motionsets.quality import tracking_quality
from schemas.layout import ArmGeometry, Target, TargetLayout, Timing
from schemas.task import ReachingTask


def _files(root):
    return sorted(p.relative_to(root) for p in root.rglob("*")) if root.exists() else []


@pytest.fixture(scope="module")
def trained():
    return read_provenance(BUNDLED_POLICY).config


def test_the_releases_tasks_lie_inside_the_bundled_policys_training(trained):
    for height in (0.75, 0.9, 1.05):
        assert training_distribution_problems(ReachingTask(desk_height_m=height), trained) == []
    circle = TargetLayout.circle(5, 0.4, centre_forward_m=0.3, centre_left_m=0.1)
    assert training_distribution_problems(ReachingTask(layout=circle), trained) == []


@pytest.mark.parametrize(
    ("task", "message"),
    [
        (ReachingTask(desk_height_m=1.4), "above the shoulder"),
        (ReachingTask(arm=ArmGeometry.from_body(2.1, 90)), "x the trained arm's"),
        (ReachingTask(timing=Timing(out_s=3.0)), "timing.out_s"),
        (
            ReachingTask(layout=TargetLayout(name="up", targets=(Target(id=1, offset_m=(0.1, 0.0, 0.3)),))),
            "rises",
        ),
    ],
)
def test_tasks_outside_the_training_distribution_are_named(trained, task, message):
    problems = training_distribution_problems(task, trained)
    assert problems and any(message in p for p in problems), problems


def test_a_task_outside_the_training_distribution_is_refused_before_the_rollout(tmp_path):
    started = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-m", "generators.reaching", "--height", "1.4", "--out", str(tmp_path)],
        capture_output=True,
        text=True,
        check=False,
    )
    assert done.returncode == 2 and "outside the policy's training distribution" in done.stderr
    assert "Traceback" not in done.stderr and time.perf_counter() - started < 2.0
    assert _files(tmp_path) == []


@pytest.fixture(scope="module")
def kept(tmp_path_factory):
    root = tmp_path_factory.mktemp("kept")
    assert main(["--height", "1.4", "--reps", "1", "--keep-poor-quality", "--out", str(root)]) == 0
    return motionsets.load("reaching-circle8-h1.40", root=root)


def test_a_kept_poor_dataset_says_so_in_its_manifest_and_first_card_lines(kept):
    quality = kept.manifest.variation.quality
    assert quality.kept_despite_problems and not quality.passed
    assert any("mean tracking error" in p for p in quality.problems)
    card = (kept.path / "card.md").read_text()
    body = card.split("\n---\n", 1)[1].lstrip().split("\n")
    assert body[0].startswith("# ") and body[2].startswith("> **Warning: this dataset is below the quality")


def test_the_manifests_quality_is_the_datas(kept):
    recorded = kept.manifest.variation.quality
    measured = tracking_quality(kept.episodes)
    assert (
        recorded.mean_error_cm == measured["mean_error_cm"]
        and recorded.p95_error_cm == measured["p95_error_cm"]
    )


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (
            lambda t: re.sub(r"## Quality.*?## How it was made", "## How it was made", t, flags=re.DOTALL),
            "missing section '## Quality'",
        ),
        (
            lambda t: t.replace(
                "**Below the quality thresholds: published on request (`--keep-poor-quality`).**",
                "Meets the quality thresholds.",
            ),
            "quality verdict",
        ),
        (lambda t: re.sub(r"> \*\*Warning.*?\n\n", "", t, flags=re.DOTALL), "warning at the top"),
        (
            lambda t: re.sub(
                r"\| mean fingertip-to-point distance \| [0-9.]+ cm",
                "| mean fingertip-to-point distance | 0.100 cm",
                t,
            ),
            "section '## Quality'",
        ),
    ],
)
def test_card_review_fails_a_card_whose_quality_was_removed_or_edited(kept, tmp_path, edit, message):
    card = tmp_path / "card.md"
    card.write_text(edit((kept.path / "card.md").read_text()))
    (tmp_path / "figures").symlink_to(kept.path / "figures")
    assert review(kept.path / "card.md") == []
    problems = review(card, dataset=kept)
    assert any(message in p for p in problems), problems


@pytest.mark.slow
def test_a_barely_trained_policy_is_refused_after_its_rollout(tmp_path):
    out = tmp_path / "root"
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "generators.reaching",
            "--train-steps",
            "500",
            "--reps",
            "1",
            "--out",
            str(out),
        ],
        capture_output=True,
        text=True,
        check=False,
        cwd=tmp_path,
    )
    assert done.returncode == 2 and "mean tracking error" in done.stderr, done.stderr[-2000:]
    assert not (out / "reaching-circle8-h0.90").exists()
