"""The gmsh O-grid: cell counts, area, cell shapes, and checkMesh."""

from __future__ import annotations

import math

import numpy as np
import pytest

from mesh.drum_mesh import cell_count, grid_counts, plane_cells, polygon_area, write_msh

from conftest import requires_openfoam


@pytest.mark.parametrize("target", [700, 1400, 5500, 22000])
def test_counts_near_target(target):
    nc, nr = grid_counts(target)
    assert abs(cell_count(nc, nr) - target) <= 0.05 * target


@pytest.mark.parametrize("target", [1400, 5500, 22000])
def test_gmsh_mesh_area_and_quads(tmp_path, target):
    msh = write_msh(tmp_path / "drum.msh", diameter=0.4, cells=target)
    points, hexes = plane_cells(msh)
    assert abs(len(hexes) - target) <= 0.05 * target
    # the back face of each hexahedron (its first four nodes in gmsh's order)
    z = points[:, 2]
    back = hexes[:, :4]
    assert np.allclose(z[back], z.min())
    area = polygon_area(points[back][:, :, :2]).sum()
    assert area == pytest.approx(math.pi * 0.2**2, rel=2e-3)
    assert np.allclose(np.ptp(z), 0.01)


def test_bad_diameter_is_named(tmp_path):
    with pytest.raises(ValueError, match="'diameter'"):
        write_msh(tmp_path / "x.msh", diameter=-1.0)


@requires_openfoam
@pytest.mark.openfoam
def test_check_mesh_passes_and_patches_are_typed(coarse_case):
    log = (coarse_case / "log.checkMesh").read_text()
    assert "Mesh OK." in log
    assert "hexahedra:     1364" in log
    from postprocess.io import _boundary

    bnd = _boundary(coarse_case / "constant" / "polyMesh")
    assert {k: v["type"] for k, v in bnd.items()} == {"wall": "wall", "front": "empty",
                                                     "back": "empty"}


@requires_openfoam
@pytest.mark.openfoam
def test_plane_mesh_matches_the_drum(coarse_case):
    from postprocess.io import read_plane_mesh

    mesh = read_plane_mesh(coarse_case)
    assert mesh.n_cells == 1364
    assert mesh.areas.sum() == pytest.approx(math.pi * 0.2**2, rel=2e-3)
    assert all(len(p) == 4 for p in mesh.polygons)
    assert np.allclose(np.hypot(*mesh.wall_points.T), 0.2, rtol=1e-6)


def test_the_box_mesh_names_its_side_patches_by_kind_and_rejects_another():
    from mesh.box_mesh import box_block_mesh

    assert "sides" not in box_block_mesh(0.1, 0.2, 4, 8)
    assert "type symmetry" in box_block_mesh(0.1, 0.2, 4, 8, "symmetry")
    cyclic = box_block_mesh(0.1, 0.2, 1, 8, "cyclic")
    assert "neighbourPatch sidesRight" in cyclic and "neighbourPatch sides;" in cyclic
    assert "(1 8 1)" in cyclic
    with pytest.raises(ValueError, match="sides"):
        box_block_mesh(0.1, 0.2, 4, 8, "periodic")


def test_the_box_mesh_can_give_its_lid_a_patch_of_its_own():
    from mesh.box_mesh import box_block_mesh

    closed, cell = box_block_mesh(0.1, 0.2, 1, 8, "cyclic"), box_block_mesh(0.1, 0.2, 1, 8, "cyclic", lid=True)
    assert "lid" not in closed and "(1 5 4 0) (3 7 6 2)" in closed
    assert "wall { type wall; faces ( (1 5 4 0) ); }" in cell
    assert "lid { type wall; faces ( (3 7 6 2) ); }" in cell
