"""Deterministic rollouts of a policy, batched over several envs, recorded at the control rate (100 Hz)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from generators.arm import JOINT_NAMES, palm_down_error, palm_normal
from generators.envs.reaching_v0 import ReachingEnv


@dataclass
class EpisodeRecord:
    """One rolled-out episode, one row per control step (the reset state included)."""

    time_s: np.ndarray
    joint_angles_deg: np.ndarray  # (T, 7) in JOINT_NAMES order
    fingertip_pos_m: np.ndarray  # (T, 3)
    point_pos_m: np.ndarray  # (T, 3)
    target_id: np.ndarray  # (T,)
    phase: np.ndarray  # (T,)
    movement_index: np.ndarray  # (T,)
    action: np.ndarray  # (T, 7), the action taken AFTER this row's state (zeros on the last row)
    palm_err_deg: np.ndarray  # (T,)
    info: dict = field(default_factory=dict)

    @property
    def tracking_error_m(self) -> np.ndarray:
        return np.linalg.norm(self.fingertip_pos_m - self.point_pos_m, axis=1)

    def joint(self, name: str) -> np.ndarray:
        return self.joint_angles_deg[:, JOINT_NAMES.index(name)]

    def channels(self, rows: np.ndarray) -> dict[str, np.ndarray]:
        """The dataset channels (``motionsets.channels.SYNTHETIC_CHANNELS``) of the selected rows, time from 0."""
        time = self.time_s[rows]
        return {
            "time_s": time - time[0],
            **{f"{name}_deg": self.joint_angles_deg[rows, j] for j, name in enumerate(JOINT_NAMES)},
            "fingertip_pos_m": self.fingertip_pos_m[rows],
            "point_pos_m": self.point_pos_m[rows],
            "target_id": self.target_id[rows].astype(np.int64),
            "phase": self.phase[rows].astype(np.int64),
            "action": self.action[rows].astype(np.float32),
        }


class _Recorder:
    def __init__(self, env: ReachingEnv):
        self.env = env
        self.rows: dict[str, list] = {
            k: [] for k in ("time", "q", "tip", "point", "target", "phase", "move", "palm")
        }
        self.actions: list[np.ndarray] = []

    def record(self, info: dict, palm_err_rad: float) -> None:
        env = self.env
        self.rows["time"].append(info["time_s"])
        self.rows["q"].append(np.degrees(env.joint_angles_rad()))
        self.rows["tip"].append(env.fingertip_m())
        self.rows["point"].append(env.point_m())
        self.rows["target"].append(info["target_id"])
        self.rows["phase"].append(info["phase"])
        self.rows["move"].append(info["movement_index"])
        self.rows["palm"].append(np.degrees(palm_err_rad))

    def finish(self) -> EpisodeRecord:
        r = self.rows
        actions = np.array([*self.actions, np.zeros(len(JOINT_NAMES))], dtype=np.float32)
        return EpisodeRecord(
            time_s=np.array(r["time"]),
            joint_angles_deg=np.array(r["q"]),
            fingertip_pos_m=np.array(r["tip"]),
            point_pos_m=np.array(r["point"]),
            target_id=np.array(r["target"], dtype=np.int16),
            phase=np.array(r["phase"], dtype=np.int8),
            movement_index=np.array(r["move"], dtype=np.int16),
            action=actions,
            palm_err_deg=np.array(r["palm"]),
            info={
                "layout": self.env.layout.name,
                "desk_height_m": self.env.desk_height_m,
            },
        )


def _palm_err(env: ReachingEnv) -> float:
    return palm_down_error(palm_normal(env.data, env.index))


def rollout(policy, envs: list[ReachingEnv], seeds: list[int] | None = None) -> list[EpisodeRecord]:
    """Roll ``policy`` (anything with ``predict(obs_batch, deterministic=True)``) out in every env at once.

    The policy is queried once per control step for all envs still running (batching is what makes generation
    fast: one forward pass instead of one per env). Deterministic: same seeds, same arrays.
    """
    seeds = list(range(len(envs))) if seeds is None else seeds
    recorders = [_Recorder(env) for env in envs]
    observations = []
    for env, recorder, seed in zip(envs, recorders, seeds, strict=True):
        obs, info = env.reset(seed=seed)
        recorder.record(info, _palm_err(env))
        observations.append(obs)
    observations = np.array(observations)
    running = np.ones(len(envs), dtype=bool)
    while running.any():
        active = np.flatnonzero(running)
        actions, _ = policy.predict(observations[active], deterministic=True)
        for row, env_index in enumerate(active):
            env, recorder = envs[env_index], recorders[env_index]
            obs, _, terminated, truncated, info = env.step(actions[row])
            recorder.actions.append(np.asarray(actions[row], dtype=np.float32))
            recorder.record(info, info["palm_err_rad"])
            observations[env_index] = obs
            if terminated or truncated:
                running[env_index] = False
    return [recorder.finish() for recorder in recorders]


def tracking_summary(records: list[EpisodeRecord]) -> dict:
    """Mean fingertip-to-point distance overall and per target (cm), and palm error (deg)."""
    errors = np.concatenate([r.tracking_error_m for r in records])
    targets = np.concatenate([r.target_id for r in records])
    palm = np.concatenate([r.palm_err_deg for r in records])
    per_target = {int(t): float(errors[targets == t].mean() * 100) for t in np.unique(targets) if t != 0}
    return {
        "mean_error_cm": float(errors.mean() * 100),
        "p95_error_cm": float(np.percentile(errors, 95) * 100),
        "max_target_mean_error_cm": max(per_target.values()) if per_target else float("nan"),
        "per_target_mean_error_cm": per_target,
        "mean_palm_err_deg": float(palm.mean()),
    }
