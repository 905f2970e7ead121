"""Build the project's canonical releases into the package, or check that today's code rebuilds them.

    python -m generators.release            # build the releases missing from motionsets/releases/
    python -m generators.release --check    # rebuild each shipped release aside and compare, file by file

The releases are circle8 at three desk heights (the study's layout and its own example of a variation), made by
the bundled policy with the main command's defaults. They ship inside the package (``motionsets/releases/``) so
``motionsets.load("reaching-circle8-h0.90")`` works offline on a fresh install; each one's card is
``motionsets/releases/<id>/<version>/card.md`` (the only copy). A published version is immutable: when the code
would build other bytes, ``--check`` fails (CI runs it) and the release gets a new version
(:data:`generators.reaching.DATASET_VERSION`).

What ``--check`` compares: every file byte for byte, except that the code revision a rebuild records (in the
manifest's provenance and in the card) is that of today's checkout; it is replaced by the shipped one before
comparing, and the card's checksum in the manifest with it. The creation time is pinned to the shipped one
(``SOURCE_DATE_EPOCH``).
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import sys
import tempfile
from collections.abc import Iterator
from pathlib import Path

from generators.reaching import DATASET_VERSION, PROG, ReachingConfig
from generators.reaching import run as build_dataset
from motionsets.commands import command_line
from motionsets.paths import CARD_FILENAME, MANIFEST_FILENAME, releases_dir
from motionsets.store import DatasetExistsError, read_manifest
from motionsets.threads import limit_threads
from schemas.task import ReachingTask

RELEASE_HEIGHTS_M = (0.75, 0.90, 1.05)


def release_configs() -> list[ReachingConfig]:
    return [
        ReachingConfig(task=ReachingTask(desk_height_m=h), version=DATASET_VERSION) for h in RELEASE_HEIGHTS_M
    ]


def release_command(config: ReachingConfig) -> str:
    return command_line(PROG, {"--height": f"{config.task.desk_height_m:.2f}"})


def build_missing(root: Path) -> list[Path]:
    folders = []
    for config in release_configs():
        try:
            folders.append(build_dataset(config, out=root, command=release_command(config)))
        except DatasetExistsError:
            print(f"{config.resolved_dataset_id}@{config.version} exists: kept")
    return folders


def _masked(folder: Path) -> dict[str, bytes]:
    """Every file of a dataset folder, with the recorded code revision replaced by a placeholder."""
    manifest = json.loads((folder / MANIFEST_FILENAME).read_text(encoding="utf-8"))
    revision = manifest["provenance"]["code_revision"].encode()
    manifest["provenance"]["code_revision"] = "<revision>"
    manifest["files"].pop(CARD_FILENAME, None)
    files = {MANIFEST_FILENAME: json.dumps(manifest, sort_keys=True).encode()}
    for path in sorted(folder.rglob("*")):
        name = path.relative_to(folder).as_posix()
        if path.is_file() and name != MANIFEST_FILENAME:
            data = path.read_bytes()
            files[name] = data.replace(revision, b"<revision>") if name == CARD_FILENAME else data
    return files


def check_releases(shipped_root: Path) -> list[str]:
    """Rebuild every release the package ships and list what differs (empty: all byte for byte)."""
    problems = []
    with tempfile.TemporaryDirectory(prefix="motionsets-release-check-") as tmp:
        for config in release_configs():
            shipped = shipped_root / config.resolved_dataset_id / config.version
            if not shipped.is_dir():
                problems.append(f"{shipped}: not shipped (run python -m generators.release)")
                continue
            created = read_manifest(shipped).created_utc
            with _source_date_epoch(int(created.timestamp())):
                rebuilt = build_dataset(config, out=Path(tmp), command=release_command(config))
            want, got = _masked(shipped), _masked(rebuilt)
            for name in sorted(set(want) | set(got)):
                if want.get(name) != got.get(name):
                    problems.append(
                        f"{config.resolved_dataset_id}@{config.version}: {name} differs from the "
                        "shipped release"
                    )
        for old in sorted(p for p in shipped_root.glob("*/*") if p.is_dir()):
            if old.name != DATASET_VERSION:
                problems.append(f"{old}: a release of another version than {DATASET_VERSION} is shipped")
    return problems


@contextlib.contextmanager
def _source_date_epoch(epoch: int) -> Iterator[None]:
    """``$SOURCE_DATE_EPOCH`` set for the rebuild only (it pins the creation time a dataset records)."""
    before = os.environ.get("SOURCE_DATE_EPOCH")
    os.environ["SOURCE_DATE_EPOCH"] = str(epoch)
    try:
        yield
    finally:
        if before is None:
            del os.environ["SOURCE_DATE_EPOCH"]
        else:
            os.environ["SOURCE_DATE_EPOCH"] = before


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m generators.release",
        description=__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("--check", action="store_true", help="rebuild the shipped releases aside and compare")
    args = parser.parse_args(argv)
    limit_threads()
    if args.check:
        problems = check_releases(releases_dir())
        for problem in problems:
            print(f"error: {problem}", file=sys.stderr)
        if problems:
            print(
                "today's code does not rebuild the shipped releases: publish them as a new version (bump "
                "generators.reaching.DATASET_VERSION, then python -m generators.release)",
                file=sys.stderr,
            )
            return 1
        print(f"every shipped release ({len(release_configs())}) is rebuilt byte for byte by today's code")
        return 0
    for folder in build_missing(releases_dir()):
        print(f"built: {folder}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
