"""Time series of bed measures: pseudo-steady state and the segregation time-scale.

Steady state
    An index is pseudo-steady from the first written time ``t`` after which
    it stays within ``tol`` (default 0.01) of its value at ``t`` for a full
    revolution, ``|I(t') - I(t)| < tol`` for every ``t <= t' <= t + T``.

Segregation time-scale (seed 004)
    The centre of mass of the large grains relaxes as
    ``y(t) = y0 + (y_inf - y0) (1 - exp(-t / tau))``. For a given ``tau`` the
    model is linear in ``y0`` and ``y_inf``; the fit scans ``tau`` on a log
    grid, refines the best one by golden-section search, and reports ``tau``,
    ``y0``, ``y_inf`` and ``R^2``. It declines (``fitted = False``, with the
    reason) when the best ``tau`` sits at the edge of the searched range, when
    ``R^2`` is below ``min_r2``, or when the series does not change.

    Seed 004 fits the centre of mass of thousands of grains, a smooth series.
    A drum's written index also carries the flowing layer's write-to-write
    scatter; with ``smooth_over`` the fit is to the centred mean of the series
    over that span (:func:`centred_mean`), and ``R^2`` is that of the mean.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def running_mean(t: np.ndarray, value: np.ndarray, span: float) -> np.ndarray:
    """Trailing mean of ``value`` over ``span``: at t_k, the mean over (t_k - span, t_k].

    NaN until the series spans ``span`` (t_k < t_0 + span), and where the
    window holds a NaN.
    """
    t, value = np.asarray(t, dtype=float), np.asarray(value, dtype=float)
    out = np.full(t.shape, np.nan)
    eps = 1e-9 * span
    for k in range(len(t)):
        if t[k] < t[0] + span - eps:
            continue
        out[k] = np.mean(value[(t > t[k] - span + eps) & (t <= t[k] + eps)])
    return out


def centred_mean(t: np.ndarray, value: np.ndarray, span: float) -> np.ndarray:
    """Centred mean of ``value`` over ``span``: at t_k, the mean over [t_k - span/2, t_k + span/2].

    NaN where the window reaches past either end of the series, and where it
    holds a NaN.
    """
    t, value = np.asarray(t, dtype=float), np.asarray(value, dtype=float)
    if span <= 0:
        raise ValueError(f"parameter 'span' must be positive, got {span}")
    out = np.full(t.shape, np.nan)
    eps = 1e-9 * span
    for k in range(len(t)):
        if t[k] - span / 2 < t[0] - eps or t[k] + span / 2 > t[-1] + eps:
            continue
        out[k] = np.mean(value[(t >= t[k] - span / 2 - eps) & (t <= t[k] + span / 2 + eps)])
    return out


def steady_state_time(t: np.ndarray, value: np.ndarray, period: float,
                      tol: float = 0.01, average_over: float | None = None) -> float:
    """First time from which ``value`` stays within ``tol`` for one ``period``.

    Parameters
    ----------
    t, value
        The series.
    period
        How long the value must stay within ``tol`` (a revolution).
    tol
        The band, absolute.
    average_over
        With a span, the criterion applies to the trailing mean of the series
        over that span (:func:`running_mean`), and the time returned is the
        end of the first window that stays in the band. A snapshot index of
        an avalanching bed swings by more than a useful tolerance from one
        write to the next while its mean over a revolution is steady; the
        mean needs the series to span ``average_over + period``.

    Returns
    -------
    float
        The time, or NaN when the series never settles (or is too short).
    """
    t, value = np.asarray(t, dtype=float), np.asarray(value, dtype=float)
    if tol <= 0:
        raise ValueError(f"parameter 'tol' must be positive, got {tol}")
    if average_over is not None:
        if average_over <= 0:
            raise ValueError(f"parameter 'average_over' must be positive, got {average_over}")
        # NaN until the series spans average_over: the test below skips those
        value = running_mean(t, value, average_over)
    for k in range(len(t)):
        window = (t >= t[k]) & (t <= t[k] + period + 1e-9 * period)
        if t[-1] < t[k] + period * (1 - 1e-9):
            break
        v = value[window]
        if np.all(np.isfinite(v)) and np.max(np.abs(v - value[k])) < tol:
            return float(t[k])
    return math.nan


@dataclass(frozen=True)
class ExponentialFit:
    """Result of :func:`fit_relaxation`."""

    fitted: bool
    tau: float
    y0: float
    y_inf: float
    r2: float
    reason: str = ""

    def model(self, t: np.ndarray) -> np.ndarray:
        return self.y0 + (self.y_inf - self.y0) * (1 - np.exp(-np.asarray(t) / self.tau))


def _linear_fit(t: np.ndarray, y: np.ndarray, tau: float) -> tuple[float, float, float]:
    """(y0, y_inf, residual sum of squares) for a fixed tau."""
    e = np.exp(-t / tau)
    A = np.column_stack([e, 1 - e])
    coef, *_ = np.linalg.lstsq(A, y, rcond=None)
    r = y - A @ coef
    return float(coef[0]), float(coef[1]), float(r @ r)


def fit_relaxation(t: np.ndarray, y: np.ndarray, min_r2: float = 0.9,
                   n_grid: int = 200, smooth_over: float | None = None) -> ExponentialFit:
    """Fit ``y0 + (y_inf - y0)(1 - exp(-t/tau))`` to a series (t from its first point).

    With ``smooth_over`` (in the units of ``t``) the fit is to the series'
    :func:`centred_mean` over that span, from the first complete window.
    """
    t, y = np.asarray(t, dtype=float), np.asarray(y, dtype=float)
    if smooth_over is not None:
        y = centred_mean(t, y, smooth_over)
    ok = np.isfinite(t) & np.isfinite(y)
    nan = math.nan
    if np.count_nonzero(ok) < 5:
        return ExponentialFit(False, nan, nan, nan, nan, "fewer than 5 points")
    t, y = t[ok] - t[ok][0], y[ok]
    sst = float(np.sum((y - y.mean()) ** 2))
    if sst <= 1e-30 * max(1.0, float(np.max(np.abs(y))) ** 2):
        return ExponentialFit(False, nan, nan, nan, nan, "the series does not change")
    span = t[-1]
    dt = float(np.min(np.diff(t))) if len(t) > 1 else span
    lo, hi = max(dt / 10, span * 1e-4), span * 10
    grid = np.geomspace(lo, hi, n_grid)
    sse = np.array([_linear_fit(t, y, tau)[2] for tau in grid])
    k = int(np.argmin(sse))
    if k in (0, len(grid) - 1):
        return ExponentialFit(False, nan, nan, nan, nan,
                              "no exponential relaxation within the record"
                              f" (best tau at the {'short' if k == 0 else 'long'} end of the range)")
    a, b = math.log(grid[k - 1]), math.log(grid[k + 1])
    g = (math.sqrt(5) - 1) / 2
    for _ in range(60):
        c, d = b - g * (b - a), a + g * (b - a)
        if _linear_fit(t, y, math.exp(c))[2] < _linear_fit(t, y, math.exp(d))[2]:
            b = d
        else:
            a = c
    tau = math.exp(0.5 * (a + b))
    y0, y_inf, rss = _linear_fit(t, y, tau)
    r2 = 1 - rss / sst
    if r2 < min_r2:
        return ExponentialFit(False, tau, y0, y_inf, r2, f"R^2 = {r2:.2f} below {min_r2}")
    return ExponentialFit(True, tau, y0, y_inf, r2)
