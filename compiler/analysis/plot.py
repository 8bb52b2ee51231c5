"""Plots of a linearisation (`dynco analyze --plot`): Bode diagram, step response, pole map.
The responses come from python-control; each function returns the curves it drew."""
from __future__ import annotations

from pathlib import Path

import numpy as np

from dynco.compiler.analysis.frf import FrequencyBand, FrequencyResponse, frequency_response
from dynco.compiler.analysis.linearise import Linearisation
from dynco.compiler.plot import Curve, pyplot, save
from dynco.dsl.source import DyncoError, SourceLoc

KINDS = ("bode", "step", "poles")


def check_kinds(kinds: list[str]) -> None:
    for kind in kinds:
        if kind not in KINDS:
            raise DyncoError(f"unknown plot {kind!r}", SourceLoc("--plot"), "--plot takes " + ", ".join(KINDS)
                             + " and a file name, e.g. --plot bode bode.png")


def plot_linearisation(lin: Linearisation, kind: str, path: Path, hz: bool = False,
                       response: FrequencyResponse | None = None) -> dict[str, list[Curve]]:
    """Write the plot `kind` of `lin` to `path` (a Bode plot of `response` when given); the
    curves by panel."""
    check_kinds([kind])
    if kind == "bode":
        return plot_bode(lin, path, hz, response)
    return plot_step(lin, path) if kind == "step" else plot_poles(lin, path)


def _channel_pairs(lin: Linearisation, kind: str) -> list[tuple[int, int]]:
    if not lin.inputs or not lin.outputs:
        raise DyncoError(f"the linearisation of {lin.name} has no "
                         f"{'inputs' if not lin.inputs else 'outputs'}: a {kind} plot needs "
                         "a channel from an input to an output", SourceLoc("--plot"),
                         "choose them with --inputs and --outputs (an output may be a "
                         "state); --plot poles needs neither")
    return [(i, j) for i in range(len(lin.outputs)) for j in range(len(lin.inputs))]


def _label(lin: Linearisation, i: int, j: int) -> str:
    return f"{lin.inputs[j]} -> {lin.outputs[i]}"


def plot_bode(lin: Linearisation, path: Path, hz: bool = False,
              response: FrequencyResponse | None = None) -> dict[str, list[Curve]]:
    """Magnitude in dB and phase in degrees against frequency, one line per channel: of
    `response` (`--frf`'s band) or over the decades around the poles and zeros."""
    if response is None:
        response = frequency_response(lin, FrequencyBand(hz=hz))
    magnitude, phase = [], []
    for channel in response.channels:
        label = f"{channel.input} -> {channel.output}"
        magnitude.append(Curve(label, response.frequencies, 20 * np.log10(channel.magnitude)))
        phase.append(Curve(label, response.frequencies, channel.phase_deg))
    fig, (top, bottom) = _figure(2, lin.name + " - Bode diagram")
    for ax, curves, unit in ((top, magnitude, "magnitude [dB]"), (bottom, phase, "phase [deg]")):
        for curve in curves:
            ax.semilogx(curve.x, curve.y, lw=1.2, label=curve.label)
        ax.set_ylabel(unit)
    bottom.set_xlabel(f"frequency [{response.unit}]")
    top.legend(fontsize="small")
    save(fig, path)
    return {"magnitude": magnitude, "phase": phase}


def plot_step(lin: Linearisation, path: Path) -> dict[str, list[Curve]]:
    """The response of each output to a unit step of each input, from the operating point
    (deviations from it)."""
    pairs = _channel_pairs(lin, "step")
    response = lin.to_control().step_response(squeeze=False)
    curves = [Curve(_label(lin, i, j), response.time, response.outputs[i, j])
              for i, j in pairs]
    fig, (ax,) = _figure(1, lin.name + " - step response of the linearisation")
    for curve in curves:
        ax.plot(curve.x, curve.y, lw=1.2, label=curve.label)
    ax.set_xlabel("time [s]")
    ax.set_ylabel("deviation from the operating point")
    ax.legend(fontsize="small")
    save(fig, path)
    return {"step": curves}


def plot_poles(lin: Linearisation, path: Path) -> dict[str, list[Curve]]:
    """Poles (x) and transmission zeros (o) in the complex plane; the imaginary axis is the
    stability boundary, the right half plane shaded."""
    zeros = lin.transmission_zeros if lin.transmission_zeros is not None else np.zeros(0)
    curves = [Curve("poles", lin.poles.real, lin.poles.imag),
              Curve("zeros", zeros.real, zeros.imag)]
    fig, (ax,) = _figure(1, lin.name + " - poles" + (" (stable)" if lin.stable else
                                                       " (NOT asymptotically stable)"))
    ax.plot(curves[0].x, curves[0].y, "x", ms=9, mew=2, label="poles")
    if zeros.size:
        ax.plot(curves[1].x, curves[1].y, "o", ms=8, mfc="none", mew=1.5,
                label="transmission zeros")
    reach = max(1.0, *np.abs(lin.poles), *np.abs(zeros)) * 1.2
    ax.axvspan(0, reach, color="tab:red", alpha=0.08, label="unstable (Re > 0)")
    ax.axvline(0, color="k", lw=1, label="stability boundary")
    ax.set_xlim(-reach, reach)
    ax.set_ylim(-reach, reach)
    ax.set_xlabel("real part [1/s]")
    ax.set_ylabel("imaginary part [rad/s]")
    ax.legend(fontsize="small")
    save(fig, path)
    return {"poles": curves}


def _figure(rows: int, title: str):
    fig, axes = pyplot().subplots(rows, 1, sharex=True, squeeze=False, figsize=(8, 2.6 * rows + 1))
    for ax in axes[:, 0]:
        ax.grid(True, which="both", alpha=0.3)
    fig.suptitle(title)
    return fig, list(axes[:, 0])
