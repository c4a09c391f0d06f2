"""``drum-post``: post-processing of drum cases from the command line.

    drum-post report CASE [--map-every REV] [--no-maps]
    drum-post map CASE [--time T] [--fines-share | --field c] [--whole-drum]
    drum-post core CASE [--threshold 0.3] [--window-revolutions 1] [--phases SMALL LARGE]
    drum-post flux CASE [--threshold 0.3] [--window-revolutions 1] [--wall-core 0.6]
    drum-post indices CASE [--window 0.01 | --cells] [--threshold 0.3] [--tol 0.01]
                           [--phases SMALL LARGE]
    drum-post compare CASE_A CASE_B [--time T] [--map OUT.png] [--revolutions R]
    drum-post montage CASE [CASE ...] -o OUT.png [--time T] [--label KEY ...] [--study]
    drum-post bounds CASE [--tol 0.01] [-o CSV]   (and the monitored volume jumps)
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from postprocess.bed import BedError
from postprocess.io import CaseError


def main(argv: list[str] | None = None) -> int:
    """Entry point of ``drum-post``."""
    parser = argparse.ArgumentParser(prog="drum-post", description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    r = sub.add_parser("report", help="angle of repose, active layer, mass and maps per time")
    r.add_argument("case", type=Path)
    r.add_argument("--map-every", type=float, default=0.5, help="revolutions between maps")
    r.add_argument("--no-maps", action="store_true")
    m = sub.add_parser("map", help="volume-fraction map of one time (default: the latest)")
    m.add_argument("case", type=Path)
    m.add_argument("--time", type=float)
    m.add_argument("--field", action="append", default=[],
                   help="field to draw instead of the solids fractions; mag(U.air) draws a"
                        " speed on its own scale; c draws the fines' share beside each"
                        " phase's alpha, as --fines-share (repeatable)")
    m.add_argument("--fines-share", action="store_true",
                   help="the fines' share c = a_s / (a_s + a_l) beside each phase's alpha,"
                        " zoomed to the bed (postprocess.core)")
    m.add_argument("--whole-drum", action="store_true",
                   help="show the whole drum rather than zoom to the bed")
    co = sub.add_parser("core", help="the fines' share c and the radial index about the bed's"
                                     " circulation centre and centroid, per time and"
                                     " revolution")
    co.add_argument("case", type=Path)
    co.add_argument("--threshold", type=float, default=0.3,
                    help="total solids fraction above which a cell is bed (default 0.3)")
    co.add_argument("--window-revolutions", type=float, default=1.0,
                    help="revolutions of mean velocity the circulation centre is found from"
                         " (default 1: the last revolution)")
    co.add_argument("--phases", nargs=2, metavar=("SMALL", "LARGE"))
    co.add_argument("--no-map", action="store_true")
    fx = sub.add_parser("flux", help="the passive bed's flux balance across the line through"
                                     " the axis, and its angular speed at the wall")
    fx.add_argument("case", type=Path)
    fx.add_argument("--threshold", type=float, default=0.3,
                    help="total solids fraction above which a point is bed (default 0.3)")
    fx.add_argument("--window-revolutions", type=float, default=1.0,
                    help="revolutions of written times averaged (default 1: the last)")
    fx.add_argument("--wall-core", type=float, default=0.6,
                    help="share of the bed's wetted wall arc, centred, whose cells are"
                         " averaged (default 0.6)")
    ix = sub.add_parser("indices", help="mixing indices, centroids, steady state, time-scale")
    ix.add_argument("case", type=Path)
    ix.add_argument("--window", type=float, default=0.010, help="window edge [m] (default 0.010)")
    ix.add_argument("--cells", action="store_true", help="sample the cells, not windows")
    ix.add_argument("--threshold", type=float, default=0.3,
                    help="total solids fraction above which a sample is bed (default 0.3)")
    ix.add_argument("--tol", type=float, default=0.01, help="steady-state tolerance per revolution")
    ix.add_argument("--average-revolutions", type=float, default=1.0,
                    help="the steady-state test applies to each index's trailing mean over"
                         " this many revolutions; 0: to the snapshots (default 1)")
    ix.add_argument("--phases", nargs=2, metavar=("SMALL", "LARGE"))
    cp = sub.add_parser("compare", help="L1/L2 differences of the solids fractions of two cases")
    cp.add_argument("case_a", type=Path)
    cp.add_argument("case_b", type=Path)
    cp.add_argument("--time", type=float, help="time to compare (default: each case's latest)")
    cp.add_argument("--map", type=Path, help="write a difference map (same mesh only)")
    cp.add_argument("--revolutions", type=float,
                    help="compare each case's mean over its last this many revolutions"
                         " (its written times holding the solids fractions), not one time")
    mo = sub.add_parser("montage", help="maps of several cases side by side, one colour scale")
    mo.add_argument("cases", type=Path, nargs="+")
    mo.add_argument("-o", "--output", type=Path, required=True)
    mo.add_argument("--time", type=float)
    mo.add_argument("--label", nargs="*", help="parameters in the panel titles (default: those"
                                               " that differ)")
    mo.add_argument("--study", action="store_true",
                    help="the reference study's layout (Figs 2-7) with the fines' share c,"
                         " zoomed to the beds")
    bd = sub.add_parser("bounds", help="phase fractions out of [0, 1] inside the solver's steps"
                                       " (from its log), and the solids volume's jumps (from"
                                       " its monitor)")
    bd.add_argument("case", type=Path)
    bd.add_argument("--tol", type=float, default=0.01,
                    help="out of bounds: below -TOL or above 1 + TOL (default 0.01)")
    bd.add_argument("-o", "--output", type=Path,
                    help="CSV of the steps out of bounds (default:"
                         " CASE/postProcessing/fraction_bounds.csv)")
    args = parser.parse_args(argv)
    try:
        if args.command == "report":
            from postprocess.report import report

            rows = report(args.case, map_every=args.map_every, maps=not args.no_maps,
                          out=sys.stdout)
            print(f"{args.case}: {len(rows)} times -> postProcessing/bed.csv, bed.png, maps/")
        elif args.command == "map":
            from postprocess.io import DrumCase
            from postprocess.maps import volume_fraction_map

            case = DrumCase(args.case)
            times = case.times()
            if not times:
                raise CaseError(f"{case.path}: no complete written time")
            t = times[-1] if args.time is None else min(times, key=lambda x: abs(x - args.time))
            radius = case.scene["drum_diameter"] / 2
            share = args.fines_share or "c" in args.field
            others = [f for f in args.field if f != "c"]
            if share:
                from postprocess.core import core_map

                print(core_map(case, t))
            if not others and not share:
                fields = {f"alpha.{p}": case.field(f"alpha.{p}", t) for p in case.solid_phases}
                out = volume_fraction_map(case.path / "postProcessing" / "maps" / f"alpha_{t:09.3f}.png",
                                          case.mesh, fields, float(case.scene["alpha_max"]),
                                          radius, t, case.period, scene=case.scene["name"],
                                          zoom=not args.whole_drum)
                print(out)
            for name in others:
                import numpy as np

                if name.startswith("mag(") and name.endswith(")"):
                    values = np.linalg.norm(case.field(name[4:-1], t), axis=1)
                else:
                    values = case.field(name, t)
                    if values.ndim != 1:
                        raise CaseError(f"field '{name}' is not a scalar: use mag({name})")
                tag = name.replace("(", "_").replace(")", "")
                # a field of the whole drum (the air's speed): not zoomed to the bed
                out = volume_fraction_map(case.path / "postProcessing" / "maps" / f"{tag}_{t:09.3f}.png",
                                          case.mesh, {name: values}, float(values.max()) or 1.0,
                                          radius, t, case.period, scene=case.scene["name"],
                                          label=name, zoom=False)
                print(out)
        elif args.command == "core":
            from postprocess.core import Centre, core_map, core_report, summary_lines

            if not 0 <= args.threshold < 1:
                raise CaseError(f"parameter '--threshold' must lie in [0, 1), got {args.threshold}")
            if args.window_revolutions < 0:
                raise CaseError("parameter '--window-revolutions' must not be negative,"
                                f" got {args.window_revolutions}")
            phases = tuple(args.phases) if args.phases else None
            summary = core_report(args.case, args.threshold, args.window_revolutions, phases,
                                  out=sys.stdout)
            print("\n".join(summary_lines(summary)))
            if not args.no_map:
                c = summary["circulation_centre"]
                centre = (Centre("circulation", c["x"], c["y"], c["speed_over_omega_R"])
                          if c else None)
                print(core_map(args.case, threshold=args.threshold, circulation=centre,
                               phases=phases))
            print(f"-> {args.case}/postProcessing/core.csv, core_revolutions.csv,"
                  " core_summary.json")
        elif args.command == "flux":
            from postprocess.flux import flux_report, summary_lines

            if not 0 <= args.threshold < 1:
                raise CaseError(f"parameter '--threshold' must lie in [0, 1), got {args.threshold}")
            if args.window_revolutions < 0:
                raise CaseError("parameter '--window-revolutions' must not be negative,"
                                f" got {args.window_revolutions}")
            if not 0 < args.wall_core <= 1:
                raise CaseError(f"parameter '--wall-core' must lie in (0, 1], got {args.wall_core}")
            record = flux_report(args.case, args.window_revolutions, args.threshold, args.wall_core)
            print("\n".join(summary_lines(record)))
            print(f"-> {args.case}/postProcessing/flux.json, flux_profile.csv, flux.png")
        elif args.command == "indices":
            from postprocess.mixing import Sampling, mixing_report, summary_line

            if args.window <= 0:
                raise CaseError(f"parameter '--window' must be positive, got {args.window}")
            if not 0 <= args.threshold < 1:
                raise CaseError(f"parameter '--threshold' must lie in [0, 1), got {args.threshold}")
            if args.average_revolutions < 0:
                raise CaseError("parameter '--average-revolutions' must not be negative,"
                                f" got {args.average_revolutions}")
            sampling = Sampling(window=None if args.cells else args.window,
                                threshold=args.threshold)
            print(sampling.describe())
            summary = mixing_report(args.case, sampling, tuple(args.phases) if args.phases else None,
                                    tol=args.tol, out=sys.stdout,
                                    average_revolutions=args.average_revolutions)
            print(summary_line(summary))
            print(f"-> {args.case}/postProcessing/indices.csv, indices.png, indices_summary.json")
        elif args.command == "compare":
            from postprocess.compare import compare, difference_map
            from postprocess.io import DrumCase

            a, b = DrumCase(args.case_a), DrumCase(args.case_b)

            def pick(case):
                times = case.times()
                if not times:
                    raise CaseError(f"{case.path}: no complete written time")
                return times[-1] if args.time is None else min(times, key=lambda t: abs(t - args.time))

            if args.revolutions is not None:
                from postprocess.core import fraction_window

                if args.time is not None or args.map:
                    raise CaseError("--revolutions compares time means: give no --time or --map")
                if args.revolutions <= 0:
                    raise CaseError(f"parameter '--revolutions' must be positive, got"
                                    f" {args.revolutions}")
                ta, tb = (fraction_window(c, args.revolutions) for c in (a, b))
                for c, ts in ((a, ta), (b, tb)):
                    print(f"{c.path.name}: mean over t = {ts[0]:g}-{ts[-1]:g} s ({len(ts)} times)")
            else:
                ta, tb = pick(a), pick(b)
            for d in compare(a, b, ta, tb):
                print(f"{d.field:20s} L1 = {d.l1:.6g}  L2 = {d.l2:.6g}  (on {d.on})")
            if args.map:
                print(difference_map(a, b, ta, tb, args.map))
        elif args.command == "montage":
            from postprocess.compare import montage
            from postprocess.io import DrumCase

            cases = [DrumCase(c) for c in args.cases]
            if args.study:
                from postprocess.compare import case_label, varying_keys
                from postprocess.core import study_montage

                keys = args.label if args.label is not None else varying_keys(cases)
                labels = [case_label(c, keys) for c in cases]
                print(study_montage(cases, args.output, args.time, labels))
            else:
                print(montage(cases, args.output, args.time, args.label))
        elif args.command == "bounds":
            from dataclasses import asdict, fields

            from postprocess.logscan import StepBounds, case_bounds
            from postprocess.monitors import solids_volume_jumps
            from postprocess.tables import write_table

            if args.tol < 0:
                raise CaseError(f"parameter '--tol' must not be negative, got {args.tol}")
            try:
                summaries, out = case_bounds(args.case, args.tol)
            except FileNotFoundError as err:
                raise CaseError(str(err)) from None
            for s in summaries.values():
                first = "never" if s.steps_out == 0 else f"first at t = {s.first_out_time:.6g} s"
                print(f"{s.field:20s} {s.steps_out} of {s.steps} steps out of "
                      f"[{-args.tol:g}, {1 + args.tol:g}] ({first}); min {s.worst_min:.3g} at "
                      f"t = {s.worst_min_time:.6g} s, max {s.worst_max:.3g} at "
                      f"t = {s.worst_max_time:.6g} s")
            try:  # what the clip of those fractions did to the mass, from the monitor
                for j in solids_volume_jumps(args.case):
                    print(f"{j.field:20s} volume {j.change:+.3g} (of the first) between "
                          f"t = {j.t_from:.6g} and {j.t_to:.6g} s")
            except FileNotFoundError:
                pass
            path = args.output or args.case / "postProcessing" / "fraction_bounds.csv"
            write_table(path, [asdict(r) for r in out],
                        columns=[f.name for f in fields(StepBounds)])
            print(f"-> {path}")
    except (CaseError, BedError) as err:
        print(f"drum-post: error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
