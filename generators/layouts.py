"""Named target layouts, and layouts read from JSON files."""

from __future__ import annotations

import json
from pathlib import Path

from pydantic import ValidationError

from schemas import MotionsetsError
from schemas.layout import TargetLayout

BUILTIN_LAYOUTS = {
    "circle8": lambda: TargetLayout.circle(8, 0.5),
    "circle4": lambda: TargetLayout.circle(4, 0.5),
}


class LayoutError(MotionsetsError, ValueError):
    """An unknown layout name or an invalid layout file."""


def resolve_layout(layout: str | Path | TargetLayout) -> TargetLayout:
    """A layout by name (``circle8``, ``circle<N>``, ``circle<N>-d<diameter>``), from a JSON file, or as given."""
    if isinstance(layout, TargetLayout):
        return layout
    text = str(layout)
    if text in BUILTIN_LAYOUTS:
        return BUILTIN_LAYOUTS[text]()
    if text.startswith("circle") and not text.endswith(".json"):
        body = text[len("circle") :]
        count, _, diameter = body.partition("-d")
        try:
            n_targets, diameter_m = int(count), float(diameter) if diameter else 0.5
        except ValueError:
            n_targets = None
        if n_targets is not None:
            try:
                return TargetLayout.circle(n_targets, diameter_m)
            except ValueError as error:
                raise LayoutError(f"layout {text!r}: {error}") from None
    path = Path(text)
    if path.suffix == ".json":
        if not path.is_file():
            raise LayoutError(f"layout file {path} does not exist")
        try:
            return TargetLayout.model_validate(json.loads(path.read_text()))
        except (json.JSONDecodeError, ValidationError) as error:
            raise LayoutError(f"layout file {path} is not a valid TargetLayout:\n{error}") from error
    raise LayoutError(
        f"unknown layout {text!r}: use one of {sorted(BUILTIN_LAYOUTS)}, circle<N> or circle<N>-d<diameter_m> "
        "(e.g. circle6-d0.4), or a JSON file of a TargetLayout"
    )
