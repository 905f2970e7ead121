"""Models of the reaching task's variation: arm geometry, target layouts, timing, reward weights.

These are written into every synthetic dataset's manifest (its ``variation``) and read back from JSON files a user
supplies (custom layouts, a subject's arm), so they live in ``schemas`` with a ``schema_version`` each.
"""

from __future__ import annotations

import math
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

LAYOUT_SCHEMA_VERSION = "1.0.0"

# Winter, Biomechanics and Motor Control of Human Movement, 4th ed. (2009), Table 4.1: segment length as a
# fraction of body height, mass as a fraction of body mass, centre of mass from the proximal end and radius of
# gyration about the centre of mass, both as fractions of segment length.
WINTER_LENGTH_FRACTION = {"upper_arm": 0.186, "forearm": 0.146, "hand": 0.108}
WINTER_MASS_FRACTION = {"upper_arm": 0.028, "forearm": 0.016, "hand": 0.006}
WINTER_COM_FRACTION = {"upper_arm": 0.436, "forearm": 0.430, "hand": 0.506}
WINTER_GYRATION_FRACTION = {"upper_arm": 0.322, "forearm": 0.303, "hand": 0.297}

DEFAULT_BODY_HEIGHT_M = 1.75
DEFAULT_BODY_MASS_KG = 75.0


#: Most targets one layout may hold: a layout is visited target by target (2.7 s each at the default timing), so
#: a layout of 100,000 targets would run for days; a user asking for one has mistyped.
MAX_TARGETS = 64


class _Strict(BaseModel):
    # NaN and inf are refused when a value is parsed: a NaN desk height would otherwise pass every bound check
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


class ArmGeometry(_Strict):
    """Lengths and mass of the simulated right arm.

    The default is Winter's proportions for a 1.75 m, 75 kg adult (close to the 50th percentile of adult men):
    upper arm 0.3255 m (shoulder to elbow joint centre), forearm 0.2555 m (elbow to wrist), hand 0.189 m (wrist to
    the tip of the middle finger). ``shoulder_height_m`` is the shoulder joint centre above the floor. Its default,
    1.20 m, is a project choice, not a measurement: with the circle8 centre 0.32 m in front of the shoulder it keeps
    the study's 0.5 m circle reachable at every desk height from 0.75 m to 1.05 m. Set it from a subject.
    """

    schema_version: str = LAYOUT_SCHEMA_VERSION
    upper_arm_m: float = Field(
        round(WINTER_LENGTH_FRACTION["upper_arm"] * DEFAULT_BODY_HEIGHT_M, 4), gt=0.15, lt=0.5
    )
    forearm_m: float = Field(
        round(WINTER_LENGTH_FRACTION["forearm"] * DEFAULT_BODY_HEIGHT_M, 4), gt=0.1, lt=0.45
    )
    hand_m: float = Field(round(WINTER_LENGTH_FRACTION["hand"] * DEFAULT_BODY_HEIGHT_M, 4), gt=0.08, lt=0.3)
    body_mass_kg: float = Field(DEFAULT_BODY_MASS_KG, gt=25, lt=200)
    shoulder_height_m: float = Field(1.20, gt=0.6, lt=1.8)

    @classmethod
    def from_body(cls, height_m: float, mass_kg: float, shoulder_height_m: float = 1.20) -> ArmGeometry:
        """Winter's proportions for a person of this height and mass."""
        return cls(
            upper_arm_m=round(WINTER_LENGTH_FRACTION["upper_arm"] * height_m, 4),
            forearm_m=round(WINTER_LENGTH_FRACTION["forearm"] * height_m, 4),
            hand_m=round(WINTER_LENGTH_FRACTION["hand"] * height_m, 4),
            body_mass_kg=mass_kg,
            shoulder_height_m=shoulder_height_m,
        )

    @property
    def reach_m(self) -> float:
        """Shoulder joint centre to fingertip with the arm straight."""
        return self.upper_arm_m + self.forearm_m + self.hand_m


class Target(_Strict):
    """One target: its id (1-based, as in the study) and its position relative to the layout's centre."""

    id: int = Field(ge=1)
    offset_m: tuple[float, float, float] = Field(
        description="dx forward, dy left, dz up from the centre, metres"
    )


class TargetLayout(_Strict):
    """Where the moving point starts (the centre) and the targets it visits, centre-out-centre, in order.

    The centre is given relative to the shoulder joint centre in the horizontal plane (x forward, y left); its
    height is the desk height of the task, so one layout serves every desk height.
    """

    schema_version: str = LAYOUT_SCHEMA_VERSION
    name: str = Field(pattern=r"^[a-z0-9][a-z0-9_.-]*$")
    centre_forward_m: float = Field(0.32, ge=0.0, le=1.0)
    centre_left_m: float = Field(0.0, ge=-1.0, le=1.0)
    centre_above_desk_m: float = Field(0.0, ge=0.0, le=0.5, description="fingertip height above the desk")
    targets: tuple[Target, ...] = Field(min_length=1, max_length=MAX_TARGETS)

    @model_validator(mode="after")
    def _unique_ids(self) -> TargetLayout:
        ids = [t.id for t in self.targets]
        if len(set(ids)) != len(ids):
            raise ValueError(f"target ids must be unique, got {ids}")
        return self

    @classmethod
    def circle(
        cls,
        n_targets: int = 8,
        diameter_m: float = 0.5,
        name: str | None = None,
        centre_forward_m: float = 0.32,
        centre_left_m: float = 0.0,
        first_angle_deg: float = 0.0,
    ) -> TargetLayout:
        """N targets evenly on a horizontal circle.

        Numbering (our reading of the study's Figure 1): target 1 lies straight ahead, away from the body
        (+x), and the ids increase counter-clockwise seen from above, so with 8 targets 3 is to the left, 5 is
        nearest the body and 7 is to the right. Odd ids are then the four on the body's axes, even ids the
        diagonals.
        """
        if not 1 <= n_targets <= MAX_TARGETS:
            raise ValueError(f"a circle holds 1 to {MAX_TARGETS} targets, not {n_targets}")
        radius = diameter_m / 2.0
        targets = []
        for i in range(n_targets):
            angle = math.radians(first_angle_deg + 360.0 * i / n_targets)
            dx, dy = radius * math.cos(angle), radius * math.sin(angle)
            targets.append(Target(id=i + 1, offset_m=(round(dx, 9), round(dy, 9), 0.0)))
        return cls(
            name=name
            or (f"circle{n_targets}" if diameter_m == 0.5 else f"circle{n_targets}-d{diameter_m:g}"),
            centre_forward_m=centre_forward_m,
            centre_left_m=centre_left_m,
            targets=tuple(targets),
        )


class Timing(_Strict):
    """How the moving point visits each target: pause at the centre, out, hold, back.

    ``profile`` "minimum_jerk" (the default) moves along the straight path with the human-like bell-shaped speed
    of Flash and Hogan (1985); "constant" moves at constant speed, as the study did.
    """

    schema_version: str = LAYOUT_SCHEMA_VERSION
    pause_s: float = Field(0.5, ge=0.0, le=10.0)
    out_s: float = Field(1.0, gt=0.1, le=10.0)
    hold_s: float = Field(0.2, ge=0.0, le=10.0)
    back_s: float = Field(1.0, gt=0.1, le=10.0)
    profile: Literal["minimum_jerk", "constant"] = "minimum_jerk"

    @property
    def per_target_s(self) -> float:
        return self.pause_s + self.out_s + self.hold_s + self.back_s


class RewardWeights(_Strict):
    """reward = -(b * pos_err_m + c * |a|^2 + d * palm_err_rad + e * |a - a_prev|^2)."""

    schema_version: str = LAYOUT_SCHEMA_VERSION
    b_position: float = Field(15.0, ge=0.0)
    c_action: float = Field(0.02, ge=0.0)
    d_palm: float = Field(0.3, ge=0.0)
    e_action_change: float = Field(0.05, ge=0.0, description="action-smoothness term (human-likeness)")
