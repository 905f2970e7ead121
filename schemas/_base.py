"""Base of every on-disk artifact model: ``schema_version``, strict fields, one error listing every problem.

Read an artifact with :func:`load_artifact` / :func:`read_json_artifact` (format-version check, then
``model_validate``); write it with ``model_dump(mode="json")``.

Format-version rule (as LeRobot's ``dataset_metadata``): ``schema_version`` is ``MAJOR.MINOR``.
A file whose major differs from the model's is refused with :class:`SchemaVersionError` (a newer major was
written by a newer motionsets: upgrade; an older major needs a migration). A file with an older minor is read
with a :class:`SchemaVersionWarning` (fields added since then take their defaults); a newer minor is read with
a warning too, its unknown fields dropped.
"""

from __future__ import annotations

import json
import math
import re
import warnings
from collections.abc import Mapping
from datetime import UTC, datetime
from pathlib import Path
from typing import Any, ClassVar, TypeVar

import pydantic
from pydantic import BaseModel, ConfigDict, Field, field_validator

SCHEMA_VERSION_PATTERN = r"^\d+\.\d+$"

#: ``<name>`` ids of datasets: lowercase letters, digits, dots and dashes, starting and ending alphanumeric.
DATASET_ID_PATTERN = r"^[a-z0-9](?:[a-z0-9.\-]{0,98}[a-z0-9])?$"
#: Semantic version MAJOR.MINOR.PATCH (no pre-release tags: a published dataset is a release).
SEMVER_PATTERN = r"^(0|[1-9]\d*)\.(0|[1-9]\d*)\.(0|[1-9]\d*)$"
#: Episode ids double as HDF5 group names: letters, digits, ``_ . -``.
EPISODE_ID_PATTERN = r"^[A-Za-z0-9][A-Za-z0-9_.\-]{0,127}$"
#: Channel names are snake_case with the unit as suffix (``elbow_flexion_deg``).
CHANNEL_NAME_PATTERN = r"^[a-z][a-z0-9_]{0,63}$"


class MotionsetsError(Exception):
    """Base of every error of the package's own (schemas, motionsets, generators): a user's mistake or a bad file,
    said in one message that names what to do. Commands print it without a traceback and exit 2."""


class ArtifactError(MotionsetsError, ValueError):
    """Base of the errors raised when reading an artifact."""


class ArtifactValidationError(ArtifactError):
    """An artifact failed validation. ``problems`` lists every problem, ``source`` names the file."""

    def __init__(self, source: str, model_name: str, problems: list[str]):
        self.source = source
        self.model_name = model_name
        self.problems = list(problems)
        n = len(self.problems)
        lines = "\n".join(f"  - {p}" for p in self.problems)
        super().__init__(f"{source}: {n} problem{'s' if n != 1 else ''} in {model_name}:\n{lines}")

    @classmethod
    def from_pydantic(
        cls, err: pydantic.ValidationError, source: str, model_name: str
    ) -> ArtifactValidationError:
        problems: list[str] = []
        for e in err.errors(include_url=False):
            loc = ".".join(str(p) for p in e["loc"]) or "(root)"
            inp = e.get("input")
            shown = "" if isinstance(inp, (dict, list)) else f" (got {inp!r})"
            msg = e["msg"].removeprefix("Value error, ")
            if "\n" in msg:  # a model validator reporting several problems at once, one per line
                problems.extend(f"{loc}: {m}" for m in msg.split("\n"))
            else:
                problems.append(f"{loc}: {msg}{shown}")
        return cls(source, model_name, problems)


class SchemaVersionError(ArtifactError):
    """The artifact's schema major version is not the one this motionsets reads."""


class SchemaVersionWarning(UserWarning):
    """The artifact's schema minor version differs from this motionsets' one; it was read anyway."""


def _parse_schema_version(v: str) -> tuple[int, int]:
    major, minor = v.split(".")
    return int(major), int(minor)


class Artifact(BaseModel):
    """Base of every artifact model. Subclasses set ``SCHEMA_VERSION`` (``MAJOR.MINOR``)."""

    model_config = ConfigDict(extra="forbid", validate_default=True)

    SCHEMA_VERSION: ClassVar[str] = "1.0"

    schema_version: str = Field(
        default="1.0",
        pattern=SCHEMA_VERSION_PATTERN,
        description="Format version of this artifact, MAJOR.MINOR. A reader refuses another major.",
    )

    @field_validator("schema_version")
    @classmethod
    def _same_major(cls, v: str) -> str:
        if re.match(SCHEMA_VERSION_PATTERN, v):
            found, supported = _parse_schema_version(v)[0], _parse_schema_version(cls.SCHEMA_VERSION)[0]
            if found != supported:
                raise ValueError(
                    f"schema_version {v} has major {found}; this motionsets reads {cls.__name__} "
                    f"{supported}.x ({'upgrade motionsets' if found > supported else 'migrate the file'})"
                )
        return v


def check_schema_version(found: object, model: type[Artifact], source: str) -> None:
    """Refuse another major version (:class:`SchemaVersionError`), warn on another minor.

    A missing or malformed ``schema_version`` is left to validation, which reports it with the other problems.
    """
    if not isinstance(found, str) or not re.match(SCHEMA_VERSION_PATTERN, found):
        return
    f_major, f_minor = _parse_schema_version(found)
    s_major, s_minor = _parse_schema_version(model.SCHEMA_VERSION)
    if f_major > s_major:
        raise SchemaVersionError(
            f"{source}: schema_version {found} of {model.__name__} is newer than this motionsets reads "
            f"({model.SCHEMA_VERSION}); it was written by a newer motionsets: upgrade motionsets to read it."
        )
    if f_major < s_major:
        raise SchemaVersionError(
            f"{source}: schema_version {found} of {model.__name__} is an older major than this motionsets "
            f"reads ({model.SCHEMA_VERSION}); rebuild the artifact or read it with an older motionsets."
        )
    if f_minor < s_minor:
        warnings.warn(
            f"{source}: schema_version {found} of {model.__name__} is older than {model.SCHEMA_VERSION}; "
            "fields added since take their defaults.",
            SchemaVersionWarning,
            stacklevel=3,
        )
    elif f_minor > s_minor:
        warnings.warn(
            f"{source}: schema_version {found} of {model.__name__} is newer than {model.SCHEMA_VERSION}; "
            "fields this motionsets does not know are ignored.",
            SchemaVersionWarning,
            stacklevel=3,
        )


A = TypeVar("A", bound=Artifact)


def load_artifact(model: type[A], data: Any, source: str) -> A:
    """Validate ``data`` (a parsed JSON/YAML mapping) as ``model``; errors name ``source``."""
    if not isinstance(data, Mapping):
        raise ArtifactValidationError(
            source, model.__name__, [f"(root): expected a mapping, got {type(data).__name__}"]
        )
    found = data.get("schema_version")
    check_schema_version(found, model, source)
    newer_minor = (
        isinstance(found, str)
        and re.match(SCHEMA_VERSION_PATTERN, found) is not None
        and _parse_schema_version(found)[1] > _parse_schema_version(model.SCHEMA_VERSION)[1]
    )
    if newer_minor:  # fields of a later minor are unknown here: drop them rather than refuse the file
        data = {k: v for k, v in data.items() if k in model.model_fields}
    try:
        return model.model_validate(data)
    except pydantic.ValidationError as err:
        raise ArtifactValidationError.from_pydantic(err, source, model.__name__) from None


def read_json_artifact(model: type[A], path: str | Path) -> A:
    """Read a JSON file as ``model``; an :class:`ArtifactValidationError` names the file and every problem."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        raise FileNotFoundError(f"{path}: no such file") from None
    try:
        data = json.loads(text)
    except json.JSONDecodeError as err:
        raise ArtifactValidationError(str(path), model.__name__, [f"not valid JSON: {err}"]) from None
    return load_artifact(model, data, str(path))


def dump_json(artifact: BaseModel) -> str:
    """The canonical JSON text of an artifact: stable key order, 2-space indent, trailing newline."""
    return json.dumps(artifact.model_dump(mode="json"), indent=2, ensure_ascii=False, allow_nan=False) + "\n"


def to_utc(v: datetime) -> datetime:
    """Naive datetimes are taken as UTC; aware ones are converted to UTC."""
    if v.tzinfo is None:
        return v.replace(tzinfo=UTC)
    return v.astimezone(UTC)


def check_finite_floats(values: Mapping[str, float]) -> Mapping[str, float]:
    bad = [k for k, x in values.items() if not math.isfinite(x)]
    if bad:
        raise ValueError(f"values must be finite numbers; not finite: {', '.join(bad)}")
    return values
