"""scripts/theta_bursts.py: a stretch of a run rerun densely written, its bursts of Theta counted."""

from __future__ import annotations

import csv
import json
import subprocess

import pytest

from conftest import requires_openfoam


def test_bad_input_is_refused_by_parameter(tmp_path, capsys):
    from theta_bursts import main

    case = tmp_path / "case"
    case.mkdir()
    out = tmp_path / "out.csv"
    with pytest.raises(SystemExit) as err:
        main([str(case), "--start", "1", "--end", "2", "-o", str(out)])
    assert err.value.code == 2 and "parameter 'CASE'" in capsys.readouterr().err
    (case / "scene.json").write_text(json.dumps({"solver": "none"}))
    with pytest.raises(SystemExit) as err:
        main([str(case), "--start", "2", "--end", "1", "-o", str(out)])
    assert err.value.code == 2 and "'--end'" in capsys.readouterr().err
    with pytest.raises(SystemExit) as err:
        main([str(case), "--start", "0", "--end", "1", "--threshold", "0", "-o", str(out)])
    assert err.value.code == 2 and "'--threshold'" in capsys.readouterr().err
    with pytest.raises(SystemExit, match="'--start'.*no written time 1"):
        main([str(case), "--start", "1", "--end", "2", "--workdir", str(tmp_path / "w"),
              "-o", str(out)])
    assert not out.exists()


@requires_openfoam
@pytest.mark.openfoam
@pytest.mark.slow
def test_a_stretch_is_rerun_beside_the_run_and_its_hot_writes_counted(tmp_path):
    from cases.generate import generate
    from cases.scene import load_scene
    from theta_bursts import main

    case = generate(load_scene("size", cells=700, end_time=0.02, write_interval=0.01,
                               stop_when_steady=False), tmp_path / "case")
    subprocess.run(["./Allrun"], cwd=case, check=True, capture_output=True)
    before = sorted(p.name for p in case.iterdir())
    work, out = tmp_path / "work", tmp_path / "bursts.csv"
    args = [str(case), "--start", "0.01", "--end", "0.02", "--write-interval", "0.005",
            "--workdir", str(work), "-o", str(out)]
    # a bed at rest is cold: no cell of it above 0.5 m2/s2 ...
    assert main(args) == 0
    assert sorted(p.name for p in case.iterdir()) == before
    (row,) = list(csv.DictReader(open(out)))
    assert int(row["writes"]) == 2 and int(row["burst_writes"]) == 0
    assert row["first_burst_s"] == "nan" and int(row["n_outer_correctors"]) == 3
    assert 0 < float(row["theta_peak"]) < 0.5
    # ... but every one of its cells is above a threshold below its coldest
    (scratch,) = work.iterdir()
    log = next(scratch.glob("log.*"))
    size = log.stat().st_size
    assert main(args + ["--threshold", "1e-30"]) == 0
    assert log.stat().st_size == size          # finished: read again, not rerun
    (row,) = list(csv.DictReader(open(out)))
    assert int(row["burst_writes"]) == 2 and float(row["first_burst_s"]) == pytest.approx(0.015)
    assert int(row["hot_cells_max"]) > 0 and 0 < float(row["hot_cells_fraction"]) <= 1


def test_the_markdown_table_is_that_of_the_csv(tmp_path, capsys):
    from theta_bursts import main

    out = tmp_path / "t.csv"
    out.write_text("case,n_outer_correctors,max_co,start_s,end_s,writes,burst_writes,"
                   "first_burst_s,theta_peak,theta_peak_s,hot_cells_max,hot_cells_fraction\n"
                   "a,2,1.0,40.0,60.0,400,9,46.7,10.89,49.8,332,0.2434\n"
                   "b,3,1.0,40.0,60.0,400,0,nan,0.01733,49.2,0,0.0\n")
    assert main(["--markdown", "-o", str(out)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[2] == "| `a` | 2 | 1 | 40-60 | 400 | 9 | 46.7 | 10.9 | 49.8 | 332 (24 %) |"
    assert lines[3] == "| `b` | 3 | 1 | 40-60 | 400 | 0 | - | 0.0173 | 49.2 | 0 (0 %) |"
    with pytest.raises(SystemExit) as err:
        main(["--markdown", "-o", str(tmp_path / "none.csv")])
    assert err.value.code == 2
