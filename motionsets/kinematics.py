"""Kinematic metrics of reaching movements: pure NumPy, arrays in, numbers out.

Conventions: positions in metres, shape (T, 3) (a (T,) array is read as one coordinate); sampling rate ``fs``
in Hz; speeds in m/s. Derivatives are central differences (``numpy.gradient``, second order inside, first order
at the ends).

References
- Flash T., Hogan N. (1985) The coordination of arm movements: an experimentally confirmed mathematical model.
  J Neurosci 5(7):1688-1703 (minimum-jerk trajectory).
- Balasubramanian S., Melendez-Calderon A., Roby-Brami A., Burdet E. (2015) On the analysis of movement
  smoothness. J NeuroEng Rehabil 12:112 (SPARC, LDLJ). The SPARC code follows the authors' reference
  implementation (github.com/siva82kb/smoothness).
"""

from __future__ import annotations

import numpy as np

__all__ = [
    "active_segments",
    "duration",
    "log_dimensionless_jerk",
    "minimum_jerk",
    "minimum_jerk_speed",
    "path_length",
    "path_straightness",
    "peak_speed",
    "sparc",
    "speed",
]


def _as_positions(pos: np.ndarray) -> np.ndarray:
    p = np.asarray(pos, dtype=float)
    if p.ndim == 1:
        p = p[:, None]
    if p.ndim != 2:
        raise ValueError(f"positions must have shape (T,) or (T, D), got {p.shape}")
    return p


def _check_fs(fs: float) -> float:
    fs = float(fs)
    if not np.isfinite(fs) or fs <= 0:
        raise ValueError(f"sampling rate fs must be a positive number of Hz, got {fs}")
    return fs


def minimum_jerk(p0, p1, n: int) -> np.ndarray:
    """Minimum-jerk point-to-point trajectory (Flash and Hogan 1985), ``n`` samples from ``p0`` to ``p1``.

    ``p(tau) = p0 + (p1 - p0) * (10 tau^3 - 15 tau^4 + 6 tau^5)``, ``tau = linspace(0, 1, n)``: zero velocity and
    acceleration at both ends; the speed profile is a symmetric bell with peak ``1.875 * |p1 - p0| / T``.

    Returns positions of shape (n, D), D = len(p0) (3 for points in space), in the units of ``p0``.
    """
    if n < 2:
        raise ValueError(f"n must be at least 2, got {n}")
    a = np.atleast_1d(np.asarray(p0, dtype=float))
    b = np.atleast_1d(np.asarray(p1, dtype=float))
    if a.shape != b.shape or a.ndim != 1:
        raise ValueError(f"p0 and p1 must be points of the same dimension, got {a.shape} and {b.shape}")
    tau = np.linspace(0.0, 1.0, int(n))
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    return a[None, :] + s[:, None] * (b - a)[None, :]


def minimum_jerk_speed(distance: float, movement_time: float, n: int) -> np.ndarray:
    """Speed profile (m/s) of a minimum-jerk movement of ``distance`` metres lasting ``movement_time`` seconds.

    ``v(tau) = (distance / T) * 30 tau^2 (1 - tau)^2``, ``tau = linspace(0, 1, n)``; shape (n,).
    """
    if n < 2:
        raise ValueError(f"n must be at least 2, got {n}")
    if movement_time <= 0:
        raise ValueError(f"movement_time must be positive, got {movement_time}")
    tau = np.linspace(0.0, 1.0, int(n))
    return float(distance) / float(movement_time) * 30 * tau**2 * (1 - tau) ** 2


def speed(pos: np.ndarray, fs: float) -> np.ndarray:
    """Tangential speed ``|dp/dt|`` (m/s for positions in m), shape (T,), of positions sampled at ``fs`` Hz."""
    p = _as_positions(pos)
    fs = _check_fs(fs)
    if len(p) < 2:
        raise ValueError("speed needs at least 2 samples")
    v = np.gradient(p, 1.0 / fs, axis=0)
    return np.linalg.norm(v, axis=1)


def sparc(speed: np.ndarray, fs: float, fc: float = 10.0, amp_th: float = 0.05, padlevel: int = 4) -> float:
    """Spectral arc length (SPARC) of a speed profile (Balasubramanian et al. 2015); dimensionless, <= 0.

    ``V(f) = |FFT(v)| / max|FFT(v)|`` on ``N = 2^(ceil(log2 T) + padlevel)`` points (zero padded); the band is
    ``[0, fc]`` Hz cut further to the first..last frequency where ``V >= amp_th``, giving ``[f_lo, f_c']``;
    ``SPARC = -sum_k sqrt((df_k / (f_c' - f_lo))^2 + dV_k^2)``.

    Less negative = smoother. A minimum-jerk movement gives about -1.40 (independent of its duration when
    ``fc`` is above its spectrum); a single-sample impulse (flat spectrum) gives exactly -1; movements made of
    several sub-movements give lower values. ``speed`` in any unit (it is normalised); ``fs`` in Hz; ``fc`` in Hz.
    """
    v = np.asarray(speed, dtype=float).ravel()
    fs = _check_fs(fs)
    if v.size < 2:
        raise ValueError("sparc needs at least 2 samples")
    if not np.all(np.isfinite(v)):
        raise ValueError("sparc: speed contains NaN or inf")
    nfft = int(2 ** (np.ceil(np.log2(v.size)) + padlevel))
    f = np.arange(nfft) * (fs / nfft)
    mag = np.abs(np.fft.fft(v, nfft))
    if mag.max() == 0:
        raise ValueError("sparc: the speed profile is all zeros")
    mag = mag / mag.max()
    band = f <= fc
    f_sel, m_sel = f[band], mag[band]
    above = np.nonzero(m_sel >= amp_th)[0]
    lo, hi = above[0], above[-1] + 1
    f_sel, m_sel = f_sel[lo:hi], m_sel[lo:hi]
    if f_sel.size < 2:
        return 0.0
    width = f_sel[-1] - f_sel[0]
    return float(-np.sum(np.sqrt((np.diff(f_sel) / width) ** 2 + np.diff(m_sel) ** 2)))


def log_dimensionless_jerk(pos: np.ndarray, fs: float) -> float:
    """Log dimensionless jerk (LDLJ, Balasubramanian et al. 2015, speed-normalised form); dimensionless.

    ``LDLJ = -ln( T^3 / v_peak^2 * integral_0^T |d^3p/dt^3|^2 dt )`` with ``T`` the duration (s), ``v_peak`` the
    peak speed (m/s), the jerk in m/s^3. Higher (less negative) = smoother. A minimum-jerk movement gives
    ``-ln(720 / 1.875^2) = -ln(204.8) = -5.322`` whatever its amplitude and duration.
    """
    p = _as_positions(pos)
    fs = _check_fs(fs)
    if len(p) < 4:
        raise ValueError("log_dimensionless_jerk needs at least 4 samples")
    dt = 1.0 / fs
    v = np.gradient(p, dt, axis=0)
    a = np.gradient(v, dt, axis=0)
    j = np.gradient(a, dt, axis=0)
    v_peak = np.linalg.norm(v, axis=1).max()
    if v_peak == 0:
        raise ValueError("log_dimensionless_jerk: the movement has zero speed")
    T = (len(p) - 1) * dt
    jerk_sq = np.sum(j**2, axis=1)
    integral = np.trapezoid(jerk_sq, dx=dt)
    return float(-np.log(T**3 / v_peak**2 * integral))


def path_length(pos: np.ndarray) -> float:
    """Length of the polyline through the positions, ``sum_k |p_{k+1} - p_k|`` (units of ``pos``)."""
    p = _as_positions(pos)
    return float(np.sum(np.linalg.norm(np.diff(p, axis=0), axis=1)))


def path_straightness(pos: np.ndarray) -> float:
    """Path length divided by the straight distance from the first to the last point; dimensionless, >= 1.

    A straight movement gives 1.0, a half circle pi/2. Raises ``ValueError`` when start and end coincide
    (the ratio is undefined: use it on one movement segment, e.g. centre-out, not a whole out-and-back).
    """
    p = _as_positions(pos)
    chord = float(np.linalg.norm(p[-1] - p[0]))
    if chord <= 1e-12:
        raise ValueError("path_straightness: start and end points coincide; the ratio is undefined")
    return path_length(p) / chord


def peak_speed(speed: np.ndarray) -> float:
    """Largest value of a speed profile (its unit, m/s for ``speed()`` of metres)."""
    v = np.asarray(speed, dtype=float)
    if v.size == 0:
        raise ValueError("peak_speed of an empty profile")
    return float(np.max(v))


def duration(speed: np.ndarray, fs: float, rel_threshold: float = 0.0) -> float:
    """Movement duration in seconds.

    With ``rel_threshold = 0`` the whole record: ``(T - 1) / fs``. With ``rel_threshold > 0`` (e.g. 0.05 = 5 %)
    the time from the first to the last sample whose speed is at least ``rel_threshold * peak speed``.
    """
    v = np.asarray(speed, dtype=float).ravel()
    fs = _check_fs(fs)
    if v.size == 0:
        raise ValueError("duration of an empty profile")
    if rel_threshold <= 0:
        return (v.size - 1) / fs
    idx = np.nonzero(v >= rel_threshold * v.max())[0]
    return float((idx[-1] - idx[0]) / fs)


def active_segments(
    speed: np.ndarray, rel_threshold: float = 0.05, min_samples: int = 3
) -> list[tuple[int, int]]:
    """Index ranges ``[start, stop)`` where speed is at least ``rel_threshold * peak`` (one per sub-movement
    separated by a pause), each at least ``min_samples`` long. Use it to cut a recording into movements before
    ``sparc`` / ``path_straightness``."""
    v = np.asarray(speed, dtype=float).ravel()
    if v.size == 0:
        return []
    on = v >= rel_threshold * v.max()
    edges = np.diff(np.concatenate([[0], on.astype(np.int8), [0]]))
    starts = np.nonzero(edges == 1)[0]
    stops = np.nonzero(edges == -1)[0]
    return [(int(a), int(b)) for a, b in zip(starts, stops, strict=True) if b - a >= min_samples]
