"""The record of a case's run: its state, as ``postProcessing/run_status.json`` holds it.

Shared by the drivers of every kind of case (:mod:`cases.run` for
OpenFOAM, :mod:`cases.dem` for LAMMPS), below both, so that neither
imports the other. The record is read by :func:`postprocess.io.run_status`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path


def machine_boot() -> tuple[str, float]:
    """This machine's boot: its id and its start (seconds since the epoch); ("", inf) unknown.

    A machine here is rebooted between working days and its speed differs
    between boots by up to a factor of 2: wall times compare within a boot.
    """
    try:
        boot_id = Path("/proc/sys/kernel/random/boot_id").read_text().strip()
        btime = next(float(line.split()[1]) for line in Path("/proc/stat").read_text().splitlines()
                     if line.startswith("btime "))
    except (OSError, StopIteration, ValueError, IndexError):
        return "", math.inf
    return boot_id, btime


class RunError(RuntimeError):
    """The solver could not be started, or it diverged."""


@dataclass
class RunStatus:
    """What ``postProcessing/run_status.json`` records."""

    status: str = "running"          # running | finished | diverged | failed | interrupted
    solver: str = ""
    start_time: float = 0.0
    sim_time: float = 0.0
    end_time: float = 0.0
    period: float = 0.0
    steps: int = 0                    # this invocation
    steps_total: int = 0              # all invocations
    wall_seconds: float = 0.0         # this invocation
    wall_seconds_total: float = 0.0   # all invocations, from the previous status
    sim_seconds_total: float = 0.0
    message: str = ""
    pid: int = 0                      # the driver's process, while running
    slurm_job: str = ""               # the SLURM job it ran in, if any (SLURM_JOB_ID)
    #: the solver's peak resident memory (VmHWM) over all invocations [MB];
    #: in parallel the sum of the ranks' peaks (mpirun's children)
    peak_memory_mb: float = math.nan
    log_tail: list[str] = field(default_factory=list)
    #: the machine's boot this invocation ran in (:func:`machine_boot`)
    boot_id: str = field(default_factory=lambda: machine_boot()[0])
    #: the boots of all invocations, each once, in order; "" for invocations
    #: that recorded none (a resumed run's: :func:`carried_boots`)
    boots: list[str] = field(default_factory=lambda: [machine_boot()[0]])

    @property
    def revolutions(self) -> float:
        return self.sim_time / self.period if self.period else math.nan

    def carry(self, previous: dict) -> RunStatus:
        """Take a resumed run's totals over from its ``previous`` record.

        Parameters
        ----------
        previous
            The resumed run's last record (``run_status.json``); a field it
            lacks, or holds as null, counts as none.

        Returns
        -------
        RunStatus
            Itself, with the wall and simulated seconds, the steps, the peak
            memory and the boots of all earlier invocations
            (:func:`carried_boots`).

        Examples
        --------
        >>> s = RunStatus(boot_id="b").carry({"wall_seconds_total": 2.0, "steps": 3,
        ...                                   "boot_id": "a"})
        >>> s.wall_seconds_total, s.steps_total, s.boots
        (2.0, 3, ['a', 'b'])
        """
        self.wall_seconds_total = float(previous.get("wall_seconds_total") or 0.0)
        self.sim_seconds_total = float(previous.get("sim_seconds_total") or 0.0)
        memory = previous.get("peak_memory_mb")
        self.peak_memory_mb = math.nan if memory is None else float(memory)
        self.steps_total = int(previous.get("steps_total") or previous.get("steps") or 0)
        self.boots = carried_boots(previous, self.boot_id)
        return self


def carried_boots(previous: dict, boot_id: str) -> list[str]:
    """The boots of a resumed run's invocations: ``previous`` record's, then ``boot_id`` if new.

    A record from before boots were listed gives its own ``boot_id``, or ""
    (unknown) if it has none either: a run resumed across boots then lists
    more than one, and its wall time is not one boot's.

    Examples
    --------
    >>> carried_boots({"boots": ["a"], "boot_id": "a"}, "a")
    ['a']
    >>> carried_boots({"boot_id": "a"}, "b")
    ['a', 'b']
    >>> carried_boots({}, "b")
    ['', 'b']
    """
    boots = list(previous.get("boots") or [previous.get("boot_id", "")])
    return boots if boot_id in boots else boots + [boot_id]


def format_seconds(s: float) -> str:
    """A duration as ``1h02m`` or ``3m07s``; ``?`` when unknown."""
    if not math.isfinite(s):
        return "?"
    s = int(round(s))
    h, rem = divmod(s, 3600)
    m, sec = divmod(rem, 60)
    return f"{h}h{m:02d}m" if h else f"{m}m{sec:02d}s"
