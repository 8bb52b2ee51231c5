"""Frequency responses of modal models (`dynco analyze --frf`) against the papers' numbers
and closed forms written here: the flexible wing's structure (journal part 1, paper 4:
printed natural frequencies), and Den Hartog's optimum absorber, the single-DOF case of the
viscoelastic-neutralizer paper (paper 5), whose plate data are not printed."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import brentq

from dynco.compiler import analyze
from tests.conftest import MODELS

WING = MODELS / "modal" / "flexible_wing_structure.yaml"
ABSORBER = MODELS / "modal" / "den_hartog_absorber.yaml"
L, MASS, J0, EI, GJ, ZETA = 10.0, 10.0, 15.0, 3.686e5, 2.493e5, 0.005  # printed; zeta chosen
PRINTED_BENDING = [6.75, 42.30, 118.45, None, 383.75]  # "w_b4" = 383.75 is the 5th mode
PRINTED_TORSION = [20.26, 60.79, 101.25]


def cantilever_bending() -> np.ndarray:
    """Euler-Bernoulli cantilever: roots of cos(bL) cosh(bL) = -1, w = (bL)^2 sqrt(EI/(m L^4))."""
    roots = [brentq(lambda b: np.cos(b) * np.cosh(b) + 1, (n - 0.5) * np.pi - 1, (n - 0.5) * np.pi + 1)
             for n in range(1, 6)]
    return np.array(roots) ** 2 * np.sqrt(EI / (MASS * L**4))


def fixed_free_torsion() -> np.ndarray:
    return (2 * np.arange(1, 4) - 1) * np.pi / (2 * L) * np.sqrt(GJ / J0)


def modal_sum(omega: np.ndarray, frequencies: np.ndarray, tip: np.ndarray, inertia: float
              ) -> np.ndarray:
    """Tip response to a tip load: sum of tip^2 / (inertia (w_n^2 - w^2 + 2 i zeta w_n w))."""
    w = omega[:, None]
    return (tip**2 / (inertia * (frequencies**2 - w**2 + 2j * ZETA * frequencies * w))).sum(1)


def peak(model, channel: tuple[str, str], around: float) -> float:
    frf = analyze(model, inputs=[channel[0]], outputs=[channel[1]],
                  frf=f"{0.97 * around}:{1.03 * around}:201").frf
    return frf.channels[0].peak_frequency


def test_wing_peaks_are_the_printed_natural_frequencies():
    bending, torsion = cantilever_bending(), fixed_free_torsion()
    for closed, printed, channel, tip, inertia in (
            (bending, PRINTED_BENDING, ("F", "v_tip"), 2.0 * (-1.0) ** np.arange(5), MASS * L),
            (torsion, PRINTED_TORSION, ("T", "theta_tip"), (-1.0) ** np.arange(3), J0 * L / 2)):
        for w, paper in zip(closed, printed):
            found = peak(WING, channel, w)
            fine = np.linspace(0.97 * w, 1.03 * w, 60001)
            reference = fine[np.argmax(np.abs(modal_sum(fine, closed, tip, inertia)))]
            assert found == pytest.approx(reference, rel=2e-6)
            assert found == pytest.approx(w, rel=3e-4)  # damping and the other modes
            if paper is not None:  # printed to 4 digits; 60.79 against 60.75 the largest gap
                assert found == pytest.approx(paper, rel=7e-4)


def test_wing_response_is_the_modal_sum():
    frf = analyze(WING, inputs=["F", "T"], outputs=["v_tip", "theta_tip"], frf="1:500:400").frf
    by_channel = {(c.input, c.output): c.values for c in frf.channels}
    omega = frf.frequencies
    bending = modal_sum(omega, cantilever_bending(), 2.0 * (-1.0) ** np.arange(5), MASS * L)
    torsion = modal_sum(omega, fixed_free_torsion(), (-1.0) ** np.arange(3), J0 * L / 2)
    np.testing.assert_allclose(by_channel["F", "v_tip"], bending, rtol=1e-8)
    np.testing.assert_allclose(by_channel["T", "theta_tip"], torsion, rtol=1e-8)
    assert np.abs(by_channel["F", "theta_tip"]).max() == 0  # no structural bend-twist coupling


def two_dof_receptance(omega: np.ndarray, mu: float, K: float = 1e4, M: float = 1.0
                       ) -> np.ndarray:
    """x1/F of the primary mass with Den Hartog's optimum absorber, by a complex solve."""
    ma, wp = mu * M, np.sqrt(K / M)
    ka = ma * (wp / (1 + mu)) ** 2
    ca = 2 * np.sqrt(3 * mu / (8 * (1 + mu) ** 3)) * ma * wp
    out = []
    for w in omega:
        dynamic = np.array([[K + ka - M * w**2 + 1j * w * ca, -ka - 1j * w * ca],
                            [-ka - 1j * w * ca, ka - ma * w**2 + 1j * w * ca]])
        out.append(np.linalg.solve(dynamic, [1.0, 0.0])[0])
    return np.array(out)


@pytest.mark.parametrize("mu", [0.1, 0.25])
def test_den_hartog_absorber_flattens_the_resonance_to_the_fixed_points(mu):
    frf = analyze(ABSORBER, inputs=["F"], outputs=["x_primary"], params={"mu": mu},
                  frf="50:150:1001").frf
    channel = frf.channels[0]
    np.testing.assert_allclose(channel.values, two_dof_receptance(frf.frequencies, mu),
                               rtol=1e-9)
    # optimum tuning: both fixed points at sqrt(1 + 2/mu) times the static deflection F/K;
    # Den Hartog's damping leaves the peaks just above them
    fixed_point = np.sqrt(1 + 2 / mu) / 1e4
    assert fixed_point < channel.peak_magnitude < 1.01 * fixed_point
    below = frf.frequencies < 100
    peaks = [channel.magnitude[below].max(), channel.magnitude[~below].max()]
    assert peaks == pytest.approx([fixed_point] * 2, rel=1e-2)
