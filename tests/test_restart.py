"""Restart archives (cases/restart.py): a run packed here resumes in another checkout."""

from __future__ import annotations

import csv
import json
import subprocess
import tarfile

import pytest

from conftest import requires_openfoam

pytestmark = [requires_openfoam, pytest.mark.openfoam]


def _rows(path) -> dict[float, dict]:
    return {float(r["time"]): r for r in csv.DictReader(open(path))}


@pytest.mark.slow
def test_a_packed_run_resumes_elsewhere_with_its_earlier_rows(tmp_path):
    from cases.generate import generate
    from cases.restart import RestartError, pack, restore
    from cases.run import run_case
    from cases.scene import load_scene

    first = tmp_path / "here" / "size"
    generate(load_scene("size", cells=700, end_time=0.3, write_interval=0.1,
                        stop_when_steady=False), first)
    subprocess.run(["./Allrun"], cwd=first, check=True, capture_output=True)
    before_bed = _rows(first / "postProcessing" / "bed.csv")
    before_mix = _rows(first / "postProcessing" / "indices.csv")
    assert sorted(before_bed) == pytest.approx([0.0, 0.1, 0.2, 0.3])

    archive = pack(first, tmp_path / "results" / "restart.tar.xz")
    with tarfile.open(archive) as tar:
        names = set(tar.getnames())
    # the first and the newest time, not the ones between
    assert {"0/alpha.small", "0.3/alpha.small", "0.3/U.large", "scene.json",
            "constant/polyMesh/owner", "postProcessing/bed.csv"} <= names
    assert not any(n.startswith(("0.1", "0.2")) for n in names)
    assert archive.stat().st_size < 2e6

    elsewhere = tmp_path / "there" / "size"
    assert restore(archive, elsewhere) == pytest.approx(0.3)
    with pytest.raises(RestartError, match="already holds a run"):
        restore(archive, elsewhere)
    assert run_case(elsewhere, end_time=0.5) == 0
    subprocess.run(["./Allrun", "-norun"], cwd=elsewhere, check=True, capture_output=True)

    bed = _rows(elsewhere / "postProcessing" / "bed.csv")
    mix = _rows(elsewhere / "postProcessing" / "indices.csv")
    for rows, earlier in ((bed, before_bed), (mix, before_mix)):
        assert sorted(rows) == pytest.approx([0.0, 0.1, 0.2, 0.3, 0.4, 0.5])
        for t in (0.1, 0.2):        # no longer on disk: kept from the packed table
            assert rows[t] == earlier[t]
    # the mass drift still refers to t = 0, and the run's totals go on
    assert abs(float(bed[0.5]["mass_drift_small"])) < 1e-6
    status = json.loads((elsewhere / "postProcessing" / "run_status.json").read_text())
    assert status["sim_time"] == pytest.approx(0.5) and status["start_time"] == pytest.approx(0.3)


@pytest.mark.slow
def test_a_pack_with_thinned_times_keeps_a_window_s_maps_and_resumes(tmp_path):
    """thinned_from: the times since then go in with their solids fractions alone."""
    from cases.generate import generate
    from cases.restart import pack, restore
    from cases.run import run_case, set_aside_incomplete
    from cases.scene import load_scene
    from postprocess.io import DrumCase
    from postprocess.report import report

    first = tmp_path / "here" / "size"
    generate(load_scene("size", cells=700, end_time=0.3, write_interval=0.1,
                        stop_when_steady=False), first)
    subprocess.run(["./Allrun"], cwd=first, check=True, capture_output=True)
    layers = {round(r.time, 6): r.active_layer_mm for r in report(first, maps=False)}
    archive = pack(first, tmp_path / "restart.tar.xz", thinned_from=0.15)
    with tarfile.open(archive) as tar:
        names = set(tar.getnames())
    assert {"0.2/alpha.small", "0.2/alpha.large", "0.3/U.large"} <= names
    assert "0.2/U.large" not in names and not any(n.startswith("0.1/") for n in names)

    elsewhere = tmp_path / "there" / "size"
    assert restore(archive, elsewhere) == pytest.approx(0.3)
    assert set_aside_incomplete(elsewhere) == []      # the newest time stays the resume point
    case = DrumCase(elsewhere)
    assert case.times(complete_for=("alpha.small",)) == pytest.approx([0.0, 0.2, 0.3])
    assert not case.has_field("U.air", 0.2) and case.has_field("U.air", 0.3)
    # the thinned time keeps the bed measures taken while it was whole
    again = {round(r.time, 6): r.active_layer_mm for r in report(elsewhere, maps=False)}
    assert again[0.2] == pytest.approx(layers[0.2], abs=0.01, nan_ok=True)   # as in bed.csv
    # the reduced bench's reference: the thinned and the whole time, not the initial bed
    from bench_reduced import over, reference_times

    times = reference_times(case)
    assert times == pytest.approx([0.2, 0.3])
    assert over(times) == "mean over t = 0.2-0.3 s (2 times)"
    # the command line packs the same
    from cases.cli import main

    cli_archive = tmp_path / "cli.tar.xz"
    assert main(["pack", str(first), "-o", str(cli_archive), "--thinned-from", "0.15"]) == 0
    with tarfile.open(cli_archive) as tar:
        assert set(tar.getnames()) == names
    assert run_case(elsewhere, end_time=0.4) == 0
    assert DrumCase(elsewhere).times()[-1] == pytest.approx(0.4)


def test_pack_refuses_what_is_not_a_generated_case(tmp_path):
    from cases.restart import RestartError, pack

    with pytest.raises(RestartError, match="not a generated case"):
        pack(tmp_path, tmp_path / "restart.tar.xz")


def test_the_cli_names_what_it_refuses(tmp_path, capsys):
    from cases.cli import main

    assert main(["pack", str(tmp_path), "-o", str(tmp_path / "a.tar.xz")]) == 2
    assert "not a generated case" in capsys.readouterr().err
    assert not (tmp_path / "a.tar.xz").exists()


@pytest.mark.slow
def test_a_decomposed_case_is_reconstructed_before_packing(tmp_path):
    """The newest time of a stopped 2-rank run is in processor*/ alone: it is packed too."""
    import shutil

    from cases.generate import generate
    from cases.restart import pack
    from cases.run import run_case
    from cases.scene import load_scene

    case = tmp_path / "size"
    generate(load_scene("size", cells=700, end_time=0.2, write_interval=0.1, n_procs=2,
                        stop_when_steady=False), case)
    subprocess.run(["./Allrun", "-mesh"], cwd=case, check=True, capture_output=True)
    assert run_case(case) == 0
    shutil.rmtree(case / "0.2")     # as after a stop: not reconstructed
    with tarfile.open(pack(case, tmp_path / "restart.tar.xz")) as tar:
        names = set(tar.getnames())
    assert "0.2/alpha.small" in names and not any(n.startswith("processor") for n in names)


def _archive(path, text):
    """A small archive of a case: its scene record and one written time."""
    src = path.parent / f"src_{path.stem}"
    (src / "1").mkdir(parents=True, exist_ok=True)
    (src / "scene.json").write_text("{}")
    (src / "1" / "alpha.small").write_text(text)
    with tarfile.open(path, "w:xz") as tar:
        for member in ("scene.json", "1"):
            tar.add(src / member, arcname=member)
    return path


def test_a_restored_copy_is_restored_again_when_its_archive_changes(tmp_path):
    from cases.restart import restored_copy

    archive = _archive(tmp_path / "run.tar.xz", "two revolutions")
    copy = restored_copy(archive, tmp_path / "copy")
    assert (copy / "1" / "alpha.small").read_text() == "two revolutions"
    (copy / "measured").write_text("kept")
    assert (restored_copy(archive, copy) / "measured").exists(), "the same archive: kept"
    _archive(archive, "four revolutions")        # the run extended and packed again
    again = restored_copy(archive, copy)
    assert (again / "1" / "alpha.small").read_text() == "four revolutions"
    assert not (again / "measured").exists()


@requires_openfoam
def test_an_archive_of_another_scene_is_packed_again_at_the_same_time(tmp_path):
    """A run started over under a changed scene can stop at the time its
    archive holds: the archive is then packed again, not kept as unchanged."""
    from cases.generate import generate
    from cases.restart import carry_over
    from cases.scene import load_scene

    case = tmp_path / "c"
    generate(load_scene("size", cells=700, end_time=0.3), case)
    subprocess.run(["./Allrun", "-mesh"], cwd=case, check=True, capture_output=True)
    (case / "postProcessing").mkdir(exist_ok=True)
    (case / "postProcessing" / "run_status.json").write_text(
        json.dumps({"status": "interrupted", "sim_time": 0.0}))
    archive = tmp_path / "run.tar.xz"
    assert carry_over(case, archive, skip_unchanged=True) is not None
    assert carry_over(case, archive, skip_unchanged=True) is None     # the same run: kept
    record = json.loads((case / "scene.json").read_text())
    record["friction_angle"] += 1.0
    (case / "scene.json").write_text(json.dumps(record))
    assert carry_over(case, archive, skip_unchanged=True) is not None
    with tarfile.open(archive) as tar:
        packed = json.load(tar.extractfile("scene.json"))
    assert packed["friction_angle"] == record["friction_angle"]
