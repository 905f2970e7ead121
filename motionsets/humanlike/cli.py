"""``python -m motionsets.humanlike``: the options are the fields of :class:`HumanlikeConfig`."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Literal

from pydantic import BaseModel, ConfigDict, Field

from motionsets.commands import add_config_arguments, config_from_arguments
from motionsets.humanlike.models import HumanlikeReport
from motionsets.humanlike.report import humanlike_report
from motionsets.humanlike.segmentation import DEFAULT_TASKS
from motionsets.store.errors import MotionsetsError
from motionsets.threads import limit_threads

PROG = "python -m motionsets.humanlike"
DESCRIPTION = "Human-likeness report: how closely a dataset's motion resembles real human motion."


class HumanlikeConfig(BaseModel):
    """Configuration of ``python -m motionsets.humanlike``."""

    model_config = ConfigDict(extra="forbid")

    real: str = Field(default="ue-adl", description="real dataset id or folder")
    synthetic: str | None = Field(
        default=None, description="synthetic dataset id or folder (none: real only)"
    )
    out: str = Field(default="humanlike", description="output folder for humanlike.json and the figures")
    root: str | None = Field(default=None, description="data root (default $MOTIONSETS_DATA_ROOT)")
    side: Literal["right", "left"] = Field(default="right", description="arm side of the real trials")
    tasks: str = Field(default=",".join(DEFAULT_TASKS), description="comma-separated tasks")
    no_figures: bool = Field(default=False, description="write humanlike.json only")
    real_fk: bool = Field(default=False, description="real fingertip paths by forward kinematics (estimate)")


def run(config: HumanlikeConfig) -> HumanlikeReport:
    return humanlike_report(
        config.real,
        config.synthetic,
        config.out,
        tasks=config.tasks.split(","),
        side=config.side,
        root=config.root,
        figures=not config.no_figures,
        real_fk=config.real_fk,
    )


def parser() -> argparse.ArgumentParser:
    out = argparse.ArgumentParser(prog=PROG, description=DESCRIPTION)
    add_config_arguments(out, HumanlikeConfig)
    return out


def main(argv: Sequence[str] | None = None) -> int:
    """Exit status 0 with the report written (goal failures are printed, not an error), 2 on a mistake of the
    command (no such dataset, no movement of the tasks asked for)."""
    limit_threads()
    try:
        config = config_from_arguments(HumanlikeConfig, parser().parse_args(argv))
        print(json.dumps({"config": config.model_dump(mode="json")}), flush=True)
        report = run(config)
    except MotionsetsError as err:
        print(f"{PROG}: error: {err}", file=sys.stderr)
        return 2
    for c in report.correlations:
        syn = f"  synthetic {c.synthetic_r:+.3f}" if c.synthetic_r is not None else ""
        print(f"{c.task:14s} {c.joint:24s} real median r {c.real_median_r:+.3f}{syn}")
    for s in report.signatures:
        st = f"{s.straightness_median:.3f}" if s.straightness_median is not None else "  -  "
        print(
            f"{s.task:14s} {s.source:12s} n={s.n_movements:3d} SPARC {s.sparc_median:+.3f} straightness {st} "
            f"duration {s.duration_s_median:.2f} s peak {s.peak_speed_m_s_median:.2f} m/s "
            f"profile r {s.speed_profile_r_vs_minimum_jerk:.3f}"
        )
    for f in report.goal_failures:
        print(f"goal not met: {f}", file=sys.stderr)
    print(f"wrote {Path(config.out) / 'humanlike.json'} and {len(report.figures)} figures")
    return 0
