"""The ``motionsets`` command: each subcommand's output and exit status, and clear errors on bad input."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import pytest

from motionsets.cli import InfoConfig, main, parse_config


def test_list_shows_every_version(make_dataset, capsys):
    make_dataset()
    make_dataset(version="1.1.0")
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "tiny@1.0.0" in out and "tiny@1.1.0" in out and "123" in out  # 40 + 41 + 42 frames


def test_list_of_an_empty_root_shows_the_shipped_releases(capsys):
    assert main(["list"]) == 0
    out = capsys.readouterr().out
    assert "reaching-circle8-h0.90@2.0.0" in out and "shipped" in out


def test_info_shows_counts_channels_and_provenance(make_dataset, capsys):
    make_dataset()
    assert main(["info", "tiny"]) == 0
    out = capsys.readouterr().out
    assert "tiny@1.0.0" in out and "episodes: 3   frames: 123" in out
    assert "elbow_flexion_deg" in out and "python -m tests.make_tiny" in out


def test_info_json_is_the_manifest(make_dataset, capsys):
    folder = make_dataset()
    assert main(["info", "tiny@1.0.0", "--json"]) == 0
    assert json.loads(capsys.readouterr().out) == json.loads((folder / "manifest.json").read_text())


def test_verify_passes_then_fails_after_tampering(make_dataset, capsys):
    folder = make_dataset()
    assert main(["verify", "tiny"]) == 0
    assert "OK, 1 file(s) match" in capsys.readouterr().out
    (folder / "stray.txt").write_text("x")
    data = folder / "data.h5"
    raw = bytearray(data.read_bytes())
    raw[len(raw) // 2] ^= 1
    data.write_bytes(bytes(raw))
    assert main(["verify", "tiny"]) == 1
    out = capsys.readouterr().out
    assert f"FAILED {data}: sha256" in out and "stray.txt: not listed in the manifest" in out


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (["info", "nope"], "no dataset 'nope'"),
        (["info", "Bad_Id"], "invalid dataset id 'Bad_Id'"),
        (["verify", "tiny", "--version", "9.9.9"], "has no version 9.9.9"),
        (["card", "review", "/no/such/card.md"], "no such card"),
    ],
)
def test_bad_input_exits_2_with_a_clear_message(make_dataset, capsys, argv, message):
    make_dataset()
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert err.startswith("motionsets: error: ") and message in err


def test_usage_errors_exit_2(capsys):
    with pytest.raises(SystemExit) as info:
        main(["export", "tiny", "--format", "csv", "--out", "x"])
    assert info.value.code == 2
    assert "invalid choice: 'csv'" in capsys.readouterr().err


def test_arguments_become_a_config():
    config, _ = parse_config(["info", "tiny", "--version", "1.0.0", "--json"])
    assert config == InfoConfig(dataset="tiny", version="1.0.0", json_output=True)


def test_console_script_runs(make_dataset):
    make_dataset()
    done = subprocess.run(
        [sys.executable, "-m", "motionsets.cli", "-v", "info", "tiny"],
        check=False,
        capture_output=True,
        text=True,
        env=os.environ.copy(),
    )
    assert done.returncode == 0, done.stderr
    assert "tiny@1.0.0" in done.stdout and '"dataset":"tiny"' in done.stderr  # the resolved config is logged


def test_card_render_then_review_delegates_to_the_cards_module(make_dataset, tmp_path, capsys):
    make_dataset()
    out = tmp_path / "card"
    assert main(["card", "render", "tiny", "--out", str(out)]) == 0
    assert (out / "card.md").is_file()
    capsys.readouterr()
    assert main(["card", "review", str(out / "card.md")]) == 0, capsys.readouterr().out
    card = out / "card.md"
    card.write_text(card.read_text().replace("## Limitations", "## Limits"))
    assert main(["card", "review", str(card)]) == 1
    assert "problem(s)" in capsys.readouterr().out


def test_export_delegates_to_the_export_module(make_dataset, tmp_path, capsys):
    make_dataset()
    assert main(["export", "tiny", "--format", "hf", "--out", str(tmp_path / "hf")]) == 0
    assert "exported tiny@1.0.0 as hf" in capsys.readouterr().out
    assert main(["export", "tiny", "--format", "hf", "--out", str(tmp_path / "hf")]) == 2  # exists
