"""Exports of a loaded dataset to the formats other libraries read, each loaded back by that library in a test.

=========  =====================================================  ============================================
format     what ``out`` is                                        read back with
=========  =====================================================  ============================================
``hf``     the folder to create: parquet + README.md card         ``datasets.load_dataset(str(out))``
``minari`` a Minari datasets root (what ``MINARI_DATASETS_PATH``  ``minari.load_dataset(minari_id)`` with
           names); the dataset goes to ``<out>/<minari_id>``      ``MINARI_DATASETS_PATH=<out>``
``lerobot`` the folder to create: a LeRobot v3.0 dataset root     ``LeRobotDataset(repo_id, root=out)``
=========  =====================================================  ============================================

Formats live behind a small registry of lazy factories (as Minari's storages): the module of a format, and
the optional library it needs, are imported only when that format is asked for. Every export builds its
output in a hidden folder beside the destination and renames it into place: an interrupted export leaves
nothing half-written, and an existing output is never replaced unless ``overwrite=True``.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from pathlib import Path

from motionsets.export._common import ExportError, ExportExistsError

__all__ = ["FORMATS", "ExportError", "ExportExistsError", "export", "formats", "register_format"]

Exporter = Callable[..., Path]
"""``fn(ds, out: Path, *, overwrite: bool, **options) -> Path``."""


# Lazy factories (Minari's storage registry): each format's module imports its library (datasets, minari,
# lerobot) only when that format is asked for, so exporting to one never needs the others installed.
def _hf() -> Exporter:
    from motionsets.export.hf import export_hf

    return export_hf


def _minari() -> Exporter:
    from motionsets.export.minari_export import export_minari

    return export_minari


def _lerobot() -> Exporter:
    from motionsets.export.lerobot_export import export_lerobot

    return export_lerobot


#: format name -> a factory returning the format's exporter.
FORMATS: dict[str, Callable[[], Exporter]] = {"hf": _hf, "minari": _minari, "lerobot": _lerobot}


def register_format(name: str, factory: Callable[[], Exporter] | str) -> None:
    """Add (or replace) a format: ``factory`` returns the exporter, or is a ``"package.module:function"`` entry
    point of another package, imported on first use."""
    if isinstance(factory, str):
        module, sep, function = factory.partition(":")
        if not sep:
            raise ValueError(f"entry point {factory!r} must be 'module:function'")

        def factory() -> Exporter:
            return getattr(importlib.import_module(module), function)

    FORMATS[name] = factory


def formats() -> list[str]:
    """The names :func:`export` accepts."""
    return sorted(FORMATS)


def _factory(fmt: str) -> Exporter:
    try:
        make = FORMATS[fmt]
    except KeyError:
        raise ExportError(f"unknown export format {fmt!r}; known: {', '.join(formats())}") from None
    return make()


def export(ds, fmt: str, out: str | Path, *, overwrite: bool = False, **options) -> Path:
    """Export ``ds`` (as returned by :func:`motionsets.load`) to format ``fmt`` at ``out``; returns the folder
    written (for ``minari``, ``<out>/<minari_id>``).

    Raises :class:`ExportExistsError` when that folder exists and ``overwrite`` is false, and
    :class:`ExportError` for an unknown format, a missing optional library (naming what to install), or a
    dataset the format cannot hold. ``options`` go to the format's exporter (see each module).
    """
    return _factory(fmt)(ds, Path(out).expanduser(), overwrite=overwrite, **options)
