"""Scenario folds: who trains, who validates, who tests — no test subject's human angle ever trains."""

import pytest

from motionsets.bench.scenarios import (
    BenchData,
    ScenarioError,
    ScenarioUnavailable,
    Segments,
    folds,
    reach_ends,
)
from schemas import DatasetRef

SUBJECTS = ("S01", "S02", "S03")


@pytest.fixture
def data(episode_factory):
    real = [
        episode_factory(s, t, task, seed=i)
        for i, (s, t, task) in enumerate(
            (s, t, task) for s in SUBJECTS for t in range(1, 6) for task in ("reach_forward", "reach_across")
        )
    ]
    seg = {s: Segments(0.3, 0.25, 0.18) for s in SUBJECTS}
    return BenchData(real=real, real_ref=DatasetRef(dataset_id="ue-adl", version="1.0.0"), segments=seg)


def _with_twins(data, episode_factory):
    for s in SUBJECTS:
        eps = [
            episode_factory(None, k, task, seed=100 + k, source="synthetic")
            for k in range(10)
            for task in ("reach_forward", "reach_across")
        ]
        data.twins[s] = (DatasetRef(dataset_id=f"reaching-ue-adl-{s.lower()}", version="1.0.0"), eps)
    return data


def test_human_avg_leaves_the_test_subject_out(data):
    fs = folds("human-avg", data)
    assert [f.key for f in fs] == list(SUBJECTS)
    for f in fs:
        assert {e.meta.subject for e in f.train + f.val} == set(SUBJECTS) - {f.key}
        assert {e.meta.subject for e in f.test} == {f.key}
        assert {e.meta.trial for e in f.val} == {5} and 5 not in {e.meta.trial for e in f.train}


def test_sparse_trains_on_one_trial_of_one_task_and_tests_on_others(data):
    for f in folds("human-sparse", data):
        assert [(e.meta.subject, e.meta.task, e.meta.trial) for e in f.train] == [(f.key, "reach_forward", 1)]
        assert f.key not in {e.meta.subject for e in f.test}
        assert {e.meta.task for e in f.test} == {"reach_forward", "reach_across"}


def test_synthetic_scenarios_skip_without_twins_and_use_them_when_there(data, episode_factory):
    with pytest.raises(ScenarioUnavailable, match="generators.twins"):
        folds("drl", data)
    _with_twins(data, episode_factory)
    for f in folds("drl", data):
        assert {e.meta.source for e in f.train + f.val} == {"synthetic"}  # never a human angle
    for f in folds("hybrid", data):
        synth = [e for e in f.train if e.meta.source == "synthetic"]
        assert synth and {e.meta.task for e in synth} == {"reach_across"}  # the task the sparse data lack
        assert str(f.train_data[1]) == f"reaching-ue-adl-{f.key.lower()}@1.0.0"
    for f in folds("hybrid-all", data):
        assert f"reaching-ue-adl-{f.key.lower()}@1.0.0" not in {str(r) for r in f.train_data}


def test_absent_subject_and_empty_split_are_named(data):
    with pytest.raises(ScenarioError, match="S09 absent"):
        folds("human-avg", data, subjects=["S09"])
    data.real = [e for e in data.real if e.meta.trial != 5]
    with pytest.raises(ScenarioError, match="empty split.*trial 5"):
        folds("human-avg", data)


def test_reach_ends_of_synthetic_phases(episode_factory):
    import numpy as np

    ep = episode_factory(None, 0, source="synthetic")
    ep.channels["phase"] = np.array([0] * 10 + [1] * 20 + [2] * 20 + [1] * 10)
    assert list(reach_ends(ep)) == [29, 59]
    assert list(reach_ends(episode_factory("S01", 1))) == [59]
