"""codegen: DerivedModel -> C sources for the simulation target (jinja2 templates)."""
from __future__ import annotations

import re
from dataclasses import dataclass, replace

import jinja2
import sympy

from dynco.compiler.ir.code import CodeBlock, DelayCode, DerivedModel, JacobianPattern
from dynco.compiler.ir.layout import (DAE_DERIVATIVE, DERIVATIVE, DISCRETE, INPUT, PARAMETER,
                                      RECORDED, STATE, WORK, Layout, Slot)
from dynco.compiler.targets.c_printer import Access, CPrinter
from dynco.compiler.targets.references import reference_enumerators
from dynco.dsl.expr import symbol
from dynco.dsl.ir.solvers import LINEAR_SOLVERS
from dynco.dsl.names import c_stem

RUNTIME_SOURCES = ("dy_cvode_main.c", "dy_cvode.c", "dy_arkode.c", "dy_ode.c", "dy_stepper.c",
                   "dy_delays.c", "dy_events.c", "dy_sundials.c", "dy_nvector.c", "dy_driver.c",
                   "dy_csv.c")
IDA_RUNTIME_SOURCES = ("dy_ida_main.c", "dy_ida.c", "dy_ode.c", "dy_stepper.c", "dy_delays.c",
                       "dy_events.c", "dy_sundials.c", "dy_nvector.c", "dy_driver.c", "dy_csv.c")
NEWTON_FRACTION = 0.01
"""The torn loops' Newton tolerances as a fraction of the integrator's (the driver sets
them from --rtol and --atol with the same fraction, DY_NEWTON_FRACTION)."""
QUICK_COMPILE_STATEMENTS = 4000
"""From this many statements in rhs, Jacobian and columns on (about 500 states of the
chain in benchmarks/scaling.py), the model file is compiled without optimisation: gcc
then takes a fifth of the CPU time of -O2, and the run of the 500-state chain took the
same time either way (benchmarks/README.md, "Scale")."""


@dataclass
class GeneratedCode:
    """The model-specific C files; the generic ones come from runtime_c/."""

    stem: str
    files: dict[str, str]
    """file name -> text"""
    runtime: tuple[str, ...] = RUNTIME_SOURCES


def _quick_compile(model: DerivedModel) -> int:
    """The statements of a model file to compile unoptimised, or 0 to optimise it."""
    statements = sum(len(block.temporaries) + len(block.results)
                     for block in (model.rhs, model.jacobian, model.columns))
    return statements if statements >= QUICK_COMPILE_STATEMENTS else 0


def _parts(model: DerivedModel, context: dict) -> dict[str, tuple[dict, str]]:
    """The functions of a large model file that go into files of their own (printed
    block, output argument), so that gcc compiles them in parallel and a change elsewhere
    in the model leaves their objects cached; none for a small model, a DAE or a program
    of solves (whose functions share its evaluate())."""
    if not context["quick_compile"] or model.implicit is not None or model.program is not None:
        return {}
    parts = {"rhs": (context["rhs"], "xdot"), "columns": (context["columns"], "y")}
    if context["jacobian_pattern"] is not None:
        parts["jac"] = (context["jac"], "J")
    return parts


def generate(model: DerivedModel) -> GeneratedCode:
    """The model file `<stem>_model.c` and its header."""
    stem = c_stem(model.name)
    layout = model.layout
    printer = CPrinter(layout, _access(layout))
    printer.delay_lines = f"{stem}_delay_lines"
    hybrid = bool(layout.count(DISCRETE)) or model.events is not None  # functions read d
    named = layout.names[PARAMETER] + layout.names[INPUT]
    slots = {name: slot for slot, name in enumerate(named)}
    by_name = {p.name: p for p in model.parameters}
    env = _environment()
    state_names = layout.names[STATE]
    nominal = {s.name: s.nominal for s in model.states}
    context = dict(
        m=model, stem=stem, guard=f"{stem.upper()}_MODEL_H",
        n=len(state_names), state_names=state_names,
        dependent=[(slots[model.parameters[i].name], printer.doprint(e))
                   for i, e in model.dependent],
        start=printer.block(model.start), rhs=printer.block(model.rhs),
        jac=printer.block(_by_nonzero(model.jacobian, model.jacobian_pattern)),
        columns=printer.block(model.columns),
        param_names=named, defaults=[_default(by_name[name].value) for name in named],
        free_params=[slots[p.name] for p in model.parameters[:model.n_free]],
        nominals=([repr(float(nominal.get(name, 1.0))) for name in state_names]
                  if any(s.nominal != 1.0 for s in model.states) else []),
        state_macros=[_macro(name) for name in state_names],
        param_macros=[_macro(name) for name in layout.names[PARAMETER]],
        input_macros=[(_macro(name), slots[name]) for name in layout.names[INPUT]],
        n_params=layout.count(PARAMETER), n_inputs=layout.count(INPUT),
        program=None if model.program is None else printer.program(model.program),
        context_reads=[("t", "double "), ("x", "double *"), ("p", "double *")]
        + ([("d", "double *")] if hybrid else []), real="double",
        newton_tolerances="loops->rtol, loops->atol", newton_steps="DY_NEWTON_STEPS",
        records_time=True, quick_compile=_quick_compile(model),
        newton_rtol=repr(NEWTON_FRACTION * float(model.experiment.rtol)),
        newton_atol=repr(NEWTON_FRACTION * float(model.experiment.atol)),
        jacobian_pattern=(model.implicit.pattern if model.implicit is not None
                          else model.jacobian_pattern),
        implicit=None if model.implicit is None else _implicit(model, layout),
        linear_solver=LINEAR_SOLVERS.index(model.experiment.linear_solver),
        hybrid=hybrid, d_argument=", const double *d" if hybrid else "",
        d_pass=", d" if hybrid else "",
        n_discrete=layout.count(DISCRETE),
        discrete_macros=[_macro(name) for name in layout.names[DISCRETE]],
        discrete_start=(printer.block(model.discrete_start) if layout.count(DISCRETE)
                        else None),
        discrete=None if model.discrete is None else dict(
            n=len(model.discrete.states),
            base_period=repr(float(model.discrete.base_period)),
            every=[str(n) for n in model.discrete.every],
            update_block=printer.block(model.discrete_update)),
        references=reference_enumerators(layout, lambda slot: True),
        variables=_variables(model),
        events=None if model.events is None else event_context(model, printer),
        delays=None if model.delays is None else delay_context(model.delays, printer),
        max_step=_max_step(model),
    )
    context["parts"] = _parts(model, context)
    files = {f"{stem}_model.c": env.get_template("model.c.j2").render(context),
             f"{stem}_model.h": env.get_template("model.h.j2").render(context)}
    part = env.get_template("model_part.c.j2")
    for name, (block, out) in context["parts"].items():
        files[f"{stem}_{name}.c"] = part.render(context, part=name, block=block, out=out)
    return GeneratedCode(stem, files, IDA_RUNTIME_SOURCES if model.implicit else RUNTIME_SOURCES)


def _max_step(model: DerivedModel) -> float:
    """The experiment's max_step, at most the shortest delay at the parameters' defaults:
    a step no longer than the delay reads it from steps already taken (0: no limit)."""
    step = float(model.experiment.max_step or 0.0)
    if model.delays is None:
        return step
    values = parameter_values(model)
    shortest = min(float(line.time.xreplace(values)) for line in model.delays.lines)
    return shortest if step <= 0.0 else min(step, shortest)


def parameter_values(model: DerivedModel) -> dict[sympy.Symbol, sympy.Expr]:
    """Every parameter's default value as a number, the dependent ones computed in order."""
    values: dict[sympy.Symbol, sympy.Expr] = {}
    for par in model.parameters:
        values[symbol(par.name)] = sympy.Float(float(par.value.xreplace(values)))
    return values


def delay_context(delays: DelayCode, printer: CPrinter) -> dict:
    """The delay lines' inputs and times printed (both targets)."""
    return dict(n=len(delays.lines), texts=[line.text for line in delays.lines],
                inputs=printer.block(delays.inputs), times=printer.block(delays.times))


generate.locates_events = True
"""CVODE locates the switches' events (derive/switching.py)."""


def _implicit(model: DerivedModel, layout: Layout) -> dict:
    """The residual and its Jacobian printed with x' at hand."""
    access = {**_access(layout), DAE_DERIVATIVE: ("xp", lambda s: f"xp[{s.index}]")}
    printer = CPrinter(layout, access)
    code = model.implicit
    return {"n_differential": code.n_differential, "residual": printer.block(code.residual),
            "jacobian": printer.block(_by_nonzero(code.jacobian, code.pattern)),
            "declared": [int(d) for d in code.declared], "reduced": int(code.reduced)}


def event_context(model: DerivedModel, printer: CPrinter) -> dict:
    """The events' tables and code, printed: per event its flags, its label (a C string),
    and its actions' results with the storage each one writes."""
    code = model.events
    actions = []
    for event, block in zip(code.events, code.actions):
        printed = printer.block(block)
        targets = [printer.doprint(symbol(name)) for name, _ in event.assignments]
        actions.append({"temps": printed["temps"],
                        "results": [(targets[slot], expr) for slot, expr in printed["results"]]})
    events = code.events
    return dict(
        n=len(events), direction=[e.direction for e in events],
        inclusive=[int(e.inclusive) for e in events],
        timed=[int(e.time is not None) for e in events], stop=[int(e.stop) for e in events],
        switch=[int(e.switch) for e in events] if any(e.switch for e in events) else None,
        names=[_c_string(e.label) for e in events], actions=actions,
        actions_use_v=any(printer.uses([e for _, e in b.temporaries + b.results])["uses_v"]
                          for b in code.actions),
        indicators=printer.block(code.indicators), times=printer.block(code.times))


def _access(layout: Layout) -> Access:
    """One array p holds the parameters, then the inputs (constant in a simulation and
    set like parameters); the discrete states have their own array d."""
    n_p = layout.count(PARAMETER)
    return {STATE: ("x", lambda s: f"x[{s.index}]"), PARAMETER: ("p", lambda s: f"p[{s.index}]"),
            INPUT: ("p", lambda s: f"p[{n_p + s.index}]"),
            DISCRETE: ("d", lambda s: f"d[{s.index}]"),
            WORK: ("v", lambda s: f"v[{s.index}]")}


C_KIND = {STATE: "DY_STATE", PARAMETER: "DY_PARAMETER", INPUT: "DY_INPUT",
          DISCRETE: "DY_DISCRETE", RECORDED: "DY_RECORDED", DERIVATIVE: "DY_DERIVATIVE"}


@dataclass(frozen=True)
class Variable:
    """A variable with a value reference, as the descriptor and an FMU describe it."""

    slot: Slot
    reference: int
    unit: str | None
    start: float | None
    """The declared value when it is a constant; None: computed from parameters."""


def declared_variables(model: DerivedModel) -> list[Variable]:
    """Every variable of the layout's `referenced`, in value-reference order."""
    declared = {name: (unit, None) for name, unit in zip(model.column_names, model.column_units)}
    declared.update({s.name: (s.unit, s.start) for s in model.states})
    declared.update({p.name: (p.unit, p.value) for p in model.parameters})
    if model.discrete_start is not None:  # sampled states and discrete variables
        starts = dict(model.discrete_start.results)
        declared.update({name: (declared.get(name, (None, None))[0], starts.get(j))
                         for j, name in enumerate(model.layout.names[DISCRETE])})
    variables = []
    for slot in model.layout.referenced:
        unit, start = declared.get(slot.name, (None, None))
        constant = start is not None and not start.free_symbols
        variables.append(Variable(slot, model.layout.value_references[slot.name], unit,
                                  float(start) if constant else None))
    return variables


def _variables(model: DerivedModel) -> list[str]:
    """The descriptor's dy_variable initializers, in value-reference order."""
    return [_variable(v) for v in declared_variables(model)]


def _variable(v: Variable) -> str:
    fields = [f".name = {_c_string(v.slot.name)}", f".value_reference = {v.reference}",
              f".kind = {C_KIND[v.slot.kind]}", f".slot = {v.slot.index}"]
    if v.unit is not None:
        fields.append(f".unit = {_c_string(v.unit)}")
    if v.start is not None:
        fields += [f".start = {v.start!r}", ".has_start = 1"]
    return "{ " + ", ".join(fields) + " }"


def _environment() -> jinja2.Environment:
    env = jinja2.Environment(loader=jinja2.PackageLoader("dynco.compiler", "templates"),
                             undefined=jinja2.StrictUndefined, trim_blocks=True,
                             lstrip_blocks=True, keep_trailing_newline=True)
    env.filters["c_string"] = _c_string
    return env


def _by_nonzero(jacobian: CodeBlock, pattern: JacobianPattern | None) -> CodeBlock:
    """The Jacobian writing its k-th structural nonzero (in the pattern's order) to slot k
    instead of row + n*col: one function feeds the dense, band and sparse solvers."""
    if pattern is None:
        return jacobian
    n = pattern.n
    index = {pattern.rows[k] + n * col: k for col in range(n)
             for k in range(pattern.column_start[col], pattern.column_start[col + 1])}
    return replace(jacobian, results=[(index[slot], e) for slot, e in jacobian.results])


def _default(value: sympy.Expr) -> str:
    return repr(float(value)) if not value.free_symbols else "0.0"


def _macro(name: str) -> str:
    return re.sub(r"[^A-Za-z0-9]", "_", name.replace(".", "__"))


def _c_string(text: str) -> str:
    """A C string literal; dynco names are identifiers and dots, escaped anyway."""
    return '"' + text.replace("\\", "\\\\").replace('"', '\\"') + '"'
