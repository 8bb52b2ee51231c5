"""z' by articulated bodies (features/multibody/articulated.py), used from
ARTICULATED_MIN_SPEEDS speeds on and forced here on small models: a branched planar tree,
a heavy top (three Euler-angle speeds at one joint) and a free body with six body-fixed
speeds, each against KanesMethod's M^-1 F; and its equations grow linearly with n."""
from __future__ import annotations

import numpy as np
import pytest

from dynco.compiler.pipeline import run
from dynco.dsl import load_model_file
from dynco.features.multibody import articulated
from tests.multibody_helpers import close, evaluate_accelerations
from tests.unit.features.multibody.test_composite import TREE, tree_dynco, tree_kane
from tests.unit.features.multibody.test_mechanics_kane import (
    FREE_BODY, HEAVY_TOP, free_body_kane, heavy_top_kane, kane_numeric, planar_chain_dynco)

RNG = np.random.default_rng(20261216)


@pytest.fixture
def always_articulated(monkeypatch):
    monkeypatch.setattr(articulated, "ARTICULATED_MIN_SPEEDS", 1)


def kane_accelerations(kane, values: dict) -> np.ndarray:
    mass, forcing = kane_numeric(kane, values)
    return np.linalg.solve(mass, forcing)


def test_branched_tree_matches_kane(always_articulated):
    n = len(TREE)
    masses, inertias, cgs = RNG.uniform(0.5, 3, n), RNG.uniform(0.01, 0.2, n), RNG.uniform(0.1, 0.6, n)
    model = tree_dynco(TREE, list(range(n)), masses, inertias, cgs).build()
    kane, q, u = tree_kane(TREE, list(range(n)), masses, inertias, cgs)
    for _ in range(2):
        qs, us = RNG.uniform(-np.pi, np.pi, n), RNG.uniform(-3, 3, n)
        state = {f"q{k}": qs[k] for k in range(n)} | {f"u{k}": us[k] for k in range(n)}
        ours = evaluate_accelerations(model, state, [f"u{k}" for k in range(n)])
        assert close(ours, kane_accelerations(kane, dict(zip(q, qs)) | dict(zip(u, us))), 1e-10)


def test_heavy_top_matches_kane(always_articulated, write_model):
    model = load_model_file(write_model(HEAVY_TOP))
    kane, q, u = heavy_top_kane()
    for _ in range(3):
        numbers = np.concatenate([RNG.uniform(-3, 3, 3), RNG.uniform(-5, 5, 3)])
        numbers[1] = RNG.uniform(0.2, 2.9)  # away from the Euler-angle singularity
        state = dict(zip(("psi", "theta", "phi", "dpsi", "dtheta", "dphi"), numbers))
        ours = evaluate_accelerations(model, state, ["dpsi", "dtheta", "dphi"])
        assert close(ours, kane_accelerations(kane, dict(zip(list(q) + list(u), numbers))), 1e-10)


def test_free_body_with_body_fixed_speeds_matches_kane(always_articulated, write_model):
    model = load_model_file(write_model(FREE_BODY))
    kane, q, u = free_body_kane()
    names = ("x", "y", "z", "psi", "theta", "phi", "vx", "vy", "vz", "wx", "wy", "wz")
    for _ in range(3):
        numbers = np.concatenate([RNG.uniform(-1, 1, 6), RNG.uniform(-2, 2, 6)])
        ours = evaluate_accelerations(model, dict(zip(names, numbers)), list(names[6:]))
        assert close(ours, kane_accelerations(kane, dict(zip(list(q) + list(u), numbers))), 1e-10)


def test_long_chain_is_articulated_and_grows_linearly():
    """From ARTICULATED_MIN_SPEEDS links on, no mass matrix; doubling n doubles the work."""
    def size(n: int) -> int:
        ode = run(planar_chain_dynco([0.5] * n, [1.0] * n, [0.02] * n),
                  through="structure").system
        assert not ode.linear_systems
        return sum(expr.count_ops() for _, expr in ode.assignments)

    n = articulated.ARTICULATED_MIN_SPEEDS
    assert size(2 * n) / size(n) < 2.2
