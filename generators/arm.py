"""The simulated arm: model building (scaled to an ArmGeometry), physics helpers and inverse kinematics.

Physics helpers are kept apart from the task (as dm_control does with ``finger_to_target``) so that the env, the
rollout and the tests share one definition of "fingertip", "palm error" and so on.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

import mujoco
import numpy as np

from schemas.layout import (
    WINTER_COM_FRACTION,
    WINTER_GYRATION_FRACTION,
    WINTER_MASS_FRACTION,
    ArmGeometry,
)

ARM_XML = Path(__file__).parent / "assets" / "arm.xml"

#: Joint names in qpos order; the dataset channels are these names + "_deg".
JOINT_NAMES = (
    "shoulder_flexion",
    "shoulder_abduction",
    "shoulder_rotation",
    "elbow_flexion",
    "forearm_pronation",
    "wrist_flexion",
    "wrist_deviation",
)
SEGMENTS = ("upper_arm", "forearm", "hand")


def _segment_lengths(geometry: ArmGeometry) -> dict[str, float]:
    return {"upper_arm": geometry.upper_arm_m, "forearm": geometry.forearm_m, "hand": geometry.hand_m}


def build_spec(geometry: ArmGeometry) -> mujoco.MjSpec:
    """Load the MJCF and scale segment lengths, masses and inertias to ``geometry`` (no XML templating)."""
    spec = mujoco.MjSpec.from_file(str(ARM_XML))
    lengths = _segment_lengths(geometry)
    spec.body("thorax").pos = [0.0, 0.0, geometry.shoulder_height_m]
    spec.body("forearm").pos = [0.0, 0.0, -lengths["upper_arm"]]
    spec.body("hand").pos = [0.0, 0.0, -lengths["forearm"]]
    for segment in SEGMENTS:
        length = lengths[segment]
        body = spec.body(segment)
        mass = WINTER_MASS_FRACTION[segment] * geometry.body_mass_kg
        gyration = WINTER_GYRATION_FRACTION[segment] * length
        body.mass = mass
        body.ipos = [0.0, 0.0, -WINTER_COM_FRACTION[segment] * length]
        # Transverse inertia from Winter's radius of gyration; axial inertia of a solid cylinder of the geom's
        # radius (Winter gives no axial value).
        radius = 0.045 if segment == "upper_arm" else 0.035 if segment == "forearm" else 0.03
        body.inertia = [mass * gyration**2, mass * gyration**2, 0.5 * mass * radius**2]
    spec.geom("upper_arm_geom").fromto = [0, 0, 0, 0, 0, -lengths["upper_arm"]]
    spec.geom("forearm_geom").fromto = [0, 0, 0, 0, 0, -lengths["forearm"]]
    hand_geom = spec.geom("hand_geom")
    hand_geom.pos = [0.0, 0.0, -lengths["hand"] / 2]
    hand_geom.size = [0.012, 0.04, lengths["hand"] / 2]
    spec.site("fingertip").pos = [0.0, 0.0, -lengths["hand"]]
    spec.site("palm").pos = [0.0, 0.012, -0.37 * lengths["hand"]]
    return spec


@lru_cache(maxsize=64)
def _compiled(geometry: ArmGeometry) -> mujoco.MjModel:
    return build_spec(geometry).compile()


def build_model(geometry: ArmGeometry | None = None) -> mujoco.MjModel:
    """A compiled model for this geometry. Models are cached per geometry; callers must not mutate them."""
    return _compiled(geometry or ArmGeometry())


class ArmIndex:
    """Ids of the named elements a task needs, looked up once per model."""

    def __init__(self, model: mujoco.MjModel):
        self.model = model
        self.joint_ids = np.array([model.joint(name).id for name in JOINT_NAMES])
        self.qpos_adr = model.jnt_qposadr[self.joint_ids]
        self.dof_adr = model.jnt_dofadr[self.joint_ids]
        self.actuator_ids = np.array([model.actuator(f"{name}_servo").id for name in JOINT_NAMES])
        self.fingertip_site = model.site("fingertip").id
        self.palm_site = model.site("palm").id
        self.point_site = model.site("moving_point").id
        self.shoulder_body = model.body("upper_arm").id
        # joint ranges in radians (compiled: angle="degree" is converted for joints)
        self.joint_low = model.jnt_range[self.joint_ids, 0].copy()
        self.joint_high = model.jnt_range[self.joint_ids, 1].copy()


def shoulder_position(data: mujoco.MjData, index: ArmIndex) -> np.ndarray:
    return data.xpos[index.shoulder_body]


def fingertip_position(data: mujoco.MjData, index: ArmIndex) -> np.ndarray:
    """Fingertip (middle fingertip site) relative to the shoulder joint centre, metres."""
    return data.site_xpos[index.fingertip_site] - data.xpos[index.shoulder_body]


def palm_normal(data: mujoco.MjData, index: ArmIndex) -> np.ndarray:
    """Outward unit normal of the palm in the world frame."""
    return data.site_xmat[index.palm_site].reshape(3, 3)[:, 2].copy()


def palm_down_error(normal: np.ndarray) -> float:
    """Angle (rad) between the palm's outward normal and straight down."""
    return float(np.arccos(np.clip(-normal[2], -1.0, 1.0)))


#: Starting postures for inverse kinematics (rad): reaching forward, across the body, folded near the chest.
IK_STARTS = (
    (0.6, 0.1, 0.2, 1.2, 1.2, 0.0, 0.0),
    (0.3, -0.3, 0.8, 1.8, 1.2, 0.0, 0.0),
    (0.0, -0.5, 1.2, 2.2, 1.0, 0.3, 0.0),
    (0.8, -0.6, 0.5, 1.5, 1.3, 0.0, 0.0),
)


def solve_ik(
    model: mujoco.MjModel,
    target_rel: np.ndarray,
    q_init: np.ndarray | None = None,
    palm_weight: float = 0.05,
    iterations: int = 200,
    damping: float = 1e-3,
) -> tuple[np.ndarray, float]:
    """Joint angles (rad) that put the fingertip at ``target_rel`` (relative to the shoulder), palm down if possible.

    Damped least squares on the fingertip position, with a weak secondary task turning the palm normal down
    (weak because a palm held exactly down cannot reach the far targets). Without ``q_init`` it starts from each
    of ``IK_STARTS`` and keeps the best. Returns (q, fingertip error in m).
    """
    starts = IK_STARTS if q_init is None else (q_init,)
    best_q, best_error = None, np.inf
    for start in starts:
        q, error = _solve_ik_from(
            model, np.asarray(target_rel, float), np.asarray(start, float), palm_weight, iterations, damping
        )
        if error < best_error - 1e-6:
            best_q, best_error = q, error
        if best_error < 1e-4:
            break
    return best_q, best_error


def _solve_ik_from(model, target_rel, q, palm_weight, iterations, damping):
    data = mujoco.MjData(model)
    index = ArmIndex(model)
    q = q.copy()
    jacp = np.zeros((3, model.nv))
    jacr = np.zeros((3, model.nv))
    error = np.inf
    for _ in range(iterations):
        data.qpos[index.qpos_adr] = q
        mujoco.mj_kinematics(model, data)
        mujoco.mj_comPos(model, data)
        delta = target_rel - fingertip_position(data, index)
        error = float(np.linalg.norm(delta))
        normal = palm_normal(data, index)
        mujoco.mj_jacSite(model, data, jacp, jacr, index.fingertip_site)
        jp = jacp[:, index.dof_adr].copy()
        # palm: rotate the normal toward -z; an angular velocity w changes the normal by w x n
        axis = np.cross(normal, np.array([0.0, 0.0, -1.0]))
        mujoco.mj_jacSite(model, data, jacp, jacr, index.palm_site)
        jr = jacr[:, index.dof_adr]
        jac = np.vstack([jp, palm_weight * jr])
        rhs = np.concatenate([delta, palm_weight * axis])
        step = jac.T @ np.linalg.solve(jac @ jac.T + damping * np.eye(6), rhs)
        q = np.clip(q + step, index.joint_low, index.joint_high)
        if error < 1e-5 and np.linalg.norm(axis) < 1e-3:
            break
    # the error of the final q, not of the last iterate before the step
    data.qpos[index.qpos_adr] = q
    mujoco.mj_kinematics(model, data)
    return q, float(np.linalg.norm(target_rel - fingertip_position(data, index)))
