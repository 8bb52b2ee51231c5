"""compiler.analysis: a pipeline run (Products) -> AnalysisReport (operating point, A B C D,
poles and zeros, stability limits, Lyapunov certificates, regressors). See docs/analysis.md."""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from dynco.compiler.analysis.auto_lyapunov import AutoLyapunov, auto_lyapunov
from dynco.compiler.analysis.certificate import Certificate, check_certificate
from dynco.compiler.analysis.equilibrium import Equilibrium, find_equilibrium
from dynco.compiler.analysis.frf import FrequencyBand, FrequencyResponse, frequency_response
from dynco.compiler.analysis.linearise import Linearisation, linearise
from dynco.compiler.analysis.regressor import RegressorRow, regressor
from dynco.compiler.analysis.stability_limit import DEFAULT_TIME_BUDGET, StabilityLimit, \
    stability_limit
from dynco.compiler.analysis.system import ClosedLoop, closed_loop
from dynco.compiler.ir.products import Products
from dynco.dsl.source import DyncoError


@dataclass
class AnalysisRequest:
    overrides: dict[str, float] = field(default_factory=dict)
    """Parameter (or input) values by flattened or unambiguous short name."""
    operating_point: str | None = None
    time: float | None = None
    """The frozen time of the linearisation (default: the operating point's, else 0)."""
    linearise: bool = True
    inputs: list[str] | None = None
    """The linearisation's inputs (unconnected inputs; default: all of them)."""
    outputs: list[str] | None = None
    """The linearisation's outputs (top-level outputs or states; default: the outputs)."""
    stability_parameter: str | None = None
    time_budget: float = DEFAULT_TIME_BUDGET
    """Seconds a numeric stability search may take."""
    stability_range: tuple[float, float] | None = None
    """The parameter's values the stability limit is looked for between."""
    progress: Callable[[str], None] | None = None
    """Where long analyses report how far they are (the CLI: a line on stderr)."""
    auto_lyapunov: bool = False
    sample_time: float | None = None
    certificate: bool = False
    regressor: bool = False
    unknown: list[str] | None = None
    """The parameters the regressor treats as unknown (default: all free parameters)."""
    frf: FrequencyBand | None = None
    """The band of a frequency response of the linearisation (None: no response)."""


@dataclass
class AnalysisReport:
    loop: ClosedLoop
    equilibrium: Equilibrium | None = None
    linearisation: Linearisation | None = None
    stability_limit: StabilityLimit | None = None
    auto_lyapunov: AutoLyapunov | None = None
    certificate: Certificate | None = None
    regressor: list[RegressorRow] | None = None
    frf: FrequencyResponse | None = None

    @property
    def claims_hold(self) -> bool:
        """False when a claimed certificate (or its decay rate) is not established."""
        return self.certificate is None or self.certificate.valid

    @property
    def model(self) -> str:
        return self.loop.ode.name

    @property
    def file(self) -> str | None:
        return self.loop.model.sources[0] if self.loop.model.sources else None

    @property
    def parameters(self) -> dict[str, float]:
        """The parameter values used (overrides applied), by flattened name."""
        return {s.name: self.loop.values[s] for s in self.loop.parameters}

    @property
    def inputs(self) -> dict[str, float]:
        """The unconnected inputs' values, by flattened name."""
        return {s.name: self.loop.values[s] for s in self.loop.inputs}

    @property
    def operating_point(self) -> dict[str, float] | None:
        """The equilibrium's state values by name (None when nothing was linearised)."""
        if self.equilibrium is None:
            return None
        return {s.name: v for s, v in zip(self.loop.states, self.equilibrium.states)}

    def to_json(self) -> dict:
        """This report as `dynco analyze --json` prints it (schema dynco-analysis/1)."""
        from dynco.compiler.analysis.report import to_json
        return to_json(self)

    def to_text(self) -> str:
        """This report as `dynco analyze` prints it."""
        from dynco.compiler.analysis.report import to_text
        return to_text(self)


def analyse(products: Products, request: AnalysisRequest) -> AnalysisReport:
    """Run the requested analyses on the equation system of a pipeline run."""
    if products.system.implicit is not None:
        raise DyncoError(f"{products.system.name} is a DAE simulated by IDA; the analyses "
                         "work on explicit ODEs", products.system.loc,
                         "analyse an ODE form of the model (e.g. in minimal coordinates)")
    if products.system.delays:
        raise DyncoError(f"{products.system.name} uses {products.system.delays[0].text}; the "
                         "analyses evaluate the right-hand side without a history",
                         products.system.loc, "simulate it, or analyse the model with the "
                         "delay replaced by its argument (or a Pade approximation)")
    loop = closed_loop(products, request.overrides)
    report = AnalysisReport(loop)
    if request.linearise or request.stability_parameter or request.auto_lyapunov or request.frf:
        report.equilibrium = find_equilibrium(loop, request.operating_point, request.time)
        report.linearisation = linearise(loop, report.equilibrium, request.inputs,
                                         request.outputs)
    if request.frf:
        report.frf = frequency_response(report.linearisation, request.frf)
    if request.stability_parameter:
        report.stability_limit = stability_limit(loop, report.equilibrium,
                                                 request.stability_parameter,
                                                 request.time_budget, request.progress,
                                                 request.stability_range)
    if request.auto_lyapunov:
        report.auto_lyapunov = auto_lyapunov(report.linearisation.A, request.sample_time)
    if request.certificate:
        lyapunov = products.model.lyapunov
        if lyapunov is None:
            raise DyncoError("the model has no lyapunov section to check", loop.ode.loc,
                             "add `lyapunov:` with coordinates and V (docs/analysis.md), "
                             "or use --auto for the linearisation")
        values = report.equilibrium.values if report.equilibrium else loop.values
        report.certificate = check_certificate(loop, lyapunov, values)
    if request.regressor:
        report.regressor = regressor(loop, request.unknown)
    return report
