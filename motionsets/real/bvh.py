"""BVH reader (hierarchy + motion) and joint angles of the arm from the BVH rotations.

Written for the files of Perception Neuron's Axis Neuron (the source study's system), which follow the usual
BVH habits: Y up, the character facing +Z (its left = +X), centimetres, a T-pose rest (all rotations zero: arms
straight out sideways, palms down), each joint's rotation composed in the order its ``CHANNELS`` line lists
(``v_parent = R_c1 R_c2 R_c3 v_local``), and joint names ``Hips, Spine ... Spine3, RightShoulder, RightArm,
RightForeArm, RightHand`` (``Left...`` for the left arm).

Joint angles: the thorax is the parent of ``<Side>Shoulder`` (Axis Neuron: ``Spine3``); thorax->humerus is
``<Side>Arm``'s orientation relative to it, humerus->forearm ``<Side>ForeArm``'s relative to the arm, forearm->
hand ``<Side>Hand``'s. Each relative rotation is re-expressed in the simulator's frame (x forward = BVH +Z,
y left = BVH +X, z up = BVH +Y) and applied to the T-pose (shoulder abducted 90 deg, palm down, which is the
simulator's neutral forearm abducted 90 deg), then decomposed with :mod:`motionsets.conventions` into the
simulator's angles (``motionsets-arm-v1``). A left arm is mirrored (y -> -y) first, so its angles read as those of
a right arm.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from motionsets.channels import COMMON_CHANNELS, specs
from motionsets.conventions import (
    ANGLE_CHANNELS,
    WRIST_AXES,
    decompose,
    elbow_angles,
    humerus_orientation,
    rot,
    shoulder_angles,
)
from motionsets.episode import Episode
from motionsets.real.errors import ImportProblem, RealDataImportError
from schemas import ChannelSpec, EpisodeMeta

__all__ = [
    "ARM_JOINTS",
    "BVH_TO_SIM",
    "BVHData",
    "BVHJoint",
    "arm_angles",
    "channel_specs",
    "format_bvh",
    "import_bvh_files",
    "read_bvh",
    "read_bvh_episode",
]

#: Axis Neuron names of the arm joints, by role; ``{side}`` is ``Right`` or ``Left``.
ARM_JOINTS = {
    "shoulder_girdle": "{side}Shoulder",
    "humerus": "{side}Arm",
    "forearm": "{side}ForeArm",
    "hand": "{side}Hand",
}
#: Rows: the simulator's x (forward), y (left), z (up) in BVH coordinates (+Z, +X, +Y).
BVH_TO_SIM = np.array([[0.0, 0.0, 1.0], [1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])
_MIRROR_Y = np.diag([1.0, -1.0, 1.0])
#: The T-pose humerus (and straight, neutral forearm and hand) in the simulator's convention.
_R_TPOSE = humerus_orientation(0.0, 90.0, 0.0)
_ROT_CHANNELS = {"xrotation": "x", "yrotation": "y", "zrotation": "z"}
_POS_CHANNELS = {"xposition", "yposition", "zposition"}


@dataclass
class BVHJoint:
    name: str
    offset: np.ndarray
    channels: list[str]
    parent: str | None
    children: list[str] = field(default_factory=list)
    line: int = 0  # line of its ROOT/JOINT statement
    channel_start: int = 0  # column of its first channel in a motion row


@dataclass
class BVHData:
    """A parsed BVH file: joints by name (hierarchy order), motion ``(n_frames, n_channels)``, frame time (s)."""

    path: str
    joints: dict[str, BVHJoint]
    motion: np.ndarray
    frame_time_s: float

    @property
    def n_frames(self) -> int:
        return int(self.motion.shape[0])

    def joint(self, name: str) -> BVHJoint:
        try:
            return self.joints[name]
        except KeyError:
            raise KeyError(
                f"{self.path}: unknown joint {name!r}; the file has {', '.join(self.joints)}"
            ) from None

    def local_rotations(self, name: str) -> np.ndarray:
        """(n_frames, 3, 3) rotation of joint ``name`` relative to its parent, in BVH coordinates."""
        j = self.joint(name)
        R = np.broadcast_to(np.eye(3), (self.n_frames, 3, 3)).copy()
        for k, ch in enumerate(j.channels):
            axis = _ROT_CHANNELS.get(ch.lower())
            if axis is not None:
                R = R @ rot(axis, self.motion[:, j.channel_start + k])
        return R

    def global_rotations(self, name: str) -> np.ndarray:
        """(n_frames, 3, 3) orientation of joint ``name`` in the BVH world frame."""
        chain = []
        j: str | None = name
        while j is not None:
            chain.append(j)
            j = self.joint(j).parent
        R = np.broadcast_to(np.eye(3), (self.n_frames, 3, 3)).copy()
        for k in reversed(chain):
            R = R @ self.local_rotations(k)
        return R


def read_bvh(path: str | Path) -> BVHData:
    """Parse a BVH file; a malformed one raises :class:`RealDataImportError` naming the file and line."""
    path = Path(path)
    try:
        lines = path.read_text().splitlines()
    except (OSError, UnicodeDecodeError) as err:
        raise RealDataImportError([ImportProblem.at(path, f"cannot read: {err}")], "read_bvh") from None

    def fail(msg: str, line: int | None) -> None:
        raise RealDataImportError([ImportProblem.at(path, msg, line)], "read_bvh")

    tokens: list[tuple[int, list[str]]] = [(n, ln.split()) for n, ln in enumerate(lines, 1) if ln.strip()]
    if not tokens or tokens[0][1][0].upper() != "HIERARCHY":
        fail("expected HIERARCHY on the first line", tokens[0][0] if tokens else 1)
    joints: dict[str, BVHJoint] = {}
    stack: list[str | None] = []
    pending: BVHJoint | None = None
    n_channels = 0
    i = 1
    end_site_depth = 0
    while i < len(tokens):
        n, t = tokens[i]
        kw = t[0].upper()
        if kw == "MOTION":
            break
        if kw in ("ROOT", "JOINT"):
            if len(t) < 2:
                fail(f"{kw} without a name", n)
            if t[1] in joints:
                fail(f"joint {t[1]!r} declared twice", n)
            parent = stack[-1] if stack else None
            if kw == "ROOT" and parent is not None:
                fail("ROOT inside another joint", n)
            pending = BVHJoint(name=t[1], offset=np.zeros(3), channels=[], parent=parent, line=n)
            joints[t[1]] = pending
            if parent is not None:
                joints[parent].children.append(t[1])
        elif kw == "END":
            end_site_depth = len(stack) + 1
            pending = None
        elif t[0] == "{":
            stack.append(pending.name if pending is not None else None)
            pending = None
        elif t[0] == "}":
            if not stack:
                fail("unbalanced '}'", n)
            stack.pop()
            if end_site_depth and len(stack) < end_site_depth:
                end_site_depth = 0
        elif kw == "OFFSET":
            try:
                off = np.array([float(x) for x in t[1:4]])
            except ValueError:
                fail(f"OFFSET needs 3 numbers, got {t[1:]}", n)
            if len(off) != 3:
                fail(f"OFFSET needs 3 numbers, got {t[1:]}", n)
            if stack and stack[-1] is not None and not end_site_depth:
                joints[stack[-1]].offset = off
        elif kw == "CHANNELS":
            owner = stack[-1] if stack else None
            if owner is None:
                fail("CHANNELS outside a joint", n)
            try:
                k = int(t[1])
            except (IndexError, ValueError):
                fail("CHANNELS needs a count", n)
            names = t[2:]
            if len(names) != k:
                fail(f"CHANNELS declares {k} channels but names {len(names)}", n)
            bad = [c for c in names if c.lower() not in _ROT_CHANNELS and c.lower() not in _POS_CHANNELS]
            if bad:
                fail(f"unknown channel(s) {bad}", n)
            joints[owner].channels = names
            joints[owner].channel_start = n_channels
            n_channels += k
        else:
            fail(f"unexpected {t[0]!r} in the hierarchy", n)
        i += 1
    if stack:
        fail("hierarchy not closed (missing '}')", tokens[min(i, len(tokens) - 1)][0])
    if not joints:
        fail("no joints in the hierarchy", tokens[0][0])
    if i >= len(tokens):
        fail("no MOTION section", tokens[-1][0])
    try:
        n_frames = int(tokens[i + 1][1][-1]) if tokens[i + 1][1][0].lower().startswith("frames") else None
        frame_time = float(tokens[i + 2][1][-1]) if tokens[i + 2][1][0].lower() == "frame" else None
    except (IndexError, ValueError):
        n_frames = frame_time = None
    if n_frames is None or frame_time is None or frame_time <= 0:
        fail("MOTION must be followed by 'Frames: N' and 'Frame Time: dt'", tokens[i][0])
    rows = tokens[i + 3 :]
    if len(rows) != n_frames:
        fail(f"'Frames: {n_frames}' but {len(rows)} motion rows", tokens[i + 1][0])
    motion = np.empty((n_frames, n_channels))
    for k, (n, t) in enumerate(rows):
        if len(t) != n_channels:
            fail(f"{len(t)} values, the hierarchy declares {n_channels} channels", n)
        try:
            motion[k] = [float(x) for x in t]
        except ValueError:
            fail("non-numeric value in a motion row", n)
    return BVHData(path=str(path), joints=joints, motion=motion, frame_time_s=frame_time)


def _to_sim(R_bvh: np.ndarray, side: str) -> np.ndarray:
    R = BVH_TO_SIM @ R_bvh @ BVH_TO_SIM.T
    if side == "left":
        R = _MIRROR_Y @ R @ _MIRROR_Y
    return R


def arm_angles(data: BVHData, side: str = "right") -> dict[str, np.ndarray]:
    """The seven angle channels (deg, ``motionsets-arm-v1``) and ``time_s`` of one arm of a BVH recording.

    Raises :class:`RealDataImportError` naming the file, the line and what the file has instead when one of the
    arm joints (:data:`ARM_JOINTS`) is missing."""
    if side not in ("right", "left"):
        raise ValueError(f"side must be 'right' or 'left', got {side!r}")
    Side = side.capitalize()
    names = {role: pattern.format(side=Side) for role, pattern in ARM_JOINTS.items()}
    missing = [n for n in names.values() if n not in data.joints]
    if missing:
        expected = list(names.values())
        problems = []
        for name in missing:
            # point at what the file has where the missing joint should be: the children of its expected parent
            k = expected.index(name)
            parent = next((expected[i] for i in range(k - 1, -1, -1) if expected[i] in data.joints), None)
            if parent is not None:
                kids = [f"{c} (line {data.joints[c].line})" for c in data.joints[parent].children] or [
                    "nothing"
                ]
                where = f"under {parent} the file has {', '.join(kids)}"
                line = data.joints[parent].line
            else:
                where = f"the file has {', '.join(data.joints)}"
                line = None
            problems.append(
                ImportProblem.at(
                    data.path, f"unknown arm joint: no {name!r} (Axis Neuron names {expected}); {where}", line
                )
            )
        raise RealDataImportError(problems, f"arm_angles ({side} arm)")
    thorax_name = data.joint(names["shoulder_girdle"]).parent
    thorax = data.global_rotations(thorax_name) if thorax_name else np.eye(3)
    g_hum = data.global_rotations(names["humerus"])
    g_fore = data.global_rotations(names["forearm"])
    g_hand = data.global_rotations(names["hand"])
    rel_hum = _to_sim(np.swapaxes(thorax, -1, -2) @ g_hum, side)
    rel_fore = _to_sim(np.swapaxes(thorax, -1, -2) @ g_fore, side)
    rel_hand = _to_sim(np.swapaxes(thorax, -1, -2) @ g_hand, side)
    H = rel_hum @ _R_TPOSE
    F = rel_fore @ _R_TPOSE
    W = rel_hand @ _R_TPOSE
    sh = shoulder_angles(H)
    el = elbow_angles(np.swapaxes(H, -1, -2) @ F)
    wr = decompose(np.swapaxes(F, -1, -2) @ W, (*WRIST_AXES, "+z"))
    values = [sh[:, 0], sh[:, 1], sh[:, 2], el[:, 0], el[:, 2], wr[:, 0], wr[:, 1]]
    out = {"time_s": np.arange(data.n_frames) * data.frame_time_s}
    out.update(dict(zip(ANGLE_CHANNELS, values, strict=True)))
    return out


def format_bvh(
    joints: list[tuple[str, str | None, tuple[float, float, float], list[str]]],
    motion: np.ndarray,
    frame_time_s: float,
) -> str:
    """A BVH text from ``(name, parent, offset, channels)`` in hierarchy order (each joint's parent listed
    before it; childless joints get an End Site) and a motion array ``(n_frames, n_channels)``."""
    children: dict[str | None, list[str]] = {}
    spec = {}
    for name, parent, offset, channels in joints:
        children.setdefault(parent, []).append(name)
        spec[name] = (offset, channels)
    out = ["HIERARCHY"]

    def emit(name: str, depth: int, root: bool) -> None:
        pad = "\t" * depth
        offset, channels = spec[name]
        out.append(f"{pad}{'ROOT' if root else 'JOINT'} {name}")
        out.append(f"{pad}{{")
        out.append(f"{pad}\tOFFSET {offset[0]:.6f} {offset[1]:.6f} {offset[2]:.6f}")
        out.append(f"{pad}\tCHANNELS {len(channels)} {' '.join(channels)}")
        kids = children.get(name, [])
        for kid in kids:
            emit(kid, depth + 1, False)
        if not kids:
            out.append(f"{pad}\tEnd Site")
            out.append(f"{pad}\t{{")
            out.append(f"{pad}\t\tOFFSET 0.000000 -10.000000 0.000000")
            out.append(f"{pad}\t}}")
        out.append(f"{pad}}}")

    roots = children.get(None, [])
    if len(roots) != 1:
        raise ValueError(f"a BVH needs exactly one root joint, got {roots}")
    emit(roots[0], 0, True)
    out += ["MOTION", f"Frames: {len(motion)}", f"Frame Time: {frame_time_s:.7f}"]
    out += [" ".join(f"{x:.6f}" for x in row) for row in np.asarray(motion, dtype=float)]
    return "\n".join(out) + "\n"


def channel_specs() -> list[ChannelSpec]:
    """Channels of an episode made by :func:`read_bvh_episode` (time and the seven angles, simulator convention)."""
    return specs(COMMON_CHANNELS)


def read_bvh_episode(path: str | Path, meta: EpisodeMeta, side: str = "right") -> Episode:
    """One BVH recording as an :class:`~motionsets.episode.Episode` (``time_s`` + the seven angles of ``side``,
    ``motionsets-arm-v1``) with metadata ``meta`` (:class:`schemas.EpisodeMeta`)."""
    return Episode(meta=meta, channels=arm_angles(read_bvh(path), side))


def import_bvh_files(
    paths, *, side: str = "right", task: str = "recording", subject: str | None = None
) -> tuple[list[Episode], list[ImportProblem]]:
    """Every BVH file as one episode (id = file stem made safe, trial = order); returns ``(episodes, problems)``:
    a malformed file or one without the arm's joints is reported (file and line) and skipped."""
    episodes, problems = [], []
    for trial, p in enumerate(sorted(Path(x) for x in paths), start=1):
        eid = re.sub(r"[^A-Za-z0-9_.\-]", "_", p.stem) or f"trial{trial}"
        meta = EpisodeMeta(
            episode_id=eid,
            task=task,
            subject=subject,
            side=side,
            trial=trial,
            source="real",
            extra={"file": p.name},
        )
        try:
            episodes.append(read_bvh_episode(p, meta, side))
        except RealDataImportError as err:
            problems.extend(err.problems)
    return episodes, problems
