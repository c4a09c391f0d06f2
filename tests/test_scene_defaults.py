"""One source of defaults: the scene table's [defaults] restate the Scene dataclass's."""

from __future__ import annotations

import dataclasses
import tomllib

from cases.scene import SCENES_FILE, Scene, load_scene, table_default_drift


def test_the_table_defaults_equal_the_dataclass_defaults():
    assert table_default_drift() == []


def test_a_default_changed_in_the_table_alone_is_named(tmp_path):
    text = SCENES_FILE.read_text().replace("friction_angle = 36.0", "friction_angle = 40.0", 1)
    path = tmp_path / "scenes.toml"
    path.write_text(text)
    assert table_default_drift(path) == ["friction_angle: [defaults] 40.0, Scene 36.0"]


def test_a_key_of_another_type_or_no_field_is_named(tmp_path):
    path = tmp_path / "scenes.toml"
    path.write_text('[defaults]\ncells = 5500.0\nface_momentum = 1\nwobble = 2\n')
    assert table_default_drift(path) == [
        "cells: [defaults] 5500.0, Scene 5500",
        "face_momentum: [defaults] 1, Scene True",
        "wobble: in [defaults] but no field of Scene with a default"]


def test_a_scene_takes_the_dataclass_default_of_every_value_it_does_not_set():
    own = set(tomllib.loads(SCENES_FILE.read_text())["scenes"]["monodisperse"])
    scene = load_scene("monodisperse")
    for field in dataclasses.fields(Scene):
        if field.default is not dataclasses.MISSING and field.name not in own:
            assert getattr(scene, field.name) == field.default, field.name


def test_an_older_scene_record_keeps_the_defaults_it_ran_with(tmp_path):
    """A scene.json written before a field existed reads with that field's old default."""
    import json

    from cases.generate import generate, read_scene

    case = generate(load_scene("monodisperse", cells=700), tmp_path / "c")
    record = json.loads((case / "scene.json").read_text())
    for key in ("face_momentum", "friction_pressure", "friction_i0", "pressure_max_iterations"):
        del record[key]
    (case / "scene.json").write_text(json.dumps(record))
    old = read_scene(case)
    assert (old.face_momentum, old.friction_pressure, old.friction_i0) == (False, "frictional",
                                                                            0.279)
    # GAMG's cap before it was a parameter: v1912's 1000 (the default is 200)
    assert old.pressure_max_iterations == 1000


def test_an_archive_of_an_older_default_cap_resumes_only_where_solver_controls_may_differ(
        tmp_path):
    """An archive whose record predates pressure_max_iterations ran with 1000:
    against a scene capped at 200 it differs in that solver control alone,
    which a study's resume ignores (RESUMABLE) and a benchmark's does not."""
    import io
    import json
    import tarfile
    from dataclasses import asdict

    from cases.restart import scene_changes
    from cases.scene import RESUMABLE, SOLVER_CONTROLS

    scene = load_scene("size", cells=1400, pressure_max_iterations=200)
    record = {k: v for k, v in asdict(scene).items() if k != "pressure_max_iterations"}
    archive = tmp_path / "run.tar.xz"
    data = json.dumps(record).encode()
    with tarfile.open(archive, "w:xz") as tar:
        info = tarfile.TarInfo("scene.json")
        info.size = len(data)
        tar.addfile(info, io.BytesIO(data))
    assert "pressure_max_iterations" in SOLVER_CONTROLS
    assert scene_changes(archive, scene) == ["pressure_max_iterations"]
    assert scene_changes(archive, scene, RESUMABLE) == []
    assert scene_changes(archive, load_scene("size", cells=1400, pressure_max_iterations=1000)) == []
    assert scene_changes(archive, load_scene("size", cells=1400)) == ["pressure_max_iterations"]
    # the outer correctors' pressure tolerance is a solver control too
    other = load_scene("size", cells=1400, pressure_max_iterations=200,
                       relaxed_outer_pressure=not scene.relaxed_outer_pressure)
    assert sorted(scene_changes(archive, other)) == ["pressure_max_iterations",
                                                      "relaxed_outer_pressure"]
    assert scene_changes(archive, other, RESUMABLE) == []
