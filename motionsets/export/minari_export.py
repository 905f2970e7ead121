"""Minari export: offline-RL users get observations, actions, rewards, terminations and truncations.

The dataset is written with Minari's own ``minari.create_dataset_from_buffers`` (no environment is made:
the spaces are built from the channels, and mujoco is never imported) under a Minari datasets root ``out``, as
``<out>/<minari_id>/data``. Read it back with ``MINARI_DATASETS_PATH=<out>`` and
``minari.load_dataset(minari_id)``. The default id is ``motionsets/<dataset_id>-v<major>``, dots of the id as
underscores (Minari ids allow none): ``reaching-circle8-h0.90`` 1.2.0 -> ``motionsets/reaching-circle8-h0_90-v1``.

Mapping of an episode of T frames to a Minari episode of T - 1 steps (Minari stores T observations, the last
one being the state after the last action):

==================  =========================================================================================
``observations``    a Dict space: ``observation`` = the joint angles the dataset has (deg, proximal to
                    distal: shoulder flexion, abduction, rotation, elbow flexion, forearm pronation, wrist
                    flexion, deviation); with ``fingertip_pos_m`` and ``point_pos_m`` also ``achieved_goal``
                    = the fingertip and ``desired_goal`` = the moving point (m), as goal-conditioned
                    Gymnasium-Robotics envs name them. Frames 0 .. T-1.
``actions``         the ``action`` channel (the policy's normalised actuator controls in [-1, 1], 7 joints)
                    of frames 0 .. T-2, when the dataset has it (synthetic data: the action taken after each
                    row's state). Otherwise (real data) the *next* frame's elbow angles
                    (``elbow_flexion_deg``, ``forearm_pronation_deg``) at frames 1 .. T-1: the quantity the
                    benchmark predicts, a prosthetic elbow's set-point.
``rewards``         ``-|fingertip - point|`` (m) after each step (the position term of the study's reward,
                    with unit weight) when both positions exist; 0 otherwise (real data have no reward).
``terminations``    all False (a reaching episode has no terminal state).
``truncations``     True at the last step only (episodes end on time).
==================  =========================================================================================
"""

from __future__ import annotations

import contextlib
import os
import shutil
import tempfile
import warnings
from pathlib import Path

import numpy as np

from motionsets.channels import ACTION, FINGERTIP_POS, POINT_POS
from motionsets.export._common import (
    ACTION_FALLBACK_CHANNELS,
    ExportError,
    ExportExistsError,
    has_action,
    has_positions,
    joint_channels,
    require,
)
from motionsets.paths import TMP_PREFIX

NAMESPACE = "motionsets"
MINARI_ENV = "MINARI_DATASETS_PATH"


def minari_id(dataset_id: str, version: str, namespace: str = NAMESPACE) -> str:
    """The default Minari id of a motionsets dataset: ``<namespace>/<id with . as _>-v<major>``."""
    return f"{namespace}/{dataset_id.replace('.', '_')}-v{int(version.split('.')[0])}"


@contextlib.contextmanager
def _minari_root(path: Path):
    """Point Minari at ``path`` for the duration (Minari reads the root from the environment only)."""
    old = os.environ.get(MINARI_ENV)
    os.environ[MINARI_ENV] = str(path)
    try:
        yield
    finally:
        if old is None:
            os.environ.pop(MINARI_ENV, None)
        else:
            os.environ[MINARI_ENV] = old


def episode_arrays(ep, angles: list[str], positions: bool, action: bool) -> dict:
    """One motionsets episode as Minari arrays (see the module docstring)."""
    q = np.stack([np.asarray(ep.channels[c], np.float64) for c in angles], axis=1)
    T = q.shape[0]
    if T < 2:
        raise ExportError(f"episode {ep.meta.episode_id!r} has {T} frame: a Minari episode needs 2 or more")
    obs = {"observation": q}
    if positions:
        tip = np.asarray(ep.channels[FINGERTIP_POS], np.float64)
        point = np.asarray(ep.channels[POINT_POS], np.float64)
        obs["achieved_goal"] = tip
        obs["desired_goal"] = point
        rewards = -np.linalg.norm(tip[1:] - point[1:], axis=1)
    else:
        rewards = np.zeros(T - 1)
    if action:
        actions = np.asarray(ep.channels[ACTION], np.float32)[: T - 1]
    else:
        actions = np.stack(
            [np.asarray(ep.channels[c], np.float64)[1:] for c in ACTION_FALLBACK_CHANNELS], axis=1
        )
    truncations = np.zeros(T - 1, dtype=bool)
    truncations[-1] = True
    return {
        "observations": obs,
        "actions": actions,
        "rewards": rewards,
        "terminations": np.zeros(T - 1, dtype=bool),
        "truncations": truncations,
    }


def spaces(angles: list[str], positions: bool, action: bool, action_dim: int):
    """Gymnasium spaces of the export (unbounded Boxes for angles and positions, [-1, 1] for policy actions)."""
    from gymnasium import spaces as gs

    def box(n, dtype=np.float64):
        return gs.Box(-np.inf, np.inf, shape=(n,), dtype=dtype)

    obs = {"observation": box(len(angles))}
    if positions:
        obs["achieved_goal"] = box(3)
        obs["desired_goal"] = box(3)
    act = (
        gs.Box(-1.0, 1.0, shape=(action_dim,), dtype=np.float32)
        if action
        else box(len(ACTION_FALLBACK_CHANNELS))
    )
    return gs.Dict(obs), act


def export_minari(ds, out: Path, *, overwrite: bool = False, dataset_id: str | None = None) -> Path:
    """Write ``ds`` as the Minari dataset ``dataset_id`` (default :func:`minari_id`) under the root ``out``.

    Returns ``<out>/<dataset_id>``. ``overwrite`` replaces an existing dataset of that id.
    """
    minari = require("minari", "pip install minari", "the Minari export")
    manifest = ds.manifest
    episodes = list(ds.episodes)
    mid = dataset_id or minari_id(manifest.dataset_id, manifest.version)
    try:
        from minari.dataset.minari_dataset import parse_dataset_id

        namespace, _name, _v = parse_dataset_id(mid)
    except ValueError as err:
        raise ExportError(str(err)) from None
    angles = joint_channels(episodes)
    missing = [c for c in ACTION_FALLBACK_CHANNELS if c not in angles]
    action = has_action(episodes)
    if not action and missing:
        raise ExportError(f"no `action` channel and no {missing}: the Minari export has no action to store")
    positions = has_positions(episodes)
    action_dim = int(np.asarray(episodes[0].channels[ACTION]).shape[1]) if action else 0
    obs_space, act_space = spaces(angles, positions, action, action_dim)
    from minari.data_collector.episode_buffer import EpisodeBuffer

    buffers = [
        EpisodeBuffer(id=i, **episode_arrays(ep, angles, positions, action)) for i, ep in enumerate(episodes)
    ]
    mapping = (
        f"observations: Dict(observation = {', '.join(angles)} (deg)"
        + (", achieved_goal = fingertip_pos_m (m), desired_goal = point_pos_m (m))" if positions else ")")
        + "; actions: "
        + (
            "the `action` channel (normalised controls in [-1, 1])"
            if action
            else f"next-frame {', '.join(ACTION_FALLBACK_CHANNELS)} (deg)"
        )
        + "; rewards: "
        + ("-|fingertip - point| (m) after the step" if positions else "0 (no reward in the data)")
        + "; terminations: none; truncations: the last step."
    )
    description = (
        f"motionsets dataset {manifest.dataset_id} {manifest.version}. {manifest.description.strip()} "
        f"Mapping: {mapping} Episode i is the manifest's episode i "
        f"({', '.join(e.meta.episode_id for e in episodes[:3])}{', ...' if len(episodes) > 3 else ''})."
    ).strip()
    synthetic = all(e.meta.source == "synthetic" for e in episodes)
    prov = manifest.provenance

    out = Path(out)
    dest = out / mid
    if dest.exists() and not overwrite:
        raise ExportExistsError(
            f"{dest} exists: Minari dataset {mid} is already in {out}; pass overwrite=True"
        )
    out.mkdir(parents=True, exist_ok=True)
    stage = Path(tempfile.mkdtemp(prefix=f"{TMP_PREFIX}minari-", dir=out))
    try:
        with _minari_root(stage), warnings.catch_warnings():
            # Minari warns for every metadata field left unset (author email, eval env, env spec): none applies.
            warnings.filterwarnings("ignore", category=UserWarning, module=r"minari\.")
            minari.create_dataset_from_buffers(
                dataset_id=mid,
                buffer=buffers,
                env=None,
                observation_space=obs_space,
                action_space=act_space,
                algorithm_name="SAC (motionsets generator)" if synthetic else "none (recorded human motion)",
                author="motionsets",
                code_permalink=f"motionsets@{prov.code_revision}",
                description=description,
            )
        # Into the root: the whole namespace folder (with Minari's namespace metadata) on its first use, else
        # the dataset folder alone, an existing one moved aside first and deleted once the new one is in place.
        top = mid.split("/")[0] if namespace is not None else None
        if top is not None and not (out / top).exists():
            os.replace(stage / top, out / top)
        else:
            dest.parent.mkdir(parents=True, exist_ok=True)
            old = None
            if dest.exists():
                old = stage / "old"
                os.replace(dest, old)
            os.replace(stage / mid, dest)
    finally:
        shutil.rmtree(stage, ignore_errors=True)
    return dest
