"""Tiny synthetic episodes for the benchmark tests: the elbow is a known function of the shoulder."""

import numpy as np
import pytest

from motionsets.channels import ELBOW_CHANNELS, SHOULDER_CHANNELS
from motionsets.episode import Episode
from schemas import EpisodeMeta


def make_episode(subject: str, rep: int, task: str = "reach_forward", n: int = 60, offset: float = 0.0,
                 seed: int = 0, source: str = "real") -> Episode:
    rng = np.random.default_rng(seed)
    s = np.linspace(0.0, 1.0, n)
    amp = 1.0 + 0.1 * rng.standard_normal()
    flex = -40 + 30 * amp * (10 * s**3 - 15 * s**4 + 6 * s**5)  # minimum-jerk rise
    abd = 10 + 5 * np.sin(np.pi * s) * (1 if task == "reach_forward" else -1)
    rot = 20 - 10 * s
    elbow = 80 - 1.5 * (flex + 40) + 0.5 * abd + offset
    pron = 10 + 0.2 * rot
    ch = dict(zip(SHOULDER_CHANNELS, (flex, abd, rot), strict=True))
    ch.update(dict(zip(ELBOW_CHANNELS, (elbow, pron), strict=True)))
    ch["time_s"] = np.arange(n) / 100.0
    meta = EpisodeMeta(episode_id=f"{subject or 'syn'}_{task}_{rep}_{seed}", task=task, subject=subject,
                       side="right", rep=rep, trial=rep, source=source,
                       extra={"upper_arm_length_m": 0.3, "forearm_length_m": 0.25, "hand_length_m": 0.18})
    return Episode(meta=meta, channels=ch)


@pytest.fixture
def tiny_episodes():
    eps = []
    for k, subj in enumerate(["S01", "S02", "S03"]):
        for rep in range(1, 4):
            for task in ("reach_forward", "reach_across"):
                eps.append(make_episode(subj, rep, task, offset=2.0 * k, seed=10 * k + rep))
    return eps


@pytest.fixture(scope="session")
def episode_factory():
    return make_episode
