"""Dataset cards: rendered from ``template.md`` plus the manifest and statistics computed from the data.

- :func:`render` writes ``card.md`` (YAML front matter validated by :class:`schemas.CardFrontMatter`) and its
  figures (``figures/joint_angles_<group>.png``) into a folder, atomically.
- :func:`render_text` is the same card as a string (no figure written): what :func:`review` compares against.
- :func:`review` checks a card against its dataset: the front matter against the schema and the manifest,
  every number of the card against the same number recomputed from the data, the required sections, and the
  figures it links. It returns the problems (an empty list means the card is clean).

A card is never typed by hand: prose may be reworded, but a number that differs from the data is a problem.

Modules: :mod:`.rendering` (the card from the data), :mod:`.reviewing` (a card against its data),
:mod:`.number_comparison` (numbers of a card against the rendered ones), :mod:`.stats` (the statistics),
:mod:`.figures` (the figures). The modules are not named ``render``/``review``: those names are the functions.
"""

from motionsets.cards.number_comparison import same_number
from motionsets.cards.rendering import (
    STUDY_CITATION,
    TASK_CATEGORIES,
    figure_refs,
    front_matter,
    hdf5_layout_text,
    render,
    render_parts,
    render_text,
)
from motionsets.cards.reviewing import REQUIRED_SECTIONS, CardReviewError, review, split_front_matter

__all__ = [
    "REQUIRED_SECTIONS",
    "STUDY_CITATION",
    "TASK_CATEGORIES",
    "CardReviewError",
    "figure_refs",
    "front_matter",
    "hdf5_layout_text",
    "render",
    "render_parts",
    "render_text",
    "review",
    "same_number",
    "split_front_matter",
]
