"""The command line: a thin layer that parses into a config, logs it, and calls a plain function.

python -m motionsets.real.markers check --markers-dir DIR --angles-dir DIR --out report.json
python -m motionsets.real.markers geometry --markers-dir DIR [--out geometry.json]
python -m motionsets.real.markers publish [--markers-dir DIR] [--angles-dir DIR] [--version V] [--root DIR]
python -m motionsets.real.markers reference [--markers-dir DIR] [--out reference.json]

Exit status: 0 done; 1 the input files have problems that stop the command (each listed); 2 a mistake of the
command (no such folder, no recordings in it, a bad or already published version), in one message.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from motionsets.commands import add_config_arguments, config_from_arguments
from motionsets.conventions import mean_reference
from motionsets.real.errors import RealDataImportError
from motionsets.real.markers.check import (
    CheckConfig,
    format_check_table,
    format_geometry_table,
    load_recordings,
    run,
    run_geometry,
)
from motionsets.real.markers.convention_check import population_references
from motionsets.real.markers.files import ue_adl_markers_dir
from motionsets.real.markers.publish import PublishConfig
from motionsets.real.markers.publish import run as run_publish
from motionsets.store import MotionsetsError, read_manifest
from motionsets.threads import limit_threads

__all__ = ["PROG", "main", "parser"]

PROG = "python -m motionsets.real.markers"


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog=PROG,
        description="UE_ADL marker recordings: measured reach geometry, the angle files checked against them, "
        "the ue-adl-markers dataset",
    )
    sub = p.add_subparsers(dest="command", required=True)
    check = sub.add_parser(
        "check", help="angle files vs markers (elbow flexion, forward kinematics, ue-adl-v2) -> JSON"
    )
    for name, f in CheckConfig.model_fields.items():
        check.add_argument(
            "--" + name.replace("_", "-"), default=f.default, help=f"{f.description} (default: {f.default})"
        )
    geo = sub.add_parser("geometry", help="measured reach geometry per subject and trial -> JSON and a table")
    geo.add_argument("--markers-dir", default=None, help=CheckConfig.model_fields["markers_dir"].description)
    geo.add_argument(
        "--out", default=None, help="where to write the ReachGeometry JSON (default: print only)"
    )
    pub = sub.add_parser(
        "publish", help="the ue-adl-markers Real dataset (landmarks, whole and aligned) + card"
    )
    add_config_arguments(pub, PublishConfig)
    ref = sub.add_parser(
        "reference", help="ue-adl-v2's population reference geometry (mean over the subjects) -> JSON"
    )
    ref.add_argument("--markers-dir", default=None, help=CheckConfig.model_fields["markers_dir"].description)
    ref.add_argument("--out", default=None, help="where to write it (default: print only)")
    return p


def _publish(args: argparse.Namespace) -> int:
    config = config_from_arguments(PublishConfig, args)
    print(json.dumps({"config": config.model_dump(mode="json")}), flush=True)
    started = time.perf_counter()
    path = run_publish(config)
    manifest = read_manifest(path)
    c = manifest.counts
    splits = ", ".join(f"{k} {len(v)}" for k, v in (manifest.splits or {}).items())
    print(
        f"wrote {path}: {c.n_episodes} episodes ({splits}), {c.n_frames} frames, "
        f"in {time.perf_counter() - started:.1f} s"
    )
    for problem in manifest.variation_mapping().get("import_problems", []):
        print(f"problem: {problem}", file=sys.stderr)
    return 0


def _reference(markers_dir: str | None, out: str | None) -> int:
    recordings, problems = load_recordings(ue_adl_markers_dir(markers_dir))
    text = json.dumps(mean_reference(list(population_references(recordings).values())).as_dict(), indent=2)
    print(text)
    if out is not None:
        Path(out).write_text(text + "\n", encoding="utf-8")
    for p in problems:
        print(f"problem: {p}", file=sys.stderr)
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    limit_threads()
    ns = parser().parse_args(argv)
    args = vars(ns).copy()
    command = args.pop("command")
    try:
        if command == "publish":
            return _publish(ns)
        if command == "reference":
            return _reference(args["markers_dir"], args["out"])
        if command == "check":
            config = CheckConfig(**args)
            print(json.dumps({"config": config.model_dump(mode="json")}), flush=True)
            report = run(config)
            print(format_geometry_table(report.reach_geometry), "", format_check_table(report), sep="\n")
            print(f"wrote {config.out}")
            problems = report.problems
        else:
            print(json.dumps({"config": args}), flush=True)
            geometry = run_geometry(args["markers_dir"], args["out"])
            print(format_geometry_table(geometry))
            if args["out"]:
                print(f"wrote {args['out']}")
            problems = geometry.problems
    except RealDataImportError as err:
        print(err, file=sys.stderr)
        return 1
    except MotionsetsError as err:
        print(f"{PROG} {command}: error: {err}", file=sys.stderr)
        return 2
    for p in problems:
        print(f"problem: {p}", file=sys.stderr)
    return 0
