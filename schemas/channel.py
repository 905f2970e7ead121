"""Description of one channel of a dataset: name, unit, per-frame shape, dtype, convention."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, model_validator

from schemas._base import CHANNEL_NAME_PATTERN, Artifact

#: Units a channel may declare. ``"1"`` is dimensionless (labels, ids, counts, normalised actions).
KNOWN_UNITS: tuple[str, ...] = (
    "deg",
    "rad",
    "deg/s",
    "rad/s",
    "m",
    "m/s",
    "m/s^2",
    "s",
    "Hz",
    "N",
    "N*m",
    "kg",
    "1",
)

#: A channel whose name ends with one of these suffixes must declare that unit (longest suffix wins).
UNIT_SUFFIXES: dict[str, str] = {
    "_deg_s": "deg/s",
    "_rad_s": "rad/s",
    "_m_s2": "m/s^2",
    "_m_s": "m/s",
    "_deg": "deg",
    "_rad": "rad",
    "_hz": "Hz",
    "_m": "m",
    "_s": "s",
}

Dtype = Literal[
    "float16", "float32", "float64", "int8", "int16", "int32", "int64", "uint8", "uint16", "uint32"
]


def unit_from_name(name: str) -> str | None:
    """The unit a channel name implies through its suffix, or None (``elbow_flexion_deg`` -> ``deg``)."""
    for suffix in sorted(UNIT_SUFFIXES, key=len, reverse=True):
        if name.endswith(suffix):
            return UNIT_SUFFIXES[suffix]
    return None


class ChannelSpec(Artifact):
    """One channel: an array of shape ``(T, *shape)`` per episode, T frames."""

    name: str = Field(pattern=CHANNEL_NAME_PATTERN, description="snake_case, unit as suffix where it has one")
    unit: str = Field(description=f"one of {', '.join(KNOWN_UNITS)}")
    shape: list[int] = Field(default_factory=list, description="per-frame shape: [] for (T,), [3] for (T, 3)")
    dtype: Dtype = "float64"
    description: str = ""
    convention: str | None = Field(
        default=None, description="angle/frame convention the values follow (e.g. motionsets-arm-v1)"
    )

    @model_validator(mode="after")
    def _check(self) -> ChannelSpec:
        problems = []
        if self.unit not in KNOWN_UNITS:
            problems.append(
                f"unit {self.unit!r} of channel {self.name!r} is not one of {', '.join(KNOWN_UNITS)}"
            )
        implied = unit_from_name(self.name)
        if implied is not None and self.unit in KNOWN_UNITS and self.unit != implied:
            problems.append(
                f"channel {self.name!r} names unit {implied!r} in its suffix but declares {self.unit!r}"
            )
        if any(d < 1 for d in self.shape):
            problems.append(f"shape {self.shape} of channel {self.name!r} must have dimensions >= 1")
        if problems:
            raise ValueError("\n".join(problems))
        return self

    @property
    def is_float(self) -> bool:
        return self.dtype.startswith("float")
