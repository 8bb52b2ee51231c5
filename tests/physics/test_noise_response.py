"""Random response to band-limited noise (docs/model-format.md, "Noise inputs") against
the linear theory computed here: the stationary variance of x is the integral over the band
of |H(f)|^2 S, with H the receptance written from the model's matrices and S = rms^2 /
(high - low) the flat one-sided spectrum. Then Soize & Le Fur's 5-DOF system (journal part
2, section 2) under their narrow-band excitation 14-28 Hz, whose intensity and shape the
paper does not print (examples/modal/soize_random.yaml says what is chosen): linear
(eps = 0) against the theory, and with the cubic stiffness against the Gaussian stochastic
linearisation with constant coefficients (their method 1, SLMCC), iterated here."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad

from dynco.compiler import simulate
from tests.conftest import EXAMPLES
from tests.integration.test_noise import OSCILLATOR as SHORT_RUN
from tests.physics.test_modal_soize import DAMPER, EPS, MASS, STIFFNESS

OSCILLATOR = SHORT_RUN.replace("stop_time: 2, ", "stop_time: 100, ")
SOIZE = EXAMPLES / "modal" / "soize_random.yaml"
BAND, F_RMS = (14.0, 28.0), 10.0
SETTLE = 2.0  # s: the start from rest has decayed (slowest mode: e^(-2.25 t))


def mean_square(result, name: str) -> float:
    keep = result.time > SETTLE
    return float(np.mean(result[name][keep] ** 2))


def test_oscillator_variance_is_the_integral_of_the_receptance(write_model):
    m, c, k, low, high, rms = 1.0, 4.0, 15791.367, 10.0, 30.0, 2.0
    spectrum = rms**2 / (high - low)
    theory = quad(lambda f: spectrum / abs(k - m * (2 * np.pi * f) ** 2
                                           + 2j * np.pi * f * c) ** 2,
                  low, high, points=[np.sqrt(k / m) / (2 * np.pi)], limit=400)[0]
    assert "stop_time: 100" in OSCILLATOR
    result = simulate(write_model(OSCILLATOR), output=None)
    assert mean_square(result, "F") == pytest.approx(rms**2, rel=2e-2)
    assert mean_square(result, "x") == pytest.approx(theory, rel=4e-2)


def modal_variances(stiffness: np.ndarray) -> np.ndarray:
    """diag of the integral of H [B] H^* over the band, [B] = rms^2/(high - low) I."""
    f = np.linspace(*BAND, 14001)
    w = 2 * np.pi * f[:, None, None]
    H = np.linalg.inv(stiffness - w**2 * MASS + 1j * w * DAMPER)
    density = np.einsum("fij,fij->fi", H, H.conj()).real * F_RMS**2 / (BAND[1] - BAND[0])
    return np.trapezoid(density, f, axis=0)


def stochastic_linearisation() -> np.ndarray:
    """Variances of the equivalent linear system K + 3 eps diag(K_jj sigma_j^2) (Gaussian
    closure of r_j = eps K_jj x_j^3), by damped fixed-point iteration."""
    diagonal, variances = np.diag(STIFFNESS), modal_variances(STIFFNESS)
    for _ in range(200):
        new = modal_variances(STIFFNESS + np.diag(3 * EPS * diagonal * variances))
        if np.allclose(new, variances, rtol=1e-9):
            return new
        variances = 0.5 * (variances + new)
    raise AssertionError("the stochastic linearisation did not converge")


def soize_variances(eps: float) -> np.ndarray:
    result = simulate(SOIZE, params={"sys.eps": eps}, outputs_only=True)
    return np.array([mean_square(result, f"x{j}") for j in range(1, 6)])


def test_soize_linear_random_response_is_the_modal_theory():
    np.testing.assert_allclose(soize_variances(0.0), modal_variances(STIFFNESS), rtol=6e-2)


@pytest.mark.slow
def test_soize_cubic_stiffness_response_is_the_stochastic_linearisation():
    nonlinear, linear = soize_variances(EPS), modal_variances(STIFFNESS)
    assert np.all(nonlinear < 0.9 * linear)  # the hardening spring takes 14 to 43 %
    np.testing.assert_allclose(nonlinear, stochastic_linearisation(), rtol=7e-2)
