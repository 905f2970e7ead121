"""Pure NumPy/SciPy helpers of a point's motion: the lab's 10 Hz low-pass, speed, and movement onset/offset at
3 % of peak speed (how the UE_ADL angle files were cut: README of the database)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.signal import butter, filtfilt

__all__ = [
    "LOWPASS_CUTOFF_HZ",
    "LOWPASS_ORDER",
    "ONSET_FRACTION_OF_PEAK",
    "MovementBounds",
    "lowpass",
    "movement_bounds",
    "speed_m_s",
]

#: The database's own filter: low-pass at 10 Hz (zero lag: Butterworth run forward and back).
LOWPASS_CUTOFF_HZ = 10.0
LOWPASS_ORDER = 2  # run twice by filtfilt: an effective 4th order
#: Onset and offset: where the fingertip speed crosses this fraction of its peak (the lab's 3 %).
ONSET_FRACTION_OF_PEAK = 0.03


def lowpass(x: np.ndarray, rate_hz: float, cutoff_hz: float = LOWPASS_CUTOFF_HZ) -> np.ndarray:
    """Zero-lag Butterworth low-pass of ``x`` (T, ...) along axis 0. NaN frames (gaps not filled) are bridged
    linearly for the filter and are NaN again in the result."""
    x = np.asarray(x, dtype=float)
    nan = np.isnan(x)
    if nan.all():
        return x.copy()
    y = x.reshape(len(x), -1).copy()
    t = np.arange(len(x))
    for j in range(y.shape[1]):
        bad = np.isnan(y[:, j])
        if bad.any():
            y[bad, j] = np.interp(t[bad], t[~bad], y[~bad, j])
    b, a = butter(LOWPASS_ORDER, cutoff_hz / (rate_hz / 2.0))
    pad = min(3 * max(len(a), len(b)), len(x) - 1)
    out = filtfilt(b, a, y, axis=0, padlen=pad).reshape(x.shape)
    out[nan] = np.nan
    return out


def speed_m_s(position_m: np.ndarray, rate_hz: float) -> np.ndarray:
    """Speed (m/s, shape (T,)) of a position (T, 3) in metres, by central differences."""
    return np.linalg.norm(np.gradient(np.asarray(position_m, dtype=float), 1.0 / rate_hz, axis=0), axis=1)


@dataclass(frozen=True)
class MovementBounds:
    """Indices (0-based frames of the trial) of the movement's onset, peak speed and offset, inclusive."""

    onset: int
    peak: int
    offset: int
    peak_speed_m_s: float


def movement_bounds(speed: np.ndarray, fraction: float = ONSET_FRACTION_OF_PEAK) -> MovementBounds | None:
    """The run of frames around the peak speed where the speed stays at or above ``fraction`` of the peak:
    onset = its first frame, offset = its last. None when the speed is never above 0 (no movement)."""
    s = np.asarray(speed, dtype=float)
    if not np.isfinite(s).any() or np.nanmax(s) <= 0:
        return None
    peak = int(np.nanargmax(s))
    threshold = fraction * s[peak]
    below = ~(s >= threshold)  # NaN counts as below: a gap ends the movement
    before = np.flatnonzero(below[:peak])
    after = np.flatnonzero(below[peak:])
    onset = int(before[-1] + 1) if len(before) else 0
    offset = int(peak + after[0] - 1) if len(after) else len(s) - 1
    return MovementBounds(onset=onset, peak=peak, offset=offset, peak_speed_m_s=float(s[peak]))
