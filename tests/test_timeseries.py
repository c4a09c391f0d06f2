"""Steady-state detection and the segregation time-scale fit."""

from __future__ import annotations

import csv
import json
import math

import numpy as np
import pytest

from postprocess.timeseries import (centred_mean, fit_relaxation, running_mean,
                                   steady_state_time)


def test_fit_recovers_tau_from_a_noisy_exponential():
    rng = np.random.default_rng(7)
    errors = []
    for seed in range(10):
        rng = np.random.default_rng(seed)
        t = np.linspace(0, 120, 121)
        y = 0.02 + (0.08 - 0.02) * (1 - np.exp(-t / 25.0)) + rng.normal(0, 0.001, t.size)
        fit = fit_relaxation(t, y)
        assert fit.fitted, fit.reason
        errors.append(abs(fit.tau - 25.0) / 25.0)
        assert fit.y_inf == pytest.approx(0.08, abs=0.002)
        assert fit.r2 > 0.98
    assert max(errors) < 0.05


def test_no_exponential_is_said_not_printed():
    t = np.linspace(0, 60, 61)
    rng = np.random.default_rng(0)
    noise = fit_relaxation(t, rng.normal(0, 1, t.size))
    assert not noise.fitted and noise.reason
    flat = fit_relaxation(t, np.full(t.size, 0.3))
    assert not flat.fitted and "does not change" in flat.reason
    line = fit_relaxation(t, 0.01 * t)           # still rising linearly at the end
    assert not line.fitted


def test_steady_state_time_of_a_settling_index():
    period = 30.0
    t = np.arange(0, 301, 1.0)
    value = 0.5 + 0.4 * np.exp(-t / 20.0)
    ts = steady_state_time(t, value, period, tol=0.01)
    # |I(t + T) - I(t)| = 0.4 e^{-t/20} (1 - e^{-1.5}) < 0.01 from t = 20 ln(0.4 (1 - e^-1.5) / 0.01)
    expected = 20 * math.log(0.4 * (1 - math.exp(-1.5)) / 0.01)
    assert ts == pytest.approx(expected, abs=1.0)


def test_steady_state_is_nan_when_never_settled_or_too_short():
    t = np.arange(0, 100, 1.0)
    assert math.isnan(steady_state_time(t, np.sin(t), 30.0))
    assert math.isnan(steady_state_time(t[:10], np.ones(10), 30.0))


def test_an_avalanching_index_is_steady_in_its_revolution_mean():
    """Snapshot noise of +-0.02 hides a settled mean from the raw criterion."""
    period = 30.0
    t = np.arange(0, 301, 1.0)
    rng = np.random.default_rng(3)
    value = 0.94 + 0.06 * np.exp(-t / 5.0) + rng.uniform(-0.02, 0.02, t.size)
    assert math.isnan(steady_state_time(t, value, period, tol=0.01))
    ts = steady_state_time(t, value, period, tol=0.01, average_over=period)
    # the first full revolution's mean still carries the start (0.06 * 5/30
    # = 0.01 above the rest): steady from the end of about the second one
    assert period <= ts <= 2.5 * period
    # too short for a mean and a revolution after it
    assert math.isnan(steady_state_time(t[:50], value[:50], period, average_over=period))
    # a drift the mean follows is never steady
    drift = 0.9 - 0.001 * t + rng.uniform(-0.02, 0.02, t.size)
    assert math.isnan(steady_state_time(t, drift, period, tol=0.01, average_over=period))


def test_running_mean_is_the_trailing_window_s():
    t = np.arange(0, 10, 1.0)
    m = running_mean(t, t, 3.0)
    assert np.isnan(m[:3]).all()
    assert m[3:] == pytest.approx(t[3:] - 1.0)     # mean of t-2, t-1, t


def test_window_means_leave_out_the_time_a_stopped_run_wrote_off_its_write_grid(tmp_path):
    """A stop at 7.355556 s and a resume: that time is not one of the regular writes."""
    from postprocess.io import on_write_grid
    from postprocess.mixing import INDEX_COLUMNS, window_means

    times = [6.75, 7.0, 7.25, 7.355556, 7.5, 10.0]
    assert on_write_grid(times, 0.25) == [6.75, 7.0, 7.25, 7.5, 10.0]
    assert on_write_grid(times, None) == times
    assert on_write_grid([1e-3 * k for k in range(1, 2001)], 1e-3) == \
        [1e-3 * k for k in range(1, 2001)]           # no rounding loss on a long grid
    table = tmp_path / "indices.csv"
    with open(table, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=["time", *INDEX_COLUMNS])
        w.writeheader()
        for t in times:
            w.writerow({"time": t, **{k: (0.0 if t == 7.355556 else 1.0) for k in INDEX_COLUMNS}})
    assert window_means(table, 7.0, 0.25)["lacey"] == 1.0
    assert window_means(table, 7.0)["lacey"] == pytest.approx(4 / 5)   # every written time
    # a case folder's own write interval (its scene.json) unless told
    case = tmp_path / "case"
    (case / "postProcessing").mkdir(parents=True)
    table.replace(case / "postProcessing" / "indices.csv")
    (case / "scene.json").write_text(json.dumps({"write_interval": 0.25}))
    assert window_means(case, 7.0)["lacey"] == 1.0
    assert window_means(case, 7.0, 0)["lacey"] == pytest.approx(4 / 5)


def test_centred_mean_is_the_window_about_each_time_and_nan_near_the_ends():
    t = np.arange(10.0)
    m = centred_mean(t, t ** 2, 2.0)
    assert np.all(np.isnan(m[[0, 9]]))
    assert m[1] == pytest.approx((0 + 1 + 4) / 3) and m[5] == pytest.approx((16 + 25 + 36) / 3)
    with pytest.raises(ValueError, match="span"):
        centred_mean(t, t, 0.0)


def test_a_relaxation_under_write_to_write_scatter_is_fitted_on_its_centred_mean():
    # a drum's index: a rise over 0.3 rev, then scatter of an eighth of the rise
    rng = np.random.default_rng(1)
    t = np.arange(0, 5, 1 / 30)
    y = 0.1 * (1 - np.exp(-t / 0.3)) + rng.normal(0, 0.012, t.size)
    raw = fit_relaxation(t, y)
    smooth = fit_relaxation(t, y, smooth_over=0.2)
    assert not raw.fitted and raw.r2 < 0.9
    assert smooth.fitted and smooth.r2 > raw.r2
    assert smooth.tau == pytest.approx(0.3, rel=0.1)
    assert smooth.y_inf == pytest.approx(0.1, abs=0.01)


def test_a_series_shorter_than_the_smoothing_span_is_declined_not_an_error():
    t = np.linspace(0, 0.05, 6)
    fit = fit_relaxation(t, t, smooth_over=0.1)
    assert not fit.fitted and "fewer than 5" in fit.reason
