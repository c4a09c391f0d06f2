"""``scripts/step_convergence.py`` on an archived run (no solver runs).

The archived fill10 state (``docs/results/fill10/restart.tar.xz``: t = 0 and
the state after 5 revolutions) is restored and reported by ``drum-post
report``; the table's measures are checked against the fields read here.
"""

from __future__ import annotations

import csv
import math
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))
import step_convergence  # noqa: E402

from postprocess.cli import main as drum_post  # noqa: E402
from postprocess.io import as_case  # noqa: E402

ARCHIVE = ROOT / "docs" / "results" / "fill10" / "restart.tar.xz"
pytestmark = pytest.mark.skipif(not ARCHIVE.exists(), reason=f"no archived run at {ARCHIVE}")


@pytest.fixture(scope="module")
def reported(tmp_path_factory) -> Path:
    from cases.restart import restore

    case = tmp_path_factory.mktemp("archived") / "fill10"
    restore(ARCHIVE, case)
    assert drum_post(["report", str(case)]) == 0
    return case


def test_the_row_takes_theta_spray_and_angle_from_the_case(reported, tmp_path):
    c = as_case(reported)
    last = max(c.times())
    out = tmp_path / "steps.csv"
    assert step_convergence.main([str(reported), "--early", "1", str(last + 1),
                                  "--window", "1", str(last + 1), "-o", str(out)]) == 0
    with open(out, newline="") as f:
        (row,) = list(csv.DictReader(f))
    theta = max(float(np.max(c.field(f"Theta.{p}", last))) for p in c.solid_phases)
    assert float(row["theta_max"]) == pytest.approx(theta)
    # the archive keeps no field within the first 2 s but t = 0
    assert math.isnan(float(row["theta_max_start"]))
    alpha = sum(c.field(f"alpha.{p}", last) for p in c.solid_phases)
    assert int(row["spray_cells"]) == int(np.count_nonzero((alpha > 0.05) & (alpha < 0.4)))
    with open(reported / "postProcessing" / "bed.csv", newline="") as f:
        bed = list(csv.DictReader(f))
    angles = [float(r["angle_deg"]) for r in bed if float(r["time"]) >= 1]
    # the bed table's row at 3 s, or none within 10 % of it
    near = [r for r in bed if abs(float(r["time"]) - 3) <= 0.3]
    wall = float(min(near, key=lambda r: abs(float(r["time"]) - 3))[
        f"passive_rotation_{c.solid_phases[0]}"]) if near else math.nan
    assert float(row["wall_rotation_3s"]) == pytest.approx(wall, nan_ok=True)
    assert float(row["angle_window_deg"]) == pytest.approx(np.mean(angles))
    assert 5 < float(row["angle_window_deg"]) < 45


def test_bad_windows_and_missing_cases_are_named(reported, tmp_path, capsys):
    with pytest.raises(SystemExit):
        step_convergence.main([str(reported), "--early", "12", "8"])
    assert "--early" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        step_convergence.main([str(tmp_path / "nowhere")])
    assert "no such case folder" in capsys.readouterr().err
