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
    with pytest.raises(SystemExit) as err:
        main([str(case), "--start", "1", "--end", "2", "--alpha", "1", "-o", str(out)])
    assert err.value.code == 2 and "'--alpha'" in capsys.readouterr().err
    with pytest.raises(SystemExit) as err:
        main([str(case), "--start", "1", "--end", "2", "--workdir", str(tmp_path / "w"),
              "-o", str(out)])
    assert err.value.code == 2 and "'--start'" in capsys.readouterr().err
    assert not out.exists() and not (tmp_path / "w").exists()


@requires_openfoam
@pytest.mark.openfoam
def test_a_write_is_hot_where_a_solid_present_there_is_hot_and_within_the_stretch(tmp_path):
    import shutil

    import numpy as np
    from foamlib import FoamFieldFile

    from conftest import box_case
    from theta_bursts import bursts

    case = box_case(tmp_path, "box", nx=2, ny=2, length=0.01, height=0.01,
                    write_format="ascii")
    # four cells; per time: (alpha, Theta) of the small and the large grains
    small_present = ([0.3, 0.3, 0.3, 0.3], [0.01, 2.0, 0.01, 0.01])
    small_absent = ([0.005, 0.3, 0.3, 0.3], [5.0, 0.01, 0.01, 0.01])
    cold = ([0.3] * 4, [0.01] * 4)
    writes = {1: (small_present, cold), 2: (small_absent, cold), 3: (cold, cold),
              4: (small_present, cold), 5: ((small_present[0], [50.0] * 4), cold)}
    for t, phases in writes.items():
        shutil.copytree(case / "0", case / str(t))
        for name, (alpha, theta) in zip(("small", "large"), phases):
            for field, values in ((f"alpha.{name}", alpha), (f"Theta.{name}", theta)):
                with FoamFieldFile(case / str(t) / field) as f:
                    f.internal_field = np.array(values, dtype=float)
    got = bursts(case, start=0.0, end=4.0, threshold=0.5, alpha=0.01)
    # time 2's hot cell holds almost no small grains; time 5 is past the end
    assert (got["writes"], got["burst_writes"], got["bursts"]) == (4, 2, 2)
    assert got["first_burst_s"] == 1.0 and got["theta_peak"] == pytest.approx(2.0)
    assert got["theta_peak_s"] == 1.0 and got["hot_cells_max"] == 1
    assert got["hot_cells_fraction"] == pytest.approx(0.25)
    assert got["theta_peak_solids"] == pytest.approx(0.6)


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
    # ... but above a threshold below its coldest Theta, every write is hot
    (scratch,) = work.iterdir()
    log = next(scratch.glob("log.*"))
    size = log.stat().st_size
    assert main(args + ["--threshold", "1e-30"]) == 0
    assert log.stat().st_size == size          # finished: read again, not rerun
    (row,) = list(csv.DictReader(open(out)))
    assert int(row["burst_writes"]) == 2 and float(row["first_burst_s"]) == pytest.approx(0.015)
    assert int(row["bursts"]) == 1 and row["status"] == "finished"
    assert int(row["hot_cells_max"]) > 0 and 0 < float(row["hot_cells_fraction"]) <= 1
    # a scratch case made from another start is not taken for this one
    with pytest.raises(SystemExit):
        main([str(case), "--start", "0", "--end", "0.02", "--workdir", str(work),
              "-o", str(out)])


def test_the_markdown_table_is_that_of_the_csv(tmp_path, capsys):
    from theta_bursts import main

    out = tmp_path / "t.csv"
    out.write_text("case,n_outer_correctors,n_alpha_subcycles,status,start_s,end_s,writes,"
                   "burst_writes,bursts,first_burst_s,theta_peak,theta_peak_s,"
                   "theta_peak_solids,hot_cells_max,hot_cells_fraction,hot_solids_max\n"
                   "a,2,2,finished,40.0,60.0,400,9,2,46.7,10.89,49.8,0.0153,40,0.0293,0.0391\n"
                   "b,3,2,finished,40.0,60.0,400,0,0,nan,0.01733,49.2,0.61,0,0.0,0.0\n")
    assert main(["--markdown", "-o", str(out)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[2] == ("| `a` | 2 | 2 | 40-60 | finished | 400 | 9 | 2 | 46.7 | 10.9 | 49.8"
                        " | 0.015 | 40 (3 %) | 0.039 |")
    assert lines[3] == ("| `b` | 3 | 2 | 40-60 | finished | 400 | 0 | 0 | - | 0.0173 | 49.2"
                        " | 0.610 | 0 (0 %) | - |")
    with pytest.raises(SystemExit) as err:
        main(["--markdown", "-o", str(tmp_path / "none.csv")])
    assert err.value.code == 2
