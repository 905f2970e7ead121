"""The README's Python code blocks run as written (against the releases shipped in the package), and after the
Quickstart's main job they run without a warning."""

import re
import warnings
from pathlib import Path

from generators.reaching import main

README = Path(__file__).resolve().parent.parent / "README.md"


def _python_blocks() -> list[str]:
    blocks = re.findall(r"```python\n(.*?)```", README.read_text(), flags=re.DOTALL)
    assert blocks, "README has no Python example"
    return blocks


def test_readme_python_blocks_run():
    for block in _python_blocks():
        exec(compile(block, str(README), "exec"), {})


def test_after_the_quickstart_the_load_example_prints_no_warning(tmp_path, monkeypatch):
    # the Quickstart's main job builds reaching-circle8-h0.90 into the data root, beside the shipped release of
    # the same id and version: it must be the same data, or load() warns that it shadows the release
    monkeypatch.setenv("MOTIONSETS_DATA_ROOT", str(tmp_path))
    assert main(["--height", "0.9"]) == 0
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for block in _python_blocks():
            exec(compile(block, str(README), "exec"), {})
