"""`dynco.compiler.analyze`: the analyses of `dynco analyze` from Python, as objects."""
from __future__ import annotations

from typing import Callable

from dynco.compiler.analysis import AnalysisReport, AnalysisRequest, analyse
from dynco.compiler.analysis.frf import FrequencyBand, parse_band
from dynco.compiler.analysis.stability_limit import DEFAULT_TIME_BUDGET
from dynco.compiler.numbers import number_range


def analyze(model, params: dict[str, float] | None = None, at: str | None = None,
            time: float | None = None, linearise: bool = False,
            inputs: list[str] | None = None, outputs: list[str] | None = None,
            stability_limit: str | None = None, time_budget: float = DEFAULT_TIME_BUDGET,
            lyapunov: bool = False, auto: bool = False, sample_time: float | None = None,
            regressor: bool = False, unknown: list[str] | None = None,
            progress: Callable[[str], None] | None = None,
            frf: FrequencyBand | str | None = None,
            stability_range: tuple[float, float] | str | None = None) -> AnalysisReport:
    """Analyse `model` (a file path or a dsl.Model) as `dynco analyze` does, with the same
    options: without an analysis asked for it linearises, and checks the model's
    `lyapunov:` section when it has one. `report.to_json()` is `dynco analyze --json`,
    `report.linearisation.to_control()` a python-control StateSpace. `frf`: a band
    (`FrequencyBand`, or "LOW:HIGH[:POINTS]" in rad/s) for `report.frf`; `stability_range`:
    (LO, HI) or "LO:HI", the values the stability limit is looked for between."""
    from dynco.compiler.pipeline import run
    products = run(model, through="structure", progress=progress)
    chosen = linearise or stability_limit or auto or regressor or lyapunov or frf is not None
    request = AnalysisRequest(
        overrides=dict(params or {}), operating_point=at, time=time,
        linearise=linearise or not chosen, inputs=_names(inputs), outputs=_names(outputs),
        stability_parameter=stability_limit, time_budget=time_budget, progress=progress,
        auto_lyapunov=auto, sample_time=sample_time,
        certificate=lyapunov or (not chosen and products.model.lyapunov is not None),
        regressor=regressor, unknown=_names(unknown),
        frf=parse_band(frf) if isinstance(frf, str) else frf,
        stability_range=(number_range(stability_range) if isinstance(stability_range, str)
                         else stability_range))
    return analyse(products, request)


def _names(names: list[str] | str | None) -> list[str] | None:
    """A list of names, or one string of comma-separated names (as on the command line)."""
    if isinstance(names, str):
        return [n.strip() for n in names.split(",") if n.strip()]
    return None if names is None else list(names)
