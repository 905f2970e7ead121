"""Build the project's canonical releases into the package, and copy their cards to ``cards/``.

    python -m generators.release

The releases are circle8 at three desk heights (the study's layout and its own example of a variation), made by
the bundled policy with the main command's defaults. They ship inside the package (``motionsets/releases/``) so
``motionsets.load("reaching-circle8-h0.90")`` works offline on a fresh install. A release that exists is kept
(published versions are immutable); bump ``RELEASE_VERSION`` when the data change.
"""

from __future__ import annotations

import shutil
from pathlib import Path

from generators.reaching import ReachingConfig
from generators.reaching import run as build_dataset
from motionsets.paths import releases_dir
from motionsets.store import DatasetExistsError

REPO_CARDS = Path(__file__).resolve().parent.parent / "cards"
RELEASE_HEIGHTS_M = (0.75, 0.90, 1.05)
RELEASE_VERSION = "1.0.0"


def release_configs() -> list[ReachingConfig]:
    return [ReachingConfig(desk_height_m=h, version=RELEASE_VERSION) for h in RELEASE_HEIGHTS_M]


def copy_card(dataset_folder: Path) -> Path:
    """``cards/<id>/<version>/`` gets the release's card and figures (reviewed in CI against the data)."""
    dataset_id, version = dataset_folder.parent.name, dataset_folder.name
    target = REPO_CARDS / dataset_id / version
    if target.exists():
        shutil.rmtree(target)
    target.mkdir(parents=True)
    shutil.copyfile(dataset_folder / "card.md", target / "card.md")
    if (dataset_folder / "figures").is_dir():
        shutil.copytree(dataset_folder / "figures", target / "figures")
    return target


def main() -> int:
    root = releases_dir()
    for config in release_configs():
        dataset_id = f"reaching-circle8-h{config.desk_height_m:.2f}"
        try:
            folder = build_dataset(config, out=root,
                                   command=f"python -m generators.reaching --height {config.desk_height_m:.2f}")
        except DatasetExistsError:
            folder = root / dataset_id / config.version
            print(f"{dataset_id}@{config.version} exists: kept")
        print(f"card: {copy_card(folder)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
