"""The drum O-grid: cell counts for a target size, and gmsh runs of drum.geo.

``drum.geo`` (beside this file) is the gmsh script; this module chooses its
counts and runs it. A case's ``Allrun`` calls gmsh itself with the counts the
generator wrote, so a case stays readable on its own.

Examples
--------
>>> grid_counts(5500)
(44, 20)
>>> python -m mesh.drum_mesh --cells 1400 -o drum.msh      # doctest: +SKIP
"""

from __future__ import annotations

import argparse
import math
import shutil
import subprocess
from pathlib import Path

import numpy as np

GEO_FILE = Path(__file__).with_name("drum.geo")
#: Corner of the core at this fraction of R (matches drum.geo's default).
CORE_RATIO = 0.55
#: Ring cells per core cell, Nr/Nc, chosen so the ring cells are near square.
RING_PER_CORE = 20.0 / 44.0


def grid_counts(target_cells: int) -> tuple[int, int]:
    """O-grid counts (Nc, Nr) whose cell count Nc^2 + 4 Nc Nr is nearest the target.

    Parameters
    ----------
    target_cells : int
        Wanted number of cells in the plane.

    Returns
    -------
    (Nc, Nr) : tuple of int
        Cells along a core side, and across the ring.
    """
    if target_cells < 20:
        raise ValueError(f"parameter 'cells' = {target_cells} is too small for an O-grid")
    nc = max(2, round(math.sqrt(target_cells / (1.0 + 4.0 * RING_PER_CORE))))
    nr = max(1, round(RING_PER_CORE * nc))
    return nc, nr


def cell_count(nc: int, nr: int) -> int:
    """Cells of an O-grid with these counts."""
    return nc * nc + 4 * nc * nr


def gmsh_arguments(radius: float, nc: int, nr: int, ring_progression: float = 1.0) -> list[str]:
    """The ``-setnumber`` arguments that parameterise drum.geo."""
    return ["-setnumber", "R", repr(radius), "-setnumber", "Nc", str(nc),
            "-setnumber", "Nr", str(nr), "-setnumber", "ringProgression", repr(ring_progression)]


def write_msh(path: Path, diameter: float = 0.4, cells: int = 5500,
              ring_progression: float = 1.0) -> Path:
    """Run gmsh on drum.geo and write an MSH 2.2 file (what gmshToFoam reads)."""
    if diameter <= 0:
        raise ValueError(f"parameter 'diameter' must be positive, got {diameter}")
    gmsh = shutil.which("gmsh")
    if gmsh is None:
        raise RuntimeError("gmsh is not on the PATH: run scripts/setup")
    nc, nr = grid_counts(cells)
    cmd = [gmsh, "-3", "-format", "msh22", *gmsh_arguments(0.5 * diameter, nc, nr, ring_progression),
           str(GEO_FILE), "-o", str(path)]
    subprocess.run(cmd, check=True, capture_output=True, text=True)
    return Path(path)


def plane_cells(msh_path: Path) -> tuple[np.ndarray, np.ndarray]:
    """Read a drum mesh with meshio: (points, hexahedra), the hexahedra as indices."""
    import meshio

    mesh = meshio.read(msh_path)
    kinds = {block.type for block in mesh.cells}
    hexes = np.concatenate([b.data for b in mesh.cells if b.type == "hexahedron"])
    other = kinds - {"hexahedron", "quad", "line", "vertex"}
    if other:
        raise ValueError(f"mesh {msh_path} has non-hexahedral cells: {sorted(other)}")
    return mesh.points, hexes


def polygon_area(xy: np.ndarray) -> np.ndarray:
    """Shoelace areas of polygons, xy of shape (n, k, 2)."""
    x, y = xy[..., 0], xy[..., 1]
    return 0.5 * np.abs(np.sum(x * np.roll(y, -1, axis=-1) - np.roll(x, -1, axis=-1) * y, axis=-1))


def main(argv: list[str] | None = None) -> None:
    """``python -m mesh.drum_mesh``: write a drum mesh and print its counts."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--diameter", type=float, default=0.4, help="drum diameter [m]")
    parser.add_argument("--cells", type=int, default=5500, help="target cell count")
    parser.add_argument("--ring-progression", type=float, default=1.0)
    parser.add_argument("-o", "--output", type=Path, default=Path("drum.msh"))
    args = parser.parse_args(argv)
    nc, nr = grid_counts(args.cells)
    write_msh(args.output, args.diameter, args.cells, args.ring_progression)
    print(f"{args.output}: Nc={nc} Nr={nr} cells={cell_count(nc, nr)}")


if __name__ == "__main__":
    main()
