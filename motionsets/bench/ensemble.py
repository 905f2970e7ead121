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
        return self.combine([m.predict(X) for m in self.members_])

    def _predict_test(self, test: Windows) -> np.ndarray:
        return self.combine([m._predict_test(test) for m in self.members_])

    @classmethod
    def member_specs(cls, settings: dict[str, Any]) -> list[tuple[str, dict[str, Any]]]:
        """(name, settings) of each member: the benchmark reuses their predictions when it has them."""
        s = {**cls.defaults, **settings}
        return [(name, dict(s["member_settings"].get(name, {}))) for name in s["members"]]

    @staticmethod
    def combine(predictions: list[np.ndarray]) -> np.ndarray:
        """The ensemble's prediction from its members' (same windows, same order)."""
        return np.mean([np.asarray(p, dtype=np.float64) for p in predictions], axis=0)
