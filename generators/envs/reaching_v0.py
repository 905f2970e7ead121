"""Reaching-v0: a 7-DOF human arm tracks a point moving centre-out-centre through a layout of targets."""

from __future__ import annotations

import math
from pathlib import Path

import gymnasium as gym
import mujoco
import numpy as np
from gymnasium import spaces

from generators.arm import (
    JOINT_NAMES,
    ArmIndex,
    build_spec,
    fingertip_position,
    palm_down_error,
    palm_normal,
    solve_ik,
)
from generators.layouts import resolve_layout
from generators.task_paths import check_shape, with_out_path
from generators.trajectory import Schedule, build_schedule
from schemas.layout import ArmGeometry, RewardWeights, Target, TargetLayout, Timing
from schemas.task import ReachingTask, TaskVariation, reach_problems

OBSERVATION_SIZE = 42
# The "free points" episodes of training (UE_ADL-like reaches from near the body, see _random_free_points): where
# the start lies, how far the targets go (fraction of the reach, times FREE_POINTS_SPREAD), and their rise.
FREE_POINTS_CENTRE_FORWARD_M = (0.15, 0.35)
FREE_POINTS_CENTRE_LEFT_M = (-0.25, 0.1)
FREE_POINTS_REACH_FRACTION = (0.3, 0.95)
FREE_POINTS_SPREAD = 0.7
FREE_POINTS_RISE_M = (0.0, 0.15)
FREE_POINTS_AZIMUTH_DEG = (-40.0, 80.0)
LOOKAHEAD_S = (0.1, 0.2)
# Fixed observation scales (so the policy file needs no running statistics): errors are amplified because the
# policy must resolve millimetres.
ERROR_GAIN = 20.0
LOOKAHEAD_GAIN = 5.0
VELOCITY_GAIN = 0.1


def reward_terms(
    pos_err_m: float,
    action: np.ndarray,
    palm_err_rad: float,
    previous_action: np.ndarray,
    weights: RewardWeights,
) -> dict[str, float]:
    """The reward's terms; reward = sum of the ``reward_*`` entries (each <= 0)."""
    action_sq = float(np.dot(action, action))
    change_sq = float(np.sum((action - previous_action) ** 2))
    return {
        "pos_err_m": pos_err_m,
        "action_sq": action_sq,
        "palm_err_rad": palm_err_rad,
        "action_change_sq": change_sq,
        "reward_position": -weights.b_position * pos_err_m,
        "reward_action": -weights.c_action * action_sq,
        "reward_palm": -weights.d_palm * palm_err_rad,
        "reward_action_change": -weights.e_action_change * change_sq,
    }


class ReachingEnv(gym.Env):
    """Track a point that moves centre-out-centre through a layout of targets at a desk.

    The arm is ``generators/assets/arm.xml`` (7 hinge joints, position servos, gravity-compensated), scaled to an
    ``ArmGeometry``. The moving point pauses at the layout's centre, moves out to a target along a straight path
    (minimum-jerk speed by default), holds, comes back, and goes on to the next target.

    ## Action space
    ``Box(-1, 1, (7,))``: change of each joint's servo set-point, times ``action_scale_rad`` (0.05 rad) per
    control step, in the order of ``generators.arm.JOINT_NAMES``. Set-points are clipped to the joint ranges.
    With ``motor_noise`` k > 0 the arm executes ``a + k |a| n`` (n standard normal per joint and step, drawn
    from ``np_random``, then clipped to [-1, 1]) instead of the commanded ``a``: signal-dependent noise, whose
    sd grows with the command (Harris and Wolpert 1998, Nature 394:780); the reward and the recorded action
    are the command's, ``info["executed_action"]`` the executed one. k = 0 (the default) draws nothing.

    ## Observation space (42 values)
    | index | what | scale |
    | --- | --- | --- |
    | 0-6 | joint angles | rad |
    | 7-13 | joint velocities | 0.1 rad/s |
    | 14-20 | servo set-points | rad |
    | 21-23 | fingertip, relative to the shoulder | m |
    | 24-26 | moving point, relative to the shoulder | m |
    | 27-29 | moving point velocity | m/s |
    | 30-35 | point 0.1 s and 0.2 s ahead minus the point now | 5 x m |
    | 36-38 | point minus fingertip | 20 x m |
    | 39-41 | outward palm normal | unit vector |

    Because the point (and where it is going) is observed, one policy tracks any layout, desk height and arm
    it was trained over (``variation``): the study trained one policy per layout.

    ## Reward
    ``-(b * pos_err + c * |a|^2 + d * palm_err + e * |a - a_prev|^2)``: pos_err is the fingertip-to-point
    distance (m), palm_err the angle between the palm normal and straight down (rad), the last term an action
    smoothness term. Every term is in ``info`` (see ``reward_terms``).

    ## Episode
    Control at 100 Hz (timestep 2 ms, frame_skip 5). An episode visits ``target_order`` (default: every target
    once) and is truncated when the schedule ends; it never terminates. At reset the arm starts at an inverse
    kinematics posture with the fingertip on the centre (seeded with ``start_posture_deg`` when given).
    ``out_path_shape`` (K, 3), when given, moves the point out along that shape instead of the straight
    minimum-jerk line (:mod:`generators.task_paths`; e.g. a measured human fingertip path, normalised by
    :func:`motionsets.reach_paths.path_shape`); back, pause and hold are unchanged.

    Build it from a parsed :class:`schemas.task.ReachingTask` with :meth:`from_task`, or from the keyword
    arguments ``layout``, ``desk_height_m``, ``arm`` and ``timing`` (parsed into one here).

    ## Version history
    v0: first version; options ``out_path_shape`` and ``motor_noise`` added later (their defaults give the
    first version's episodes bit for bit).
    """

    metadata = {"render_modes": ["rgb_array"], "render_fps": 100}  # noqa: RUF012 (gymnasium convention)

    def __init__(
        self,
        layout: str | Path | TargetLayout = "circle8",
        desk_height_m: float = 0.9,
        arm: ArmGeometry | None = None,
        timing: Timing | None = None,
        reward_weights: RewardWeights | None = None,
        target_order: list[int] | None = None,
        variation: TaskVariation | None = None,
        action_scale_rad: float = 0.05,
        frame_skip: int = 5,
        initial_noise_rad: float = 0.0,
        start_posture_deg: tuple[float, ...] | None = None,
        render_mode: str | None = None,
        *,
        task: ReachingTask | None = None,
        out_path_shape: np.ndarray | None = None,
        motor_noise: float = 0.0,
    ):
        # the task is parsed (bounds, finite values, reachability) once, here, unless it comes parsed
        if task is None:
            task = ReachingTask(
                layout=resolve_layout(layout),
                desk_height_m=desk_height_m,
                arm=arm or ArmGeometry(),
                timing=timing or Timing(),
            )
        self.task = task
        self.base_layout = task.layout
        self.base_desk_height_m = task.desk_height_m
        self.base_arm = task.arm
        self.base_timing = task.timing
        self.reward_weights = reward_weights or RewardWeights()
        self.target_order = target_order
        self.variation = variation
        self.action_scale_rad = float(action_scale_rad)
        self.frame_skip = int(frame_skip)
        self.initial_noise_rad = float(initial_noise_rad)
        # a posture to start the reset's inverse kinematics from: the arm is redundant, and a human-like seed
        # (e.g. the UE_ADL protocol's start posture) keeps the solution human-like
        self.start_posture_rad = (
            None if start_posture_deg is None else np.radians(np.asarray(start_posture_deg))
        )
        self.out_path_shape = None if out_path_shape is None else check_shape(out_path_shape)
        if not (math.isfinite(motor_noise) and motor_noise >= 0):
            raise ValueError(f"motor_noise must be a finite number >= 0, got {motor_noise}")
        self.motor_noise = float(motor_noise)
        self.render_mode = render_mode

        self.action_space = spaces.Box(-1.0, 1.0, shape=(len(JOINT_NAMES),), dtype=np.float32)
        self.observation_space = spaces.Box(-np.inf, np.inf, shape=(OBSERVATION_SIZE,), dtype=np.float64)

        self._geometry: ArmGeometry | None = None
        self._load_arm(self.base_arm)
        self.dt = self.model.opt.timestep * self.frame_skip
        self._ik_cache: dict[tuple, np.ndarray] = {}
        self._renderer = None
        self.layout = self.base_layout
        self.desk_height_m = self.base_desk_height_m
        self.timing = self.base_timing
        self.schedule: Schedule | None = None

    @classmethod
    def from_task(cls, task: ReachingTask, **kwargs) -> ReachingEnv:
        """The env of a parsed task (the main command's, a twin's); ``kwargs`` are the other keyword arguments."""
        return cls(task=task, **kwargs)

    # -- set-up ---------------------------------------------------------------------------------------------
    def _load_arm(self, geometry: ArmGeometry) -> None:
        if geometry == self._geometry:
            return
        # each env compiles its own model: rendering moves the point's site in the model
        self.model = build_spec(geometry).compile()
        self.data = mujoco.MjData(self.model)
        self.index = ArmIndex(self.model)
        self._geometry = geometry
        self._ik_cache = {}

    def _sample_episode(self) -> tuple[ArmGeometry, TargetLayout, float, Timing, list[int] | None]:
        """Arm, layout, desk height, timing and target order of the next episode."""
        if self.variation is None:
            return (
                self.base_arm,
                self.base_layout,
                self.base_desk_height_m,
                self.base_timing,
                self.target_order,
            )
        v, rng = self.variation, self.np_random
        for _ in range(50):
            scale = round(float(rng.uniform(*v.arm_scale)) / 0.02) * 0.02  # quantised: few distinct models
            arm = self.base_arm.model_copy(
                update={
                    "upper_arm_m": round(self.base_arm.upper_arm_m * scale, 4),
                    "forearm_m": round(self.base_arm.forearm_m * scale, 4),
                    "hand_m": round(self.base_arm.hand_m * scale, 4),
                }
            )
            height = float(rng.uniform(*v.desk_height_m))
            time_scale = float(rng.uniform(*v.movement_time_scale))
            timing = self.base_timing.model_copy(
                update={
                    "out_s": self.base_timing.out_s * time_scale,
                    "back_s": self.base_timing.back_s * time_scale,
                }
            )
            kind = rng.uniform()
            if kind < v.base_layout_probability:
                layout = self.base_layout
            elif kind < v.base_layout_probability + v.free_points_probability:
                layout = self._random_free_points(rng, arm)
            else:
                layout = TargetLayout.circle(
                    n_targets=int(rng.integers(2, 9)),
                    diameter_m=float(rng.uniform(*v.circle_diameter_m)),
                    name="random-circle",
                    centre_forward_m=float(rng.uniform(*v.centre_forward_m)),
                    centre_left_m=float(rng.uniform(*v.centre_left_m)),
                    first_angle_deg=float(rng.uniform(0, 360)),
                )
            if reach_problems(layout, height, arm):
                continue
            ids = [t.id for t in layout.targets]
            order = [int(i) for i in rng.choice(ids, size=v.targets_per_episode, replace=True)]
            return arm, layout, height, timing, order
        return self.base_arm, self.base_layout, self.base_desk_height_m, self.base_timing, self.target_order

    @staticmethod
    def _random_free_points(rng: np.random.Generator, arm: ArmGeometry) -> TargetLayout:
        """A start near the body and targets anywhere in front: forward and across reaches, as in UE_ADL."""
        reach = arm.reach_m
        centre_forward = float(rng.uniform(*FREE_POINTS_CENTRE_FORWARD_M))
        centre_left = float(rng.uniform(*FREE_POINTS_CENTRE_LEFT_M))
        targets = []
        for target_id in range(1, 4):
            # from the right to across the body
            angle = rng.uniform(
                math.radians(FREE_POINTS_AZIMUTH_DEG[0]), math.radians(FREE_POINTS_AZIMUTH_DEG[1])
            )
            distance = rng.uniform(*FREE_POINTS_REACH_FRACTION) * reach
            targets.append(
                Target(
                    id=target_id,
                    offset_m=(
                        float(distance * math.cos(angle) * FREE_POINTS_SPREAD),
                        float(distance * math.sin(angle) * FREE_POINTS_SPREAD),
                        float(rng.uniform(*FREE_POINTS_RISE_M)),
                    ),
                )
            )
        return TargetLayout(
            name="random-points",
            centre_forward_m=centre_forward,
            centre_left_m=centre_left,
            targets=tuple(targets),
        )

    def _initial_posture(self, start: np.ndarray) -> np.ndarray:
        key = tuple(np.round(start, 4))
        if key not in self._ik_cache:
            if self.start_posture_rad is None:
                q, _ = solve_ik(self.model, start)
            else:
                # keep the given posture (refined on position only, no palm-down pull) so the start stays human
                q, _ = solve_ik(self.model, start, q_init=self.start_posture_rad, palm_weight=0.0)
            self._ik_cache[key] = q
        return self._ik_cache[key]

    # -- gymnasium API --------------------------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        arm, self.layout, self.desk_height_m, self.timing, order = self._sample_episode()
        self._load_arm(arm)
        self.schedule = build_schedule(self.layout, self.desk_height_m, arm, self.timing, order, dt=self.dt)
        if self.out_path_shape is not None:
            self.schedule = with_out_path(
                self.schedule, self.out_path_shape, self.layout, self.desk_height_m, arm
            )
        self.step_index = 0
        q = self._initial_posture(self.schedule.point_pos_m[0]).copy()
        if self.initial_noise_rad > 0:
            q += self.np_random.normal(0.0, self.initial_noise_rad, size=q.shape)
            q = np.clip(q, self.index.joint_low, self.index.joint_high)
        mujoco.mj_resetData(self.model, self.data)
        self.data.qpos[self.index.qpos_adr] = q
        self.setpoint = q.copy()
        self.data.ctrl[self.index.actuator_ids] = self.setpoint
        mujoco.mj_forward(self.model, self.data)
        self.previous_action = np.zeros(len(JOINT_NAMES))
        return self._observation(), self._info_now()

    def step(self, action):
        action = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
        executed = action
        if self.motor_noise > 0:
            noise = self.np_random.standard_normal(action.shape)
            executed = np.clip(action + self.motor_noise * np.abs(action) * noise, -1.0, 1.0)
        self.setpoint = np.clip(
            self.setpoint + self.action_scale_rad * executed, self.index.joint_low, self.index.joint_high
        )
        self.data.ctrl[self.index.actuator_ids] = self.setpoint
        mujoco.mj_step(self.model, self.data, nstep=self.frame_skip)
        self.step_index += 1
        fingertip = fingertip_position(self.data, self.index)
        point = self.schedule.point_pos_m[self.step_index]
        pos_err = float(np.linalg.norm(fingertip - point))
        palm_err = palm_down_error(palm_normal(self.data, self.index))
        terms = reward_terms(pos_err, action, palm_err, self.previous_action, self.reward_weights)
        reward = sum(value for key, value in terms.items() if key.startswith("reward_"))
        self.previous_action = action
        truncated = self.step_index >= len(self.schedule) - 1
        info = self._info_now() | terms
        if self.motor_noise > 0:
            info["executed_action"] = executed
        return self._observation(), float(reward), False, truncated, info

    def _info_now(self) -> dict:
        s = self.schedule
        return {
            "time_s": float(s.time_s[self.step_index]),
            "target_id": int(s.target_id[self.step_index]),
            "phase": int(s.phase[self.step_index]),
            "movement_index": int(s.movement_index[self.step_index]),
        }

    def _observation(self) -> np.ndarray:
        s, i = self.schedule, self.step_index
        q = self.data.qpos[self.index.qpos_adr]
        qdot = self.data.qvel[self.index.dof_adr]
        fingertip = fingertip_position(self.data, self.index)
        point = s.point_pos_m[i]
        ahead = [LOOKAHEAD_GAIN * (s.ahead(i, seconds) - point) for seconds in LOOKAHEAD_S]
        return np.concatenate(
            [
                q,
                VELOCITY_GAIN * qdot,
                self.setpoint,
                fingertip,
                point,
                s.point_vel_m_s[i],
                *ahead,
                ERROR_GAIN * (point - fingertip),
                palm_normal(self.data, self.index),
            ]
        )

    # -- recording helpers used by the rollout --------------------------------------------------------------
    def joint_angles_rad(self) -> np.ndarray:
        return self.data.qpos[self.index.qpos_adr].copy()

    def fingertip_m(self) -> np.ndarray:
        return fingertip_position(self.data, self.index).copy()

    def point_m(self) -> np.ndarray:
        return self.schedule.point_pos_m[self.step_index].copy()

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        if self._renderer is None:
            self._renderer = mujoco.Renderer(self.model, 480, 640)
        shoulder = self.data.xpos[self.index.shoulder_body]
        self.model.site_pos[self.index.point_site] = shoulder + self.point_m()
        mujoco.mj_forward(self.model, self.data)
        self._renderer.update_scene(self.data, camera="side_view")
        return self._renderer.render()

    def close(self):
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None
