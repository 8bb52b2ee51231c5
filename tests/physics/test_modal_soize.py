"""Soize & Le Fur's 5-DOF weakly nonlinear system (journal part 2, section 2): the
matrices built from the printed modal data, the printed eigenfrequencies from
`dynco analyze`, and the cubic stiffness against scipy on the physical equations
M X'' + C X' + K X + r(X) = 0 written out here. The random-excitation response is
tests/physics/test_noise_response.py."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from dynco.compiler import simulate
from dynco.compiler.pipeline import run
from tests.conftest import EXAMPLES, MODELS

MODEL = MODELS / "modal" / "soize_five_dof.yaml"
S = np.array([[0.208513, 0.333334, 0.301512, 0.447214, 0.447214],
              [0.208513, -0.333334, 0.301512, -0.447214, 0.447214],
              [0.625543, 0.577350, 0.522233, 0.447214, 0.0],
              [0.625543, 0.577350, -0.522233, -0.447214, 0.0],
              [0.361158, -0.333334, -0.522233, 0.447214, 0.774597]])
HZ = np.array([18.0, 20.0, 20.4, 22.0, 23.0])  # printed
DAMPING = np.array([4.5, 5.0, 5.13, 5.5, 5.8])
EPS = 1875.0
S_INV = np.linalg.inv(S)
MASS = S_INV.T @ S_INV
DAMPER = S_INV.T @ np.diag(DAMPING) @ S_INV
STIFFNESS = S_INV.T @ np.diag((2 * np.pi * HZ) ** 2) @ S_INV


def test_eigenfrequencies_are_the_printed_ones(analyze_json):
    lin = analyze_json(MODEL)["linearisation"]
    poles = np.array([complex(*p) for p in lin["poles"]])
    np.testing.assert_allclose(np.sort(np.abs(poles)) / (2 * np.pi), np.repeat(HZ, 2), rtol=1e-10)
    np.testing.assert_allclose(np.sort(-poles.real), np.repeat(DAMPING / 2, 2), rtol=1e-10)
    assert lin["states"] == [f"x{j}" for j in range(1, 6)] + [f"v{j}" for j in range(1, 6)]
    A = np.array(lin["A"])
    np.testing.assert_allclose(A[:5, 5:], np.eye(5), atol=1e-12)
    np.testing.assert_allclose(A[5:, :5], -np.linalg.solve(MASS, STIFFNESS), rtol=1e-9, atol=1e-6)
    np.testing.assert_allclose(A[5:, 5:], -np.linalg.solve(MASS, DAMPER), rtol=1e-9, atol=1e-9)
    # the modal outputs Q = S^-1 X: the modal matrix, inverted by dynco's linear solve
    np.testing.assert_allclose(np.array(lin["C"])[:, :5], S_INV, rtol=1e-9, atol=1e-12)


def test_cubic_coefficients_are_the_stiffness_diagonal():
    """The file's [K]_jj (used in r) are diag(S^-T Kt S^-1); the digest rounds them."""
    ode = run(MODEL, through="structure").system
    values = {p.name: float(p.value) for p in ode.parameters if p.value.is_number}
    file_diagonal = np.array([values[f"K{j}{j}"] for j in range(1, 6)])
    np.testing.assert_allclose(file_diagonal, np.diag(STIFFNESS), rtol=1e-10)
    np.testing.assert_allclose(file_diagonal, [150290, 28865, 68724, 20320, 24748], atol=0.5)
    assert np.linalg.norm(S, axis=0) == pytest.approx(np.ones(5), abs=1e-6)  # unit columns


def physical_free_decay(times: np.ndarray, start: np.ndarray, eps: float) -> np.ndarray:
    diagonal = np.diag(STIFFNESS)

    def rhs(t, z):
        x, v = z[:5], z[5:]
        force = -DAMPER @ v - STIFFNESS @ x - eps * diagonal * x**3
        return np.concatenate([v, np.linalg.solve(MASS, force)])
    done = solve_ivp(rhs, (0, times[-1]), np.concatenate([start, np.zeros(5)]),
                     method="DOP853", t_eval=times, rtol=1e-12, atol=1e-15)
    return done.y[:5]


def test_free_decay_with_cubic_stiffness_matches_scipy():
    start = np.array([0.005, 0, 0, 0, 0])
    responses = {}
    for eps in (EPS, 0.0):
        res = simulate(EXAMPLES / "modal" / "soize_free_decay.yaml", params={"sys.eps": eps})
        computed = np.stack([res[f"sys.x{j}"] for j in range(1, 6)])
        reference = physical_free_decay(res.time, start, eps)
        np.testing.assert_allclose(computed, reference, rtol=0, atol=1e-8)
        responses[eps] = computed
    assert np.abs(responses[EPS] - responses[0.0]).max() > 1e-3  # the cubic term matters
