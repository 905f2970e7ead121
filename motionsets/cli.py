"""The ``motionsets`` command: list, info, verify, export and card (render, review) datasets.

A thin layer: arguments are parsed into a config model (one per subcommand, pydantic), the resolved config is
logged (``-v``), and a plain ``run(config)`` does the work. Exit status: 0 success, 1 a problem was found
(``verify``, ``card review``), 2 bad input: a usage error, an unknown dataset, a bad file (the message says which).

    motionsets list
    motionsets info reaching-circle8-h0.90[@1.0.0] [--json]
    motionsets verify reaching-circle8-h0.90
    motionsets export reaching-circle8-h0.90 --format hf --out DIR
    motionsets card render reaching-circle8-h0.90 --out DIR
    motionsets card review path/to/card.md
"""

from __future__ import annotations

import argparse
import json
import logging
import sys
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from motionsets.dataset import load
from motionsets.store.errors import MotionsetsError
from motionsets.store.reader import list_datasets, read_manifest, resolve, verify_dataset
from motionsets.threads import limit_threads
from schemas import ArtifactError, ArtifactValidationError, dump_json

log = logging.getLogger("motionsets.cli")


class _Config(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)


class _DatasetArg(_Config):
    dataset: str = Field(description="dataset id, id@version, or a dataset folder")
    version: str | None = Field(default=None, description="version (default: the newest)")
    root: Path | None = Field(default=None, description="datasets root (default: $MOTIONSETS_DATA_ROOT)")


class ListConfig(_Config):
    """List every dataset version under the data root and the shipped releases."""

    command: Literal["list"] = "list"
    root: Path | None = Field(default=None, description="datasets root (default: $MOTIONSETS_DATA_ROOT)")


class InfoConfig(_DatasetArg):
    """Show a dataset's identity, counts, channels, splits and provenance."""

    command: Literal["info"] = "info"
    json_output: bool = Field(default=False, description="print the whole manifest as JSON")


class VerifyConfig(_DatasetArg):
    """Hash every file of a dataset against its manifest (no cache) and report unlisted files."""

    command: Literal["verify"] = "verify"


class ExportConfig(_DatasetArg):
    """Export a dataset to another library's format."""

    command: Literal["export"] = "export"
    format: Literal["hf", "lerobot", "minari"] = Field(description="target format")
    out: Path = Field(description="output folder (see motionsets.export for what each format writes)")
    overwrite: bool = Field(default=False, description="replace an existing output")


class CardRenderConfig(_DatasetArg):
    """Render a dataset's card (card.md and figures) into a folder."""

    command: Literal["card-render"] = "card-render"
    out: Path = Field(description="folder to write card.md and figures/ into")


class CardReviewConfig(_Config):
    """Check a card against its schema and its dataset; exit 1 on any problem."""

    command: Literal["card-review"] = "card-review"
    card: Path = Field(description="path of the card (card.md or README.md)")


Config = ListConfig | InfoConfig | VerifyConfig | ExportConfig | CardRenderConfig | CardReviewConfig


def _extra_missing(err: ModuleNotFoundError, what: str, extra: str) -> MotionsetsError:
    return MotionsetsError(
        f"{what} needs the {err.name!r} package, which is not installed: pip install 'motionsets[{extra}]'"
    )


def _print(text: str = "") -> None:
    sys.stdout.write(text + "\n")


def run(config: Config) -> int:
    """Do what ``config`` says; return the exit status. Raises motionsets' errors on bad input."""
    if isinstance(config, ListConfig):
        return _run_list(config)
    if isinstance(config, InfoConfig):
        return _run_info(config)
    if isinstance(config, VerifyConfig):
        return _run_verify(config)
    if isinstance(config, ExportConfig):
        from motionsets.export import export  # the exports' libraries are an extra: imported when asked for

        ds = load(config.dataset, config.version, root=config.root)
        out = export(ds, config.format, config.out, overwrite=config.overwrite)
        _print(f"exported {ds.dataset_id}@{ds.version} as {config.format} to {out}")
        return 0
    if isinstance(config, CardRenderConfig):
        try:
            from motionsets.cards import render  # matplotlib and jinja2: the cards extra
        except ModuleNotFoundError as err:
            raise _extra_missing(err, "card render", "cards") from None
        ds = load(config.dataset, config.version, root=config.root)
        path = render(ds, config.out)
        _print(f"rendered the card of {ds.dataset_id}@{ds.version} to {path}")
        return 0
    if isinstance(config, CardReviewConfig):
        try:
            from motionsets.cards import review
        except ModuleNotFoundError as err:
            raise _extra_missing(err, "card review", "cards") from None
        if not config.card.is_file():
            raise MotionsetsError(f"{config.card}: no such card")
        problems = review(config.card)
        for p in problems:
            _print(f"{config.card}: {p}")
        _print(f"{config.card}: {'OK' if not problems else f'{len(problems)} problem(s)'}")
        return 1 if problems else 0
    raise TypeError(f"unknown config {config!r}")


def _run_list(config: ListConfig) -> int:
    rows = []
    for d in list_datasets(config.root):
        try:
            m = read_manifest(d.path)
            counts = (str(m.counts.n_episodes), str(m.counts.n_frames))
        except (ArtifactError, MotionsetsError) as err:
            counts = ("?", f"unreadable manifest: {str(err).splitlines()[0]}")
        rows.append((f"{d.dataset_id}@{d.version}", *counts, "shipped" if d.shipped else str(d.path)))
    if not rows:
        _print("no datasets (searched: the data root $MOTIONSETS_DATA_ROOT and the shipped releases)")
        return 0
    header = ("dataset", "episodes", "frames", "location")
    widths = [max(len(r[i]) for r in [header, *rows]) for i in range(3)]
    for r in [header, *rows]:
        _print("  ".join(c.ljust(w) for c, w in zip(r[:3], widths, strict=True)) + "  " + r[3])
    return 0


def _run_info(config: InfoConfig) -> int:
    folder = resolve(config.dataset, config.version, config.root)
    m = read_manifest(folder)
    if config.json_output:
        sys.stdout.write(dump_json(m))
        return 0
    c = m.counts
    _print(f"{m.dataset_id}@{m.version}  ({folder})")
    if m.description:
        _print(f"  {m.description}")
    _print(f"  license: {m.license}   created: {m.created_utc.isoformat()}   schema: {m.schema_version}")
    _print(f"  episodes: {c.n_episodes}   frames: {c.n_frames}   angle convention: {m.angle_convention}")
    _print(f"  per task: {json.dumps(c.episodes_per_task)}")
    _print(f"  per target: {json.dumps(c.episodes_per_target)}")
    if any(k != "none" for k in c.episodes_per_subject):
        _print(f"  per subject: {json.dumps(c.episodes_per_subject)}")
    if m.splits:
        _print("  splits: " + ", ".join(f"{k} ({len(v)} episodes)" for k, v in m.splits.items()))
    if m.variation:
        _print(f"  variation: {json.dumps(m.variation_mapping())}")
    _print("  channels:")
    for ch in m.channels:
        shape = "(T" + "".join(f", {d}" for d in ch.shape) + ")"
        _print(f"    {ch.name:<26} {ch.unit:<6} {shape:<10} {ch.dtype:<8} {ch.description}")
    p = m.provenance
    _print(f"  made by: {p.command}")
    _print(f"  code revision: {p.code_revision}   seeds: {p.seeds[:10]}{' ...' if len(p.seeds) > 10 else ''}")
    if p.source is not None:
        _print(f"  source: {p.source.name} {p.source.url or ''} ({p.source.license or 'license not given'})")
    _print("  files: " + ", ".join(f"{k} ({v.size} B)" for k, v in m.files.items()))
    return 0


def _run_verify(config: VerifyConfig) -> int:
    folder = resolve(config.dataset, config.version, config.root)
    m = read_manifest(folder)
    problems = verify_dataset(folder, m, full=True)
    for p in problems:
        _print(f"FAILED {p}")
    if problems:
        _print(f"{m.dataset_id}@{m.version}: {len(problems)} problem(s) ({folder})")
        return 1
    _print(f"{m.dataset_id}@{m.version}: OK, {len(m.files)} file(s) match the manifest ({folder})")
    return 0


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="motionsets", description=__doc__.splitlines()[0])
    parser.add_argument("-v", "--verbose", action="store_true", help="log the resolved config")
    parser.add_argument("--debug", action="store_true", help="show the traceback of an error")
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def dataset_args(p: argparse.ArgumentParser) -> None:
        for name, field in _DatasetArg.model_fields.items():
            flag = name if name == "dataset" else f"--{name}"
            p.add_argument(flag, help=field.description, type=Path if name == "root" else str, default=None)

    p = sub.add_parser("list", help=ListConfig.__doc__)
    p.add_argument("--root", type=Path, default=None, help=ListConfig.model_fields["root"].description)
    p = sub.add_parser("info", help=InfoConfig.__doc__)
    dataset_args(p)
    p.add_argument(
        "--json",
        dest="json_output",
        action="store_true",
        help=InfoConfig.model_fields["json_output"].description,
    )
    p = sub.add_parser("verify", help=VerifyConfig.__doc__)
    dataset_args(p)
    p = sub.add_parser("export", help=ExportConfig.__doc__)
    dataset_args(p)
    p.add_argument(
        "--format",
        required=True,
        choices=["hf", "lerobot", "minari"],
        help=ExportConfig.model_fields["format"].description,
    )
    p.add_argument("--out", required=True, type=Path, help=ExportConfig.model_fields["out"].description)
    p.add_argument(
        "--overwrite", action="store_true", help=ExportConfig.model_fields["overwrite"].description
    )
    card = sub.add_parser("card", help="render or review dataset cards")
    card_sub = card.add_subparsers(dest="card_command", required=True, metavar="ACTION")
    p = card_sub.add_parser("render", help=CardRenderConfig.__doc__)
    dataset_args(p)
    p.add_argument("--out", required=True, type=Path, help=CardRenderConfig.model_fields["out"].description)
    p = card_sub.add_parser("review", help=CardReviewConfig.__doc__)
    p.add_argument("card", type=Path, help=CardReviewConfig.model_fields["card"].description)
    return parser


_CONFIGS: dict[str, type[_Config]] = {
    "list": ListConfig,
    "info": InfoConfig,
    "verify": VerifyConfig,
    "export": ExportConfig,
    "card-render": CardRenderConfig,
    "card-review": CardReviewConfig,
}


def config_of(args: argparse.Namespace) -> Config:
    """The parsed command line as its config model; raises :class:`schemas.ArtifactValidationError` listing
    every bad value."""
    command = args.command if args.command != "card" else f"card-{args.card_command}"
    model = _CONFIGS[command]
    values = {k: v for k, v in vars(args).items() if k in model.model_fields and k != "command"}
    try:
        return model(**values)
    except ValidationError as err:
        raise ArtifactValidationError.from_pydantic(err, "the command line", model.__name__) from None


def parse_config(argv: list[str] | None = None) -> tuple[Config, argparse.Namespace]:
    """Parse the command line into its config model."""
    args = build_parser().parse_args(argv)
    return config_of(args), args


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    logging.basicConfig(level=logging.INFO if args.verbose else logging.WARNING, format="%(message)s")
    limit_threads()
    try:
        config = config_of(args)
        log.info("motionsets %s: %s", config.command, config.model_dump_json())
        return run(config)
    except (MotionsetsError, OSError) as err:  # a user's mistake or a bad file: the message, no traceback
        if args.debug:
            raise
        sys.stderr.write(f"motionsets: error: {err}\n")
        return 2


if __name__ == "__main__":
    sys.exit(main())
