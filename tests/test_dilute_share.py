"""scripts/dilute_share.py: each solid's share in the dilute cells, by hand and on an archived run."""

from __future__ import annotations

import csv
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "scripts"))

import dilute_share as ds  # noqa: E402


def test_the_share_counts_the_cells_below_the_threshold_by_volume():
    volumes = np.array([1.0, 2.0, 1.0])
    alphas = {"small": np.array([0.3, 0.05, 0.0]), "large": np.array([0.25, 0.05, 0.1])}
    # cell 0 is dense (0.55), cells 1 and 2 dilute (0.1)
    share = ds.dilute_share(alphas, volumes, 0.2)
    assert share["small"] == pytest.approx(0.1 / 0.4, rel=1e-14)
    assert share["large"] == pytest.approx(0.2 / 0.45, rel=1e-14)
    with pytest.raises(ValueError, match="threshold"):
        ds.dilute_share(alphas, volumes, 1.5)


def test_an_archived_run_is_restored_and_measured(tmp_path):
    """The density scene at c_d 0.21 (its archive): every share in [0, 1], growing with the threshold."""
    out = tmp_path / "dilute.csv"
    name = "density scene, mixture theory, c_d 0.21"
    assert ds.main([name, "--threshold", "0.3", "0.05", "--study-workdir", str(tmp_path / "none"),
                    "--workdir", str(tmp_path / "work"), "-o", str(out)]) == 0
    row = next(csv.DictReader(open(out)))
    assert row["variant"] == name and int(row["n_times"]) > 10
    for phase in ("fines", "large"):
        low, high = float(row[f"{phase}_below_0.05"]), float(row[f"{phase}_below_0.3"])
        assert 0 <= low <= high < 1
    with pytest.raises(SystemExit):
        ds.main([name, "--threshold", "0", "-o", str(out)])
