"""Case comparison: norms, same-mesh and raster differences, montage."""

from __future__ import annotations

import shutil

import numpy as np
import pytest
from foamlib import FoamFieldFile

from postprocess.cli import main as drum_post
from postprocess.compare import compare, norms
from postprocess.io import DrumCase

from conftest import requires_openfoam


def test_norms_of_known_fields():
    a = np.array([0.0, 0.5, 0.5, 0.0])
    b = np.array([0.0, 0.0, 0.5, 0.5])
    w = np.array([1.0, 1.0, 1.0, 1.0])
    assert norms(a, b, w) == pytest.approx((0.25, np.sqrt(0.125)))
    assert norms(a, a, w) == (0.0, 0.0)
    # weights: the second cell counts three times
    assert norms(a, b, np.array([1.0, 3.0, 1.0, 1.0]))[0] == pytest.approx((1.5 + 0.5) / 6)


def _with_field(src, dst, values, time="1"):
    shutil.copytree(src, dst, ignore=shutil.ignore_patterns("log.*", "postProcessing", "0.[0-9]*"))
    (dst / time).mkdir()
    shutil.copy(src / "0" / "alpha.particles", dst / time / "alpha.particles")
    f = FoamFieldFile(dst / time / "alpha.particles")
    with f:
        f.internal_field = values
    return DrumCase(dst)


@requires_openfoam
@pytest.mark.openfoam
def test_a_case_against_itself_and_a_known_difference(coarse_case, tmp_path):
    c = DrumCase(coarse_case)
    base = c.field("alpha.particles", 0.0)
    a = _with_field(coarse_case, tmp_path / "a", base)
    b = _with_field(coarse_case, tmp_path / "b", np.where(base > 0, base - 0.1, 0.0))
    [same] = compare(a, a, 1.0, 1.0)
    assert same.on == "cells" and same.l1 == 0.0 and same.l2 == 0.0
    [d] = compare(a, b, 1.0, 1.0)
    # the bed (alpha 0.55) lost 0.1 everywhere: L1 = 0.1 x bed area / drum area
    bed = (base > 0)
    share = c.mesh.areas[bed].sum() / c.mesh.areas.sum()
    assert d.l1 == pytest.approx(0.1 * share, rel=1e-9)
    assert d.l2 == pytest.approx(0.1 * np.sqrt(share), rel=1e-9)


@requires_openfoam
@pytest.mark.openfoam
def test_cases_on_different_meshes_go_through_a_raster(coarse_case, tmp_path):
    import subprocess

    from cases.generate import generate
    from cases.scene import load_scene

    fine = generate(load_scene("monodisperse", cells=5500), tmp_path / "fine")
    subprocess.run(["./Allrun", "-mesh"], cwd=fine, check=True, capture_output=True)
    [d] = compare(DrumCase(coarse_case), DrumCase(fine), 0.0, 0.0)
    assert d.on.startswith("raster")
    # the same initial bed on two meshes: they differ only along its stepped surface
    assert 0 < d.l1 < 0.02


@requires_openfoam
@pytest.mark.openfoam
def test_compare_and_montage_cli(coarse_case, tmp_path, capsys):
    base = DrumCase(coarse_case).field("alpha.particles", 0.0)
    a = _with_field(coarse_case, tmp_path / "a", base)
    assert drum_post(["compare", str(a.path), str(a.path), "--map", str(tmp_path / "d.png")]) == 0
    assert "L1 = 0" in capsys.readouterr().out
    assert (tmp_path / "d.png").stat().st_size > 0
    assert drum_post(["montage", str(coarse_case), str(a.path), "-o", str(tmp_path / "m.png")]) == 0
    assert (tmp_path / "m.png").stat().st_size > 0


@requires_openfoam
@pytest.mark.openfoam
def test_a_case_keeps_the_fields_it_is_told_to_and_finds_a_rounded_time(coarse_case, tmp_path):
    """``keep``: read once and shared read-only; a time rounded by a table still names its folder."""
    base = DrumCase(coarse_case).field("alpha.particles", 0.0)
    written = _with_field(coarse_case, tmp_path / "a", base, time="5.01682112").path
    c = DrumCase(written, keep=("alpha.",))
    first = c.field("alpha.particles", 5.01682112)
    # changed on disk after the first read: a kept field is not read again
    f = FoamFieldFile(written / "5.01682112" / "alpha.particles")
    with f:
        f.internal_field = np.zeros_like(base)
    assert c.field("alpha.particles", 5.01682112) is first
    assert not first.flags.writeable
    assert np.array_equal(first, base)
    # a case keeping nothing reads the file again
    assert np.all(DrumCase(written).field("alpha.particles", 5.01682112) == 0.0)
    # tables written before times kept full precision rounded them to 8 digits
    assert np.all(DrumCase(written).field("alpha.particles", 5.0168211) == 0.0)
    with pytest.raises(Exception, match="no written time 5.0169"):
        DrumCase(written).field("alpha.particles", 5.0169)


@requires_openfoam
@pytest.mark.openfoam
def test_compare_cli_takes_each_case_s_mean_over_its_last_revolutions(coarse_case, tmp_path,
                                                                      capsys):
    """--revolutions: time means (here of 0 and 1 s), not the newest times."""
    c = DrumCase(coarse_case)
    base = c.field("alpha.particles", 0.0)
    a = _with_field(coarse_case, tmp_path / "a", np.where(base > 0, base - 0.1, 0.0))
    b = _with_field(coarse_case, tmp_path / "b", base)
    assert drum_post(["compare", str(a.path), str(b.path), "--revolutions", "1"]) == 0
    out = capsys.readouterr().out
    assert "a: mean over t = 0-1 s (2 times)" in out
    l1 = float(out.split("L1 = ")[1].split()[0])
    share = c.mesh.areas[base > 0].sum() / c.mesh.areas.sum()
    assert l1 == pytest.approx(0.05 * share, rel=1e-6)      # half the newest time's 0.1
    assert drum_post(["compare", str(a.path), str(b.path), "--revolutions", "0"]) != 0
