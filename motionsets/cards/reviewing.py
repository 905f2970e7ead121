"""Reviewing a card against its dataset: the front matter against the schema and the manifest, the required
sections, every number against the card re-rendered from the data, and the figures it links."""

from __future__ import annotations

import re
from pathlib import Path

import yaml

from motionsets.cards.number_comparison import NUMBER, number_problems
from motionsets.cards.quality_section import quality_view, recorded_vs_data
from motionsets.cards.rendering import front_matter, render_text
from motionsets.cards.stats import compute_stats
from motionsets.dataset import load
from motionsets.paths import MANIFEST_FILENAME
from motionsets.store.errors import MotionsetsError
from schemas import ArtifactValidationError, CardFrontMatter, SchemaVersionError, load_artifact

#: Level-2 headings every card must have, in order.
REQUIRED_SECTIONS: tuple[str, ...] = (
    "What it is",
    "How it was made",
    "Channels",
    "Statistics",
    "Figures",
    "HDF5 layout",
    "Loading",
    "Intended use",
    "Limitations",
    "License",
    "Citation",
)

_HEADING = re.compile(r"^## (.+?)\s*$")
_IMAGE = re.compile(r"!\[[^\]]*\]\(([^)\s]+)\)")


class CardReviewError(MotionsetsError, ValueError):
    """A card could not be reviewed at all (no front matter, no dataset to compare with)."""


def split_front_matter(text: str, source: str = "card") -> tuple[dict, str, int]:
    """(front matter mapping, body, line number where the body starts). CardReviewError when absent/invalid."""
    if not text.startswith("---\n"):
        raise CardReviewError(f"{source}: no YAML front matter (the card must start with a line '---')")
    end = text.find("\n---\n", 4)
    if end < 0:
        raise CardReviewError(f"{source}: the YAML front matter is not closed by a line '---'")
    try:
        data = yaml.safe_load(text[4:end]) or {}
    except yaml.YAMLError as err:
        raise CardReviewError(f"{source}: the YAML front matter does not parse: {err}") from None
    if not isinstance(data, dict):
        raise CardReviewError(f"{source}: the YAML front matter is not a mapping")
    body_start = text[: end + 5].count("\n") + 1
    return data, text[end + 5 :], body_start


def _sections(lines: list[str], first_line: int) -> dict[str, tuple[int, list[str]]]:
    """Heading -> (line number of its first line, its lines); text before the first ``##`` is ``(top)``."""
    out: dict[str, tuple[int, list[str]]] = {}
    name, start, chunk = "(top)", first_line, []
    for i, line in enumerate(lines):
        m = _HEADING.match(line)
        if m:
            out.setdefault(name, (start, chunk))
            name, start, chunk = m.group(1), first_line + i, []
        chunk.append(line)
    out.setdefault(name, (start, chunk))
    return out


def _load_for(card_path: Path, fm: dict):
    """The dataset a card describes: the folder it is in, else the id and version of its front matter."""
    if (card_path.parent / MANIFEST_FILENAME).exists():
        return load(card_path.parent)
    if "dataset_id" in fm and "version" in fm:
        return load(str(fm["dataset_id"]), version=str(fm["version"]))
    raise CardReviewError(
        f"{card_path}: no {MANIFEST_FILENAME} beside the card and no dataset_id/version in its front matter: "
        "pass the dataset to review it against"
    )


def _quality_problems(src: str, manifest, episodes, card_sections: dict, exp_sections: dict) -> list[str]:
    """The quality verdict and the top warning word for word, and the manifest's quality against the data."""
    view = quality_view(manifest, episodes)
    if view is None:
        return []
    problems = [f"{src}: {p}" for p in recorded_vs_data(view)]
    if "Quality" in card_sections and view.verdict not in card_sections["Quality"][1]:
        problems.append(
            f"{src}:{card_sections['Quality'][0]}: the quality verdict is not the data's: {view.verdict!r}"
        )
    top = "\n".join(card_sections.get("(top)", (0, []))[1])
    for problem in view.problems:
        if f"> - {problem}" not in top:
            problems.append(f"{src}: the warning at the top does not list the problem {problem!r}")
    return problems


def review(card_path: str | Path, dataset=None) -> list[str]:
    """Problems of the card at ``card_path`` against ``dataset`` (default: the dataset folder the card is in,
    else the dataset its front matter names). An empty list means the card is clean.

    Checked: the front matter against :class:`schemas.CardFrontMatter` and against the manifest (id, version,
    licence, size category); every level-2 section of :data:`REQUIRED_SECTIONS`; every number of every section
    against the card re-rendered from the data (see :func:`.number_comparison.number_problems`: rewording prose
    is allowed, and a card rendered by an older template reviews clean as long as its numbers are the data's);
    every linked figure exists beside the card.
    """
    card_path = Path(card_path)
    src = str(card_path)
    try:
        text = card_path.read_text(encoding="utf-8")
    except FileNotFoundError:
        return [f"{src}: no such file"]
    problems: list[str] = []
    try:
        fm_data, body, body_start = split_front_matter(text, src)
    except CardReviewError as err:
        return [str(err)]
    fm: CardFrontMatter | None = None
    try:
        fm = load_artifact(CardFrontMatter, fm_data, f"{src} (front matter)")
    except ArtifactValidationError as err:
        problems.extend(f"{src}: front matter: {p}" for p in err.problems)
    except SchemaVersionError as err:
        problems.append(str(err))

    try:
        ds = dataset if dataset is not None else _load_for(card_path, fm_data)
    except Exception as err:
        return [*problems, f"{src}: cannot open the dataset to compare with: {err}"]
    manifest, episodes = ds.manifest, list(ds.episodes)
    stats = compute_stats(episodes)
    configs = fm.configs if fm is not None else None
    expected_text = render_text(manifest, episodes, configs=configs, stats=stats)
    expected_fm = front_matter(manifest, stats, configs)

    # Front matter against the data (also when it failed validation: each field is compared on its own).
    want_fm = expected_fm.model_dump(mode="json")
    for name in ("dataset_id", "version", "license", "size_categories"):
        if name in fm_data and fm_data[name] != want_fm[name]:
            problems.append(
                f"{src}: front matter: {name} is {fm_data[name]!r}, the dataset gives {want_fm[name]!r}"
            )

    # Sections.
    card_sections = _sections(body.split("\n"), body_start)
    _, exp_body, exp_start = split_front_matter(expected_text)
    exp_sections = _sections(exp_body.split("\n"), exp_start)
    # every required section, and every section the data call for (a synthetic dataset's Quality)
    for name in dict.fromkeys([*REQUIRED_SECTIONS, *(n for n in exp_sections if n != "(top)")]):
        if name not in card_sections:
            problems.append(f"{src}: missing section '## {name}'")
    problems += _quality_problems(src, manifest, episodes, card_sections, exp_sections)

    # Numbers, section by section.
    for name, (_exp_line0, exp_lines) in exp_sections.items():
        if name not in card_sections:
            continue
        line0, lines = card_sections[name]
        problems.extend(number_problems(src, name, line0, lines, exp_lines))
    for name in card_sections:
        if name not in exp_sections and name != "(top)":
            line0, lines = card_sections[name]
            if any(NUMBER.search(line) for line in lines[1:]):
                problems.append(
                    f"{src}:{line0}: section '## {name}' is not in the rendered card and has numbers "
                    "that are not computed from the data"
                )

    # Figures linked from the card exist beside it.
    for i, line in enumerate(body.split("\n")):
        for rel in _IMAGE.findall(line):
            if not (card_path.parent / rel).is_file():
                problems.append(f"{src}:{body_start + i}: figure {rel} does not exist beside the card")
    return problems
