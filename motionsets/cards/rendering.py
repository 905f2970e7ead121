"""Rendering a card: ``template.md`` filled from the manifest and statistics computed from the data, with YAML
front matter (:class:`schemas.CardFrontMatter`) and the figures it links."""

from __future__ import annotations

import math
import os
import re
import tempfile
import textwrap
from collections import Counter
from collections.abc import Sequence
from importlib import resources
from pathlib import Path
from typing import Any

import jinja2
import yaml

from motionsets.cards.figures import FigureRef, figure_path, figure_plans, render_figures
from motionsets.cards.quality_section import quality_view
from motionsets.cards.stats import DatasetStats, compute_stats
from motionsets.channels import ANGLE_CONVENTION
from motionsets.paths import CARD_FILENAME, FIGURES_DIRNAME
from motionsets.store import hdf5
from schemas import CardFrontMatter, ConfigEntry
from schemas import size_category as _size_category

#: The source study every motionsets dataset follows.
STUDY_CITATION = (
    "Ahmed, M. H.; Kutsuzawa, K.; Hayashibe, M. Transhumeral Arm Reaching Motion Prediction through Deep "
    "Reinforcement Learning-Based Synthetic Motion Cloning. Biomimetics 2023, 8(4), 367. "
    "https://doi.org/10.3390/biomimetics8040367"
)
#: Hub task categories of every motionsets dataset.
TASK_CATEGORIES: tuple[str, ...] = ("robotics", "time-series-forecasting")


# --------------------------------------------------------------------------------------------- values shown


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
    """A value as one table cell: floats to 6 significant digits, pipes escaped, one line."""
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


# --------------------------------------------------------------------------------------------- front matter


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


# --------------------------------------------------------------------------------------------- the card


def figure_refs(episodes, stats: DatasetStats, figures_dirname: str = FIGURES_DIRNAME) -> list[FigureRef]:
    """The figures a card links (the same ones :func:`render` draws), without drawing them."""
    return [
        FigureRef(key=p.group.key, path=figure_path(p.group.key, figures_dirname), caption=p.caption)
        for p in figure_plans(episodes, stats)
    ]


def hdf5_layout_text() -> str:
    """The layout block of :mod:`motionsets.store.hdf5`'s docstring (the one description of the layout)."""
    doc = hdf5.__doc__ or ""
    _, sep, rest = doc.partition("::\n")
    block = []
    for line in rest.split("\n") if sep else []:
        if line.strip() and not line.startswith(" "):
            break
        block.append(line)
    text = textwrap.dedent("\n".join(block)).strip("\n")
    return text or "see motionsets.store.hdf5"


def _template() -> jinja2.Template:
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
        variation=_rows(
            {k: v for k, v in manifest.variation_mapping().items() if k != "quality"}, "variation"
        ),
        quality=quality_view(manifest, episodes),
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
        compression_level=hdf5.COMPRESSION_LEVEL,
        chunk_frames=hdf5.CHUNK_FRAMES,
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
    """:func:`render` from a manifest and episodes (for the exports, whose folders are not datasets).

    Writes ``out_dir/filename`` and, with ``figures``, ``out_dir/figures/*.png``; each file is written to a
    temporary name beside it and renamed, so a failure leaves an existing card intact.
    """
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
    return render_parts(
        ds.manifest, list(ds.episodes), out_dir, configs=configs, filename=filename, figures=figures
    )
