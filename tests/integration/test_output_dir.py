"""`dynco build -o DIR` never deletes or overwrites a file it did not write."""
from __future__ import annotations

import subprocess

from dynco.compiler.cli import main
from dynco.compiler.output_dir import MANIFEST

TANK = """
model: Tank
parameters:
  A: {value: 2.0, unit: m^2}
  k: {value: 0.1, unit: m^2.5/s}
states:
  h: {start: 1.0, unit: m}
equations:
  - A*der(h) = -k*sqrt(h)
embedded: {dt: 0.01, method: rk4}
"""


def _build(path, out, *extra) -> int:
    return main(["build", str(path), "-o", str(out), *extra])


def test_build_into_the_model_folder_is_refused_and_deletes_nothing(write_model, tmp_path,
                                                                     capsys, monkeypatch):
    path = write_model(TANK)
    notes = tmp_path / "notes.txt"
    notes.write_text("mine")
    monkeypatch.chdir(tmp_path)
    assert _build(path, ".") == 2
    err = capsys.readouterr().err
    assert "refusing to write the build into" in err and "not written by a dynco build" in err
    assert path.read_text().startswith("model: Tank") and notes.read_text() == "mine"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["model.yaml", "notes.txt"]


def test_new_folder_then_rebuild_replaces_only_dynco_files(write_model, tmp_path, capsys):
    path = write_model(TANK)
    out = tmp_path / "out"
    assert _build(path, out) == 0
    written = {p.name for p in out.iterdir()}
    assert {"tank", "tank_model.c", MANIFEST} <= written
    assert subprocess.run([str(out / "tank"), "--stop-time", "1", "--output",
                           str(tmp_path / "r.csv")]).returncode == 0
    (out / "README.mine").write_text("kept")
    path.write_text(TANK.replace("value: 0.1", "value: 0.2"))
    assert _build(path, out) == 0
    assert (out / "README.mine").read_text() == "kept"
    assert "0.2" in (out / "tank_model.c").read_text()


def test_a_generated_file_edited_by_the_user_is_not_overwritten(write_model, tmp_path, capsys):
    path = write_model(TANK)
    out = tmp_path / "out"
    assert _build(path, out) == 0
    (out / "tank_model.c").write_text("/* my fix */\n")
    assert _build(path, out) == 2
    assert "was changed since dynco wrote it" in capsys.readouterr().err
    assert (out / "tank_model.c").read_text() == "/* my fix */\n"


def test_a_user_file_named_like_a_generated_one_is_not_overwritten(write_model, tmp_path,
                                                                     capsys):
    path = write_model(TANK)
    out = tmp_path / "emb"
    out.mkdir()
    (out / "tank.c").write_text("int mine;\n")
    assert _build(path, out, "--target", "embedded") == 2
    err = capsys.readouterr().err
    assert "not written by a dynco build" in err and "compiling" not in err
    assert (out / "tank.c").read_text() == "int mine;\n"
    assert sorted(p.name for p in out.iterdir()) == ["tank.c"]


def test_embedded_build_into_an_empty_folder_and_again(write_model, tmp_path, capsys):
    path = write_model(TANK)
    out = tmp_path / "emb"
    out.mkdir()
    assert _build(path, out, "--target", "embedded") == 0
    assert {"tank.c", "tank.h", "tank_host", "tank_cost.txt", MANIFEST} <= \
        {p.name for p in out.iterdir()}
    assert _build(path, out, "--target", "embedded", "--method", "euler") == 0
    assert "euler" in (out / "tank_cost.txt").read_text()


def test_switching_target_in_an_owned_folder_keeps_a_user_file_of_the_same_name(
        write_model, tmp_path, capsys):
    path = write_model(TANK)
    out = tmp_path / "out"
    assert _build(path, out) == 0
    (out / "tank.c").write_text("int mine;\n")
    assert _build(path, out, "--target", "embedded") == 2
    assert "tank.c exists and was not written by dynco" in capsys.readouterr().err
    assert (out / "tank.c").read_text() == "int mine;\n" and (out / "tank").is_file()
