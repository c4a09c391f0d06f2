"""Short versions of the stability suite's hard cases (scripts/stability.py)."""

from __future__ import annotations

import math

import pytest

from conftest import requires_openfoam

from stability import HARD_CASES, run_hard_case

pytestmark = [requires_openfoam, pytest.mark.openfoam]

#: Hard cases whose solids mass drifts beyond 1e-6 even in a short run: the
#: twoPhaseEulerFoam ones, kept as the evidence for running every scene in
#: the N-phase solver (README). Their drift is measured, not asserted.
KNOWN_MASS_DRIFT = {n for n, o in HARD_CASES.items() if o.get("solver") == "twoPhaseEulerFoam"}
#: Hard cases whose algebraic granular temperature reaches the model's cap
#: (100 m2/s2) in dilute cells at once; measured, not asserted (README).
KNOWN_THETA_CAP = {n for n in HARD_CASES if "equilibrium Theta" in n}
#: Hard cases that diverge within their first steps since the alpha
#: sub-cycling patch: the algebraic granular temperature at the study's
#: fixed 1e-3 s from a bed at rest (also with one sub-cycle, which the patch
#: does not touch), and at 5e-4 s, which has both diverged and finished on
#: this machine, its mass then drifting past 1e-6 (measured, not asserted;
#: docs/stability.md). The harness must stop a divergence as
#: such and name the fraction that left its bounds. Under the gated weight
#: partition (the default since 2026-12-24) the 1e-3 s case has finished its
#: 0.15 s too, so both may diverge (tests/test_openfoam.py checks that a
#: divergence stops the run).
#: A fixed 2e-3 s step from rest under the default's partial elimination
#: diverges too (docs/stability.md); its remedy, the same step without it,
#: must finish.
MAY_DIVERGE = {"bidisperse: equilibrium Theta, fixed dt 1e-3",
               "bidisperse: equilibrium Theta, fixed dt 5e-4",
               "bidisperse: fixed dt 2e-3"}


@pytest.mark.parametrize("name", list(HARD_CASES))
@pytest.mark.slow
def test_hard_case_short_run(name, tmp_path, coarse_case):
    row = run_hard_case(name, 0.15, tmp_path, write_interval=0.05, mesh_from=coarse_case)
    if row["status"] == "diverged" and name in MAY_DIVERGE:
        assert "left [0, 1]" in row["message"], row["message"]
        return
    assert row["status"] == "finished", row["message"]
    assert row["last_time_s"] == pytest.approx(0.15)
    assert not row["nan"]
    assert row["packing_ok"], f"max solids {row['max_solids']}"
    if name not in KNOWN_THETA_CAP:
        assert row["theta_ok"], f"max Theta {row['theta_max']}"
    assert math.isfinite(row["mass_drift"])
    if name not in KNOWN_MASS_DRIFT | MAY_DIVERGE:
        assert row["mass_ok"], f"mass drift {row['mass_drift']:.2e}"


def test_a_rerun_resumes_interrupted_cases_and_skips_the_others(tmp_path, monkeypatch):
    import stability
    from postprocess.tables import write_table

    out = tmp_path / "table.csv"
    write_table(out, [{"case": "10 rpm", "status": "finished", "healthy": "True"},
                      {"case": "30 rpm", "status": "interrupted", "healthy": "False"},
                      {"case": "fill 30 %", "status": "finished", "healthy": "True"},
                      {"case": "a case no longer named", "status": "finished",
                       "healthy": "True"}])
    ran = []

    def fake_run(name, sim_time, workdir, cells=1400, common=None):
        ran.append(name)
        return {"case": name, "status": "finished", "healthy": True}

    monkeypatch.setattr(stability, "run_hard_case", fake_run)
    stability.main(["--only", "10 rpm", "30 rpm", "--workdir", str(tmp_path / "w"),
                    "-o", str(out)])
    assert ran == ["30 rpm"]
    # the rows of cases it did not run are kept, in the table's order
    from postprocess.tables import read_table

    assert [r["case"] for r in read_table(out)] == ["fill 30 %", "10 rpm", "30 rpm",
                                                    "a case no longer named"]


def test_the_readme_table_is_printed_from_the_csv(tmp_path, capsys):
    import stability
    from postprocess.tables import write_table

    out = write_table(tmp_path / "t.csv", [
        {"case": "10 rpm", "status": "finished", "sim_time_s": 12.0, "max_solids": 0.5503,
         "mass_drift": 1.62e-6, "theta_max": 0.125, "steps_out_of_bounds": 0, "healthy": False},
        {"case": "bidisperse: size ratio 10", "status": "diverged", "sim_time_s": 15.0776,
         "max_solids": 0.55, "mass_drift": 0.0563, "theta_max": 100.0,
         "steps_out_of_bounds": 5, "healthy": False}])
    assert stability.main(["--markdown", "-o", str(out)]) == 0
    lines = capsys.readouterr().out.splitlines()
    assert lines[2] == "| 10 rpm | finished | 12 | 0.550 | 1.6e-06 | 0.125 | 0 | False |"
    assert lines[3].startswith("| bidisperse: size ratio 10 | diverged at 15.08 s | 15.08 |")


def test_set_applies_a_parameter_to_every_case_and_refuses_a_bad_one(tmp_path, capsys):
    """--set: the hard cases under a variant's closures (the weight partition), a short run."""
    import json

    import stability
    from postprocess.tables import read_table

    out, work = tmp_path / "t.csv", tmp_path / "w"
    weight = 'segregation_pressure_gradient="weight"'
    assert stability.main(["--sim-time", "0.02", "--cells", "700", "--only", "bidisperse: 10 rpm",
                           "--set", weight, "--workdir", str(work), "-o", str(out)]) == 0
    row = read_table(out)[0]
    assert json.loads(row["overrides"]) == {"segregation_pressure_gradient": "weight",
                                            "scene": "size", "rpm": 10.0}
    scene = json.loads((work / "bidisperse__10_rpm" / "scene.json").read_text())
    assert scene["segregation_pressure_gradient"] == "weight"
    with pytest.raises(SystemExit):
        stability.main(["--only", "bidisperse: 10 rpm", "--set",
                        'segregation_pressure_gradient="wieght"', "-o", str(tmp_path / "u.csv")])
    assert "segregation_pressure_gradient" in capsys.readouterr().err
    assert not (tmp_path / "u.csv").exists()
