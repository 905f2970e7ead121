"""Figures of a dataset card: joint-angle curves per target (or per task), one PNG per group.

Matplotlib is imported inside :func:`render_figures` (it is slow to import and only cards need it), through
its object API (``Figure`` + Agg canvas): no pyplot state, no display needed.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from motionsets.cards.stats import DatasetStats
from motionsets.channels import FINGERTIP_POS, POINT_POS, TARGET_ID, TIME

#: At most this many movements are drawn per group (evenly spaced over the group), to keep figures legible.
MAX_CURVES = 30
#: Smallest y range of an angle panel (deg).
MIN_SPAN_DEG = 5.0
#: Colour per joint (shoulder blues, elbow/forearm oranges, wrist greens).
JOINT_COLOURS = {
    "shoulder_flexion_deg": "#1f4e9c",
    "shoulder_abduction_deg": "#3b7dd8",
    "shoulder_rotation_deg": "#7fb0f0",
    "elbow_flexion_deg": "#c0560f",
    "forearm_pronation_deg": "#f08c3b",
    "wrist_flexion_deg": "#2e7d32",
    "wrist_deviation_deg": "#66bb6a",
}


@dataclass(frozen=True)
class FigureRef:
    """One figure beside the card: its path relative to the card, and its caption."""

    key: str
    path: str
    caption: str


def _segments(episodes, stats: DatasetStats, key: str) -> list[tuple[object, slice]]:
    """(episode, frame slice) of every movement of group ``key``."""
    out: list[tuple[object, slice]] = []
    if stats.group_by == "target":
        k = int(key.removeprefix("target-"))
        for ep in episodes:
            m = np.asarray(ep.channels[TARGET_ID]) == k
            if not m.any():
                continue
            edges = np.flatnonzero(np.diff(np.concatenate([[0], m.astype(np.int8), [0]])))
            out.extend((ep, slice(int(a), int(b))) for a, b in zip(edges[::2], edges[1::2], strict=True))
    elif stats.group_by == "target_id":
        k = int(key.removeprefix("target-"))
        out = [(ep, slice(None)) for ep in episodes if ep.meta.target_id == k]
    else:
        task = key.removeprefix("task-")
        out = [(ep, slice(None)) for ep in episodes if ep.meta.task == task]
    return out


def figure_groups(stats: DatasetStats) -> list:
    """The groups that get a figure: all but the centre pauses of target-grouped data."""
    return [g for g in stats.groups if not (stats.group_by == "target" and g.key == "target-0")]


def figure_path(key: str, figures_dirname: str) -> str:
    return f"{figures_dirname}/joint_angles_{key}.png"


def _lengths(segs) -> set[int]:
    return {len(np.asarray(ep.channels[TIME])[sl]) for ep, sl in segs}


@dataclass(frozen=True)
class FigurePlan:
    """What one figure draws: its group, the movements shown, and whether time is normalised."""

    group: object
    segments: list
    normalised: bool  # movements of different lengths are drawn against % of the movement
    movements: bool  # segments are movements within episodes (target channel), not whole episodes

    @property
    def caption(self) -> str:
        g = self.group
        what = "movement" if self.movements else "episode"
        if g.n_movements == 1:
            return f"Joint angles, {g.label}: its 1 {what}"
        n = len(self.segments)
        shown = f"all {g.n_movements}" if n == g.n_movements else f"{n} of {g.n_movements}"
        x = ", time-normalised (lengths differ)" if self.normalised else ""
        return f"Joint angles, {g.label}: {shown} {what}s (thin), their mean (thick){x}"


def figure_plans(episodes, stats: DatasetStats) -> list[FigurePlan]:
    """One plan per figure; the card's captions come from these, so they match the drawn figures. None for a
    dataset with neither angle channels nor fingertip paths: there is nothing to draw."""
    with_paths = all(FINGERTIP_POS in ep.channels and POINT_POS in ep.channels for ep in episodes)
    if not stats.angle_channels and not with_paths:
        return []
    plans = []
    for group in figure_groups(stats):
        segs = _segments(episodes, stats, group.key)
        normalised = len(_lengths(segs)) > 1
        if len(segs) > MAX_CURVES:
            pick = np.linspace(0, len(segs) - 1, MAX_CURVES).round().astype(int)
            segs = [segs[i] for i in pick]
        plans.append(
            FigurePlan(
                group=group, segments=segs, normalised=normalised, movements=stats.group_by == "target"
            )
        )
    return plans


def render_figures(
    episodes, stats: DatasetStats, out_dir: Path, figures_dirname: str, title: str
) -> list[FigureRef]:
    """Write one PNG per group under ``out_dir/figures_dirname`` and return their references."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    refs: list[FigureRef] = []
    fig_dir = out_dir / figures_dirname
    fig_dir.mkdir(parents=True, exist_ok=True)
    with_paths = all(FINGERTIP_POS in ep.channels and POINT_POS in ep.channels for ep in episodes)
    for plan in figure_plans(episodes, stats):
        group, segs = plan.group, plan.segments
        channels = stats.angle_channels
        n_panels = len(channels) + (1 if with_paths else 0)
        ncols = min(n_panels, 4)
        nrows = int(np.ceil(n_panels / ncols))
        # fixed margins, not layout="constrained": the constraint solver took 40% of a card's render time
        fig = Figure(figsize=(3.4 * ncols, 2.8 * nrows + 0.6), dpi=100)
        fig.subplots_adjust(left=0.06, right=0.985, bottom=0.09, top=0.9, wspace=0.32, hspace=0.5)
        FigureCanvasAgg(fig)
        axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
        for ax, ch in zip(axes, channels, strict=False):
            colour = JOINT_COLOURS.get(ch, "#444444")
            curves = []
            for ep, sl in segs:
                t = np.asarray(ep.channels[TIME], float)[sl]
                y = np.asarray(ep.channels[ch], float)[sl]
                x = np.linspace(0.0, 100.0, len(y)) if plan.normalised else t - t[0]
                ax.plot(x, y, color=colour, alpha=0.35, linewidth=0.8)
                curves.append((x, y))
            if plan.normalised:
                grid = np.linspace(0.0, 100.0, 101)
                mean = np.mean([np.interp(grid, x, y) for x, y in curves], axis=0)
            else:
                grid = curves[0][0]
                mean = np.mean([y for _, y in curves], axis=0)
            ax.plot(grid, mean, color=colour, linewidth=2.2)
            ax.set_title(ch.removesuffix("_deg").replace("_", " "), fontsize=10)
            unit = "movement" if plan.movements else "episode"
            ax.set_xlabel(
                f"% of the {unit}" if plan.normalised else f"time from {unit} start (s)", fontsize=8
            )
            ax.set_ylabel("angle (deg)", fontsize=8)
            ax.ticklabel_format(axis="y", useOffset=False)
            lo, hi = ax.get_ylim()
            if hi - lo < MIN_SPAN_DEG:  # a joint resting at its limit: show it flat, not as noise around 1e-3
                mid = 0.5 * (lo + hi)
                ax.set_ylim(mid - MIN_SPAN_DEG / 2, mid + MIN_SPAN_DEG / 2)
            ax.tick_params(labelsize=8)
            ax.grid(True, alpha=0.3)
        used = len(channels)
        if with_paths:
            ax = axes[used]
            for i, (ep, sl) in enumerate(segs):
                tip = np.asarray(ep.channels[FINGERTIP_POS], float)[sl]
                pt = np.asarray(ep.channels[POINT_POS], float)[sl]
                ax.plot(
                    pt[:, 1],
                    pt[:, 0],
                    color="#999999",
                    linewidth=2.5,
                    alpha=0.5,
                    label="moving point" if i == 0 else None,
                )
                ax.plot(
                    tip[:, 1],
                    tip[:, 0],
                    color="#8e24aa",
                    linewidth=0.8,
                    alpha=0.6,
                    label="fingertip" if i == 0 else None,
                )
            ax.set_title("top view of the fingertip path", fontsize=10)
            ax.set_xlabel("y, left (m)", fontsize=8)
            ax.set_ylabel("x, forward (m)", fontsize=8)
            ax.invert_xaxis()  # seen from above with x forward up the page, +y (left) is on the left
            ax.set_aspect("equal", adjustable="datalim")
            ax.tick_params(labelsize=8)
            ax.grid(True, alpha=0.3)
            ax.legend(fontsize=7, loc="upper right")  # "best" searches every point of every line: slow
            used += 1
        for ax in axes[used:]:
            ax.set_axis_off()
        fig.suptitle(f"{title}: {group.label}", fontsize=12)
        rel = figure_path(group.key, figures_dirname)
        # No timestamp in the PNG metadata: the same data gives the same bytes.
        fig.savefig(out_dir / rel, format="png", metadata={"Software": None})
        refs.append(FigureRef(key=group.key, path=rel, caption=plan.caption))
    return refs
