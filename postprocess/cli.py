"""``drum-post``: post-processing of drum cases from the command line.

    drum-post report CASE [--map-every REV] [--no-maps]
    drum-post map CASE [--time T]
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
            fields = {f"alpha.{p}": case.field(f"alpha.{p}", t) for p in case.solid_phases}
            out = volume_fraction_map(case.path / "postProcessing" / "maps" / f"alpha_{t:09.3f}.png",
                                      case.mesh, fields, float(case.scene["alpha_max"]),
                                      case.scene["drum_diameter"] / 2, t, case.period,
                                      scene=case.scene["name"])
            print(out)
    except (CaseError, BedError) as err:
        print(f"drum-post: error: {err}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main())
