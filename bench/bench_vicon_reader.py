"""Reading speed of the Vicon Nexus Trajectories reader over a folder of exports (the UE_ADL marker recordings).

    python bench/bench_vicon_reader.py [--markers-dir DIR] [--repeats 3]

Times :func:`motionsets.real.vicon.read_trajectory_folder` (header checks, pandas' C parser, gap filling) over
every file below the folder, best of ``--repeats``, and, as the baseline in the same process, a plain
``csv.reader`` + ``float()`` loop over the same files' data cells (what a first reader would do, without any of
the checks). Target (issue 10): all 132 UE_ADL files in under 10 s. Prints the time, files/s, MB/s and the ratio.
"""

from __future__ import annotations

import argparse
import csv
import time
from pathlib import Path

from motionsets.real.markers.files import ue_adl_markers_dir
from motionsets.real.vicon import find_csv_files, read_trajectory_folder


def naive_read(path: Path) -> int:
    """The baseline: every data cell through ``float`` (empty cells skipped); returns the number of values."""
    n = 0
    with path.open(newline="", encoding="utf-8-sig") as fh:
        for k, row in enumerate(csv.reader(fh)):
            if k < 5:
                continue
            n += sum(1 for cell in row if cell and float(cell) == float(cell))
    return n


def best_of(repeats: int, fn) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--markers-dir", default=None, help="default $MOTIONSETS_UE_ADL_MARKERS_DIR")
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    root = ue_adl_markers_dir(args.markers_dir)
    files = find_csv_files(root)
    mb = sum(p.stat().st_size for p in files) / 1e6
    result = read_trajectory_folder(root)  # warm the page cache and check the folder reads
    frames = sum(t.n_frames for t in result.trials.values())
    t_reader = best_of(args.repeats, lambda: read_trajectory_folder(root))
    t_naive = best_of(args.repeats, lambda: [naive_read(p) for p in files])
    print(
        f"{len(files)} files, {mb:.1f} MB, {frames} frames, {len(result.problems)} problem(s), under {root}"
    )
    print(
        f"read_trajectory_folder: {t_reader:6.2f} s  {len(files) / t_reader:7.1f} files/s  {mb / t_reader:6.1f} MB/s"
    )
    print(
        f"csv + float (baseline): {t_naive:6.2f} s  {len(files) / t_naive:7.1f} files/s  {mb / t_naive:6.1f} MB/s"
    )
    print(
        f"speed-up over the baseline: {t_naive / t_reader:.1f}x; target: all files in < 10 s: "
        f"{'met' if t_reader < 10 else 'NOT met'}"
    )


if __name__ == "__main__":
    main()
