"""The benchmark bicycle's eigenvalues against forward speed (Meijaard et al. 2007, Fig. 3).

    python examples/bicycle/eigenvalues.py [out.png]

The model goes through the pipeline once; `dynco.compiler.analysis.analyse` linearises it
at each speed v (the upright steady motion: lean, steer and their rates, as
`dynco analyze --param v=...` does) and the plot shows the real and
imaginary parts of the four eigenvalues; `dynco analyze ... --stability-limit v` gives the
stable range between the weave and capsize speeds.
"""
from __future__ import annotations

import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from dynco.compiler.analysis import AnalysisRequest, analyse  # noqa: E402
from dynco.compiler.pipeline import run  # noqa: E402

MODEL = Path(__file__).with_name("benchmark_bicycle.yaml")


def eigenvalues(speeds: np.ndarray) -> np.ndarray:
    """One row of four eigenvalues per speed, sorted by real part."""
    products = run(MODEL, through="structure")
    rows = []
    for v in speeds:
        poles = analyse(products, AnalysisRequest({"v": float(v)})).linearisation.poles
        rows.append(sorted(np.asarray(poles, dtype=complex), key=lambda p: (p.real, p.imag)))
    return np.array(rows)


def main(out: str = "bicycle_eigenvalues.png") -> None:
    speeds = np.linspace(0.1, 10, 60)
    values = eigenvalues(speeds)
    fig, ax = plt.subplots(figsize=(7, 5))
    ax.plot(speeds, values.real, "k.", markersize=3)
    ax.plot(speeds, np.abs(values.imag), ".", color="tab:grey", markersize=2)
    ax.axhline(0, color="k", linewidth=0.5)
    for speed, name in ((4.292, "weave"), (6.024, "capsize")):
        ax.axvline(speed, color="tab:red", linewidth=0.8, linestyle="--")
        ax.annotate(name, (speed, 8), rotation=90, ha="right", color="tab:red")
    ax.set(xlabel="forward speed v [m/s]", ylabel="eigenvalues [1/s]", ylim=(-10, 10),
           title="benchmark bicycle: real (black) and imaginary (grey) parts")
    fig.savefig(out, dpi=120, bbox_inches="tight")
    print(f"wrote {out}")


if __name__ == "__main__":
    main(*sys.argv[1:])
