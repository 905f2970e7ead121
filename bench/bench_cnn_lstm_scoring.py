"""Scoring a trained CNN-LSTM on every sample of the test trials: one window per sample vs a hop of 10.

    python bench/bench_cnn_lstm_scoring.py [--real-dir ../shared/realdata/ue_adl] [--hop 10] [--fold 3]

Trains the study's network (the full leaderboard's settings) on one human-sparse fold of the real data (one
subject's trial 1 of reach_forward; its test part is the 11 other subjects, about 11k windows of 50
samples), then, in the same process, times ``predict_windows`` with ``predict_hop=1`` (the network run on
each sample's own window: the baseline) and with ``--hop`` (one window every ``hop`` samples, each sample read
at its own step inside it; :func:`motionsets.bench.models.hop_plan`), and prints the ratio, the largest
difference between the two predictions and both RMSEs. One torch thread.
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import torch

from motionsets.bench.data import load_bench_data
from motionsets.bench.leaderboard import FULL_SETTINGS
from motionsets.bench.metrics import rmse_deg
from motionsets.bench.models import get_model
from motionsets.bench.runner import fold_windows
from motionsets.bench.scenarios import folds


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--real-dir", default=None, help="UE_ADLdatabase folder (default: the store's ue-adl)")
    p.add_argument("--hop", type=int, default=10)
    p.add_argument("--fold", type=int, default=3, help="which human-sparse fold (training subject) to use")
    p.add_argument("--reference", default="onset")
    a = p.parse_args()
    torch.set_num_threads(1)
    data = load_bench_data(a.real_dir, synthetic=False)  # human-sparse: real data only
    fold = folds("human-sparse", data)[a.fold]
    fw = fold_windows(fold, 50, a.reference)
    settings = {**FULL_SETTINGS["cnn_lstm"], "threads": 1, "predict_hop": 1}
    m = get_model("cnn_lstm", seed=0, **settings)
    info = m.fit(fw.train, fw.val)
    timings, preds = {}, {}
    for hop in (1, a.hop, 1, a.hop):  # twice each, interleaved: the second pair is reported
        m.settings["predict_hop"] = hop
        t0 = time.perf_counter()
        preds[hop] = m.predict_windows(fw.test)
        timings[hop] = time.perf_counter() - t0
    base, fast = timings[1], timings[a.hop]
    r1, rh = rmse_deg(fw.test.y_last, preds[1]), rmse_deg(fw.test.y_last, preds[a.hop])
    print(
        f"human-sparse fold {fold.key} ({a.reference}): {len(fw.test)} test windows of 50 samples, "
        f"{info['epochs']} epochs of training"
    )
    print(f"one window per sample (hop 1): {base:6.2f} s")
    print(f"hop {a.hop:<2d}                       : {fast:6.2f} s")
    print(f"ratio hop 1 / hop {a.hop} = {base / fast:.1f}x")
    print(
        f"RMSE (flexion, pronation) hop 1 {np.round(r1, 3).tolist()}, hop {a.hop} {np.round(rh, 3).tolist()}; "
        f"largest |difference| of the predictions {np.abs(preds[1] - preds[a.hop]).max():.3f} deg"
    )


if __name__ == "__main__":
    main()
