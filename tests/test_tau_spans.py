"""scripts/tau_spans.py: the swings' periods of a series (no solver run)."""

from __future__ import annotations

import numpy as np
import pytest

from tau_spans import swing_periods


def test_the_strongest_swing_of_a_noisy_sine_is_its_period():
    t = np.arange(0.0, 4.0, 1 / 30)                  # 30 writes a revolution, 4 revolutions
    rng = np.random.default_rng(1)
    y = 0.08 * (1 - np.exp(-t / 0.3)) + 0.01 * np.sin(2 * np.pi * t / 0.25)
    y += 0.002 * rng.standard_normal(t.size)
    y[40] = np.nan                                    # a time without a bed
    periods = swing_periods(t, y, after=1.0)
    assert periods[0] == pytest.approx(0.25, rel=0.05)


def test_too_short_a_series_is_refused():
    with pytest.raises(ValueError, match="fewer than 8"):
        swing_periods(np.arange(10.0), np.zeros(10), after=5.0)
