"""``python -m motionsets.real.ue_adl``: the options are the fields of :class:`.publish.UEADLConfig`."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence

from motionsets.commands import add_config_arguments, config_from_arguments
from motionsets.real.errors import RealDataImportError
from motionsets.real.ue_adl.publish import UEADLConfig, run
from motionsets.store import MotionsetsError, read_manifest
from motionsets.threads import limit_threads

PROG = "python -m motionsets.real.ue_adl"
DESCRIPTION = (
    "Importer of the UE_ADLdatabase (Huang, San Francisco State University; MIT licence; "
    "https://github.com/MiaH-kin/UE_ADLdatabase) into the ``ue-adl`` Real dataset."
)


def parser() -> argparse.ArgumentParser:
    out = argparse.ArgumentParser(prog=PROG, description=DESCRIPTION)
    add_config_arguments(out, UEADLConfig)
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Exit status 0 when published, 1 when the input files have problems (each listed), 2 on a mistake of the
    command (no such folder, no trial files in it, a bad or already published version), in one message."""
    limit_threads()
    try:
        config = config_from_arguments(UEADLConfig, parser().parse_args(argv))
        print(json.dumps({"config": config.model_dump(mode="json")}), flush=True)
        path = run(config)
    except RealDataImportError as err:
        print(err, file=sys.stderr)
        return 1
    except MotionsetsError as err:
        print(f"{PROG}: error: {err}", file=sys.stderr)
        return 2
    manifest = read_manifest(path)
    print(f"wrote {path}: {manifest.counts.n_episodes} episodes, {manifest.counts.n_frames} frames")
    for a in manifest.variation.get("convention_anomalies", []):
        where = "all tasks" if a["tasks"] is None else ",".join(a["tasks"])
        print(
            f"anomaly: {a['subject']} {a['channel']} ({where}) score {a['log_rms_ratio']} -> {a['treatment']}"
        )
    for p in manifest.variation.get("import_problems", []):
        print(f"problem: {p}", file=sys.stderr)
    return 0
