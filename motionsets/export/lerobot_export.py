"""LeRobot v3.0 export, written by lerobot's own ``LeRobotDataset.create / add_frame / save_episode / finalize``.

Needs the ``lerobot`` extra, which needs torch<2.11: install it in a venv of its own (``.ci/lerobot.sh`` does:
``pip install "lerobot>=0.4,<0.5"``, then this package with ``--no-deps``). Read it back offline with
``LeRobotDataset(repo_id, root=out)``. No video, no image: every feature is a float or int vector.

Feature mapping (per frame; LeRobot adds ``timestamp``, ``frame_index``, ``episode_index``, ``index``,
``task_index``; the task of every frame is the episode's ``task``):

=================================  =====================================================================
``observation.state``              float32, the joint angles (deg, proximal to distal) but, when there is
                                   no ``action`` channel, the elbow's two (they become the action):
                                   synthetic data -> all 7; real data -> shoulder 3 (+ wrist 2 if present)
``action``                         float32: the ``action`` channel (7 normalised actuator controls in
                                   [-1, 1], the action taken after this frame's state) when present, else
                                   the elbow angles ``elbow_flexion_deg``, ``forearm_pronation_deg`` (deg)
``observation.environment_state``  float32 (6,): ``point_pos_m`` then ``fingertip_pos_m`` (m), when both
                                   exist
``target_id``, ``phase``           int64 (1,), when the dataset has them
=================================  =====================================================================

The ``names`` of each feature are the motionsets channel names (``point_pos_m.x`` for components). A
``README.md`` dataset card (motionsets' card, its configs pointing at ``data/*/*.parquet``) and its figures are
written beside LeRobot's ``meta/`` and ``data/``.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from motionsets.channels import ACTION, FINGERTIP_POS, PHASE, POINT_POS, TARGET_ID
from motionsets.export._common import (
    ACTION_FALLBACK_CHANNELS,
    ExportError,
    common_channels,
    frame_rate_hz,
    has_action,
    has_positions,
    joint_channels,
    require,
    staged_dir,
)

INSTALL_HINT = (
    "a venv of its own (lerobot needs torch<2.11): `python -m venv .venv-lerobot && "
    '.venv-lerobot/bin/pip install "lerobot>=0.4,<0.5" && .venv-lerobot/bin/pip install --no-deps -e .` '
    "(see .ci/lerobot.sh)"
)
README_FILENAME = "README.md"
ROOT_DIRNAME = "dataset"


def repo_id(dataset_id: str, namespace: str = "motionsets") -> str:
    """The default LeRobot repo id of a motionsets dataset (``motionsets/<dataset_id>``)."""
    return f"{namespace}/{dataset_id}"


def feature_mapping(episodes) -> dict[str, dict]:
    """The LeRobot ``features`` of ``episodes`` and, under ``"channels"``, the motionsets channels of each."""
    action = has_action(episodes)
    state = joint_channels(episodes, exclude=() if action else ACTION_FALLBACK_CHANNELS)
    if not state:
        raise ExportError("no joint-angle channel for observation.state")
    features: dict[str, dict] = {
        "observation.state": {"dtype": "float32", "shape": (len(state),), "names": state},
    }
    channels: dict[str, list[str]] = {"observation.state": state}
    if action:
        dim = int(np.asarray(episodes[0].channels[ACTION]).shape[1])
        names = [f"action.{i}" for i in range(dim)]
        features["action"] = {"dtype": "float32", "shape": (dim,), "names": names}
        channels["action"] = [ACTION]
    else:
        missing = [c for c in ACTION_FALLBACK_CHANNELS if c not in common_channels(episodes)]
        if missing:
            raise ExportError(f"no `action` channel and no {missing}: nothing to export as the action")
        features["action"] = {"dtype": "float32", "shape": (2,), "names": list(ACTION_FALLBACK_CHANNELS)}
        channels["action"] = list(ACTION_FALLBACK_CHANNELS)
    if has_positions(episodes):
        names = [f"{c}.{a}" for c in (POINT_POS, FINGERTIP_POS) for a in "xyz"]
        features["observation.environment_state"] = {"dtype": "float32", "shape": (6,), "names": names}
        channels["observation.environment_state"] = [POINT_POS, FINGERTIP_POS]
    have = common_channels(episodes)
    for name in (TARGET_ID, PHASE):
        if name in have:
            features[name] = {"dtype": "int64", "shape": (1,), "names": [name]}
            channels[name] = [name]
    return {"features": features, "channels": channels}


def episode_features(ep, mapping: dict) -> dict[str, np.ndarray]:
    """Per-feature arrays (T, dim) of one episode, in the dtype of each feature."""
    out = {}
    for key, spec in mapping["features"].items():
        cols = [np.asarray(ep.channels[c]).reshape(ep.n_frames, -1) for c in mapping["channels"][key]]
        out[key] = np.concatenate(cols, axis=1).astype(spec["dtype"])
    return out


def export_lerobot(
    ds, out: Path, *, overwrite: bool = False, repo_id: str | None = None, card: bool = True
) -> Path:
    """Write ``ds`` as a LeRobot v3.0 dataset rooted at ``out``; returns ``out``.

    ``repo_id`` defaults to ``motionsets/<dataset_id>`` (pass the same to ``LeRobotDataset(repo_id, root=out)``).
    """
    require("lerobot", INSTALL_HINT, "the LeRobot export")
    from lerobot.datasets.lerobot_dataset import LeRobotDataset

    manifest = ds.manifest
    episodes = list(ds.episodes)
    rid = repo_id or globals()["repo_id"](manifest.dataset_id)
    fps = frame_rate_hz(episodes)
    mapping = feature_mapping(episodes)
    robot = "motionsets-sim-arm-7dof" if all(e.meta.source == "synthetic" for e in episodes) else "human-arm"
    with staged_dir(out, overwrite=overwrite) as stage:
        root = stage / ROOT_DIRNAME  # LeRobot makes its root itself and refuses an existing one
        lr = LeRobotDataset.create(
            repo_id=rid,
            fps=fps,
            features={k: {**v, "shape": tuple(v["shape"])} for k, v in mapping["features"].items()},
            root=root,
            robot_type=robot,
            use_videos=False,
        )
        for ep in episodes:
            arrays = episode_features(ep, mapping)
            for t in range(ep.n_frames):
                lr.add_frame({**{k: v[t] for k, v in arrays.items()}, "task": ep.meta.task})
            lr.save_episode()
        lr.finalize()
        if card:
            from motionsets import cards

            configs = [{"config_name": "default", "data_files": "data/*/*.parquet"}]
            cards.render_parts(manifest, episodes, root, configs=configs, filename=README_FILENAME)
        for item in list(root.iterdir()):
            item.rename(stage / item.name)
        root.rmdir()
    return out
