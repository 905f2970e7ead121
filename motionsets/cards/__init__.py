"""Dataset cards: rendered from ``template.md`` plus the manifest and statistics computed from the data.

- :func:`render` writes ``card.md`` (YAML front matter validated by :class:`schemas.CardFrontMatter`) and its
  figures (``figures/joint_angles_<group>.png``) into a folder, atomically.
- :func:`render_text` is the same card as a string (no figure written): what :func:`review` compares against.
- :func:`review` checks a card against its dataset: the front matter against the schema and the manifest,
  every number of the card against the same number recomputed from the data, the required sections, and the
  figures it links. It returns the problems (an empty list means the card is clean).

A card is never typed by hand: prose may be reworded, but a number that differs from the data is a problem.
"""

from __future__ import annotations

import math
import os
import re
import tempfile
from collections import Counter, defaultdict
from collections.abc import Sequence
from importlib import resources
from pathlib import Path
from typing import Any

import yaml

from motionsets.cards.figures import FigureRef, figure_path, figure_plans
from motionsets.cards.stats import DatasetStats, compute_stats
from motionsets.channels import ANGLE_CONVENTION
from motionsets.paths import CARD_FILENAME, FIGURES_DIRNAME, MANIFEST_FILENAME
from schemas import ArtifactValidationError, CardFrontMatter, ConfigEntry, SchemaVersionError, load_artifact
from schemas import size_category as _size_category

__all__ = [
    "REQUIRED_SECTIONS",
    "STUDY_CITATION",
    "CardReviewError",
    "front_matter",
    "render",
    "render_text",
    "review",
    "same_number",
]

#: The source study every motionsets dataset follows.
STUDY_CITATION = (
    "Ahmed, M. H.; Kutsuzawa, K.; Hayashibe, M. Transhumeral Arm Reaching Motion Prediction through Deep "
    "Reinforcement Learning-Based Synthetic Motion Cloning. Biomimetics 2023, 8(4), 367. "
    "https://doi.org/10.3390/biomimetics8040367"
)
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
#: Hub task categories of every motionsets dataset.
TASK_CATEGORIES: tuple[str, ...] = ("robotics", "time-series-forecasting")

#: A number token: not part of a word (``circle8``), an id (``h0.90``) or a longer number.
_NUMBER = re.compile(r"(?<![\w.])[-+]?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?")
_HEADING = re.compile(r"^## (.+?)\s*$")
_IMAGE = re.compile(r"!\[[^\]]*\]\(([^)\s]+)\)")


class CardReviewError(ValueError):
    """A card could not be reviewed at all (no front matter, no dataset to compare with)."""


# --------------------------------------------------------------------------------------------- rendering


def _f2(x: float) -> str:
    """Numbers of the card: 2 decimals; NaN as "n/a"."""
    if math.isnan(x):
        return "n/a"
    s = f"{x:.2f}"
    return "0.00" if s == "-0.00" else s


def _is_plain(v: Any) -> bool:
    return not isinstance(v, (dict, list, tuple)) or (
        isinstance(v, (list, tuple)) and all(not isinstance(x, (dict, list, tuple)) for x in v)
    )


def _shown(v: Any) -> str:
    if isinstance(v, (list, tuple)):
        return ", ".join(_scalar(x) for x in v) if v else "none"
    return _scalar(v)


def _rows(d: dict, where: str, depth: int = 3) -> list[tuple[str, str]]:
    """A mapping as (dotted key, shown value) rows, sorted: scalars and lists of scalars as they are, mappings
    flattened down to ``depth`` levels, anything else (lists of mappings, deeper levels) summarised with a
    pointer into the manifest. ``schema_version`` fields of nested models are left out."""
    rows: list[tuple[str, str]] = []

    def walk(v: Any, key: str, level: int) -> None:
        if _is_plain(v):
            rows.append((key, _shown(v)))
        elif isinstance(v, dict) and level < depth:
            for k in sorted(v, key=str):
                if not (level > 0 and k == "schema_version"):
                    walk(v[k], f"{key}.{k}" if key else str(k), level + 1)
        else:
            rows.append((key, f"{len(v)} entries, in manifest.json `{where}.{key}`"))

    walk(d, "", 0)
    return rows


def _scalar(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    return str(v).replace("|", "\\|").replace("\n", " ")


def _seeds_text(seeds: Sequence[int]) -> str:
    if not seeds:
        return ""
    s = list(seeds)
    if len(s) > 2 and s == list(range(s[0], s[0] + len(s))):
        return f"{s[0]} to {s[-1]} ({len(s)} seeds)"
    if len(s) > 12:
        return ", ".join(map(str, s[:10])) + f", ... ({len(s)} seeds)"
    return ", ".join(map(str, s))


def _episodes_and_manifest(ds) -> tuple[Any, Sequence]:
    return ds.manifest, list(ds.episodes)


def front_matter(
    manifest, stats: DatasetStats, configs: Sequence[ConfigEntry | dict] | None = None
) -> CardFrontMatter:
    """The card's front matter: Hub fields (license, task categories, tags, size) and the dataset identity."""
    synthetic = stats.synthetic
    tags = ["motionsets", "upper-limb", "arm-reaching", "joint-angles", "biomechanics", "prosthetics"]
    tags.append("synthetic" if synthetic else "motion-capture")
    if synthetic:
        tags += ["mujoco", "reinforcement-learning"]
    source = manifest.provenance.source
    return CardFrontMatter(
        license=_hub_license(manifest.license),
        task_categories=list(TASK_CATEGORIES),
        tags=tags,
        size_categories=[_size_category(stats.n_frames)],
        configs=[c if isinstance(c, ConfigEntry) else ConfigEntry.model_validate(c) for c in (configs or [])],
        pretty_name=f"motionsets {manifest.dataset_id} {manifest.version}",
        source_datasets=[source.name] if (source is not None and not synthetic) else None,
        dataset_id=manifest.dataset_id,
        version=manifest.version,
    )


def _hub_license(license: str) -> str:
    """The Hub's licence identifiers are lowercase SPDX ids (``MIT`` -> ``mit``, ``CC-BY-4.0`` -> ``cc-by-4.0``)."""
    return license.strip().lower()


def _front_matter_text(fm: CardFrontMatter) -> str:
    data = fm.model_dump(mode="json", exclude_none=True)
    if not data.get("configs"):
        data.pop("configs", None)
    return yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=1000)


def figure_refs(episodes, stats: DatasetStats, figures_dirname: str = FIGURES_DIRNAME) -> list[FigureRef]:
    """The figures a card links (the same ones :func:`render` draws), without drawing them."""
    return [
        FigureRef(key=p.group.key, path=figure_path(p.group.key, figures_dirname), caption=p.caption)
        for p in figure_plans(episodes, stats)
    ]


def hdf5_layout_text() -> str:
    """The layout block of :mod:`motionsets.store.hdf5`'s docstring (the one description of the layout)."""
    import textwrap

    from motionsets.store import hdf5

    doc = hdf5.__doc__ or ""
    _, sep, rest = doc.partition("::\n")
    block = []
    for line in rest.split("\n") if sep else []:
        if line.strip() and not line.startswith(" "):
            break
        block.append(line)
    text = textwrap.dedent("\n".join(block)).strip("\n")
    return text or "see motionsets.store.hdf5"


def _template():
    import jinja2

    text = resources.files("motionsets.cards").joinpath("template.md").read_text(encoding="utf-8")
    env = jinja2.Environment(
        undefined=jinja2.StrictUndefined,
        trim_blocks=True,
        lstrip_blocks=True,
        keep_trailing_newline=True,
        autoescape=False,
    )
    return env.from_string(text)


def render_text(
    manifest,
    episodes: Sequence,
    *,
    configs: Sequence[ConfigEntry | dict] | None = None,
    stats: DatasetStats | None = None,
    figures_dirname: str = FIGURES_DIRNAME,
) -> str:
    """The card of a dataset (``manifest`` + its ``episodes``) as Markdown text; figures are linked, not drawn."""
    from motionsets.store.hdf5 import CHUNK_FRAMES, COMPRESSION_LEVEL

    stats = stats or compute_stats(episodes)
    fm = front_matter(manifest, stats, configs)
    p = manifest.provenance
    synthetic = stats.synthetic
    if synthetic:
        origin = "synthetic motion of a 7-DOF MuJoCo arm driven by a SAC policy"
    else:
        name = p.source.name if p.source else "real motion capture"
        origin = f"real human motion capture from {name}"
    group_header = {"target": "target", "target_id": "target", "task": "task"}[stats.group_by]
    group_by_text = {
        "target": "the per-frame `target_id` channel (0 = pauses at the centre)",
        "target_id": "the episodes' `target_id`",
        "task": "the episodes' `task`",
    }[stats.group_by]
    data_entry = manifest.files.get(manifest.storage.data_file)
    task_counts = Counter(ep.meta.task for ep in episodes)
    tasks = ", ".join(f"{t} ({task_counts[t]} episodes)" for t in sorted(task_counts))
    present = {ep.meta.episode_id for ep in episodes}  # a filtered view has fewer episodes than its manifest
    text = _template().render(
        front_matter=_front_matter_text(fm),
        title=fm.pretty_name,
        description=manifest.description.strip() or f"Arm-reaching motion dataset `{manifest.dataset_id}`.",
        m=manifest,
        p=p,
        s=stats,
        f2=_f2,
        origin=origin,
        tasks=tasks,
        synthetic=synthetic,
        variation=_rows(manifest.variation, "variation"),
        sim_convention=manifest.angle_convention == ANGLE_CONVENTION,
        sim_convention_name=ANGLE_CONVENTION,
        splits=[(k, sum(m in present for m in v)) for k, v in (manifest.splits or {}).items()],
        created=manifest.created_utc.strftime("%Y-%m-%d %H:%M:%S"),
        seeds=_seeds_text(p.seeds),
        policy=_rows(p.policy, "provenance.policy") if p.policy else [],
        config=_rows(p.config, "provenance.config") if p.config else [],
        versions=", ".join(f"{k} {v}" for k, v in sorted(p.package_versions.items())),
        channels=[
            {
                "name": c.name,
                "unit": c.unit,
                "shape": "scalar" if not c.shape else "x".join(map(str, c.shape)),
                "dtype": c.dtype,
                "convention": c.convention or "",
                "description": _scalar(c.description),
            }
            for c in manifest.channels
        ],
        group_header=group_header,
        group_by_text=group_by_text,
        groups_and_all=[*stats.groups, stats.overall],
        figures=figure_refs(episodes, stats, figures_dirname),
        compression_level=COMPRESSION_LEVEL,
        chunk_frames=CHUNK_FRAMES,
        data_sha256=data_entry.sha256 if data_entry else "unknown",
        h5_layout=hdf5_layout_text(),
        study_citation=STUDY_CITATION,
    )
    return re.sub(r"\n{3,}", "\n\n", text).rstrip("\n") + "\n"


def render_parts(
    manifest,
    episodes: Sequence,
    out_dir: str | Path,
    *,
    configs: Sequence[ConfigEntry | dict] | None = None,
    filename: str = CARD_FILENAME,
    figures: bool = True,
) -> Path:
    """:func:`render` from a manifest and episodes (for the store, which renders before the dataset is loadable).

    Writes ``out_dir/filename`` and, with ``figures``, ``out_dir/figures/*.png``; each file is written to a
    temporary name beside it and renamed, so a failure leaves an existing card intact.
    """
    from motionsets.cards.figures import render_figures

    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    stats = compute_stats(episodes)
    text = render_text(manifest, episodes, configs=configs, stats=stats)
    if figures:
        with tempfile.TemporaryDirectory(dir=out_dir, prefix=".tmp-figures-") as tmp:
            refs = render_figures(
                episodes, stats, Path(tmp), FIGURES_DIRNAME, f"{manifest.dataset_id} {manifest.version}"
            )
            (out_dir / FIGURES_DIRNAME).mkdir(exist_ok=True)
            for ref in refs:
                os.replace(Path(tmp) / ref.path, out_dir / ref.path)
    path = out_dir / filename
    tmp_path = path.with_name(f".tmp-{filename}")
    tmp_path.write_text(text, encoding="utf-8")
    os.replace(tmp_path, path)
    return path


def render(
    ds,
    out_dir: str | Path,
    *,
    configs: Sequence[ConfigEntry | dict] | None = None,
    filename: str = CARD_FILENAME,
    figures: bool = True,
) -> Path:
    """Render the card of ``ds`` (a loaded dataset: ``manifest`` + ``episodes``) into ``out_dir``; returns its path.

    ``configs`` fills the Hub ``configs:`` of the front matter (the Hugging Face export sets its parquet files).
    """
    manifest, episodes = _episodes_and_manifest(ds)
    return render_parts(manifest, episodes, out_dir, configs=configs, filename=filename, figures=figures)


# --------------------------------------------------------------------------------------------- review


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
    import motionsets

    if (card_path.parent / MANIFEST_FILENAME).exists():
        return motionsets.load(card_path.parent)
    if "dataset_id" in fm and "version" in fm:
        return motionsets.load(str(fm["dataset_id"]), version=str(fm["version"]))
    raise CardReviewError(
        f"{card_path}: no {MANIFEST_FILENAME} beside the card and no dataset_id/version in its front matter: "
        "pass the dataset to review it against"
    )


def review(card_path: str | Path, dataset=None) -> list[str]:
    """Problems of the card at ``card_path`` against ``dataset`` (default: the dataset folder the card is in,
    else the dataset its front matter names). An empty list means the card is clean.

    Checked: the front matter against :class:`schemas.CardFrontMatter` and against the manifest (id, version,
    licence, size category); every level-2 section of :data:`REQUIRED_SECTIONS`; every number of every section
    against the card re-rendered from the data (see :func:`_number_problems`: rewording prose is allowed, and
    a card rendered by an older template reviews clean as long as its numbers are the data's); every linked
    figure exists beside the card.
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
    except Exception as err:  # noqa: BLE001 - any failure to open the dataset is reported as a problem
        return [*problems, f"{src}: cannot open the dataset to compare with: {err}"]
    manifest, episodes = _episodes_and_manifest(ds)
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
    for name in REQUIRED_SECTIONS:
        if name not in card_sections:
            problems.append(f"{src}: missing section '## {name}'")

    # Numbers, section by section.
    for name, (exp_line0, exp_lines) in exp_sections.items():
        if name not in card_sections:
            continue
        line0, lines = card_sections[name]
        problems.extend(_number_problems(src, name, line0, lines, exp_lines))
    for name in card_sections:
        if name not in exp_sections and name != "(top)":
            line0, lines = card_sections[name]
            if any(_NUMBER.search(line) for line in lines[1:]):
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


def _ulp(token: str) -> float:
    """The unit in the last place a number token shows (``"1.60"`` -> 0.01, ``"1.2e+06"`` -> 1e5)."""
    mantissa, _, exponent = token.lower().partition("e")
    decimals = len(mantissa.partition(".")[2])
    return 10.0 ** (int(exponent or 0) - decimals)


def same_number(a: str, b: str) -> bool:
    """Two number tokens agree when they differ by less than half the last place of the less precise one
    (``"65.4341"`` and ``"65.43411600299"`` agree, ``"75"`` and ``"75.0"`` too; ``"1.60"`` and ``"1.61"`` do not)."""
    if a == b:
        return True
    try:
        return abs(float(a) - float(b)) <= 0.5 * max(_ulp(a), _ulp(b)) * (1 + 1e-9)
    except OverflowError:  # digits of a hash read as a huge exponent ("5e409"): they agree only as equal text
        return False


def _shape(line: str) -> str:
    """A line with its numbers replaced by ``#``: lines of the same shape say the same thing about other values."""
    return " ".join(_NUMBER.sub("#", line).split())


def _number_problems(src: str, section: str, line0: int, lines: list[str], exp_lines: list[str]) -> list[str]:
    """Every number of ``lines`` (a section of the card) that the re-rendered section ``exp_lines`` contradicts.

    A card line equal to a rendered line is fine. Otherwise, if rendered lines of the same shape exist (same
    text, other numbers: a table row, a sentence with counts), the card line is compared with the closest of
    them and each differing number is a problem. A line of no rendered shape (prose reworded, or a card made by
    an older template) must only use numbers that the rendered section has. Rendered lines the card lacks are
    not problems (an older template had fewer rows); a missing section is.
    """
    problems = []
    exact = set(exp_lines)
    tokens = Counter(t for line in exp_lines for t in _NUMBER.findall(line))
    by_shape: dict[str, list[list[str]]] = defaultdict(list)
    for line in exp_lines:
        nums = _NUMBER.findall(line)
        if nums:
            by_shape[_shape(line)].append(nums)
    for k, line in enumerate(lines):
        if line in exact:
            continue
        nums = _NUMBER.findall(line)
        if not nums:
            continue  # prose
        where = f"{src}:{line0 + k}: section '## {section}'"
        candidates = by_shape.get(_shape(line))
        if candidates:
            best = max(candidates, key=lambda want: sum(map(same_number, nums, want)))
            diffs = [f"{a} (data: {b})" for a, b in zip(nums, best, strict=True) if not same_number(a, b)]
            if diffs:
                problems.append(f"{where}: {', '.join(diffs)} in {line.strip()!r}")
        else:
            foreign = [n for n in nums if n not in tokens and not any(same_number(n, t) for t in tokens)]
            if foreign:
                problems.append(
                    f"{where}: {', '.join(foreign)} not computed from the data, in {line.strip()!r}"
                )
    return problems
