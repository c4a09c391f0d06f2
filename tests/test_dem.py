"""DEM scenes (solver = "lammps", cases/dem.py): the generator's checks and files, the
restitution closure, and short real LAMMPS runs (a binary collision; a settled bed,
stopped and resumed while the drum turns)."""

from __future__ import annotations

import json
import math
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from scipy.spatial import cKDTree

from cases.dem import (dem_steps, dump_files, generate_dem, hertz_restitution, restart_files,
                       tsuji_alpha, tsuji_input, wall_grains)
from cases.scene import SceneError, dem_grain_counts, dem_references, dem_slab_depth, load_scene
from conftest import requires_lammps, requires_openfoam, run
from postprocess.coarse_grain import read_dump

ROOT = Path(__file__).resolve().parent.parent


def test_generator_rejects_too_many_grains_naming_count_and_remedy():
    with pytest.raises(SceneError) as err:
        load_scene("scaled_size_dem", dem_max_grains=1000)
    text = str(err.value)
    n = sum(dem_grain_counts(load_scene("scaled_size_dem")))
    assert f"needs {n} grains" in text and "dem_max_grains = 1000" in text
    assert "larger grains" in text and "dem_slab_thickness" in text
    # the study's own drum: billions of grains
    with pytest.raises(SceneError, match=r"175 um|0.175 mm"):
        load_scene("scaled_size_dem", phases=[
            {"name": "small", "diameter": 175e-6, "density": 1760.0, "fraction": 0.5},
            {"name": "large", "diameter": 1e-3, "density": 1760.0, "fraction": 0.5}])


@pytest.mark.parametrize("override, key", [
    ({"dem_time_step_fraction": 0.5}, "dem_time_step_fraction"),
    ({"dem_poisson": 0.5}, "dem_poisson"),
    ({"stop_when_steady": True}, "stop_when_steady"),
    ({"dem_dump_interval": 2.0}, "dem_dump_interval"),
    ({"dem_slab_thickness": 0.5}, "dem_slab_thickness"),
])
def test_bad_dem_parameters_are_named(override, key):
    with pytest.raises(SceneError, match=key):
        load_scene("scaled_size_dem", **override)


def test_scaled_scenes_froude_and_counts():
    for name in dem_references().values():
        s = load_scene(name)
        assert s.froude == pytest.approx(5e-3, rel=0.01)
        assert s.solver == "lammps" and s.fill_definition == "volume"
    assert 1500 < sum(dem_grain_counts(load_scene("scaled_size_dem"))) < 3000


def test_generated_case_holds_a_fill_without_overlaps(tmp_path):
    scene = load_scene("scaled_size_dem")
    case = generate_dem(scene, tmp_path / "case")
    for name in ("in.drum", "data.fill", "Allrun", "Allclean", "drum.geo", "scene.json",
                 "system/controlDict", "system/changeDictionaryDict"):
        assert (case / name).is_file(), name
    text = (case / "in.drum").read_text()
    assert "@" not in text.replace("# ", "")     # every placeholder filled
    steps = dem_steps(scene)
    assert steps.ratio == pytest.approx(scene.dem_time_step_fraction)
    assert f"variable        n_end index {steps.n_end}" in text
    derived = json.loads((case / "scene.json").read_text())["derived"]["dem"]
    assert derived["grains"] == {"small": dem_grain_counts(scene)[0],
                                 "large": dem_grain_counts(scene)[1]}
    rows = np.loadtxt(case / "data.fill", skiprows=11)
    kinds, d, xyz = rows[:, 1].astype(int), rows[:, 2], rows[:, 4:7]
    assert np.bincount(kinds)[1:3].tolist() == dem_grain_counts(scene)
    assert (kinds == 3).sum() == len(wall_grains(scene))
    bed = kinds < 3
    depth = 3 * 4e-3
    # pairs across the periodic ends too: the grains and their images at +-depth
    pts, dia = xyz[bed], d[bed]
    images = np.vstack([pts, pts + [0, 0, depth], pts - [0, 0, depth]])
    tree = cKDTree(images)
    pairs = tree.query_pairs(4e-3, output_type="ndarray")
    i, j = pairs[:, 0] % len(pts), pairs[:, 1] % len(pts)
    keep = i != j
    gap = (np.linalg.norm(images[pairs[keep, 0]] - images[pairs[keep, 1]], axis=1)
           - 0.5 * (dia[i[keep]] + dia[j[keep]]))
    assert gap.min() >= 0
    assert (np.hypot(xyz[bed, 0], xyz[bed, 1]) + 0.5 * d[bed]).max() <= scene.drum_radius


@pytest.mark.slow
def test_tsuji_input_gives_the_restitution():
    """The Hertz impact with Tsuji's damping: restitution 0.928 for LAMMPS's e = 0.9, so
    the input is inverted; the inverse reproduces the target."""
    assert hertz_restitution(tsuji_alpha(0.9)) == pytest.approx(0.9284, abs=2e-4)
    for e in (0.5, 0.8, 0.9, 0.95):
        assert hertz_restitution(tsuji_alpha(tsuji_input(e))) == pytest.approx(e, abs=1e-6)
    assert tsuji_input(1.0) == 1.0


COLLISION = """units si
atom_style sphere
atom_modify map array
boundary f f f
comm_modify vel yes
region box block -0.02 0.02 -0.02 0.02 -0.02 0.02
create_box 1 box
{pair_style}
{pair_coeff}
create_atoms 1 single -{x} 0 0
create_atoms 1 single {x} 0 0
set type 1 diameter {d}
set type 1 density 2500
velocity all set 0 0 0
set atom 1 vx {v}
set atom 2 vx -{v}
neighbor {d} bin
fix 1 all nve/sphere
timestep {dt}
variable dv equal vx[2]-vx[1]
thermo_style custom step v_dv
thermo {steps}
run {steps}
"""


@requires_lammps
@pytest.mark.lammps
@pytest.mark.parametrize("speed", [0.1, 1.0])
def test_binary_collision_restitution_matches_the_scene(tmp_path, speed):
    """Two small grains head-on, with the case's own pair_coeff line and step."""
    scene = load_scene("scaled_size_dem")
    case = generate_dem(scene, tmp_path / "case")
    text = (case / "in.drum").read_text()
    pair_style = re.search(r"^pair_style .*$", text, re.M).group(0)
    pair_coeff = re.search(r"^pair_coeff\s+\* \* .*$", text, re.M).group(0)
    steps = dem_steps(scene)
    d = scene.phases[0].diameter
    n = int(20 * steps.contact_time / steps.dt)
    (tmp_path / "in.collision").write_text(COLLISION.format(
        pair_style=pair_style, pair_coeff=pair_coeff, x=0.5 * d * 1.01, d=d, v=0.5 * speed,
        dt=steps.dt, steps=n))
    out = subprocess.run(["lmp", "-in", "in.collision", "-log", "none", "-nocite"],
                         cwd=tmp_path, capture_output=True, text=True, check=True).stdout
    rows = [line.split() for line in out.splitlines()
            if re.match(r"^\s+\d+\s+[-0-9.eE+]+\s*$", line)]
    relative = float(rows[-1][1])
    assert relative / speed == pytest.approx(scene.restitution, rel=0.02)


@requires_lammps
@pytest.mark.lammps
@pytest.mark.slow
def test_settled_bed_then_rotation_stopped_and_resumed(tmp_path):
    """A thin slab of the density scene: the settled bed's packing fraction and
    surface angle; a stop (SIGTERM) while turning writes a restart, the rerun resumes
    (from the restart before it when that one is cut short); the passive bed turns
    with the wall."""
    scene = load_scene("scaled_density_dem", dem_slab_thickness=2.0, end_time=0.6,
                       write_interval=0.2, dem_dump_interval=0.05, dem_settle_time=0.4)
    case = generate_dem(scene, tmp_path / "case")
    steps = dem_steps(scene)
    cmd = [sys.executable, "-m", "cases.cli", "run", str(case)]
    env = {"PYTHONPATH": str(ROOT), "PATH": "/usr/bin:/bin"}
    proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.STDOUT, text=True)
    deadline = time.monotonic() + 120
    while not any(s > steps.n_settle for s, _ in restart_files(case)):
        assert proc.poll() is None, proc.communicate()[0]
        assert time.monotonic() < deadline
        time.sleep(0.5)
    proc.send_signal(signal.SIGTERM)
    first = proc.communicate(timeout=60)[0]
    assert proc.returncode == 1 and "INTERRUPTED" in first
    stopped_at = restart_files(case)[-1][0]
    assert steps.n_settle < stopped_at < steps.n_end
    status = json.loads((case / "postProcessing" / "run_status.json").read_text())
    assert status["status"] == "interrupted"

    # the newest restart cut short (as by a kill while writing): the rerun sets it
    # aside and resumes from the one before
    previous = restart_files(case)[-2][0]
    newest = restart_files(case)[-1][1]
    newest.write_bytes(newest.read_bytes()[:200])
    second = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    assert second.returncode == 0, second.stdout + second.stderr
    assert f"lammps from step {stopped_at}" in second.stdout
    assert "set aside" in second.stdout and f"lammps from step {previous}" in second.stdout
    assert "resumed from step" in (case / "log.lmp").read_text()
    assert restart_files(case)[-1][0] == steps.n_end
    dumps = dict(dump_files(case))
    assert set(range(0, steps.n_end + 1, steps.n_dump)) <= set(dumps)

    # the settled bed (the dump at the end of the settling)
    g = read_dump(dumps[steps.n_settle])
    assert np.abs(g.velocities).max() < 0.05
    r = np.hypot(g.positions[:, 0], g.positions[:, 1])
    depth = 2.0 * 3e-3
    # packing fraction: the grains' centres in a box in the bed's middle, away from the
    # wall and the surface (volume of the centres inside over the box's: its edges
    # cut as many grains as they add)
    top = np.quantile(g.positions[:, 1], 0.98)
    box = ((np.abs(g.positions[:, 0]) < 0.02) & (g.positions[:, 1] > -scene.drum_radius + 8e-3)
           & (g.positions[:, 1] < top - 6e-3))
    height = (top - 6e-3) - (-scene.drum_radius + 8e-3)
    packing = g.volumes[box].sum() / (0.04 * height * depth)
    assert 0.50 < packing < 0.66
    # the surface: the highest grain in each 5 mm of the chord, fitted by a line
    bins = np.arange(-0.035, 0.0351, 5e-3)
    x_top, y_top = [], []
    for lo, hi in zip(bins[:-1], bins[1:]):
        sel = (g.positions[:, 0] >= lo) & (g.positions[:, 0] < hi)
        if sel.any():
            x_top.append(0.5 * (lo + hi))
            y_top.append(g.positions[sel, 1].max())
    slope = np.polyfit(x_top, y_top, 1)[0]
    settled_angle = math.degrees(math.atan(abs(slope)))
    assert settled_angle < 8.0
    (tmp_path / "settled.json").write_text(json.dumps({"packing": packing,
                                                       "angle_deg": settled_angle}))

    # turning: the grains of the passive bed near the wall move at its speed
    g = read_dump(dumps[steps.n_end])
    vt = (g.positions[:, 0] * g.velocities[:, 1] - g.positions[:, 1] * g.velocities[:, 0]) / r
    near = (r > scene.drum_radius - 2 * 3e-3) & (g.positions[:, 1] < -0.7 * scene.drum_radius)
    assert near.sum() > 10
    assert np.median(vt[near] / (scene.omega * r[near])) == pytest.approx(1.0, abs=0.1)
    assert json.loads((case / "postProcessing" / "run_status.json").read_text())[
        "wall_ratio"] == pytest.approx(1.0, abs=0.1)


def _write_dump(path: Path, step: int, rows: np.ndarray) -> None:
    """A LAMMPS text dump of ``id type radius mass x y z vx vy vz`` rows."""
    head = (f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ATOMS\n{len(rows)}\n"
            "ITEM: BOX BOUNDS ff ff pp\n-1 1\n-1 1\n0 1\n"
            "ITEM: ATOMS id type radius mass x y z vx vy vz")
    np.savetxt(path, rows, header=head, comments="")


@requires_openfoam
@pytest.mark.openfoam
@pytest.mark.slow
def test_dem_case_is_coarse_grained_onto_its_mesh_and_reported(tmp_path, monkeypatch):
    """A generated DEM case's mesh (Allrun -mesh), dumps of its fill at rest: the
    coarse-grained times hold each phase's mass, and drum-post report reads them."""
    from postprocess.coarse_grain import coarse_grain_case
    from postprocess.io import DrumCase

    scene = load_scene("scaled_density_dem", dem_slab_thickness=1.0)
    case = generate_dem(scene, tmp_path / "case")
    run(["./Allrun", "-mesh"], case, "Allrun.mesh")
    steps = dem_steps(scene)
    fill = np.loadtxt(case / "data.fill", skiprows=11)
    bed = fill[fill[:, 1] <= len(scene.phases)]
    masses = bed[:, 3] * np.pi * bed[:, 2] ** 3 / 6
    rows = np.column_stack([bed[:, 0], bed[:, 1], bed[:, 2] / 2, masses, bed[:, 4:7],
                            np.zeros((len(bed), 3))])
    (case / "dump").mkdir()
    for s in range(steps.n_settle, steps.n_settle + steps.n_write + 1, steps.n_dump):
        _write_dump(case / "dump" / f"dump.{s}.txt", s, rows)
    assert coarse_grain_case(case) == [0.0, scene.write_interval]
    c = DrumCase(case)
    assert c.times() == [0.0, scene.write_interval]
    for k, p in enumerate(scene.phases, start=1):
        for t in c.times():
            mass = np.sum(c.field(f"alpha.{p.name}", t) * c.mesh.volumes) * p.density
            depth_ratio = dem_slab_depth(scene) / c.mesh.depth
            assert mass * depth_ratio == pytest.approx(masses[bed[:, 1] == k].sum(), rel=1e-6)
    proc = subprocess.run([sys.executable, "-m", "postprocess.cli", "report", str(case),
                           "--no-maps"], cwd=ROOT, capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    assert (case / "postProcessing" / "bed.csv").exists()
    # archived with its fields (scripts/dem_study.py), measured elsewhere from them
    import dem_study
    from dem_compare import dem_case_or_archive

    monkeypatch.setattr(dem_study, "ARCHIVE", tmp_path / "archive")
    out = dem_study.archive(case)
    assert (out / dem_study.FIELDS).exists() and (out / "bed.csv").exists()
    restored = dem_case_or_archive(tmp_path / "absent" / case.name, tmp_path / "elsewhere")
    assert restored == tmp_path / "elsewhere" / case.name
    assert DrumCase(restored).times() == c.times()
    assert np.array_equal(DrumCase(restored).field("U.heavy", scene.write_interval),
                          c.field("U.heavy", scene.write_interval))


def test_each_dem_scene_judges_the_scene_it_inherits_its_grains_from():
    """dem_references: every lammps scene, under the continuum scene whose drum and grains it runs."""
    references = dem_references()
    assert {"scaled_size", "scaled_density", "scaled_fill"} <= set(references)
    for continuum, dem in references.items():
        a, b = load_scene(continuum), load_scene(dem)
        assert b.solver == "lammps" and a.solver != "lammps"
        assert (a.drum_diameter, a.fill, a.rpm, a.phases) == (b.drum_diameter, b.fill, b.rpm, b.phases)
