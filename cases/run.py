"""Run a generated case: resume from its latest time, show progress, stop on divergence.

The solver's output goes to ``log.<solver>`` (appended to on a resume, with a
marker line). While it runs, one line of progress is printed every few
seconds: simulated time, revolutions, time step, wall time and ETA. A run
that diverges (a NaN residual, a floating-point exception, a fatal error,
a negative temperature) is stopped at once with a message naming the field
and the time; the times already written are kept.

The state of the last run is written to ``postProcessing/run_status.json``.
"""

from __future__ import annotations

import json
import math
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from dataclasses import asdict
from pathlib import Path
from typing import TYPE_CHECKING, Callable

from foamlib import FoamFile

# the run record, shared with cases.dem; re-exported (callers import RunError from here)
from cases.runstate import RunError, RunStatus, format_seconds
from postprocess.io import live_driver_pid, run_status, time_folder, time_folders
from postprocess.logscan import SOLVING, TIME, out_of_bounds, parse_bounds

if TYPE_CHECKING:
    from cases.scene import Scene

_DT = re.compile(r"^deltaT = ([0-9.eE+-]+)")
# Markers of a dead or dying run in an OpenFOAM log (the banner's "trapFpe:
# Floating point exception trapping enabled" is not one of them).
_FATAL = ("FOAM FATAL", "Negative initial temperature", "Foam::sigFpe::sigHandler",
          "Foam::sigSegv::sigHandler", "Maximum number of iterations exceeded")


#: A solver log larger than this is gzipped to log.<solver>.<k>.gz and a new
#: one begun: OpenFOAM writes about 2.5 kB per step, 75 MB per revolution of
#: the coarse drum, and compresses about tenfold.
LOG_ROTATE_BYTES = 20 * 1024**2


class RotatingLog:
    """A solver log that gzips itself to ``log.<solver>.<k>.gz`` past a size.

    Rotation happens only at a ``Time = `` line, so each part starts with a
    whole time step.
    """

    def __init__(self, path: Path, mode: str, limit: int = LOG_ROTATE_BYTES):
        self.path, self.limit = path, limit
        self._fh = open(path, mode)

    def write(self, line: str) -> None:
        if self._fh.tell() > self.limit and TIME.match(line):
            self._rotate()
        self._fh.write(line)

    def _rotate(self) -> None:
        import gzip

        self._fh.close()
        k = 1
        while self.path.with_name(f"{self.path.name}.{k}.gz").exists():
            k += 1
        with open(self.path, "rb") as src, \
                gzip.open(self.path.with_name(f"{self.path.name}.{k}.gz"), "wb", 6) as dst:
            shutil.copyfileobj(src, dst)
        self._fh = open(self.path, "w")

    def close(self) -> None:
        self._fh.close()

    def __enter__(self) -> "RotatingLog":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


def reached_end(case: Path) -> bool:
    """Whether a case's last run reached its end: its end time, a steady stop or its cap."""
    record = run_status(case)
    return record.get("status") == "finished" or record.get("stopped_because") in ("steady",
                                                                                   "cap")


def written_times(case: Path) -> list[float]:
    """Times written in the case (serial, or processor0 for a decomposed case)."""
    def times(d: Path) -> list[float]:
        return [t for t, folder in time_folders(d) if any(folder.iterdir())]

    serial = times(case)
    parallel = times(case / "processor0")
    return sorted(set(serial) | set(parallel))


def _diagnose(line: str, last_time: float) -> str | None:
    """A divergence message for a log line, or None."""
    m = SOLVING.search(line)
    if m:
        for value in (m.group(2), m.group(3)):
            if value.strip().lower() in ("nan", "-nan", "inf", "-inf"):
                return f"field {m.group(1)} diverged (residual {value.strip()}) at t = {last_time:g} s"
    if "nan" in line.lower().split() and "=" in line:
        return f"NaN in the solver output at t = {last_time:g} s: {line.strip()}"
    for marker in _FATAL:
        if marker in line:
            return f"{marker.strip()} at t = {last_time:g} s: {line.strip()}"
    return None


def _crash_context(tail: list[str]) -> str:
    """What the log says before a crash: fractions out of [0, 1], last field solved.

    A floating-point exception names no field; the solver's own bounds
    report (``<phase> fraction, min, max`` of the N-phase solver,
    ``Min(alpha.<phase>)`` of twoPhaseEulerFoam) and the last ``Solving
    for`` line do.
    """
    bounds: dict[str, tuple[float, float]] = {}
    solved = None
    for line in tail:
        parsed = parse_bounds(line)
        if parsed:
            bounds[parsed[0]] = parsed[1:]
        m = SOLVING.search(line)
        if m:
            solved = m.group(1)
    parts = [f"{n} left [0, 1] (min {lo:.3g}, max {hi:.3g})" for n, (lo, hi) in bounds.items()
             if out_of_bounds(lo, hi)]
    if solved:
        parts.append(f"last field solved: {solved}")
    return "; ".join(parts)


def _read_reason(stream, log, max_lines: int = 40) -> str:
    """The first lines of a fatal error's text, copied to the log as read."""
    reason: list[str] = []
    for _ in range(max_lines):
        line = stream.readline()
        if not line:
            break
        log.write(line)
        text = line.strip()
        if text and not text.startswith(("From ", "in file", "file:", "FOAM exiting")):
            reason.append(text)
    return " ".join(reason[:3])


def check_solver(solver: str) -> str:
    """The path of the rebuilt solver; refuse Debian's own binary.

    Debian's -O3 build of the v1912 multiphase solvers is miscompiled (its
    twoPhaseEulerFoam diverges on the first step of a drum), so a solver
    found outside the source tree's ``$FOAM_APPBIN`` is an error, not a
    fallback.
    """
    path = shutil.which(solver)
    if path is None:
        raise RunError(f"{solver} is not on the PATH: run scripts/setup, then source scripts/env.sh")
    appbin = os.environ.get("FOAM_APPBIN", "")
    if not appbin or not os.path.realpath(path).startswith(os.path.realpath(appbin) + os.sep):
        raise RunError(f"{solver} resolves to {path}, not to the safe-flag rebuild in"
                       f" $FOAM_APPBIN ({appbin or 'unset'}): run scripts/setup and source"
                       " scripts/env.sh (Debian's own binary is miscompiled)")
    return path


def _peak_memory_mb(pid: int, ranks_of: str | None = None) -> float:
    """The peak resident memory of a running process, from /proc [MB].

    With ``ranks_of`` (a solver's name), ``pid`` is an ``mpirun``: the sum
    of the peaks of its descendants running that solver, its ranks (an
    upper bound of their joint peak, should they peak at different times).
    """
    if ranks_of is not None:
        ranks = [r for r in _descendants(pid) if _command(r) == ranks_of[:15]]
        peaks = [_peak_memory_mb(r) for r in ranks]
        return sum(peaks) if peaks and all(math.isfinite(m) for m in peaks) else math.nan
    try:
        for line in open(f"/proc/{pid}/status"):
            if line.startswith("VmHWM:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        pass
    return math.nan


def _descendants(pid: int) -> list[int]:
    """Every process below ``pid`` (from /proc/<pid>/task/<tid>/children)."""
    found, todo = [], [pid]
    while todo:
        parent = todo.pop()
        try:
            tasks = os.listdir(f"/proc/{parent}/task")
        except OSError:
            continue
        for task in tasks:
            try:
                children = [int(c) for c in
                            open(f"/proc/{parent}/task/{task}/children").read().split()]
            except OSError:
                continue
            found += children
            todo += children
    return found


def _command(pid: int) -> str:
    """A process's name as the kernel keeps it (its first 15 characters)."""
    try:
        return open(f"/proc/{pid}/comm").read().strip()
    except OSError:
        return ""


def _or_nan(x: float) -> float:
    """Sort key that ranks NaN lowest (max of a measured value and "unknown")."""
    return -math.inf if math.isnan(x) else x


def _aligned_stretches(case: Path, start: float, end: float, dt: float
                       ) -> list[tuple[float, float | None]]:
    """``(end time, write interval or None)`` of each stretch from start to end.

    One stretch when both ends lie on the write grid (or writes are not
    controlled by run time); else up to three: to the first grid time, on
    the grid, and from the last grid time to ``end``. ``dt``: the grid's
    spacing (the scene's write interval).
    """
    control = FoamFile(case / "system" / "controlDict")
    if str(control.get("writeControl")) not in ("adjustableRunTime", "runTime"):
        return [(end, None)]
    tol = 1e-6 * dt
    first = math.ceil(start / dt - 1e-6) * dt
    last = math.floor(end / dt + 1e-6) * dt
    if first > end - tol:           # no grid time up to the end: one short stretch
        return [(end, None if abs(end - start - dt) <= tol else end - start)]
    out: list[tuple[float, float | None]] = []
    if first - start > tol:
        out.append((first, first - start))
    if last - first > tol:
        out.append((last, None))
    if end - last > tol:
        out.append((end, end - last))
    return out


def _set_write_interval(case: Path, interval: float) -> None:
    with FoamFile(case / "system" / "controlDict") as control:
        control["writeInterval"] = float(f"{interval:.10g}")


def _set_start(case: Path, resume_from: float | None, end_time: float | None) -> None:
    control = FoamFile(case / "system" / "controlDict")
    with control:
        control["startFrom"] = "latestTime" if resume_from else "startTime"
        if end_time is not None:
            control["endTime"] = end_time
        if resume_from:
            # A time written on a stop signal can carry more digits than
            # timePrecision (the solver widens it to name the folder); read
            # back with fewer, its name is not found ("cannot find file").
            name = time_folder(case, resume_from).name
            digits = len(name.replace("-", "").replace(".", "").lstrip("0"))
            if digits > int(control.get("timePrecision", 6)):
                control["timePrecision"] = digits


#: set by :func:`request_stop`: no solver is started after it
_STOP_REQUESTED = False


def request_stop(signum: int | None = None, _frame=None) -> None:
    """A signal handler: :func:`run_case` starts no solver (and no further stretch) after it.

    Installed by a pool's workers, so that a stop forwarded to one between
    two solver runs (a write-grid stretch, a decomposition) ends its task
    cleanly; during a solver run the run's own handler stops it.
    """
    global _STOP_REQUESTED
    _STOP_REQUESTED = True


def solver_commands(case: Path, solver: str, n_procs: int) -> tuple[list[list[str]], list[str]]:
    """(preparation commands, solver command)."""
    if n_procs <= 1:
        return [], [solver]
    prep = []
    if not (case / "processor0").is_dir():
        prep.append(["decomposePar", "-force"])
    mpirun = ["mpirun", "-np", str(n_procs)]
    if os.geteuid() == 0:
        mpirun.append("--allow-run-as-root")
    mpirun += ["--oversubscribe"] if n_procs > (os.cpu_count() or 1) else []
    return prep, [*mpirun, solver, "-parallel"]


def set_aside_incomplete(case: Path) -> list[Path]:
    """Rename newest time folders with fewer fields than the one before to ``<time>.incomplete``.

    A run killed while writing (the machine or its user going away) can leave
    a time with only some of its fields; resuming from it fails. Such a time
    is kept, renamed, and the run resumes from the newest complete one. The
    first written time is compared with the phase fractions, velocities and
    pressure of ``0/`` (not every field of ``0/`` is written again).
    """
    moved = []
    while True:
        times = [t for t in written_times(case) if t > 0]
        if not times:
            return moved
        newest = time_folder(case, times[-1])
        if len(times) > 1:
            needed = {f.name for f in time_folder(case, times[-2]).iterdir() if f.is_file()}
        else:
            zero = case / "0"
            needed = {f.name for f in zero.iterdir() if f.is_file() and f.name.startswith(
                ("alpha.", "U.", "p"))} if zero.is_dir() else set()
        if needed <= {f.name for f in newest.iterdir() if f.is_file()}:
            return moved
        target = newest.with_name(newest.name + ".incomplete")
        shutil.rmtree(target, ignore_errors=True)
        newest.rename(target)
        moved.append(target)


class Tee:
    """A text stream writing (and flushing) every line to several streams.

    ``drum-case run`` prints its progress to the terminal and to the case's
    ``log.drum-case``: whoever started it (a sweep, foamlib, ``nohup``), the
    progress of a case can be read in the case.
    """

    def __init__(self, *streams):
        self.streams = streams

    def write(self, text: str) -> int:
        for stream in self.streams:
            stream.write(text)
            stream.flush()
        return len(text)

    def flush(self) -> None:
        for stream in self.streams:
            stream.flush()


def run_case(case: Path, resume: bool = True, end_time: float | None = None,
             progress_every: float = 10.0, out=sys.stdout,
             note: Callable[[], str] | None = None, align_writes: bool = True,
             eta_end: float | tuple[float, ...] | None = None) -> int:
    """Run (or resume) the solver of a generated case; return 0 on success.

    Parameters
    ----------
    case : Path
        A generated case with its mesh and initial fields (``Allrun -mesh``).
    resume : bool
        Continue from the latest written time (default), else start at 0.
    end_time : float, optional
        Override ``endTime`` in ``system/controlDict``.
    progress_every : float
        Seconds between progress lines.
    note : callable, optional
        Text appended to each progress line (e.g. the latest mixing index).
    eta_end : float or tuple of float, optional
        The simulated time(s) the progress line's ETA counts to, when it is
        not this call's end (a run driven in stretches, :mod:`cases.steady`,
        gives its earliest stop and its cap); the line then names each.
    align_writes : bool
        Keep the written times on the case's write grid (multiples of
        ``writeInterval``) and write the end time. OpenFOAM counts write
        times from the time it starts at, so a run resumed from a time
        written on a stop signal would otherwise write at shifted times, and
        an end time off the grid would not be written at all: the run is
        split into stretches, the first and last with their own interval.
    """
    from cases.casefiles import read_scene

    case = Path(case).resolve()
    scene = read_scene(case)
    if scene.solver == "lammps":
        # a DEM case: LAMMPS, its restart files and its progress (cases/dem.py)
        from cases.dem import run_dem

        return run_dem(case, resume=resume, end_time=end_time, progress_every=progress_every,
                       out=out)
    driver = live_driver_pid(case)
    if driver is not None and driver != os.getpid():
        # two drivers on one case would write the same times and logs
        raise RunError(f"{case} is being run by process {driver}"
                       " (postProcessing/run_status.json): stop it or wait for it")
    if not (case / "constant" / "polyMesh" / "owner").exists():
        raise RunError(f"{case} has no mesh: run its Allrun (or Allrun -mesh) first")
    if not (case / "0").is_dir():
        raise RunError(f"{case} has no 0/ directory: run its Allrun -mesh first")
    solver = scene.solver
    check_solver(solver)
    status_path = case / "postProcessing" / "run_status.json"
    status_path.parent.mkdir(exist_ok=True)
    previous = run_status(case)

    if resume:
        for folder in set_aside_incomplete(case):
            print(f"{case.name}: {folder.name}: an incompletely written time, set aside",
                  file=out)
    times = written_times(case)
    latest = times[-1] if times else 0.0
    resume_from = latest if (resume and latest > 0) else None
    target = end_time if end_time is not None else float(
        FoamFile(case / "system" / "controlDict")["endTime"])
    _set_start(case, resume_from, end_time)
    if resume_from is not None and latest >= target - 1e-9:
        print(f"{case.name}: already at t = {latest:g} s >= endTime {target:g} s", file=out)
        if previous and previous.get("status") != "finished":
            # stopped after its last write reached the end (a signal then)
            previous.update(status="finished", message="", sim_time=latest)
            status_path.write_text(json.dumps(previous, indent=2) + "\n")
        return 0
    if align_writes:
        # the grid is the scene's, not the controlDict's: a run killed in a
        # short stretch leaves that stretch's interval in the controlDict
        grid = scene.write_interval
        stretches = _aligned_stretches(case, latest if resume_from else 0.0, target, grid)
        if stretches != [(target, None)]:
            try:
                for stop, interval in stretches:
                    _set_write_interval(case, interval or grid)
                    rc = run_case(case, resume=True, end_time=stop,
                                  progress_every=progress_every, out=out, note=note,
                                  align_writes=False, eta_end=eta_end)
                    if rc:
                        return rc
            finally:
                _set_write_interval(case, grid)
            return 0
        _set_write_interval(case, grid)

    status = RunStatus(solver=solver, start_time=latest if resume_from else 0.0,
                       sim_time=latest if resume_from else 0.0, end_time=target,
                       period=scene.period, pid=os.getpid(),
                       slurm_job=os.environ.get("SLURM_JOB_ID", ""))
    if resume_from:
        status.carry(previous)
    log_path = case / f"log.{solver}"
    status_path.write_text(json.dumps(asdict(status), indent=2) + "\n")   # "running"
    prep, cmd = solver_commands(case, solver, scene.n_procs)
    for c in prep:
        with open(case / f"log.{c[0]}", "w") as log:
            if subprocess.run(c, cwd=case, stdout=log, stderr=subprocess.STDOUT).returncode:
                raise RunError(f"{c[0]} failed, see {case / ('log.' + c[0])}")

    if _STOP_REQUESTED:
        status.status = "interrupted"
        status.message = f"stopped by a signal before the solver started, at t = {status.sim_time:g} s"
        status_path.write_text(json.dumps({**asdict(status), "revolutions": status.revolutions},
                                          indent=2) + "\n")
        print(f"{case.name}: {status.message}", file=sys.stderr)
        return 1
    mode = "a" if resume_from is not None and log_path.exists() else "w"
    tail: list[str] = []
    t0 = time.monotonic()
    last_print = 0.0
    with RotatingLog(log_path, mode) as log:
        if mode == "a":
            log.write(f"\n// ---- drum-case run: resumed from t = {latest:g} s ----\n")
        print(f"{case.name}: {' '.join(cmd)} from t = {status.sim_time:g} s to {target:g} s"
              f" ({target / scene.period:.2f} rev), log in {log_path.name}", file=out, flush=True)
        proc = subprocess.Popen(cmd, cwd=case, stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                                text=True, bufsize=1, start_new_session=True)
        # The solver runs in its own session (so a terminal's Ctrl-C reaches
        # only this driver, which then stops it cleanly); a SIGTERM or SIGHUP
        # sent to the driver must not leave it running unattended either.
        def _forward(signum, _frame):
            raise KeyboardInterrupt
        previous_handlers = {sig: signal.signal(sig, _forward)
                             for sig in (signal.SIGTERM, signal.SIGHUP)}
        # a fixed-step run prints no "deltaT =" line: the scene's step then
        dt = math.nan if scene.adjust_time_step else scene.delta_t
        # p_rgh solves since the last progress line, and those that ran to the cap
        solves = at_cap = 0
        try:
            assert proc.stdout is not None
            for line in proc.stdout:
                log.write(line)
                tail.append(line.rstrip())
                del tail[:-40]
                m = TIME.match(line)
                if m:
                    status.sim_time = float(m.group(1))
                    status.steps += 1
                    status.steps_total += 1
                    if status.steps % 50 == 1:
                        status.peak_memory_mb = max(
                            _peak_memory_mb(proc.pid, solver if scene.n_procs > 1 else None),
                            status.peak_memory_mb, key=_or_nan)
                    continue
                m = _DT.match(line)
                if m:
                    dt = float(m.group(1))
                if "Solving for p_rgh" in line:
                    m = SOLVING.search(line)
                    if m and m.group(1) == "p_rgh" and m.group(4):
                        solves += 1
                        at_cap += int(m.group(4)) >= scene.pressure_max_iterations
                problem = _diagnose(line, status.sim_time)
                if problem:
                    if "sigFpe" in line or "sigSegv" in line:
                        kind = ("floating-point exception" if "sigFpe" in line
                                else "segmentation fault")
                        context = _crash_context(tail)
                        problem = (f"{kind} at t = {status.sim_time:g} s"
                                   + (f": {context}" if context else ""))
                    elif "FOAM FATAL" in line:
                        # The solver prints its reason after this line and
                        # exits by itself: keep the reason, for the message.
                        problem += " " + _read_reason(proc.stdout, log)
                    status.status, status.message = "diverged", problem
                    os.killpg(proc.pid, signal.SIGTERM)
                    break
                now = time.monotonic()
                if status.steps and now - last_print >= progress_every:
                    last_print = now
                    _progress(status, now - t0, dt, out, note, eta_end,
                              _stalled(scene, solves, at_cap))
                    solves = at_cap = 0
        except KeyboardInterrupt:
            # A second signal (a pool's parent forwarding the one its workers
            # got too) must not cut short the wait for the write below.
            for sig in previous_handlers:
                signal.signal(sig, signal.SIG_IGN)
            # SIGUSR1 = the case's stopAtWriteNowSignal: write, then stop.
            os.killpg(proc.pid, signal.SIGUSR1)
            try:
                for line in proc.stdout:
                    log.write(line)
                    # the solver writes at the end of the step it is in:
                    # that step's time is the one written
                    m = TIME.match(line)
                    if m:
                        status.sim_time = float(m.group(1))
                        status.steps += 1
                        status.steps_total += 1
                proc.wait(timeout=120)
            except (subprocess.TimeoutExpired, OSError, ValueError):
                os.killpg(proc.pid, signal.SIGTERM)
            status.status = "interrupted"
            status.message = f"stopped by a signal at t = {status.sim_time:g} s (time written)"
        finally:
            for sig, handler in previous_handlers.items():
                signal.signal(sig, handler)
        rc = proc.wait()
    status.wall_seconds = time.monotonic() - t0
    status.wall_seconds_total += status.wall_seconds
    status.sim_seconds_total += status.sim_time - status.start_time
    status.log_tail = tail[-20:]
    if status.status == "running":
        if rc == 0:
            status.status = "finished"
        else:
            status.status = "failed"
            status.message = f"{solver} exited with code {rc} at t = {status.sim_time:g} s"
    if scene.n_procs > 1 and status.status == "finished":
        with open(case / "log.reconstructPar", "w") as log:
            subprocess.run(["reconstructPar", "-newTimes"], cwd=case, stdout=log,
                           stderr=subprocess.STDOUT, check=False)
    status_path.write_text(json.dumps({**asdict(status), "revolutions": status.revolutions},
                                      indent=2) + "\n")
    _progress(status, status.wall_seconds, dt, out, note, eta_end)
    if status.status != "finished":
        print(f"{case.name}: {status.status.upper()}: {status.message}\n"
              f"  the written times are kept (latest: {written_times(case)[-1:]});"
              f" see {log_path}", file=sys.stderr)
        return 1
    return 0


def _stalled(scene: Scene, solves: int, at_cap: int) -> str:
    """A progress line's note when half or more of ``solves`` p_rgh solves ran to the cap."""
    if not solves or at_cap < 0.5 * solves:
        return ""
    return (f"  p_rgh: {at_cap} of {solves} solves at the {scene.pressure_max_iterations}"
            f"-iteration cap (a residual floor above pressure_tolerance"
            f" {scene.pressure_tolerance:g}: a looser tolerance is cheaper)")


def _progress(status: RunStatus, wall: float, dt: float, out,
              note: Callable[[], str] | None = None,
              eta_end: float | tuple[float, ...] | None = None, stall: str = "") -> None:
    done = status.sim_time - status.start_time
    rate = wall / done if done > 0 else math.nan   # wall s per simulated s

    def eta(end: float) -> str:
        return format_seconds(rate * max(end - status.sim_time, 0.0) if done > 0 else math.nan)

    if eta_end is None:
        etas = eta(status.end_time)
    else:
        ends = (eta_end,) if isinstance(eta_end, (int, float)) else eta_end
        etas = ", ".join(f"{eta(end)} (to {end:g} s)" for end in ends)
    print(f"  t = {status.sim_time:9.4f} s  rev {status.revolutions:6.3f}"
          f"  dt = {dt:.2e} s  steps {status.steps:7d}  wall {format_seconds(wall)}"
          f"  {rate * status.period:8.0f} s/rev  ETA {etas}"
          + (f"  {note()}" if note else "") + stall, file=out, flush=True)
