"""Reading a run's inner history: phase-fraction bounds from the solver log
(postprocess.logscan) and the solver's monitors (postprocess.monitors)."""

from __future__ import annotations

import gzip
import math

import numpy as np
import pytest

from postprocess.cli import main as drum_post
from postprocess.logscan import case_bounds, case_residuals, parse_bounds, step_bounds
from postprocess.monitors import (monitored_maxima, read_monitor, solids_volume_drift,
                                  solids_volume_jumps)

#: three time steps of reactingMultiphaseEulerFoam's log: in the second, the
#: second of two alpha solutions takes alpha.large to -0.18 and the air above 1
N_PHASE_LOG = """\
Time = 0.1

large fraction, min, max = 0.0258 0 0.28
air fraction, min, max = 0.948 0.45 1
Time = 0.2

large fraction, min, max = 0.0258 0 0.28
air fraction, min, max = 0.948 0.45 1
large fraction, min, max = 0.0258 -0.18 0.29
air fraction, min, max = 0.948 0.45 1.16
ExecutionTime = 47.91 s

Courant Number mean: 0.25 max: 6.72
deltaT = 0.00074
Time = 0.3

large fraction, min, max = 0.0261 0 0.30
air fraction, min, max = 0.948 0.45 nan
"""


def test_bound_lines_of_both_solvers():
    assert parse_bounds("small fraction, min, max = 0.02 1e-31 0.27") == ("alpha.small", 1e-31, 0.27)
    assert parse_bounds("Min(alpha.particles) = -0.002  Max(alpha.particles) = 0.62") == (
        "alpha.particles", -0.002, 0.62)
    name, lo, hi = parse_bounds("air fraction, min, max = 0.9 nan nan")
    assert name == "alpha.air" and math.isnan(lo) and math.isnan(hi)
    assert parse_bounds("MULES: Solving for alpha.large") is None


def test_each_step_keeps_its_worst_solution():
    steps = list(step_bounds(N_PHASE_LOG.splitlines(keepends=True)))
    by = {(s.time, s.field): (s.min, s.max) for s in steps}
    assert by[(0.2, "alpha.large")] == (-0.18, 0.29)
    assert by[(0.2, "alpha.air")] == (0.45, 1.16)
    assert by[(0.1, "alpha.large")] == (0.0, 0.28)
    assert all(math.isnan(v) for v in by[(0.3, "alpha.air")])
    # the Courant number printed at the end of a step belongs to it
    assert {s.time: s.courant for s in steps}[0.2] == 6.72
    assert math.isnan({s.time: s.courant for s in steps}[0.1])


def test_a_case_log_with_a_gzipped_piece(tmp_path, capsys):
    # drum-case run gzips a long log to log.<solver>.1.gz and goes on in a new one
    first, second = N_PHASE_LOG.split("Time = 0.3\n")
    with gzip.open(tmp_path / "log.reactingMultiphaseEulerFoam.1.gz", "wt") as fh:
        fh.write(first)
    (tmp_path / "log.reactingMultiphaseEulerFoam").write_text("Time = 0.3\n" + second)
    summaries, out = case_bounds(tmp_path)
    large = summaries["alpha.large"]
    assert (large.steps, large.steps_out, large.first_out_time) == (3, 1, 0.2)
    assert large.worst_min == -0.18 and large.worst_max == pytest.approx(0.30)
    assert summaries["alpha.air"].steps_out == 2  # 1.16 at 0.2 s, NaN at 0.3 s
    assert {(r.time, r.field) for r in out} == {(0.2, "alpha.large"), (0.2, "alpha.air"),
                                                (0.3, "alpha.air")}
    assert drum_post(["bounds", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert "alpha.large" in text and "1 of 3 steps" in text and "first at t = 0.2 s" in text
    assert (tmp_path / "postProcessing" / "fraction_bounds.csv").read_text().startswith(
        "time,field,min,max,courant")


def test_a_case_without_a_log_is_a_clear_error(tmp_path, capsys):
    assert drum_post(["bounds", str(tmp_path)]) == 2
    assert "no solver log" in capsys.readouterr().err


def _monitor(case, name, start, header, rows):
    d = case / "postProcessing" / name / start
    d.mkdir(parents=True, exist_ok=True)
    text = "# Region        : all region0\n# Time          \t" + "\t".join(header) + "\n"
    text += "".join("\t".join(f"{v:.9g}" for v in row) + "\n" for row in rows)
    (d / "volFieldValue.dat").write_text(text)


def test_monitors_join_resumes_and_measure_drift(tmp_path):
    cols = ["volIntegrate(alpha.small)", "volIntegrate(alpha.large)"]
    _monitor(tmp_path, "solidsVolume", "0", cols,
             [(0.1, 1.0, 2.0), (0.2, 1.0, 2.0), (0.3, 1.0, 2.2), (0.4, 1.0, 2.0)])
    # resumed from the time written at 0.25 s: its rows replace 0.3 and 0.4
    _monitor(tmp_path, "solidsVolume", "0.25", cols, [(0.3, 1.0, 2.0), (0.4, 1.0, 2.02)])
    mon = read_monitor(tmp_path, "solidsVolume")
    assert list(mon.time) == [0.1, 0.2, 0.3, 0.4]
    drift = solids_volume_drift(tmp_path)
    assert drift["alpha.small"] == 0.0
    assert drift["alpha.large"] == pytest.approx(0.01)
    # the one jump, between the monitored times that bracket it
    (jump,) = solids_volume_jumps(tmp_path)
    assert (jump.field, jump.t_from, jump.t_to) == ("alpha.large", 0.3, 0.4)
    assert jump.change == pytest.approx(0.01)
    _monitor(tmp_path, "solidsMax", "0", ["max(alpha.small)", "max(Theta.small)"],
             [(0.1, 0.3, 1e-3), (0.2, 0.31, 100.0)])
    assert monitored_maxima(tmp_path) == {"alpha.small": 0.31, "Theta.small": 100.0}


def test_a_missing_monitor_says_which(tmp_path):
    with pytest.raises(FileNotFoundError, match="solidsVolume"):
        read_monitor(tmp_path, "solidsVolume")


def test_a_line_cut_by_a_killed_solver_is_skipped(tmp_path):
    _monitor(tmp_path, "solidsVolume", "0", ["volIntegrate(alpha.small)"], [(0.1, 1.0), (0.2, 1.0)])
    path = tmp_path / "postProcessing" / "solidsVolume" / "0" / "volFieldValue.dat"
    path.write_text(path.read_text() + "0.3\t")  # the solver died writing this row
    assert np.array_equal(read_monitor(tmp_path, "solidsVolume").time, [0.1, 0.2])


def _pimple_step(time: float, residuals: list[float], iterations: list[int]) -> str:
    """A step of reactingMultiphaseEulerFoam's log: a p_rgh and a Theta solve per outer corrector."""
    lines = [f"Time = {time:g}", ""]
    for k, (r, n) in enumerate(zip(residuals, iterations), start=1):
        lines += [f"PIMPLE: iteration {k}",
                  f"GAMG:  Solving for p_rgh, Initial residual = {r}, Final residual = 9e-08,"
                  f" No Iterations {n}",
                  # a second pressure corrector's solve: the latest, which pimpleControl checks
                  f"GAMG:  Solving for p_rgh, Initial residual = {r / 10}, Final residual = 9e-08,"
                  " No Iterations 3",
                  "DILUPBiCGStab:  Solving for Theta.small, Initial residual = 0.5,"
                  " Final residual = 5e-08, No Iterations 5"]
    return "\n".join(lines) + "\nExecutionTime = 1 s\n"


def test_outer_residuals_by_corrector_from_a_rotated_log(tmp_path, capsys):
    """scripts/outer_residuals.py: each corrector's first p_rgh solve, from every log piece."""
    import outer_residuals

    with gzip.open(tmp_path / "log.reactingMultiphaseEulerFoam.1.gz", "wt") as fh:
        fh.write(_pimple_step(1.0, [0.2, 0.4, 0.1], [30, 20, 10]))
        fh.write(_pimple_step(1.01, [0.04, 0.08, 0.02], [32, 22, 12]))
    (tmp_path / "log.reactingMultiphaseEulerFoam").write_text(
        _pimple_step(1.02, [0.06, 0.12, 0.03], [34, 24, 14])
        + _pimple_step(1.03, [0.5, 1.0], [36, 26]))   # ran 2: left out of the spread
    steps = case_residuals(tmp_path)
    assert [s.time for s in steps] == [1.0, 1.01, 1.02, 1.03]
    rows = outer_residuals.corrector_rows(steps[3:])
    assert [r["corrector"] for r in rows] == [1, 2] and rows[0]["steps"] == 1
    rows = outer_residuals.corrector_rows(steps)
    assert [r["corrector"] for r in rows] == [1, 2, 3] and rows[0]["steps"] == 3
    assert rows[0]["initial_median"] == pytest.approx(0.006)   # the corrector's last solve
    assert rows[1]["median_ratio_to_first"] == pytest.approx(2.0)
    assert rows[2]["median_iterations"] == 12 + 3               # both pressure correctors'
    assert outer_residuals.shorter_share(steps, 0.01) == pytest.approx(0.5)
    assert outer_residuals.shorter_share(steps[1:], 0.01) == pytest.approx(2 / 3)
    with pytest.raises(SystemExit, match="no step solves p_rgh"):
        outer_residuals.main([str(tmp_path), "--from", "5"])
