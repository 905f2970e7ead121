"""The benchmark: predict the elbow's 2 angles from the shoulder's 3, trained on real, synthetic or hybrid data.

- :mod:`motionsets.bench.models` — model registry (``register_model``), baselines and the study's CNN-LSTM
- :mod:`motionsets.bench.metrics` — RMSE, Pearson r, reaching error (pure NumPy)
- :mod:`motionsets.bench.scenarios` — Human-Avg, DRL, Human-Sparse, Hybrid, Hybrid-all, synthetic circle8
- :mod:`motionsets.bench.streaming` — one sample in, elbow out; TorchScript export
- :mod:`motionsets.bench.leaderboard` — ``python -m motionsets.bench.leaderboard``

torch and matplotlib are imported only by the functions that use them.
"""
