"""The maglev beam magnet and its 3 kHz gap controller on the embedded target."""
from __future__ import annotations

import math
import subprocess

import numpy as np
import pytest

from dynco.compiler import simulate
from dynco.compiler.api import read_csv
from dynco.compiler.targets.embedded.build import build_embedded
from dynco.compiler import pipeline
from dynco.compiler.targets.embedded.stability import jacobian_at_start
from tests.conftest import EXAMPLES, MODELS

MU0, A, C, N = 4 * math.pi * 1e-7, 0.03, 0.06, 1300
Z0, I0, G, R, POLE = 5e-3, 0.7, 9.81, 10.0, 250.0
KP, KD, TF, VE0 = 2470.3, 34.142, 1e-3, 7.0
K1 = MU0 * A * C * N**2 / 2
MASS = K1 * (I0 / Z0) ** 2 / G


def run(build, *args: str):
    csv = build.out_dir / "run.csv"
    subprocess.run([str(build.host), *args, "--output", str(csv)], check=True)
    return read_csv(csv)


def test_open_loop_magnet_grows_with_sqrt_2g_over_z0(tmp_path):
    build = build_embedded(MODELS / "maglev" / "beam_magnet.yaml", tmp_path / "plant",
                           measure=False, method="rk4", dt=1 / 3000)
    growing = [m.eigenvalue for m in build.stability.growing_modes]
    assert len(growing) == 1
    assert growing[0].real == pytest.approx(math.sqrt(2 * G / Z0), rel=1e-9)


def test_closed_loop_jacobian_matches_the_hand_linearisation(write_model):
    path = write_model(f"""
    model: AtEquilibrium
    components:
      magnet: {{model: {MODELS / 'maglev' / 'beam_magnet.yaml'}}}
      ctrl:   {{model: {MODELS / 'maglev' / 'gap_controller.yaml'}}}
    connect:
      - magnet.z -> ctrl.gap
      - ctrl.Ve -> magnet.Ve
    """)
    computed = jacobian_at_start(pipeline.run(path).derived)
    # states z, v, i, zf; F = k1 (i/z)^2, Ve = Ve0 + kp (z - z0) + kd (z - zf)/Tf
    dF_dz, dF_di = -2 * K1 * I0**2 / Z0**3, 2 * K1 * I0 / Z0**2
    dVe_dz, dVe_dzf = KP + KD / TF, -KD / TF
    expected = np.array([
        [0, 1, 0, 0],
        [-dF_dz / MASS, 0, -dF_di / MASS, 0],
        [POLE / R * dVe_dz, 0, -POLE, POLE / R * dVe_dzf],
        [1 / TF, 0, 0, -1 / TF]])
    np.testing.assert_allclose(computed, expected, rtol=1e-9, atol=1e-9)
    assert np.linalg.eigvals(computed).real.max() < 0
    # the model's mass, seen through dv'/di: the digest's 37.5 N at (0.7 A, 5 mm)
    assert -dF_di / computed[1, 2] == pytest.approx(3.82, abs=5e-3)


def test_levitation_at_3khz_in_float_settles_at_the_design_point(tmp_path):
    build = build_embedded(EXAMPLES / "maglev" / "beam_levitation.yaml", tmp_path / "loop",
                           measure=False, strict=True)
    assert build.options.real == "float" and build.options.dt == pytest.approx(1 / 3000)
    result = run(build)
    assert result.time[-1] == pytest.approx(0.5, rel=1e-6)
    assert abs(result.voltage).max() <= 55.0
    # the equilibrium: k1 (i/z)^2 = m g at the reference gap, i = Ve0 / R
    assert result.gap[-1] == pytest.approx(Z0, abs=1e-7)
    assert result.current[-1] == pytest.approx(VE0 / R, abs=1e-4)


def test_controller_for_the_board_is_backward_euler_of_the_filter(tmp_path):
    build = build_embedded(EXAMPLES / "maglev" / "gap_controller_3khz.yaml", tmp_path / "mcu",
                           measure=False)
    inputs = tmp_path / "gap.csv"
    inputs.write_text("time,gap\n0,5.2e-3\n")
    result = run(build, "--inputs", str(inputs), "--steps", "30")
    h, gap = 1 / 3000, 5.2e-3
    zf, expected = Z0, []
    for _ in range(30):
        zf = (zf + h / TF * gap) / (1 + h / TF)  # (zf1 - zf0)/h = (gap - zf1)/Tf
        expected.append(VE0 + KP * (gap - Z0) + KD * (gap - zf) / TF)
    np.testing.assert_allclose(result.Ve[1:], expected, rtol=2e-5)


def test_embedded_loop_agrees_with_cvode_and_converges_at_first_order(tmp_path):
    """CVODE (rtol 1e-9) is the reference for the 1 mm disturbance response. The loop's
    linearly implicit Euler is first order: with h |lambda| ~ 0.08 for the fastest design
    pole its error is a few per cent of the transient, and halving h halves it."""
    example = EXAMPLES / "maglev" / "beam_levitation.yaml"
    reference = simulate(example, rtol=1e-9, atol=1e-12)
    transient = np.abs(reference.gap - reference.gap[-1]).max()
    errors = []
    for dt in (1 / 3000, 1 / 6000):
        loop = run(build_embedded(example, tmp_path / f"loop{round(1 / dt)}", measure=False,
                                  dt=dt))
        gap = np.interp(reference.time, loop.time, loop.gap)
        errors.append(np.abs(gap - reference.gap).max())
        assert gap[-1] == pytest.approx(reference.gap[-1], abs=1e-7)
    assert transient == pytest.approx(1e-3, rel=1e-3)
    assert errors[0] < 0.1 * transient
    assert errors[0] / errors[1] == pytest.approx(2.0, rel=0.2)
