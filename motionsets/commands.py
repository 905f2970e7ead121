"""Command lines: options from a config model, and a config back as the command that remakes it.

Every command parses its options into a pydantic config (:func:`add_config_arguments`,
:func:`config_from_arguments`) and records how to remake what it wrote as text (:func:`command_line`).
"""

from __future__ import annotations

import argparse
import shlex
from collections.abc import Iterable, Mapping
from typing import Any, Literal, TypeVar, get_args, get_origin

from pydantic import BaseModel, ValidationError

from schemas import ArtifactValidationError

M = TypeVar("M", bound=BaseModel)


def command_line(module: str, options: Mapping[str, object] | None = None) -> str:
    """``python -m <module> --flag value ...``: the options in the order given, ``None`` and ``False`` left out,
    ``True`` as a bare flag, a list or tuple as comma-separated values, every word quoted for a POSIX shell.

    >>> command_line("generators.reaching", {"--height": "0.90", "--reps": 2, "--policy": None})
    'python -m generators.reaching --height 0.90 --reps 2'
    """
    words = ["python", "-m", module]
    for flag, value in (options or {}).items():
        if value is None or value is False:
            continue
        words.append(flag)
        if value is True:
            continue
        words.append(",".join(map(str, value)) if isinstance(value, (list, tuple)) else str(value))
    return shlex.join(words)


def flag_of(field_name: str) -> str:
    """``desk_height_m`` -> ``--desk-height-m``."""
    return "--" + field_name.replace("_", "-")


def add_config_arguments(
    parser: argparse.ArgumentParser,
    model: type[BaseModel],
    *,
    skip: Iterable[str] = (),
    defaults: bool = True,
) -> None:
    """One option per field of ``model`` (CleanRL's habit: the field descriptions are the help): a ``bool`` as
    a bare flag, a ``Literal`` with its choices, any other field as text that the model parses. ``defaults``
    False leaves unset options ``None`` (for a config file that the flags override)."""
    skipped = set(skip) | {"schema_version"}
    for name, field in model.model_fields.items():
        if name in skipped:
            continue
        help_text = field.description or ""
        if field.annotation is bool:
            parser.add_argument(
                flag_of(name),
                action="store_true",
                default=None if not defaults else field.default,
                help=help_text,
            )
            continue
        choices = get_args(field.annotation) if get_origin(field.annotation) is Literal else None
        default = field.get_default(call_default_factory=True) if defaults else None
        shown = f" (default: {default})" if defaults and default is not None else ""
        parser.add_argument(flag_of(name), default=default, choices=choices, help=help_text + shown)


def config_from_arguments(
    model: type[M], args: argparse.Namespace, base: Mapping[str, Any] | None = None
) -> M:
    """The parsed options as ``model`` (over ``base``, e.g. a config file; options left ``None`` are not set).
    Raises :class:`schemas.ArtifactValidationError` listing every bad value."""
    given = {
        name: value for name, value in vars(args).items() if name in model.model_fields and value is not None
    }
    try:
        return model.model_validate(dict(base or {}) | given)
    except ValidationError as error:
        raise ArtifactValidationError.from_pydantic(error, "the command line", model.__name__) from None
