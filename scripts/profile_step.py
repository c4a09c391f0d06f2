#!/usr/bin/env python3
"""A profile by function of a case's steps: Linux ``perf`` sampling the rebuilt solver.

OpenFOAM's own profiling (``scripts/bench_profile.py``) times only the
sections v1912 instruments (the linear solves, the turbulence models), so
about two thirds of a bidisperse step are unnamed. This script samples the
solver's call stacks instead: it copies a run case's set-up and newest whole
written time to a scratch folder (the case is not touched), runs the case's
solver from there for exactly ``--steps`` steps (``stopAt nextWrite``, the
time index set to 0), attaches ``perf record`` once the solver has started
stepping (so the start-up, reading the case and building the models, is left
out) and reads the samples with ``perf report``:

- ``self``: the functions where the samples fall (their own code, not their
  callees'), each with its library and its share of the sampled steps;
- ``library``: those shares summed by library (Debian's core OpenFOAM
  libraries, the rebuilt phase-system libraries, the multi-solid library of
  ``src/``, libm, libc);
- ``inclusive`` (``--call-graph``, the default): the share of the samples
  with the function anywhere on the stack (its callees included), from
  DWARF unwinding: how the step splits into the solver's parts.

Symbols: the rebuilt libraries (``~/.cache/drum-ktgf/OpenFOAM-v1912``) and
``src/``'s keep their symbol tables; Debian's core libraries are stripped to
their exported (dynamic) symbols, which name their functions but not the
inlined or file-local ones. ``perf`` samples the ``cpu-clock`` software
event: a virtual machine without hardware counters has no ``cycles``.

Usage::

    python scripts/profile_step.py CASE [--steps 100] [--frequency 400] [--top 25]
        [--no-call-graph] [-o docs/results/profile_step.csv] [--keep DIR]
    python scripts/profile_step.py --markdown [-o docs/results/profile_step.csv]

Needs ``perf`` (Debian package ``linux-perf``) and, not as root,
``/proc/sys/kernel/perf_event_paranoid`` at most 2 (a user's own processes).
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
from collections import defaultdict
from pathlib import Path

from foamlib import FoamFile

from bench_profile import newest_whole, scratch_copy
from postprocess.tables import markdown_table, read_table_option, require_positive, write_table

OUTPUT = Path("docs/results/profile_step.csv")
#: the separator of perf report's fields (-t): in no C++ symbol
SEP = "\x1f"


class ProfileError(RuntimeError):
    """perf is missing or cannot sample here, or the solver failed."""


def check_perf() -> str:
    """``perf``'s path, once it has sampled a trivial command here; else why not."""
    perf = shutil.which("perf")
    if perf is None:
        raise ProfileError("no 'perf' on the PATH: install the Debian package linux-perf"
                           " (or use scripts/bench_profile.py, OpenFOAM's own profiling)")
    paranoid = Path("/proc/sys/kernel/perf_event_paranoid")
    level = int(paranoid.read_text()) if paranoid.exists() else None
    with tempfile.TemporaryDirectory() as tmp:
        probe = subprocess.run([perf, "record", "-q", "-e", "cpu-clock", "-o",
                                f"{tmp}/probe.data", "--", "true"], capture_output=True, text=True,
                               env=_REPORT_ENV)
    if probe.returncode:
        raise ProfileError(f"perf cannot sample here (perf_event_paranoid = {level},"
                           f" uid {os.geteuid()}): {probe.stderr.strip()[-300:]}; as a user,"
                           " perf_event_paranoid must be at most 2 (or use"
                           " scripts/bench_profile.py, OpenFOAM's own profiling)")
    return perf


def scratch_case(case: Path, work: Path, steps: int) -> tuple[Path, str, float]:
    """Copy ``case``'s set-up and newest whole time into ``work``, to run ``steps`` steps on.

    Returns the scratch case, its solver and its start time.
    """
    start = newest_whole(case)
    solver = json.loads((case / "scene.json").read_text())["solver"]
    t0 = float(start.name)
    # the write after ``steps`` steps ends the run
    scratch_copy(case, start, work, {"startFrom": "latestTime", "stopAt": "nextWrite",
                                      "endTime": t0 + 1e6, "writeControl": "timeStep",
                                      "writeInterval": steps})
    # the time index counted from 0, so that the first write (and the stop) is after ``steps``
    uniform_time = work / start.name / "uniform" / "time"
    if uniform_time.exists():
        with FoamFile(uniform_time) as f:
            f["index"] = 0
    return work, solver, t0


def _wait_stepping(proc: subprocess.Popen, log: Path, timeout: float = 600) -> None:
    deadline = time.monotonic() + timeout
    while not (log.exists() and "\nTime = " in log.read_text()):
        if proc.poll() is not None:
            raise ProfileError(f"the solver ended before its first step; see {log}:\n"
                               + "\n".join(log.read_text().splitlines()[-15:]))
        if time.monotonic() > deadline:
            proc.terminate()
            raise ProfileError(f"the solver took over {timeout} s to start; see {log}")
        time.sleep(0.2)


def _wait_attached(sampler: subprocess.Popen, data: Path, timeout: float = 60) -> None:
    """Wait until ``perf record`` has written its file's header (its events are open)."""
    deadline = time.monotonic() + timeout
    while not (data.exists() and data.stat().st_size > 0):
        if sampler.poll() is not None or time.monotonic() > deadline:
            break              # perf's own error is reported after the run
        time.sleep(0.05)
    time.sleep(0.5)            # perf enables its events after writing the header


def record(perf: str, case: Path, solver: str, frequency: int, call_graph: bool) -> dict:
    """Run the solver in ``case`` under ``perf record`` (attached after start-up); its timings."""
    log = case / f"log.{solver}"
    data = case / "perf.data"
    with open(log, "w") as out:
        proc = subprocess.Popen([solver], cwd=case, stdout=out, stderr=subprocess.STDOUT)
        try:
            _wait_stepping(proc, log)
            # the solver waits while perf attaches, so that a short run is sampled whole
            os.kill(proc.pid, signal.SIGSTOP)
            command = [perf, "record", "-q", "-e", "cpu-clock", "-F", str(frequency),
                       "-p", str(proc.pid), "-o", str(data)]
            if call_graph:
                command += ["--call-graph", "dwarf,32768"]
            sampler = subprocess.Popen(command, stdout=subprocess.DEVNULL,
                                       stderr=subprocess.PIPE, text=True)
            _wait_attached(sampler, data)
            # the step running when perf attaches is sampled in part: counted from the next
            steps_before = log.read_text().count("\nTime = ")
            t0 = time.monotonic()
            os.kill(proc.pid, signal.SIGCONT)
            rc = proc.wait()
            wall = time.monotonic() - t0
            try:
                _, err = sampler.communicate(timeout=120)
            except subprocess.TimeoutExpired:
                sampler.send_signal(signal.SIGINT)
                _, err = sampler.communicate()
        finally:
            if proc.poll() is None:
                proc.kill()
    if rc:
        raise ProfileError(f"{solver} failed (exit {rc}); see {log}:\n"
                           + "\n".join(log.read_text().splitlines()[-15:]))
    if not data.exists():
        raise ProfileError(f"perf record wrote nothing: {err.strip()[-300:]}")
    text = log.read_text()
    steps = text.count("\nTime = ")
    cpu = [float(x) for x in re.findall(r"^ExecutionTime = ([0-9.eE+-]+) s", text, re.M)]
    return {"steps": steps, "sampled_steps": steps - steps_before, "wall_s": wall,
            "solver_cpu_s": cpu[-1] if cpu else float("nan"), "data": data}


#: perf report without the network (debuginfod) and without addr2line's
#: inlined frames, which take it minutes
_REPORT_ENV = {**os.environ, "DEBUGINFOD_URLS": ""}


def sampled_cpu_s(perf: str, data: Path) -> float:
    """The CPU seconds the samples stand for (the ``cpu-clock`` event count, in ns)."""
    done = subprocess.run([perf, "report", "-i", str(data), "--stdio", "--sort", "dso",
                           "--no-children", "-g", "none", "--no-inline"],
                          capture_output=True, text=True, env=_REPORT_ENV)
    found = re.search(r"^# Event count \(approx\.\): (\d+)", done.stdout, re.M)
    if done.returncode or not found:
        raise ProfileError(f"perf report gave no event count: {done.stderr.strip()[-300:]}")
    return int(found.group(1)) * 1e-9


def _report(perf: str, data: Path, children: bool) -> list[tuple[float, float, str, str]]:
    """``perf report``'s rows: (children %, self %, library, symbol)."""
    command = [perf, "report", "-i", str(data), "--stdio", "-q", "-t", SEP, "--no-inline",
               "--sort", "dso,sym", "--percent-limit", "0.05", "-g", "none"]
    command += ["--children"] if children else ["--no-children"]
    done = subprocess.run(command, capture_output=True, text=True, env=_REPORT_ENV)
    if done.returncode:
        raise ProfileError(f"perf report failed: {done.stderr.strip()[-300:]}")
    rows = []
    for line in done.stdout.splitlines():
        parts = [p.strip() for p in line.split(SEP)]
        if len(parts) < 3 or not parts[0].endswith("%"):
            continue
        if children:
            total, own, dso, sym = parts[0], parts[1], parts[2], SEP.join(parts[3:])
        else:
            total, own, dso, sym = parts[0], parts[0], parts[1], SEP.join(parts[2:])
        sym = re.sub(r"^\[[.k]\]\s*", "", sym)
        rows.append((float(total.rstrip("%")), float(own.rstrip("%")), dso, sym))
    return rows


#: the parts of a step (``kind`` part): a sample belongs to the first part
#: one of whose patterns names a frame of its stack below ``main``. The
#: solver's equations (UEqns.H, pEqn.H, EEqns.H) are inlined in ``main``, so
#: a part is named by the library functions they call: the energy solves are
#: the PBiCGStab solves called from ``main`` itself (Theta's are called from
#: the kinetic theory, alpha's smoothSolver from the alpha solution).
PARTS: tuple[tuple[str, str], ...] = (
    ("energy equations: assembly and heat transfer",
     r"::heEqn$|HeatTransferPhaseSystem<.*>::heatTransfer$|::correctEnergyTransport$"),
    ("energy equations: PBiCGStab solves", r"^@main>fvMesh::solve>.*PBiCGStab"),
    ("thermophysical properties (correctThermo)", r"::correctThermo$"),
    ("pressure solve (GAMG, p_rgh)", r"^GAMGSolver::"),
    ("kinetic theory (multi-solid library: correct, pPrime, Theta)",
     r"multiSolidKineticTheory|kineticTheoryModel"),
    ("alpha equations (MULES, implicit phase pressure)", r"^multiphaseSystem::solve$"),
    ("drag coefficients", r"dragModel|GidaspowErgunWenYu|solidSolid\w*::K"),
    ("momentum transfer: the interfacial terms' assembly",
     r"^MomentumTransferPhaseSystem<"),
    ("momentum equations (UfEqn)", r"::UfEqn$|::UEqn$"),
    ("function objects (monitors)", r"functionObject"),
    ("writing fields", r"^Time::write|::writeObject$|regIOobject::write"),
)


def _stack_key(frames: list[str]) -> list[str]:
    """A sample's frames below ``main``, outermost first, shortened; "@main" marks the top."""
    names = []
    for frame in frames:                 # innermost first, as perf script prints them
        if frame == "main":
            break
        names.append(frame)
    else:
        return []                        # not in the solver's main loop (start-up, exit)
    return ["@main", *(n.replace("Foam::", "") for n in reversed(names))]


def step_parts(perf: str, data: Path, others: int = 8) -> list[tuple[str, float]]:
    """:func:`split_samples` of the samples in ``data``."""
    done = subprocess.run([perf, "script", "-i", str(data), "-F", "period,ip,sym", "--no-inline"],
                          capture_output=True, text=True, env=_REPORT_ENV)
    if done.returncode:
        raise ProfileError(f"perf script failed: {done.stderr.strip()[-300:]}")
    return split_samples(done.stdout, others)


def split_samples(script: str, others: int = 8) -> list[tuple[str, float]]:
    """The samples of ``perf script -F period,ip,sym`` split into :data:`PARTS`.

    A sample no part names goes to "other: F", F the function ``main``
    called on its stack; the ``others`` largest of those are kept, the rest
    summed. Returns (part, share) rows: the named parts largest first, then
    the others; each sample counts once, weighted by its period.
    """
    patterns = [(title, re.compile(pattern)) for title, pattern in PARTS]
    weights: dict[str, float] = defaultdict(float)
    total = 0.0

    def add(period: float, frames: list[str]) -> None:
        nonlocal total
        if not frames:
            return
        total += period
        stack = _stack_key(frames)
        if not stack:
            weights["outside the main loop (start-up, exit)"] += period
            return
        joined = ">".join(stack)
        for title, pattern in patterns:
            if pattern.pattern.startswith("^@main") and pattern.search(joined) or any(
                    pattern.search(short) for short in stack[1:]):
                weights[title] += period
                return
        called = short_name(stack[1]) if len(stack) > 1 else "main's own code"
        weights[f"other: {called}"] += period

    period, frames = 0.0, []
    for line in script.splitlines():
        if not line.strip():
            continue
        if not line.startswith((" \t", "\t")) and line.strip().isdigit():
            add(period, frames)
            period, frames = float(line.strip()), []
        else:
            parts = line.strip().split(None, 1)
            frames.append(re.sub(r"\+0x[0-9a-f]+$", "", parts[1]) if len(parts) > 1 else "?")
    add(period, frames)
    if not total:
        raise ProfileError("perf script gave no samples")
    named = [(t, weights.pop(t) / total) for t, _ in PARTS if t in weights]
    rest = sorted(((t, w / total) for t, w in weights.items()), key=lambda kv: -kv[1])
    tail = rest[others:]
    rest = rest[:others] + ([(f"other: {len(tail)} more functions main calls",
                              sum(w for _, w in tail))] if tail else [])
    return sorted(named, key=lambda kv: -kv[1]) + rest


def short_name(symbol: str, width: int = 90) -> str:
    """A demangled C++ symbol without ``Foam::``, its arguments, and long template arguments."""
    s = symbol.replace("Foam::", "")
    # drop the argument list: the last balanced (...) at the end (and a trailing const)
    s = re.sub(r"\s+const$", "", s)
    if s.endswith(")"):
        depth = 0
        for i in range(len(s) - 1, -1, -1):
            depth += {")": 1, "(": -1}.get(s[i], 0)
            if depth == 0:
                s = s[:i] if i > 0 and not s[:i].endswith("operator") else s
                break
    # drop a return type: what precedes the last space outside template arguments
    depth, cut = 0, -1
    for i, ch in enumerate(s):
        depth += {"<": 1, ">": -1}.get(ch, 0)
        if ch == " " and depth == 0 and not s[:i].endswith("operator"):
            cut = i
    s = s[cut + 1:]
    # template arguments nested deeper than one level, then any too long, as <...>
    out, depth = [], 0
    for ch in s:
        if ch == "<":
            depth += 1
            if depth == 2:
                out.append("<...>")
            if depth >= 2:
                continue
        elif ch == ">":
            depth -= 1
            if depth >= 1 and out and out[-1] == "<...>":
                continue
            if depth >= 1:
                continue
        elif depth >= 2:
            continue
        out.append(ch)
    s = "".join(out)
    return s if len(s) <= width else s[:width - 3] + "..."


def library_of(dso: str) -> str:
    """A library's name without its folder (``libfiniteVolume.so``)."""
    return Path(dso).name if dso else "?"


def profile(case: Path, steps: int, frequency: int, call_graph: bool, top: int,
            keep: Path | None = None) -> tuple[list[dict], dict]:
    """The rows of the table (``kind`` self, library, inclusive) and the run's facts."""
    perf = check_perf()
    with tempfile.TemporaryDirectory(prefix="profile_step_") as tmp:
        work = Path(tmp)
        if keep is not None:
            shutil.rmtree(keep, ignore_errors=True)
            keep.mkdir(parents=True)
            work = keep
        work, solver, t0 = scratch_case(Path(case), work, steps)
        facts = record(perf, work, solver, frequency, call_graph)
        own = _report(perf, facts["data"], children=False)
        inclusive = _report(perf, facts["data"], children=True) if call_graph else []
        facts["sampled_cpu_s"] = sampled_cpu_s(perf, facts["data"])
        parts = step_parts(perf, facts["data"]) if call_graph else []
    # the samples' CPU time a step (the wall time counts the machine's other load)
    per_step = 1e3 * facts["sampled_cpu_s"] / max(facts["sampled_steps"], 1)
    facts.update(case=str(case), start_s=t0, solver=solver, frequency_hz=frequency,
                 cpu_ms_per_step=per_step, wall_ms_per_step=1e3 * facts["wall_s"]
                 / max(facts["sampled_steps"], 1))
    facts.pop("data")
    rows = []
    for rank, (_, share, dso, sym) in enumerate(own[:top], 1):
        rows.append({"kind": "self", "rank": rank, "share": share / 100,
                     "ms_per_step": share / 100 * per_step, "function": short_name(sym),
                     "library": library_of(dso), "symbol": sym})
    libraries: dict[str, float] = defaultdict(float)
    for _, share, dso, _ in own:
        libraries[library_of(dso)] += share
    for rank, (lib, share) in enumerate(sorted(libraries.items(), key=lambda kv: -kv[1]), 1):
        rows.append({"kind": "library", "rank": rank, "share": share / 100,
                     "ms_per_step": share / 100 * per_step, "function": "", "library": lib,
                     "symbol": ""})
    for rank, (title, share) in enumerate(parts, 1):
        rows.append({"kind": "part", "rank": rank, "share": share, "ms_per_step": share * per_step,
                     "function": title, "library": "", "symbol": ""})
    # inclusive: the solver's own parts, not the process's frames above main
    skip = re.compile(r"^(_start|__libc_start\w*(@@\w+(\.\w+)*)?|main|\[unknown\]|0x[0-9a-f]+)"
                      r"( \(inlined\))?$")
    inc = [r for r in inclusive if not skip.match(r[3])]
    for rank, (total, share, dso, sym) in enumerate(inc[:top], 1):
        rows.append({"kind": "inclusive", "rank": rank, "share": total / 100,
                     "ms_per_step": total / 100 * per_step, "function": short_name(sym),
                     "library": library_of(dso), "symbol": sym})
    return rows, facts


#: the kinds of rows, in the order they are printed
KINDS = ("part", "self", "library", "inclusive")


def markdown(rows: list[dict], kind: str, top: int = 15) -> str:
    """The docs' table of one ``kind`` of rows (the first ``top``)."""
    mine = [r for r in rows if r["kind"] == kind][:top]
    first = {"library": "library", "part": "part of the step"}.get(kind, "function")
    with_library = kind in ("self", "inclusive")
    return markdown_table(
        [first, *(["library"] if with_library else []), "share of the sampled steps",
         "CPU ms per step"],
        [[f"`{r['library']}`" if kind == "library" else
          (r["function"] if kind == "part" else f"`{r['function']}`"),
          *([f"`{r['library']}`"] if with_library else []),
          f"{100 * float(r['share']):.1f} %", f"{float(r['ms_per_step']):.1f}"] for r in mine])


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("case", type=Path, nargs="?", help="a run case, started from its newest"
                        " whole written time")
    parser.add_argument("--steps", type=int, default=100, help="steps to run (default: 100)")
    parser.add_argument("--frequency", type=int, default=400,
                        help="samples per second (default: %(default)s)")
    parser.add_argument("--top", type=int, default=25, help="rows of each kind to keep")
    parser.add_argument("--no-call-graph", dest="call_graph", action="store_false",
                        help="the functions' own time only (no inclusive shares)")
    parser.add_argument("-o", "--output", type=Path, default=OUTPUT,
                        help="the table (default: %(default)s); the run's facts beside it (.json)")
    parser.add_argument("--keep", type=Path, metavar="DIR",
                        help="run in DIR and keep it (the log, perf.data), instead of a scratch"
                             " folder")
    parser.add_argument("--markdown", action="store_true",
                        help="print the docs' tables of --output, run nothing")
    args = parser.parse_args(argv)
    if args.markdown:
        rows = read_table_option(parser, args.output)
        for kind in KINDS:
            if any(r["kind"] == kind for r in rows):
                print(f"{kind}:\n{markdown(rows, kind)}\n")
        return 0
    if args.case is None:
        parser.error("give the run CASE to profile, or --markdown")
    require_positive(parser, args, "steps", "frequency", "top")
    try:
        rows, facts = profile(args.case, args.steps, args.frequency, args.call_graph, args.top,
                              args.keep)
    except ProfileError as err:
        sys.exit(f"profile_step: {err}")
    write_table(args.output, rows)
    args.output.with_suffix(".json").write_text(json.dumps(facts, indent=1) + "\n")
    print(f"{facts['sampled_steps']} steps sampled of {facts['steps']} from t ="
          f" {facts['start_s']:g} s: {facts['sampled_cpu_s']:.1f} CPU s sampled,"
          f" {facts['cpu_ms_per_step']:.0f} CPU ms a step ({facts['wall_ms_per_step']:.0f}"
          " wall ms)")
    for kind in KINDS:
        if any(r["kind"] == kind for r in rows):
            print(f"\n{kind}:\n{markdown(rows, kind, args.top)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
