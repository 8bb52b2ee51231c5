"""The benchmark bicycle (Meijaard, Papadopoulos, Ruina, Schwab 2007, Proc. R. Soc. A 463):
dynco's nonlinear Whipple model with rolling constraints (examples/bicycle/), linearised by
`dynco analyze`, against the paper's published linearised equations
M q'' + v C1 q' + (g K0 + v^2 K2) q = 0 in q = (lean, steer) (their eqs A 21-25 at the
benchmark parameters, Table 2), and its published weave and capsize speeds."""
from __future__ import annotations

import numpy as np
import pytest

from dynco.compiler import analyze
from tests.conftest import EXAMPLES

MODEL = EXAMPLES / "bicycle" / "benchmark_bicycle.yaml"
M = np.array([[80.81722, 2.31941332208709], [2.31941332208709, 0.29784188199686]])
C1 = np.array([[0.0, 33.86641391492494], [-0.85035641456978, 1.68540397397560]])
K0 = np.array([[-80.95, -2.59951685249872], [-2.59951685249872, -0.80329488458618]])
K2 = np.array([[0.0, 76.59734589573222], [0.0, 2.65431523794604]])
WEAVE, CAPSIZE = 4.292382, 6.024262  # their Table 2 (4.2924, 6.0243 to 4 decimals)


def published_eigenvalues(v: float, g: float = 9.81) -> np.ndarray:
    inverse = np.linalg.inv(M)
    state = np.block([[np.zeros((2, 2)), np.eye(2)],
                      [-inverse @ (g * K0 + v ** 2 * K2), -v * inverse @ C1]])
    return np.sort_complex(np.linalg.eigvals(state))


@pytest.mark.parametrize("v", [1.0, 3.0, 5.0, 8.0])
def test_eigenvalues_match_the_published_linearisation(v):
    poles = np.sort_complex(np.asarray(analyze(MODEL, params={"v": v}).linearisation.poles,
                                       dtype=complex))
    reference = published_eigenvalues(v)
    assert len(poles) == 4
    assert np.abs(poles - reference).max() < 1e-6 * np.abs(reference).max()


def test_weave_and_capsize_speeds():
    limit = analyze(MODEL, stability_limit="v").stability_limit
    low, high = next((a, b) for a, b in limit.intervals if a < 5 < b)
    assert round(low, 3) == round(WEAVE, 3) == 4.292
    assert round(high, 3) == round(CAPSIZE, 3) == 6.024
