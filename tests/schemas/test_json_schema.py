"""The committed JSON Schema files are the models' (``python -m schemas.export`` regenerates them)."""

from __future__ import annotations

import json

from schemas import DatasetManifest
from schemas.export import JSON_DIR, artifact_models, drift, main


def test_committed_json_schemas_match_the_models():
    problems = drift()
    assert not problems, "run `python -m schemas.export` and commit schemas/json/:\n" + "\n".join(problems)


def test_every_artifact_has_a_schema_file_with_schema_version():
    models = artifact_models()
    assert "dataset_manifest" in models and "benchmark_result" in models and "card_front_matter" in models
    for stem in models:
        schema = json.loads((JSON_DIR / f"{stem}.schema.json").read_text())
        assert "schema_version" in schema["properties"], stem


def test_export_check_flags_drift(tmp_path):
    assert main(["--dir", str(tmp_path)]) == 0
    assert main(["--check", "--dir", str(tmp_path)]) == 0
    path = tmp_path / "dataset_manifest.schema.json"
    path.write_text(path.read_text().replace('"dataset_id"', '"datasetid"', 1))
    assert main(["--check", "--dir", str(tmp_path)]) == 1
    assert DatasetManifest.model_json_schema()["title"] == "DatasetManifest"
