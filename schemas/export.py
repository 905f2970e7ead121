"""Write the JSON Schema of every artifact model to ``schemas/json/``: ``python -m schemas.export [--check]``.

The files are generated, never edited by hand; ``--check`` exits 1 when the committed files drift from the
models (a test does the same).
"""

from __future__ import annotations

import argparse
import json
import re
import sys
from pathlib import Path

from pydantic import BaseModel

import schemas

JSON_DIR = Path(__file__).parent / "json"


def artifact_models() -> dict[str, type[BaseModel]]:
    """Every model exported by ``schemas`` that carries ``schema_version``, by file stem (snake_case)."""
    out = {}
    for name in schemas.__all__:
        obj = getattr(schemas, name)
        if isinstance(obj, type) and issubclass(obj, BaseModel) and "schema_version" in obj.model_fields:
            if obj is schemas.Artifact:
                continue
            out[re.sub(r"(?<!^)(?=[A-Z])", "_", name).lower()] = obj
    return dict(sorted(out.items()))


def render_schemas() -> dict[str, str]:
    """File name -> JSON text of each model's JSON Schema (validation mode)."""
    return {
        f"{stem}.schema.json": json.dumps(model.model_json_schema(), indent=2, sort_keys=True) + "\n"
        for stem, model in artifact_models().items()
    }


def drift(directory: Path = JSON_DIR) -> list[str]:
    """Problems between the committed files and the models; empty when in sync."""
    wanted = render_schemas()
    problems = []
    for name, text in wanted.items():
        path = directory / name
        if not path.exists():
            problems.append(f"{path}: missing")
        elif path.read_text(encoding="utf-8") != text:
            problems.append(f"{path}: differs from the model")
    for path in sorted(directory.glob("*.schema.json")):
        if path.name not in wanted:
            problems.append(f"{path}: no model of that name any more")
    return problems


def write(directory: Path = JSON_DIR) -> list[Path]:
    directory.mkdir(parents=True, exist_ok=True)
    wanted = render_schemas()
    written = []
    for name, text in wanted.items():
        path = directory / name
        tmp = path.with_name(f".{name}.tmp")
        tmp.write_text(text, encoding="utf-8")
        tmp.replace(path)
        written.append(path)
    for path in directory.glob("*.schema.json"):
        if path.name not in wanted:
            path.unlink()
    return written


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python -m schemas.export", description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true", help="exit 1 if the committed files drift")
    parser.add_argument("--dir", type=Path, default=JSON_DIR, help="output folder (default: %(default)s)")
    args = parser.parse_args(argv)
    if args.check:
        problems = drift(args.dir)
        for p in problems:
            print(p, file=sys.stderr)
        if problems:
            print("run `python -m schemas.export` and commit schemas/json/", file=sys.stderr)
        return 1 if problems else 0
    for path in write(args.dir):
        print(path)
    return 0


if __name__ == "__main__":
    sys.exit(main())
