"""Publishing: the store's write plus the dataset's card. A layer above the store and the cards, so that the
store writes data and manifest only and never reaches up.

    from motionsets.publish import publish_dataset
    folder = publish_dataset(dataset_id=..., version=..., episodes=..., channels=..., provenance=..., ...)

Every generator and importer publishes through :func:`publish_dataset`; :func:`motionsets.store.write_dataset`
stays for writing a dataset without a card (tests, benchmarks, a card made later with ``motionsets card render``).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from motionsets.cards import render
from motionsets.dataset import open_dataset
from motionsets.store import write_dataset


def render_card_into(folder: Path) -> None:
    """Render ``card.md`` and its figures into a dataset folder that is being built (not yet verified)."""
    with open_dataset(folder, verify=False) as ds:
        render(ds, folder)


def publish_dataset(*args: Any, card: bool = True, **kwargs: Any) -> Path:
    """:func:`motionsets.store.write_dataset` (same arguments), with the card rendered into the dataset before
    it is published (``card=False``: without one). Returns the dataset's folder."""
    return write_dataset(*args, add_files=render_card_into if card else None, **kwargs)
