"""The study's training scenarios, adapted to the data at hand, as folds of episodes.

Real data: the ``ue-adl`` dataset (UE_ADLdatabase, 12 subjects), right arm, tasks ``reach_forward`` and
``reach_across``, 5 trials each, onset to offset. Synthetic data: the twins ``reaching-ue-adl-<subject>``
(the simulated arm with that subject's segment lengths reaching that subject's tasks; no human angle) and
``reaching-circle8-h0.90`` (the study's own 8-target circle). Everything is brought into the simulator's
joint-angle convention (``motionsets-arm-v1``): real angles with :func:`motionsets.conventions.ue_adl_to_sim`.

| scenario | trained on | tested on | the study |
| --- | --- | --- | --- |
| ``human-avg`` | real, all other subjects (trials 1-4; trial 5 validates) | each subject, all its trials | Human-Avg-Model |
| ``drl`` | synthetic twins of all subjects, no human angle | each real subject | DRL-Model |
| ``human-sparse`` | one subject, trial 1 of ``reach_forward`` (trial 2 validates) | every *other* subject, both tasks | Human-Sparse-Model (targets 1,3,5,7) |
| ``hybrid`` | human-sparse + that subject's twin for ``reach_across`` (the missing task) | as human-sparse | Hybrid-Model |
| ``hybrid-all`` | human-avg + the twins of the training subjects | as human-avg | (new: augmentation with plenty of data) |
| ``synthetic-circle8`` | circle8 synthetic episodes (4 of 5) | held-out circle8 episodes | the study's setting |

A subject whose channels the importer sign-corrected (ADL009: shoulder flexion and forearm pronation of the
opposite sign) is kept, with the importer's correction, and marked in the leaderboard.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from motionsets.episode import Episode
from motionsets.store.errors import MotionsetsError
from schemas import DatasetRef

__all__ = [
    "REAL_TASKS",
    "SCENARIOS",
    "SYNTHETIC_SCENARIOS",
    "TWINS_COMMAND",
    "TWIN_PREFIX",
    "BenchData",
    "Fold",
    "ScenarioError",
    "ScenarioUnavailable",
    "Segments",
    "folds",
    "twin_id",
]

REAL_TASKS = ("reach_forward", "reach_across")
SPARSE_TASK = "reach_forward"
CIRCLE8_ID = "reaching-circle8-h0.90"
#: The generator's command that makes the twins: told to the user, never run (motionsets never starts generators).
#: ``BenchData.twins_command`` names the real data's folder instead of DIR when it is known.
TWINS_COMMAND = "python -m generators.twins --real-dir DIR"
#: The scenarios that read synthetic data (the twins, or circle8).
SYNTHETIC_SCENARIOS = ("drl", "hybrid", "hybrid-all", "synthetic-circle8")


#: Every twin's dataset id starts so (:func:`twin_id`); they are made together, at one version.
TWIN_PREFIX = "reaching-ue-adl-"


def twin_id(subject: str) -> str:
    """Dataset id of a subject's synthetic twin."""
    return f"{TWIN_PREFIX}{subject.lower()}"


class ScenarioError(MotionsetsError, ValueError):
    """A scenario cannot be built from the data given (an empty split, a subject absent)."""


class ScenarioUnavailable(MotionsetsError, RuntimeError):
    """A scenario needs data that is not there (synthetic datasets not yet generated): the leaderboard stops
    before any work, or skips the scenario with ``--quick``."""


@dataclass(frozen=True)
class Segments:
    """Segment lengths (m) for the forward kinematics of the reaching error."""

    upper_arm_m: float
    forearm_m: float
    hand_m: float


@dataclass
class BenchData:
    """Everything the scenarios draw from. ``real`` episodes are in the simulator's convention."""

    real: list[Episode]
    real_ref: DatasetRef
    segments: dict[str, Segments]  # by subject; "synthetic" for the simulated arm of circle8
    sign_corrected: dict[str, str] = field(default_factory=dict)  # subject -> channels the importer negated
    twins: dict[str, tuple[DatasetRef, list[Episode]]] = field(default_factory=dict)  # by subject
    twins_version: str | None = None  # the one version of every twin (None: no twin read)
    twins_command: str = TWINS_COMMAND  # what makes the missing twins of these data
    circle8: tuple[DatasetRef, list[Episode]] | None = None
    checksums: dict[str, str] = field(default_factory=dict)  # dataset ref -> checksum of its data
    notes: list[str] = field(default_factory=list)

    @property
    def subjects(self) -> list[str]:
        return sorted({e.meta.subject for e in self.real if e.meta.subject})


@dataclass
class Fold:
    """One training run's data. ``key`` names the fold: the test subject (leave-one-out scenarios), the
    training subject (sparse scenarios), or ``"synthetic"``."""

    key: str
    train: list[Episode]
    val: list[Episode]
    test: list[Episode]
    train_data: list[DatasetRef]
    test_data: list[DatasetRef]


SCENARIOS: dict[str, str] = {
    "human-avg": "real data of all other subjects (leave one subject out)",
    "drl": "synthetic twins only (no human angle)",
    "human-sparse": "one subject, one trial of reach_forward; tested on the other subjects",
    "hybrid": "human-sparse + that subject's synthetic twin for reach_across; tested on the other subjects",
    "hybrid-all": "human-avg + the synthetic twins of the training subjects",
    "synthetic-circle8": "synthetic circle8 only, tested on held-out synthetic circle8 episodes",
}


def _of(eps: Sequence[Episode], **crit: Any) -> list[Episode]:
    out = []
    for e in eps:
        ok = True
        for k, v in crit.items():
            got = getattr(e.meta, k)
            ok = ok and (bool(v(got)) if callable(v) else got == v)
        if ok:
            out.append(e)
    return out


def _every_fifth(eps: Sequence[Episode], holdout: bool) -> list[Episode]:
    """A deterministic 1-in-5 split of synthetic episodes (by position)."""
    return [e for i, e in enumerate(eps) if (i % 5 == 4) == holdout]


def _need(eps: list[Episode], what: str) -> list[Episode]:
    if not eps:
        raise ScenarioError(f"empty split: {what}")
    return eps


def _twins(data: BenchData, subjects: Sequence[str], scenario: str) -> list[tuple[DatasetRef, list[Episode]]]:
    missing = [s for s in subjects if s not in data.twins]
    if missing:
        listed = ", ".join(missing[:3]) + (f" and {len(missing) - 3} more" if len(missing) > 3 else "")
        raise ScenarioUnavailable(
            f"{scenario}: no synthetic twin ({twin_id('<subject>')}) of {listed} in the "
            f"store; make them with `{data.twins_command}`"
        )
    return [data.twins[s] for s in subjects]


def folds(scenario: str, data: BenchData, subjects: Sequence[str] | None = None) -> list[Fold]:
    """The folds of ``scenario``; ``subjects`` picks which subjects get a fold (default: all). It never narrows
    the training data: a fold trains on every other subject there is (leave one subject out).

    Raises :class:`ScenarioError` for a subject absent from the real data or an empty split, and
    :class:`ScenarioUnavailable` when synthetic data the scenario needs is missing.
    """
    if scenario not in SCENARIOS:
        raise ScenarioError(f"unknown scenario {scenario!r}; known: {', '.join(SCENARIOS)}")
    all_subjects = data.subjects
    if subjects is None:
        subjects = all_subjects
    absent = [s for s in subjects if s not in all_subjects]
    if absent:
        raise ScenarioError(
            f"subject(s) {', '.join(absent)} absent from {data.real_ref} "
            f"(it has {', '.join(all_subjects) or 'no subjects'})"
        )
    real = data.real
    out: list[Fold] = []
    if scenario in ("human-avg", "hybrid-all"):
        for s in subjects:
            others = [o for o in all_subjects if o != s]
            train = _of(real, subject=lambda x, s=s: x != s, trial=lambda t: t != 5)
            val = _of(real, subject=lambda x, s=s: x != s, trial=5)
            refs = [data.real_ref]
            if scenario == "hybrid-all":
                for ref, eps in _twins(data, others, scenario):
                    train = train + _every_fifth(eps, holdout=False)
                    val = val + _every_fifth(eps, holdout=True)
                    refs.append(ref)
            out.append(
                Fold(
                    s,
                    _need(train, f"{scenario} training data without {s}"),
                    _need(val, f"{scenario} validation data (trial 5) without {s}"),
                    _need(_of(real, subject=s), f"{scenario} test data of {s}"),
                    refs,
                    [data.real_ref],
                )
            )
    elif scenario == "drl":
        twins = _twins(data, all_subjects, scenario)
        train = [e for _, eps in twins for e in _every_fifth(eps, holdout=False)]
        val = [e for _, eps in twins for e in _every_fifth(eps, holdout=True)]
        for s in subjects:
            out.append(
                Fold(
                    s,
                    _need(train, "drl synthetic training data"),
                    _need(val, "drl validation data"),
                    _need(_of(real, subject=s), f"drl test data of {s}"),
                    [r for r, _ in twins],
                    [data.real_ref],
                )
            )
    elif scenario in ("human-sparse", "hybrid"):
        if len(all_subjects) < 2:
            raise ScenarioError(f"{scenario} tests across subjects and needs 2 or more; got {all_subjects}")
        for s in subjects:
            train = _of(real, subject=s, task=SPARSE_TASK, trial=1)
            val = _of(real, subject=s, task=SPARSE_TASK, trial=2)
            refs = [data.real_ref]
            if scenario == "hybrid":
                ((ref, eps),) = _twins(data, [s], scenario)
                missing_task = [e for e in eps if e.meta.task != SPARSE_TASK]
                if not missing_task:
                    raise ScenarioError(
                        f"hybrid: twin {ref} of {s} has no episode of a task other than "
                        f"{SPARSE_TASK} (tasks: {sorted({e.meta.task for e in eps})})"
                    )
                train = train + _every_fifth(missing_task, holdout=False)
                val = val + _every_fifth(missing_task, holdout=True)
                refs.append(ref)
            out.append(
                Fold(
                    s,
                    _need(train, f"{scenario}: {s} trial 1 of {SPARSE_TASK}"),
                    _need(val, f"{scenario}: {s} trial 2 of {SPARSE_TASK}"),
                    _need(_of(real, subject=lambda x, s=s: x != s), f"{scenario} test subjects"),
                    refs,
                    [data.real_ref],
                )
            )
    elif scenario == "synthetic-circle8":
        if data.circle8 is None:
            raise ScenarioUnavailable(
                f"synthetic-circle8: no {CIRCLE8_ID} in the store; make it with "
                "`python -m generators.reaching --height 0.90`"
            )
        ref, eps = data.circle8
        rest, test = _every_fifth(eps, holdout=False), _every_fifth(eps, holdout=True)
        train, val = _every_fifth(rest, holdout=False), _every_fifth(rest, holdout=True)
        out.append(
            Fold(
                "synthetic",
                _need(train, "circle8 training"),
                _need(val, "circle8 validation"),
                _need(test, "circle8 test"),
                [ref],
                [ref],
            )
        )
    return out


def reach_ends(ep: Episode) -> np.ndarray:
    """Sample indices where a reach ends: the last sample of a real trial (movement offset, finger on the
    target); for synthetic episodes with a ``phase`` channel, the last sample of each outward phase."""
    if "phase" in ep.channels and ep.meta.source == "synthetic":
        ph = np.asarray(ep.channels["phase"]).reshape(-1)
        out = ph == 1
        ends = np.flatnonzero(out & ~np.append(out[1:], False))
        if len(ends):
            return ends
    n = (
        len(np.asarray(ep.channels["time_s"]))
        if "time_s" in ep.channels
        else len(next(iter(ep.channels.values())))
    )
    return np.array([n - 1])
