"""A run's restart archive: carry a case to another checkout.

A checkout keeps no time directories (``cases/<scene>/`` is not in git, and
a fresh clone starts without it), so a scene that needs more wall time
than one sitting on a machine has would start over in every clone.
:func:`pack` writes what a resume and the reports need into one ``.tar.xz``
(about 1.2 MB for a 5456-cell three-phase case):

- the case's own files (``Allrun``, ``Allclean``, ``scene.json``,
  ``drum.geo``, ``system/``, ``constant/`` with the mesh, ``0.orig/``, ``0/``);
- its newest complete written time, whole: the run resumes from it;
- ``postProcessing/`` (run status, ``indices.csv``, ``bed.csv``, ``core.csv``
  of two solids, brought up to date with every time on disk first): the
  reports keep the rows of the times the archive leaves out
  (:func:`postprocess.io.rows_not_on_disk`), so the index series, the
  steady-state test and the summaries go on from where they were;
- ``log.drum-case``, the progress so far.

The reports' PNGs are left out (drawn again). A finished case is packed
too: another checkout then draws its figures and tables from it, or runs it
further, without running it again.

:func:`restore` unpacks it into a case folder that holds no run yet. The
solver's own logs, the older times and ``processor*`` folders are left out
(a decomposed case is reconstructed first; the resumed run decomposes again).
"""

from __future__ import annotations

import hashlib
import json
import shutil
import tarfile
from pathlib import Path

from cases.casefiles import scene_from_record
from cases.run import reached_end, set_aside_incomplete, written_times
from cases.scene import Scene, scene_differences
from cases.storage import THIN_KEEP, kept_when_thinned
from postprocess.io import RUN_STATUS, run_status, time_folder

#: files and folders of a case an archive always holds (when present)
CASE_ITEMS = ("Allrun", "Allclean", "scene.json", "drum.geo", "system", "constant", "0.orig", "0",
              "postProcessing", "log.drum-case")


class RestartError(RuntimeError):
    """An archive that cannot be written or restored where asked."""


def _newest_complete(case: Path) -> Path | None:
    """The newest written time beyond 0 that holds every field of the time before it."""
    set_aside_incomplete(case)
    times = [t for t in written_times(case) if t > 0]
    return time_folder(case, times[-1]) if times else None


def _update_reports(case: Path) -> None:
    """Measure every time on disk into ``bed.csv``, ``indices.csv`` and ``core.csv`` before most are left out.

    A run stopped before its Allrun reached the reports (or its first
    steady-state check) has no tables yet; the core series (two solids) is
    not one of Allrun's reports, and without it a resumed run's index would
    start at the archive's oldest time.
    """
    from postprocess.bed import BedError
    from postprocess.core import core_report
    from postprocess.io import CaseError
    from postprocess.mixing import mixing_report
    from postprocess.report import report

    try:
        report(case, maps=False)
    except (BedError, CaseError) as err:
        raise RestartError(f"{case}: its bed cannot be measured ({err})") from err
    for measure in (mixing_report, core_report):
        try:
            measure(case)
        except CaseError:       # one solid: no mixing indices, no core
            pass


def _no_images(member: tarfile.TarInfo) -> tarfile.TarInfo | None:
    # the reports' PNGs are drawn again from the tables and the newest time
    return None if member.name.endswith(".png") else member


def pack(case: Path, archive: Path, thinned_from: float | None = None,
         keep: tuple[str, ...] = THIN_KEEP) -> Path:
    """Write ``case``'s restart archive to ``archive`` (a ``.tar.xz``).

    With ``thinned_from`` [s], the written times from then on before the
    newest go in too, thinned to the fields ``keep`` names (default the
    solids fractions, :data:`cases.storage.THIN_KEEP`): what a window mean
    of the maps needs (``scripts/speed_error.py``) when its run stops inside
    the window; with the velocities too, what ``scripts/dem_compare.py``
    measures of a DEM case at every time.

    Raises
    ------
    RestartError
        When the case has no ``scene.json`` (not a generated case) or its
        run is going on (``postProcessing/run_status.json`` says running).
    """
    case = Path(case)
    if not (case / "scene.json").is_file():
        raise RestartError(f"{case} is not a generated case (no scene.json)")
    if run_status(case).get("status") == "running":
        from postprocess.io import live_driver_pid

        if live_driver_pid(case) is not None:
            raise RestartError(f"{case} is running: stop it (its time is written) before packing")
    if (case / "processor0").is_dir():
        # a decomposed run stopped by a signal wrote its newest time in the
        # processor folders alone (cases.run reconstructs finished runs only)
        import subprocess

        with open(case / "log.reconstructPar", "w") as log:
            if subprocess.run(["reconstructPar", "-newTimes"], cwd=case, stdout=log,
                              stderr=subprocess.STDOUT).returncode:
                raise RestartError(f"{case}: reconstructPar failed, see log.reconstructPar")
    newest = _newest_complete(case)
    _update_reports(case)
    archive = Path(archive)
    archive.parent.mkdir(parents=True, exist_ok=True)
    partial = archive.with_name(archive.name + ".part")
    with tarfile.open(partial, "w:xz") as tar:
        for name in CASE_ITEMS:
            if (case / name).exists():
                tar.add(case / name, arcname=name, filter=_no_images)
        if newest is not None:
            tar.add(newest, arcname=newest.name)
            if thinned_from is not None:
                _add_thinned(tar, case, thinned_from, float(newest.name), keep)
    partial.replace(archive)        # never a half-written archive under the real name
    return archive


def _add_thinned(tar: tarfile.TarFile, case: Path, start: float, newest: float,
                 keep: tuple[str, ...] = THIN_KEEP) -> None:
    """Add the times in [``start``, ``newest``) with only the fields ``keep`` names."""
    for t in written_times(case):
        if start - 1e-9 <= t < newest - 1e-9 and t > 0:
            folder = time_folder(case, t)
            for field in sorted(folder.iterdir()):
                if field.is_file() and kept_when_thinned(field.name, keep):
                    tar.add(field, arcname=f"{folder.name}/{field.name}")


def restore(archive: Path, case: Path) -> float:
    """Unpack ``archive`` into ``case``; return the time the run resumes from.

    ``case`` may exist (freshly generated, say) but must hold no written time
    beyond 0: an archive never overwrites a run.
    """
    case = Path(case)
    if case.is_dir() and [t for t in written_times(case) if t > 0]:
        raise RestartError(f"{case} already holds a run (times {written_times(case)[-1:]});"
                           " not restoring over it")
    case.mkdir(parents=True, exist_ok=True)
    with tarfile.open(archive, "r:xz") as tar:
        for member in tar.getmembers():
            target = (case / member.name).resolve()
            if case.resolve() not in target.parents and target != case.resolve():
                raise RestartError(f"{archive}: member {member.name!r} lies outside the case")
        tar.extractall(case)
    times = [t for t in written_times(case) if t > 0]
    return times[-1] if times else 0.0


#: in a restored copy: the SHA-256 of the archive it was restored from
RESTORED_FROM = ".restored_from"


def restored_copy(archive: Path, target: Path) -> Path:
    """``archive`` restored into ``target``, once for each content of the archive.

    ``target`` holds a restored copy only: a copy of the same archive
    content (its :data:`RESTORED_FROM` stamp) is used as it is; a copy of an
    earlier content (a run since extended and packed again), or one without
    a stamp, is removed and restored again, so that it is never measured
    for the archive of today.
    """
    archive, target = Path(archive), Path(target)
    digest = hashlib.sha256(archive.read_bytes()).hexdigest()
    stamp = target / RESTORED_FROM
    if (target / "scene.json").exists() and stamp.exists() and stamp.read_text().strip() == digest:
        return target
    if target.exists():
        print(f"{target.name}: a copy of an earlier {archive.name}; restored again", flush=True)
        shutil.rmtree(target)
    restore(archive, target)
    stamp.write_text(digest + "\n")
    return target


def on_disk_or_restored(case: Path, archive: Path, workdir: Path) -> Path:
    """``case`` when it is on disk, else ``archive`` restored into ``workdir/<case name>``.

    For measuring a run another checkout made (:func:`restored_copy`: a copy
    is restored again when the archive has changed). Without either,
    ``case`` itself (the caller says it is missing).
    """
    case = Path(case)
    if (case / "scene.json").exists() or not Path(archive).exists():
        return case
    restored = Path(workdir) / case.name
    if not (restored / "scene.json").exists():
        print(f"{case.name}: not on disk; restored from {archive}", flush=True)
    return restored_copy(archive, restored)


def scene_changes(archive: Path, scene: Scene, ignore: tuple[str, ...] = ()) -> list[str]:
    """The parameters in which ``scene`` differs from the scene ``archive`` was packed from.

    A parameter the archive's record predates counts with its default of
    then (:func:`cases.casefiles.scene_from_record`). ``ignore``: parameters
    that may differ (``end_time``, for a run to be extended).
    """
    with tarfile.open(archive, "r:xz") as tar:
        member = tar.extractfile("scene.json")
        if member is None:
            raise RestartError(f"{archive} holds no scene.json")
        then = scene_from_record(json.load(member))
    return sorted(scene_differences(then, scene, ignore))


def restore_scene(archive: Path, case: Path, scene: Scene, ignore: tuple[str, ...] = ()) -> float:
    """Restore ``archive`` into ``case`` if it was packed from ``scene``; the resume time.

    Resuming a run under changed parameters would mix two scenes: an
    archive of another scene is refused, naming the changed parameters
    (those in ``ignore`` aside).
    """
    changed = scene_changes(archive, scene, ignore)
    if changed:
        raise RestartError(f"{archive} was packed from another {scene.name!r}: parameter"
                           f"{'s' if len(changed) > 1 else ''} {', '.join(map(repr, changed))}"
                           " changed since; delete the archive to start over")
    return restore(archive, case)


def restore_or_start_over(archive: Path, case: Path, scene: Scene,
                          ignore: tuple[str, ...] = ()) -> str | None:
    """Restore ``case`` from ``archive`` when the case is not on disk and the archive is.

    Returns what was done, as a line to print, or None (nothing to do). An
    archive packed from another scene (those in ``ignore`` aside) is not
    restored, and the case folder is removed, to start over.
    """
    import shutil

    if (Path(case) / "scene.json").exists() or not Path(archive).exists():
        return None
    try:
        t = restore_scene(archive, case, scene, ignore)
        return f"{Path(case).name}: restored from {archive}, resumes from t = {t:g} s"
    except RestartError as err:
        shutil.rmtree(case, ignore_errors=True)
        return f"{Path(case).name}: starts over: {err}"


def _same_run(archive: Path, case: Path) -> bool:
    """Whether ``archive`` holds the run as ``case`` has it now: the same scene, status and time.

    (A run started over under a changed scene can end at the same time as
    the one archived.)
    """
    with tarfile.open(archive, "r:xz") as tar:
        try:
            status = tar.extractfile(RUN_STATUS.as_posix())
            scene = tar.extractfile("scene.json")
        except KeyError:
            return False
        then = json.load(status) if status is not None else {}
        then_scene = json.load(scene) if scene is not None else None
    now = run_status(case)
    record = Path(case) / "scene.json"
    now_scene = json.loads(record.read_text()) if record.is_file() else None
    return (then_scene == now_scene
            and all(then.get(k) == now.get(k) for k in ("status", "sim_time")))


def carry_over(case: Path, archive: Path, thinned_from: float | None = None,
               skip_unchanged: bool = False, keep: tuple[str, ...] = THIN_KEEP) -> str | None:
    """After a run: pack the case into ``archive`` if it stopped or reached its end.

    A stopped run's archive lets another checkout resume it; a finished
    one's lets it draw the figures and tables, or run the case further,
    without running it again. With ``skip_unchanged``, an archive that holds
    the run's scene, status and time as they are is kept (a restored case measured
    again is not packed again). ``keep``: the fields of the thinned times,
    as :func:`pack`. Returns what was done, as a
    line to print, or None (a run that failed or diverged is not packed:
    resumed, it would fail again).
    """
    if not (reached_end(case) or run_status(case).get("status") == "interrupted"):
        return None
    archive = Path(archive)
    if skip_unchanged and archive.exists() and _same_run(archive, case):
        return None
    archive = pack(case, archive, thinned_from, keep)
    state = "finished" if reached_end(case) else "stopped"
    return (f"{Path(case).name}: {state}; archive {archive} ({archive.stat().st_size / 1e6:.1f}"
            " MB): commit it to resume or redraw elsewhere")
