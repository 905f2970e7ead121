#!/usr/bin/env bash
# The LeRobot export test, in a venv of its own: lerobot 0.4.x (the last for Python 3.11) needs torch<2.11,
# while the main venv has torch 2.13. PyPI's only torch<2.11 for x86_64 Linux is the CUDA build: torch 2.10.0
# plus its nvidia-* wheels (about 3.5 GB to download, 8 GB installed); older ones are no smaller and predate
# NumPy 2, which lerobot 0.4 pulls in. The venv is reused when it is already there.
#   bash .ci/lerobot.sh            (env MOTIONSETS_LEROBOT_VENV: where the venv lives, default .venv-lerobot)
set -euo pipefail
cd "$(dirname "$0")/.."
VENV="${MOTIONSETS_LEROBOT_VENV:-.venv-lerobot}"

echo "== lerobot venv ($VENV) =="
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV"
fi
# lerobot pins torch<2.11 itself; pinning both keeps the CI install the one these tests were written against.
"$VENV/bin/pip" install -qq "lerobot==0.4.4" "torch==2.10.0" h5py matplotlib jinja2 pyyaml pydantic threadpoolctl pytest
# This package without its own dependencies (its torch==2.13.0 pin is the main venv's, not this one's).
"$VENV/bin/pip" install -qq --no-deps -e .
"$VENV/bin/python" -c "import lerobot, torch, motionsets.export; print('lerobot', lerobot.__version__, 'torch', torch.__version__)"

echo "== lerobot tests =="
export HF_HUB_OFFLINE=1 HF_DATASETS_OFFLINE=1
"$VENV/bin/python" -m pytest -q -p no:cacheprovider -m lerobot tests/motionsets/test_export_lerobot.py
