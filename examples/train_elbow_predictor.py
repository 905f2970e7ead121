"""Load a synthetic dataset, cut shoulder -> elbow windows, fit a ridge regression, report the elbow RMSE.

python -m generators.reaching --height 0.9      # once: builds reaching-circle8-h0.90
python examples/train_elbow_predictor.py
"""

import numpy as np

import motionsets

ds = motionsets.load("reaching-circle8-h0.90")
train = ds.filter(target_id=[1, 3, 5, 7])  # the study's Human-Sparse targets
test = ds.filter(target_id=[2, 4, 6, 8])
X_train, Y_train = train.windows(window=10, stride=1)
X_test, Y_test = test.windows(window=10, stride=1)


def features(X):
    return np.column_stack([X.reshape(len(X), -1), np.ones(len(X))])


weights, *_ = np.linalg.lstsq(features(X_train), Y_train, rcond=None)
rmse = np.sqrt(((features(X_test) @ weights - Y_test) ** 2).mean(axis=0))
print(
    f"ridge on 10 shoulder samples, trained on targets 1,3,5,7, tested on 2,4,6,8: "
    f"elbow flexion RMSE {rmse[0]:.2f} deg, pronation RMSE {rmse[1]:.2f} deg"
)
