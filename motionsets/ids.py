"""Dataset ids and versions: parse/format pairs.

An id names the task and its variation, without a namespace: lowercase letters, digits, dots and dashes,
starting and ending alphanumeric, e.g. ``reaching-circle8-h0.90``. A *reference* pins a version:
``reaching-circle8-h0.90@1.0.0``; without ``@`` it means the newest version.

Versions are semantic (``MAJOR.MINOR.PATCH``) and follow the TFDS rule
(https://www.tensorflow.org/datasets/datasets_versioning):

- PATCH: same data, same fields (a fix of the card, the metadata's wording, the packaging);
- MINOR: new fields or channels, existing data unchanged (a reader of the old version still works);
- MAJOR: the data changed (other episodes, other values, a changed convention): results are not comparable.

A published version is immutable; to change anything, publish a new version.
"""

from __future__ import annotations

import re
from typing import Literal, NamedTuple

from schemas import DATASET_ID_PATTERN, SEMVER_PATTERN, MotionsetsError

_ID_RE = re.compile(DATASET_ID_PATTERN)
_SEMVER_RE = re.compile(SEMVER_PATTERN)


class InvalidReferenceError(MotionsetsError, ValueError):
    """A dataset id, version or reference that is not well formed; the message says what is allowed."""


class Version(NamedTuple):
    """A semantic version; sorts numerically (``1.10.0 > 1.9.0``)."""

    major: int
    minor: int
    patch: int

    def __str__(self) -> str:
        return f"{self.major}.{self.minor}.{self.patch}"


class Reference(NamedTuple):
    """``<dataset_id>[@<version>]``; ``version`` None means the newest."""

    dataset_id: str
    version: str | None = None

    def __str__(self) -> str:
        return format_ref(self.dataset_id, self.version)


def parse_dataset_id(text: str) -> str:
    """Return ``text`` if it is a valid dataset id, else raise ValueError saying what is allowed."""
    if not isinstance(text, str) or not _ID_RE.match(text):
        raise InvalidReferenceError(
            f"invalid dataset id {text!r}: use lowercase letters, digits, dots and dashes, starting and "
            "ending with a letter or digit, at most 100 characters (e.g. 'reaching-circle8-h0.90')"
        )
    return text


def parse_version(text: str) -> Version:
    """``"1.2.3"`` -> ``Version(1, 2, 3)``; raise ValueError otherwise."""
    m = _SEMVER_RE.match(text) if isinstance(text, str) else None
    if not m:
        raise InvalidReferenceError(f"invalid version {text!r}: use MAJOR.MINOR.PATCH, e.g. '1.0.0'")
    return Version(int(m[1]), int(m[2]), int(m[3]))


def format_version(version: Version | tuple[int, int, int]) -> str:
    return "{}.{}.{}".format(*version)


def parse_ref(text: str) -> Reference:
    """``"id"`` or ``"id@1.0.0"`` -> :class:`Reference` (validated)."""
    name, sep, version = text.partition("@")
    parse_dataset_id(name)
    if sep:
        parse_version(version)
        return Reference(name, version)
    return Reference(name, None)


def format_ref(dataset_id: str, version: str | None = None) -> str:
    parse_dataset_id(dataset_id)
    if version is None:
        return dataset_id
    parse_version(version)
    return f"{dataset_id}@{version}"


def twin_dataset_id(subject: str) -> str:
    """The id of the synthetic twin of a real subject: ``reaching-ue-adl-<subject>`` in lower case (the twins
    reproduce the UE_ADL protocol), e.g. ``reaching-ue-adl-adl001``."""
    return parse_dataset_id(f"reaching-ue-adl-{subject.lower()}")


def next_version(version: str, change: Literal["patch", "minor", "major"]) -> str:
    """The version to publish after ``version`` for a change of that kind (TFDS rule above)."""
    v = parse_version(version)
    if change == "patch":
        return str(Version(v.major, v.minor, v.patch + 1))
    if change == "minor":
        return str(Version(v.major, v.minor + 1, 0))
    if change == "major":
        return str(Version(v.major + 1, 0, 0))
    raise ValueError(f"change must be 'patch', 'minor' or 'major', not {change!r}")
