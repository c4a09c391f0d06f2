"""The study runner (scripts/run_study.py): scenes N at a time, a clean stop, resume, summaries."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import pytest

from conftest import ROOT, requires_openfoam, stop_once_stepping

pytestmark = [requires_openfoam, pytest.mark.openfoam]

#: two scenes on the 700-cell mesh, a 0.5 s cap
TINY = ["--set", "cells=700", "--set", "end_time=0.5", "--set", "write_interval=0.1"]


def _study(tmp_path, *extra: str) -> subprocess.Popen:
    cmd = [sys.executable, str(ROOT / "scripts" / "run_study.py"), "size", "density",
           "--jobs", "1", "--cases-dir", str(tmp_path / "cases"), "--results",
           str(tmp_path / "results"), *TINY, *extra]
    return subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True)


def _status(case) -> dict:
    return json.loads((case / "postProcessing" / "run_status.json").read_text())


def test_a_stopped_study_resumes_and_summarises_every_scene(tmp_path):
    cases = tmp_path / "cases"
    proc = _study(tmp_path)
    log = cases / "size" / "log.reactingMultiphaseEulerFoam"
    stdout, stderr = stop_once_stepping(proc, log)
    assert proc.returncode == 1, stdout + stderr
    assert "size: stopped or failed" in stdout and "density: not started" in stdout
    assert _status(cases / "size")["status"] == "interrupted"
    # the second scene was generated, not started
    assert (cases / "density" / "scene.json").exists()
    assert not (cases / "density" / "postProcessing" / "run_status.json").exists()

    proc = _study(tmp_path)
    stdout, stderr = proc.communicate(timeout=900)
    assert proc.returncode == 0, stdout + stderr
    for scene in ("size", "density"):
        status = _status(cases / scene)
        assert status["stopped_because"] == "cap" and status["sim_time"] == pytest.approx(0.5)
        summary = json.loads((tmp_path / "results" / scene / "summary.json").read_text())
        assert summary["cells"] < 1000 and summary["simulated_time_s"] == pytest.approx(0.5)
        assert (tmp_path / "results" / scene / "map_last.png").stat().st_size > 0
    rows = {r["scene"]: r for r in csv.DictReader(open(tmp_path / "results" / "study"
                                                       / "study_vs_ours.csv"))}
    assert rows["size"]["run"] == rows["density"]["run"] == "cap"
    assert rows["fill10"]["run"] == "not run"
    assert "| size |" in stdout and "| density |" in stdout

    # a third call runs nothing
    proc = _study(tmp_path)
    stdout, _ = proc.communicate(timeout=300)
    assert proc.returncode == 0
    assert "size: finished before, not run again" in stdout and "running" not in stdout
