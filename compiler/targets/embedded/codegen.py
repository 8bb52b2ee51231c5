"""embedded: DerivedModel -> C for a fixed-step loop on controller hardware.

The generated `<m>.c/.h` hold only the model functions (right-hand side, Jacobian,
outputs) and the `<m>_initialize / <m>_step / <m>_terminate` entry points; the
integration methods and the dense solves are the hand-written runtime_c/dy_embedded.h and
dy_dense.h, compiled into `<m>.c` in the model's precision.
"""
from __future__ import annotations

import math
from collections import Counter
from dataclasses import dataclass, field

import sympy

from dynco.compiler.ir.code import CodeBlock, DerivedModel, NewtonStep
from dynco.compiler.ir.layout import DISCRETE, INPUT, KINDS, PARAMETER, RECORDED, STATE, WORK
from dynco.compiler.targets.c_printer import Access, CPrinter, program_expressions
from dynco.compiler.targets.references import reference_enumerators
from dynco.compiler.targets.simulation import _environment, event_context, parameter_values
from dynco.compiler.targets.embedded import program as embedded_program
from dynco.dsl.ir.embedded import METHODS, REALS
from dynco.dsl.expr import symbol
from dynco.dsl.names import c_identifier, c_stem
from dynco.dsl.source import DyncoError, SourceLoc

RUNTIME_HEADERS = ("dy_embedded.h", "dy_dense.h", "dy_costs.h", "dy_newton.h", "dy_noise.h",
                   "dy_table.h", "dy_delay.h")
_CLOCK_OPERATIONS = Counter(mul=1)
"""The step's own time update, `(real)s->tick * DT` (the template's text, not an IR
expression)."""
NEWTON_STEPS_COUNTED = 2
"""Newton steps per solve of a torn loop in the cost report: warm-started from the last
solution, as measured on examples/hydraulic/orifices_in_series.yaml (2.08 per solve
with RK4 at 0.1 ms)."""
NEWTON_FRACTION = 0.01
"""The loops' Newton tolerances as a fraction of the experiment's rtol and atol, ..."""
NEWTON_PRECISION = {"double": 1e-13, "float": 1e-5}
"""... the relative one not below what the precision resolves."""


@dataclass(frozen=True)
class EmbeddedOptions:
    method: str = "rk4"
    dt: float = 1e-3
    real: str = "double"
    strict: bool = False
    newton_iterations: int = 2
    """Newton steps per implicit Euler step: fixed, so the step time is too."""
    implicit: tuple[str, ...] | None = None
    """States solved implicitly by linearly-implicit-euler; None: all of them."""
    implicit_loc: SourceLoc | None = None

    @property
    def implicit_method(self) -> bool:
        return self.method in ("implicit-euler", "linearly-implicit-euler")


@dataclass
class FunctionCost:
    name: str
    calls_per_step: int
    operations: Counter


@dataclass
class EmbeddedCode:
    """The model-specific files (`files`), the runtime headers they need, and the
    operation counts of the generated functions, from the printer (CPrinter.operations)."""

    stem: str
    files: dict[str, str]
    operations: dict[str, Counter]
    """Per call: rhs, outputs, clock (the step's own time update), and where there are
    any jacobian (analytic), evaluate (the program, without its solves), loop<k> (the
    residual function of torn loop k), discrete_update."""
    runtime: tuple[str, ...] = RUNTIME_HEADERS
    input_names: list[str] = field(default_factory=list)
    output_names: list[str] = field(default_factory=list)
    outputs_evaluate: bool = True
    """Whether the outputs run the program (they read its values, or keep its loops'
    guesses current); outputs of states, inputs and parameters alone do not."""
    program_calls: dict[str, int] = field(default_factory=dict)
    """Runs of the program per call of discrete_update and events (their worst round:
    the indicators twice and the actions), where they read its values."""

    def step_costs(self, runtime: dict[str, Counter]) -> tuple[list[FunctionCost], Counter]:
        """The functions one step calls, and the integration method's own arithmetic.

        `runtime`: what the runtime's functions cost for this model's sizes, as the host
        harness reports them from dy_costs.h (`--costs`): the step method per step
        (calls of rhs and jac included), the program's solves per evaluate(), and the
        difference Jacobian per call (its rhs calls included)."""
        step = Counter(runtime["step"])
        calls = {kind: step.pop(kind, 0) for kind in ("rhs", "jac")}
        evaluate = self.operations.get("evaluate", Counter()) + runtime.get("evaluate", Counter())
        for part in [name for name in self.operations if name.startswith("loop")]:
            solve = Counter(runtime[part])
            evaluate += scaled(self.operations[part], solve.pop("residual")) + solve
        rhs = self.operations["rhs"] + evaluate
        functions = [FunctionCost("rhs", calls["rhs"], rhs)]
        if calls["jac"]:
            if "jacobian" in runtime:
                differences = Counter(runtime["jacobian"])
                jacobian = scaled(rhs, differences.pop("rhs")) + differences
            else:
                jacobian = self.operations["jacobian"]
            functions.append(FunctionCost("jacobian", calls["jac"], jacobian))
        functions.append(FunctionCost("outputs", 1, self.operations["outputs"]
                                      + (evaluate if self.outputs_evaluate else Counter())))
        for name in ("discrete_update", "events"):  # counted in every step: the worst case
            if name in self.operations:
                functions.append(FunctionCost(name, 1, self.operations[name] + scaled(
                    evaluate, self.program_calls.get(name, 0))))
        return functions, step + self.operations["clock"]


def scaled(counts: Counter, factor: int) -> Counter:
    return Counter({key: value * factor for key, value in counts.items()})


def check_options(options: EmbeddedOptions, loc: SourceLoc) -> None:
    if options.method not in METHODS:
        raise DyncoError(f"unknown embedded method {options.method!r}", loc,
                         f"choose one of {', '.join(METHODS)}")
    if options.real not in REALS:
        raise DyncoError(f"unknown real type {options.real!r}", loc, "choose float or double")
    if not options.dt > 0:
        raise DyncoError(f"the step dt must be positive, got {options.dt:g}", loc,
                         "give --dt H, e.g. --dt 1/3000 for a 3 kHz loop")
    if options.newton_iterations < 1:
        raise DyncoError("implicit Euler needs at least one Newton iteration", loc)


def default_steps(model: DerivedModel, options: EmbeddedOptions) -> int:
    """Steps of the host harness's default run: the experiment's stop time."""
    return max(1, round(model.experiment.stop_time / options.dt))


def generate_embedded(model: DerivedModel, output_names: list[str],
                      options: EmbeddedOptions) -> EmbeddedCode:
    """`<stem>.h`, `<stem>.c`, `<stem>_host.c` and a Makefile for the embedded loop."""
    check_options(options, model.loc)
    if model.implicit is not None:
        raise DyncoError(f"{model.name} is a DAE simulated by IDA; the embedded target "
                         "integrates explicit ODEs only", model.loc,
                         "write the model in coordinates that make it an ODE")
    if getattr(model, "discrete", None) is not None:
        _check_sample_steps(model, options)
    return _Generator(model, output_names, options).code()


def _check_sample_steps(model: DerivedModel, options: EmbeddedOptions) -> int:
    """Fixed steps per base sample period; the period must be a multiple of dt."""
    ratio = model.discrete.base_period / options.dt
    steps = round(ratio)
    if steps < 1 or abs(ratio - steps) > 1e-9 * ratio:
        raise DyncoError(f"the base sample period {model.discrete.base_period:g} s of "
                         f"{model.name} is not an integer multiple of the step dt = "
                         f"{options.dt:g} s (ratio {ratio:.6g})", model.discrete.loc,
                         "choose a --dt that divides every discrete period")
    return steps


class _Generator:
    def __init__(self, model: DerivedModel, output_names: list[str], options: EmbeddedOptions):
        self.model = model
        self.options = options
        self.stem = c_stem(model.name)
        self.inputs = [p for p in model.parameters if p.is_input]
        self.params = [p for p in model.parameters if not p.is_input]
        self.output_names = output_names
        self.n = len(model.states)
        self.implicit = self._implicit_states()
        self.discrete = model.discrete.states if model.discrete is not None else []
        self.printer = CPrinter(model.layout, _ACCESS, options.real)
        self.printer.delay_lines = "s->delay_lines"
        self._check_parameters_independent_of_inputs()

    def _implicit_states(self) -> list[int]:
        if self.options.method != "linearly-implicit-euler":
            return []
        if self.options.implicit is None:
            return list(range(self.n))
        index = {s.name: i for i, s in enumerate(self.model.states)}
        for name in self.options.implicit:
            if name not in index:
                raise DyncoError(f"{name!r} in the implicit group is not a state of "
                                 f"{self.model.name}", self.options.implicit_loc or self.model.loc,
                                 "states: " + ", ".join(index))
        return sorted(index[name] for name in self.options.implicit)

    def _check_parameters_independent_of_inputs(self) -> None:
        inputs = {symbol(p.name) for p in self.inputs}
        for par in self.params:
            if par.value.free_symbols & inputs:
                raise DyncoError(f"parameter {par.name} is computed from an input; the "
                                 "embedded target holds parameters fixed during a step",
                                 par.loc, "compute it as a variable instead")

    # -- C text ---------------------------------------------------------------
    def block(self, block: CodeBlock, target: str) -> dict:
        printed = self.printer.block(block)
        printed["results"] = [(target.format(slot=slot), e) for slot, e in printed["results"]]
        return {**printed, "operations": self.printer.operations(
            [e for _, e in block.temporaries + block.results])}

    def output_block(self) -> CodeBlock:
        slots = {i: c_identifier(name) for i, name in enumerate(self.output_names)}
        return _select(self.model.columns, slots)

    def code(self) -> EmbeddedCode:
        opts = self.options
        upper = self.stem.upper()
        rhs = self.block(self.model.rhs, "xdot[{slot}]")
        program = self._program_context()
        analytic = self._analytic_jacobian()
        jac = self.block(analytic, "J[{slot}]") if analytic is not None else None
        fd = self._fd_context() if opts.implicit_method and program is not None and jac is None \
            else None
        outputs = self.block(self.output_block(), "y->{slot}")
        outputs["evaluate"] = program is not None and (outputs["uses_v"] or bool(program["loops"]))
        start = self.block(self.model.start, "x[{slot}]")
        clock = f"({self.stem}_real)s->tick * {upper}_DT"
        discrete_names = self.model.layout.names[DISCRETE]
        hybrid = bool(discrete_names) or self.model.events is not None  # functions read d
        dependent = [(self.printer.doprint(symbol(self.model.parameters[i].name)),
                      self.printer.doprint(e))
                     for i, e in self.model.dependent if not self.model.parameters[i].is_input]
        input_defaults = [(c_identifier(p.name), self.printer.doprint(p.value))
                          for p in self.inputs]
        context = dict(
            stem=self.stem, upper=upper, m=self.model, opts=opts, n=self.n,
            real="float" if opts.real == "float" else "double",
            fabs="fabsf" if opts.real == "float" else "fabs",
            sqrt="sqrtf" if opts.real == "float" else "sqrt",
            dt=self.printer.number(float(opts.dt)), dt_value=float(opts.dt),
            params=self.params, inputs=self.inputs, output_names=self.output_names,
            c_identifier=c_identifier, c_string=lambda text: '"' + text + '"',
            defaults=[self._default(p.value) for p in self.params],
            input_defaults=input_defaults,
            inputs_use_p=self.printer.uses([p.value for p in self.inputs])["uses_p"],
            dependent=dependent, rhs=rhs, jac=jac, outputs=outputs, start=start,
            implicit=self.implicit, step=self._step(), clock=clock,
            max_digits=9 if opts.real == "float" else 17,
            default_steps=default_steps(self.model, opts),
            discrete=self._discrete_context(), events=self._events_context(),
            hybrid=hybrid,
            n_discrete=len(discrete_names),
            discrete_names=[c_identifier(name) for name in discrete_names],
            discrete_start=(self.block(self.model.discrete_start, "d[{slot}]")
                            if discrete_names else None),
            program=program, fd=fd,
            runtime_headers=" ".join(RUNTIME_HEADERS),
            references=reference_enumerators(self.model.layout, self._holds),
            context_reads=[("t", f"{self.stem}_real "), ("x", f"{self.stem}_real *"),
                           ("p", f"{self.stem}_real *"), ("u", f"{self.stem}_inputs *")]
            + ([("d", f"{self.stem}_real *")] if hybrid else []),
            loops_parameter=f"{self.stem}_loops *loops, " if program and program["loops"] else "",
            d_parameter=f"const {self.stem}_real *d, " if hybrid else "",
            newton_steps_counted=NEWTON_STEPS_COUNTED, **self._newton_tolerances(),
            newton_tolerances=f"{upper}_NEWTON_RTOL, {upper}_NEWTON_ATOL",
            newton_steps=f"{upper}_NEWTON_STEPS", records_time=False,
            delays=self._delays_context(),
        )
        env = _environment()
        files = {f"{self.stem}.h": env.get_template("embedded.h.j2").render(context),
                 f"{self.stem}.c": env.get_template("embedded.c.j2").render(context),
                 f"{self.stem}_host.c": env.get_template("embedded_host.c.j2").render(context),
                 "Makefile": env.get_template("embedded_makefile.j2").render(context)}
        operations = {"rhs": rhs["operations"], "outputs": outputs["operations"],
                      "clock": _CLOCK_OPERATIONS}
        if jac is not None:
            operations["jacobian"] = jac["operations"]
        if program is not None:
            operations["evaluate"] = program["operations"]
            operations.update({f"loop{loop['index']}": loop["operations"]
                               for loop in program["loops"]})
        if context["discrete"] is not None:
            operations["discrete_update"] = context["discrete"]["update_block"]["operations"]
        if context["events"] is not None:
            operations["events"] = context["events"]["operations"]
        return EmbeddedCode(self.stem, files, operations,
                            input_names=[p.name for p in self.inputs],
                            output_names=list(self.output_names),
                            outputs_evaluate=outputs["evaluate"],
                            program_calls=_program_calls(context))

    def _delays_context(self) -> dict | None:
        """The delay lines: each line's history of the last T_max (its default value)
        in a ring of fixed length in the state struct, one sample per step."""
        delays = self.model.delays
        if delays is None:
            return None
        n = len(delays.lines)
        values = parameter_values(self.model)
        times = [float(e.xreplace(values)) for e in
                 [line.time for line in delays.lines] + [line.longest for line in delays.lines]]
        dt = float(self.options.dt)
        for line, time, most in zip(delays.lines, times[:n], times[n:]):
            if time < dt * (1 - 1e-12):
                raise DyncoError(f"{line.text} in {self.model.name}: the delay {time:g} s is "
                                 f"shorter than the step dt = {dt:g} s", self.model.loc,
                                 "the embedded loop reads delays from the steps already "
                                 "taken: choose a --dt no longer than the shortest delay")
        length = max(math.ceil(most / dt - 1e-9) for most in times[n:]) + 4
        return dict(n=n, length=length,
                    inputs=self.block(delays.inputs, "v[{slot}]"),
                    times=self.block(delays.times, "times[{slot}]"))

    def _holds(self, slot) -> bool:
        """What the loop's structs hold: states, parameters, inputs, discrete states and
        the outputs asked for."""
        return slot.kind in KINDS or slot.kind == RECORDED and slot.name in self.output_names

    def _program_context(self) -> dict | None:
        """The printed program; operations: of evaluate() without its solves, and of each
        loop's residual function (inner values, residuals and Jacobian)."""
        if self.model.program is None:
            return None
        printed = self.printer.program(self.model.program)
        steps = self.model.program.steps
        expressions = [e for step in steps if not isinstance(step, NewtonStep)
                       for e in program_expressions(step)]
        for loop, step in zip(printed["loops"], [s for s in steps if isinstance(s, NewtonStep)]):
            loop["operations"] = self.printer.operations(
                [e for _, e in step.inner.statements] +
                [e for part in (step.residuals, step.jacobian)
                 for _, e in part.temporaries + part.results])
        return {**printed, "operations": self.printer.operations(expressions)}

    def _newton_tolerances(self) -> dict[str, str]:
        experiment = self.model.experiment
        rtol = max(NEWTON_FRACTION * float(experiment.rtol), NEWTON_PRECISION[self.options.real])
        return {"newton_rtol": self.printer.number(rtol),
                "newton_atol": self.printer.number(NEWTON_FRACTION * float(experiment.atol))}

    def _solved_implicitly(self) -> list[int]:
        """The states whose Jacobian block the method forms: the implicit ones, or all."""
        return self.implicit or list(range(self.n))

    def _block_slot(self) -> dict[tuple[int, int], int]:
        """(row, column) of df/dx -> its slot in the method's column-major block."""
        index = self._solved_implicitly()
        m = len(index)
        return {(r, c): i + m * j for j, c in enumerate(index) for i, r in enumerate(index)}

    def _analytic_jacobian(self) -> CodeBlock | None:
        """The Jacobian block the method solves, as code: the derived Jacobian's entries,
        or, for a program, the chain rule along its assignments where the implicit rows
        reach no solve (partial implicit Euler's lags); None: forward differences."""
        if not self.options.implicit_method:
            return None
        if self.model.program is None:
            block = self._block_slot()
            slots = {r + self.n * c: slot for (r, c), slot in block.items()}
            return _select(self.model.jacobian, slots)
        if self.options.method != "linearly-implicit-euler":
            return None  # every row implicit: the speeds' rows go through M
        return embedded_program.block_jacobian(self.model, self._solved_implicitly())

    def _fd_context(self) -> dict:
        """The difference Jacobian's column groups as flat C arrays, and its increments."""
        groups = embedded_program.fd_groups(self.model, self._solved_implicitly())
        columns = [c for group_columns, _ in groups for c in group_columns]
        entries = [e for _, group_entries in groups for e in group_entries]
        block = self._block_slot()
        return dict(
            groups=len(groups), columns=columns, entries=entries,
            slots=[block[e] for e in entries],
            column_start=_offsets([len(c) for c, _ in groups]),
            entry_start=_offsets([len(e) for _, e in groups]),
            scale=[self.printer.number(float(s.nominal)) for s in self.model.states],
            epsilon=embedded_program.FD_EPSILON[self.options.real])

    def _discrete_context(self) -> dict | None:
        """Update code of the sampled states, and their schedule in steps."""
        if not self.discrete:
            return None
        return dict(
            n=len(self.discrete),
            steps=_check_sample_steps(self.model, self.options),
            every=[str(n) for n in self.model.discrete.every],
            update_block=self.block(self.model.discrete_update, "next[{slot}]"))

    def _events_context(self) -> dict | None:
        """The events' code; its cost: the indicators twice (after the step and after
        the actions) and every action, the worst case of one round."""
        if self.model.events is None:
            return None
        code = self.model.events
        indicators = [e for _, e in code.indicators.temporaries + code.indicators.results]
        actions = [e for block in code.actions for _, e in block.temporaries + block.results]
        return {**event_context(self.model, self.printer),
                "operations": self.printer.operations(indicators + indicators + actions)}

    def _default(self, value: sympy.Expr) -> str:
        return self.printer.number(float(value)) if not value.free_symbols else "0"

    def _step(self) -> dict:
        """The runtime's step function and the sizes its dy_costs.h macros take."""
        n, method = self.n, self.options.method
        work = f"{n}, {len(self.implicit)}" if method == "linearly-implicit-euler" else f"{n}"
        costs = f"{n}, {self.options.newton_iterations}" if method == "implicit-euler" else work
        return {"function": "dy_step_" + method.replace("-", "_"), "work_sizes": work,
                "cost_sizes": costs}


_ACCESS: Access = {
    STATE: ("x", lambda s: f"x[{s.index}]"), PARAMETER: ("p", lambda s: f"p[{s.index}]"),
    INPUT: ("u", lambda s: f"u->{c_identifier(s.name)}"),
    DISCRETE: ("d", lambda s: f"d[{s.index}]"), WORK: ("v", lambda s: f"v[{s.index}]")}
"""Parameters in p, discrete states in d (both in the caller's state struct), inputs in
the struct u by name."""


def _program_calls(context: dict) -> dict[str, int]:
    """How often discrete_update and the events run the program per step, at most."""
    calls = {}
    if context["discrete"] is not None:
        calls["discrete_update"] = int(context["discrete"]["update_block"]["uses_v"])
    if context["events"] is not None:
        events = context["events"]
        calls["events"] = 2 * int(events["indicators"]["uses_v"]) + int(events["actions_use_v"])
    return calls


def _offsets(sizes: list[int]) -> list[int]:
    """Start indices of consecutive runs of `sizes`, and the end."""
    starts = [0]
    for size in sizes:
        starts.append(starts[-1] + size)
    return starts


def _select(block: CodeBlock, slots: dict[int, str]) -> CodeBlock:
    """The results of `block` in `slots`, renamed, with only the temporaries they need."""
    results = [(slots[slot], e) for slot, e in block.results if slot in slots]
    needed = embedded_program.needed(dict(block.temporaries), [e for _, e in results])
    return CodeBlock([(s, e) for s, e in block.temporaries if s in needed], results)

