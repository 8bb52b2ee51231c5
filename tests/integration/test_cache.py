"""The build cache never runs an out-of-date model."""
from __future__ import annotations

import math

from dynco.compiler.api import simulate
from tests.unit.structure.test_index_reduction import PRESCRIBED_POSITION

LOOP = """
model: Loop
parameters:
  w: {value: 1, unit: 1/s}
components:
  ctrl: {model: hydraulic/p_controller}
inputs:
  r: {value: 0, unit: m}
states:
  y: {start: 1, unit: m}
connect:
  - y -> ctrl.y
  - r -> ctrl.yd
equations:
  - der(y) = w*ctrl.u
experiment: {stop_time: 1, rtol: 1e-10, atol: 1e-12}
"""

LOCAL_CONTROLLER = """
model: PController
parameters:
  P: {value: 0.5, unit: 1}
inputs:
  y:  {unit: m}
  yd: {unit: m}
outputs:
  u: {expr: P*(yd - y), unit: m}
"""


def _final(path) -> float:
    return float(simulate(path).y[-1])


def test_a_local_file_that_now_shadows_the_library_model_is_used(write_model, tmp_path):
    path = write_model(LOOP)
    assert math.isclose(_final(path), math.exp(-4e-3), rel_tol=1e-8)  # the library's P
    (tmp_path / "hydraulic").mkdir()
    (tmp_path / "hydraulic" / "p_controller.yaml").write_text(LOCAL_CONTROLLER)
    assert math.isclose(_final(path), math.exp(-0.5), rel_tol=1e-8)
    (tmp_path / "hydraulic" / "p_controller.yaml").unlink()
    assert math.isclose(_final(path), math.exp(-4e-3), rel_tol=1e-8)


def test_an_edited_component_file_is_rebuilt(write_model, tmp_path):
    (tmp_path / "ctrl.yaml").write_text(LOCAL_CONTROLLER)
    path = write_model(LOOP.replace("hydraulic/p_controller", "ctrl"))
    assert math.isclose(_final(path), math.exp(-0.5), rel_tol=1e-8)
    (tmp_path / "ctrl.yaml").write_text(LOCAL_CONTROLLER.replace("0.5", "0.25"))
    assert math.isclose(_final(path), math.exp(-0.25), rel_tol=1e-8)


MOVED_MASS = PRESCRIBED_POSITION.replace("s: {start: 0,", "s: {start: 0.25,")


def test_a_cache_hit_prints_the_warnings_of_the_build(write_model):
    """s(0) = 0.25 cannot be honoured (s = A sin(omega t)): said at the build and again at
    every run from the cache, which still imports no sympy."""
    import subprocess
    import sys
    path = write_model(MOVED_MASS)
    warning = f"{path}:7:3: warning: the start value 0.25 of s cannot be honoured"
    code = ("import sys; from dynco.compiler.api import build_model; "
            f"build_model({str(path)!r}); print('sympy' in sys.modules)")
    runs = [subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
            for _ in range(2)]
    assert [r.returncode for r in runs] == [0, 0], runs[-1].stderr
    assert [r.stdout.strip() for r in runs] == ["True", "False"]  # built, then a hit
    for done in runs:
        assert done.stderr.count(warning) == 1, done.stderr


def test_simulate_with_a_plot_from_the_cache_imports_no_sympy(write_model, tmp_path):
    """The plot's title and unit labels come from the cache entry on a hit: the second
    `dynco simulate --plot` reads no model (no sympy), and labels the axes as the first."""
    import subprocess
    import sys
    path = write_model(LOOP)
    code = ("import sys; from dynco.compiler.cli import main; "
            f"main(['simulate', {str(path)!r}, '--output', {str(tmp_path / 'r.csv')!r}, "
            f"'--plot', sys.argv[1]]); print('sympy' in sys.modules)")
    runs = [subprocess.run([sys.executable, "-c", code, str(tmp_path / f"{k}.png")],
                           capture_output=True, text=True) for k in range(2)]
    assert [r.returncode for r in runs] == [0, 0], runs[-1].stderr
    assert [r.stdout.strip() for r in runs] == ["True", "False"]  # built, then a hit
    assert (tmp_path / "0.png").read_bytes() == (tmp_path / "1.png").read_bytes()


def test_the_cache_entry_holds_the_name_and_units(write_model):
    from dynco.compiler import cache
    path = write_model(LOOP)
    simulate(path, output=path.with_suffix(".csv"))
    name, units = cache.recorded_signals(path, cache.SIMULATION)
    assert name == "Loop" and units["y"] == "m" and units["ctrl.u"] == "m"


def test_a_cache_hit_imports_no_build_only_modules(write_model):
    """A hit neither compiles nor writes a scratch folder: tempfile, shutil (with its
    compression modules) and concurrent.futures stay unimported, as sympy does."""
    import subprocess
    import sys
    path = write_model(LOOP)
    heavy = ("tempfile", "shutil", "concurrent.futures", "sympy")
    code = ("import sys; from dynco.compiler.api import build_model; "
            f"build_model({str(path)!r}); print([m for m in {heavy!r} if m in sys.modules])")
    runs = [subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
            for _ in range(2)]
    assert [r.returncode for r in runs] == [0, 0], runs[-1].stderr
    assert runs[-1].stdout.strip() == "[]"
