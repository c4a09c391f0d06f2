#!/usr/bin/env python3
"""Benchmark: mixing indices for many written times of a large case.

Builds a real gmsh/gmshToFoam drum mesh (default about 22000 cells), writes
``--times`` time directories of two synthetic solid phases in binary, and
times ``postprocess.mixing.mixing_report`` over them (every field read once
per time). Prints the wall time, split into the one-off window map and the
per-time work.

Usage::

    python scripts/bench_indices.py [--cells 22000] [--times 500]
"""

from __future__ import annotations

import argparse
import json
import math
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from foamlib import FoamFieldFile

from cases.generate import generate
from cases.scene import load_scene
from postprocess.indices import WindowMap
from postprocess.io import read_plane_mesh
from postprocess.mixing import mixing_report


def make_case(root: Path, cells: int, n_times: int) -> Path:
    """A meshed case with ``n_times`` binary two-phase time directories."""
    case = root / "bench"
    generate(load_scene("monodisperse", cells=cells), case)
    subprocess.run(["./Allrun", "-mesh"], cwd=case, check=True, capture_output=True)
    scene = json.loads((case / "scene.json").read_text())
    scene["phases"] = [{"name": "small", "diameter": 175e-6, "density": 1760.0, "fraction": 0.5},
                       {"name": "large", "diameter": 1e-3, "density": 3000.0, "fraction": 0.5}]
    (case / "scene.json").write_text(json.dumps(scene))
    c = read_plane_mesh(case).centres
    bed = np.where(c[:, 1] < -0.14, 0.55, 0.0)
    template = case / "0" / "alpha.particles"
    rng = np.random.default_rng(0)
    for k in range(n_times):
        d = case / f"{0.5 * (k + 1):g}"
        d.mkdir()
        xa = np.clip(0.5 + 0.3 * (1 - math.exp(-k / 50)) * np.tanh((c[:, 1] + 0.17) / 0.01)
                     + rng.normal(0, 0.02, len(c)), 0, 1)
        for name, values in (("alpha.small", xa * bed), ("alpha.large", (1 - xa) * bed)):
            shutil.copy(template, d / name)
            f = FoamFieldFile(d / name)
            with f:
                f.format = "binary"
                f.object_ = name
                f.internal_field = values
    return case


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cells", type=int, default=22000)
    parser.add_argument("--times", type=int, default=500)
    args = parser.parse_args(argv)
    with tempfile.TemporaryDirectory(prefix="bench_ix_") as tmp:
        case = make_case(Path(tmp), args.cells, args.times)
        mesh = read_plane_mesh(case)
        t0 = time.perf_counter()
        WindowMap.build(mesh.polygons)
        t_map = time.perf_counter() - t0
        t0 = time.perf_counter()
        summary = mixing_report(case)
        total = time.perf_counter() - t0
    print(f"cells {mesh.n_cells}, written times {args.times}")
    print(f"window map (once per mesh): {t_map:.2f} s")
    print(f"mixing_report, all times:   {total:.2f} s  ({1e3 * (total - t_map) / args.times:.1f} ms"
          f" per time, target < 30 s in all)")
    print(f"last-time samples: {summary['n_samples_last']}, particles per sample"
          f" {summary['n_mean_last']:.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
