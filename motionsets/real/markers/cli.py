"""The command line: a thin layer that parses into :class:`CheckConfig`, logs it, and calls ``run``.

python -m motionsets.real.markers check --markers-dir DIR --angles-dir DIR --out report.json
python -m motionsets.real.markers geometry --markers-dir DIR [--out geometry.json]
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

from motionsets.real.errors import RealDataImportError
from motionsets.real.markers.check import (
    CheckConfig,
    format_check_table,
    format_geometry_table,
    run,
    run_geometry,
)

__all__ = ["main", "parser"]


def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="python -m motionsets.real.markers",
        description="UE_ADL marker recordings: measured reach geometry, and the angle files checked against them",
    )
    sub = p.add_subparsers(dest="command", required=True)
    check = sub.add_parser("check", help="angle files vs markers (elbow flexion, forward kinematics) -> JSON")
    for name, f in CheckConfig.model_fields.items():
        check.add_argument(
            "--" + name.replace("_", "-"), default=f.default, help=f"{f.description} (default: {f.default})"
        )
    geo = sub.add_parser("geometry", help="measured reach geometry per subject and trial -> JSON and a table")
    geo.add_argument("--markers-dir", default=None, help=CheckConfig.model_fields["markers_dir"].description)
    geo.add_argument(
        "--out", default=None, help="where to write the ReachGeometry JSON (default: print only)"
    )
    return p


def main(argv: Sequence[str] | None = None) -> int:
    args = vars(parser().parse_args(argv))
    command = args.pop("command")
    try:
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
    for p in problems:
        print(f"problem: {p}", file=sys.stderr)
    return 0
