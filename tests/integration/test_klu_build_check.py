"""KLU asked for (the experiment's `linear_solver: klu`, or `--linear-solver klu` /
`linear_solver="klu"`) where the toolchain cannot link it is refused at build time with the
install command, before gcc runs; an executable built without KLU is not handed out for a
KLU run."""
from __future__ import annotations

import dataclasses

import pytest

from dynco.compiler import api, build
from dynco.dsl.source import DyncoError, SourceLoc

DECAY = "model: Decay\nstates:\n  x: {start: 1}\nequations:\n  - der(x) = -x\n"
real_sundials = build.find_sundials


def without_klu(monkeypatch) -> None:
    monkeypatch.setattr(build, "find_sundials",
                        lambda: dataclasses.replace(real_sundials(), klu=None))


def test_an_experiment_asking_klu_without_klu_is_refused_before_gcc(write_model, monkeypatch):
    path = write_model(DECAY + "experiment: {linear_solver: klu}\n")
    without_klu(monkeypatch)
    before = build.compiler_seconds()
    with pytest.raises(DyncoError) as error:
        api.build_model(path)
    assert error.value.loc.file == str(path)
    assert "KLU" in error.value.message
    assert "sudo apt-get install libsuitesparse-dev" in error.value.hint
    assert build.compiler_seconds() == before


@pytest.mark.parametrize("output", [None, "file"])
def test_a_run_asking_klu_without_klu_is_refused(output, write_model, monkeypatch, tmp_path):
    path = write_model(DECAY)
    without_klu(monkeypatch)
    with pytest.raises(DyncoError, match="KLU"):
        api.simulate(path, linear_solver="klu",
                     output=None if output is None else tmp_path / "out.csv")


def test_only_a_build_with_klu_in_it_passes_the_link_check(write_model, monkeypatch):
    if real_sundials().klu is None:
        pytest.skip("this machine has no KLU to link")
    where = SourceLoc("test")
    build.check_klu_linked(api.build_model(write_model(DECAY, "with.yaml")), where)
    without_klu(monkeypatch)
    built_without = api.build_model(write_model(DECAY, "without.yaml"))
    with pytest.raises(DyncoError, match="built without it"):
        build.check_klu_linked(built_without, where)
