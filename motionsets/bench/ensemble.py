"""An ensemble model: the mean of the predictions of several registered models fitted on the same windows.

Registered as ``ensemble`` (ridge + MLP + CNN-LSTM by default). Averaging models that err differently — a
linear map of the shoulder's change, a non-linear one, and the recurrent network — lowers the error on
subjects none of them has seen. It is also an example of a model added from outside ``models.py``: one class,
one ``@register_model`` (the leaderboard hashes the source of such a module into its records' inputs).
"""

from __future__ import annotations

from typing import Any, ClassVar

import numpy as np

from motionsets.bench.models import BenchModel, get_model, register_model
from motionsets.bench.windows import Windows

__all__ = ["Ensemble"]


@register_model("ensemble")
class Ensemble(BenchModel):
    """Mean of ``members`` (model names), each built with ``member_settings[name]`` and the ensemble's seed."""

    defaults: ClassVar[dict[str, Any]] = {"members": ("ridge", "mlp", "cnn_lstm"), "member_settings": {}}

    def fit(self, train: Windows, val: Windows) -> dict[str, Any]:
        self.check_fit_input(train, val)
        self.members_ = []
        info: dict[str, Any] = {}
        for name in self.settings["members"]:
            m = get_model(name, seed=self.seed, **dict(self.settings["member_settings"].get(name, {})))
            got = m.fit(train, val)
            info.update({f"{name}.{k}": v for k, v in got.items() if isinstance(v, (int, float, bool))})
            self.members_.append(m)
        return info

    def predict(self, X: np.ndarray) -> np.ndarray:
        return np.mean([np.asarray(m.predict(X), dtype=np.float64) for m in self.members_], axis=0)
