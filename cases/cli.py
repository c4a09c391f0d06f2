"""The ``drum-case`` command line: generate, run, thin, pack, restore, list and sweep cases.

::

    drum-case generate SCENE [-o DIR] [--set key=value ...] [--force]
    drum-case run CASE [--no-resume] [--end-time T] [--until-steady [--keep-all-times]]
    drum-case thin CASE [--whole-every S] [--recent S]
    drum-case pack CASE [-o ARCHIVE]
    drum-case restore ARCHIVE CASE
    drum-case list
    drum-case sweep SPEC.toml [--set key=value ...] [-o DIR] [--dry-run] [--slurm]
                    [--retry-failed] [--figures]

The command line lives here, apart from the modules it drives, so that
none of them imports another in a circle (tests/test_imports.py). Each
command's module is imported when the command runs: ``drum-case list``
does not load the solver driver.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from cases.generate import ROOT, generate, parse_overrides, read_scene, table_differences
from cases.scene import SCENES_FILE, SceneError, load_scene, load_table
from mesh.drum_mesh import cell_count


def parser() -> argparse.ArgumentParser:
    """The argument parser of ``drum-case``."""
    p = argparse.ArgumentParser(prog="drum-case", description="Generate and run drum cases.")
    sub = p.add_subparsers(dest="command", required=True)
    g = sub.add_parser("generate", help="write a case from the scene table")
    g.add_argument("scene")
    g.add_argument("-o", "--output", type=Path, help="case directory (default cases/SCENE)")
    g.add_argument("--table", type=Path, default=SCENES_FILE)
    g.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override a parameter (JSON value), e.g. --set fill=0.2")
    g.add_argument("--force", action="store_true", help="replace an existing case without results")
    r = sub.add_parser("run", help="run or resume a generated case, with progress")
    r.add_argument("case", type=Path)
    r.add_argument("--no-resume", action="store_true", help="start again from time 0")
    r.add_argument("--end-time", type=float, help="override endTime [s] (the cap with --until-steady)")
    r.add_argument("--until-steady", action="store_true",
                   help="two solids: stop once the Lacey index is steady (scene stop_when_steady)")
    r.add_argument("--keep-all-times", action="store_true",
                   help="with --until-steady: do not thin older times to their solids fractions")
    th = sub.add_parser("thin", help="thin a case's older times to their solids fractions")
    th.add_argument("case", type=Path)
    th.add_argument("--whole-every", type=float,
                    help="keep one whole time per this many seconds (default: a revolution)")
    th.add_argument("--recent", type=float,
                    help="keep the times of the last this many seconds whole (default: a revolution)")
    pk = sub.add_parser("pack", help="write a stopped case's restart archive (cases.restart)")
    pk.add_argument("case", type=Path)
    pk.add_argument("-o", "--output", type=Path,
                    help="the archive (default docs/results/<case name>/restart.tar.xz)")
    pk.add_argument("--thinned-from", type=float, metavar="T",
                    help="also keep the written times from T [s] on, thinned to their"
                         " solids fractions (what a mean over a window needs)")
    rs = sub.add_parser("restore", help="unpack a restart archive into a case folder")
    rs.add_argument("archive", type=Path)
    rs.add_argument("case", type=Path)
    sub.add_parser("list", help="list the scenes of the table")
    sw = sub.add_parser("sweep", help="generate and run a parameter sweep from a TOML spec")
    sw.add_argument("spec", type=Path)
    sw.add_argument("--dry-run", action="store_true", help="list the cases, run nothing")
    sw.add_argument("--slurm", action="store_true", help="submit through foamlib's SLURM case")
    sw.add_argument("--retry-failed", action="store_true", help="run failed cases again")
    sw.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                    help="override a parameter of every case (JSON value), on top of the"
                         " spec's [set], e.g. --set 'model=\"reduced\"'; not an axis")
    sw.add_argument("-o", "--output", type=Path,
                    help="the cases' folder (default: the spec's output)")
    sw.add_argument("--figures", action="store_true",
                    help="reduced cases: draw each case's figures too (bed.png, indices.png,"
                         " its map), as its Allrun does")
    return p


def _generate(args: argparse.Namespace) -> int:
    scene = load_scene(args.scene, args.table, **parse_overrides(args.set))
    out = generate(scene, args.output or ROOT / "cases" / scene.name, force=args.force)
    if scene.model == "reduced":
        print(f"{out}: reduced model ({scene.reduced_kinematics} kinematics), fill {scene.fill:g}"
              f" by {scene.fill_definition}, {scene.rpm:g} rpm; run it with {out}/Allrun")
        return 0
    if scene.solver == "lammps":
        from cases.dem import describe

        print(f"{out}: {describe(scene)}")
        return 0
    nc, nr = scene.mesh_counts
    print(f"{out}: {scene.solver}, {len(scene.phases)} solid phase(s),"
          f" {cell_count(nc, nr)} cells, fill {scene.fill:g} by {scene.fill_definition}"
          f" (bed depth {scene.bed_depth * 1e3:.1f} mm), {scene.rpm:g} rpm,"
          f" Fr = {scene.froude:.2e}")
    return 0


def _run(args: argparse.Namespace) -> int:
    from cases.run import Tee, run_case

    scene = read_scene(args.case)
    for line in table_differences(scene):
        print(f"drum-case: note: {line}", file=sys.stderr)
    with open(Path(args.case) / "log.drum-case", "a") as log:
        out = Tee(sys.stdout, log)
        if scene.model == "reduced":
            from reduced.case import run_reduced

            return run_reduced(args.case, scene, resume=not args.no_resume,
                               end_time=args.end_time, out=out)
        if args.until_steady and scene.solver == "lammps":
            print("drum-case: error: --until-steady is not available for a DEM case (solver"
                  " 'lammps'); give --end-time", file=sys.stderr)
            return 2
        if args.until_steady or (scene.stop_when_steady and not args.no_resume
                                 and args.end_time is None):
            from cases.steady import run_to_steady

            return run_to_steady(args.case, cap=args.end_time, out=out,
                                 thin=not args.keep_all_times)
        return run_case(args.case, resume=not args.no_resume, end_time=args.end_time, out=out)


def _sweep(args: argparse.Namespace) -> int:
    from cases.sweep import load_sweep, run_sweep

    sweep = load_sweep(args.spec, parse_overrides(args.set), args.output)
    if args.dry_run:
        for point in sweep.cases:
            print(f"{sweep.output / point.name}: {point.values}")
        return 0
    table = run_sweep(sweep, slurm=args.slurm, retry_failed=args.retry_failed, out=sys.stdout,
                      figures=args.figures)
    print(f"results: {table}")
    return 0


def _thin(args: argparse.Namespace) -> int:
    from cases.storage import case_size_mb, thin_written_times

    period = read_scene(args.case).period
    done = thin_written_times(args.case, args.whole_every or period,
                              period if args.recent is None else args.recent)
    print(f"{args.case}: {done.thinned} times thinned, {done.kept_whole} kept whole,"
          f" {done.freed_bytes / 1e6:.0f} MB freed; {case_size_mb(args.case):.0f} MB now")
    return 0


def _pack_or_restore(args: argparse.Namespace) -> int:
    from cases.restart import RestartError, pack, restore

    try:
        if args.command == "pack":
            out = pack(args.case, args.output or ROOT / "docs" / "results"
                       / Path(args.case).resolve().name / "restart.tar.xz",
                       thinned_from=args.thinned_from)
            print(f"{out}: {out.stat().st_size / 1e6:.1f} MB")
        else:
            t = restore(args.archive, args.case)
            print(f"{args.case}: restored; resumes from t = {t:g} s")
    except RestartError as err:
        print(f"drum-case: error: {err}", file=sys.stderr)
        return 2
    return 0


def _list(args: argparse.Namespace) -> int:
    for name, raw in load_table().items():
        print(f"{name:16s} {raw.get('notes', '')}")
    return 0


_COMMANDS = {"generate": _generate, "run": _run, "sweep": _sweep, "thin": _thin,
             "pack": _pack_or_restore, "restore": _pack_or_restore, "list": _list}


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``drum-case``; a bad scene parameter exits 2 with its message."""
    args = parser().parse_args(argv)
    try:
        return _COMMANDS[args.command](args)
    except SceneError as err:
        print(f"drum-case: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
