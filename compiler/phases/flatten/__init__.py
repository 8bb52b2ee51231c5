"""flatten: hierarchical ModelIR -> FlatModel, dotted names, connections and blocks expanded."""
from __future__ import annotations

from dataclasses import replace

import networkx as nx
import sympy

from dynco.compiler.ir.flat import FlatClock, FlatEquation, FlatModel, FlatOutput, \
    FlatParameter, FlatState, FlatVariable
from dynco.features.blocks.flatten import lower_blocks
from dynco.features.delays.flatten import locate_inputs, with_delays
from dynco.features.noise.flatten import lower_noise
from dynco.features.tables.flatten import add_table_scales, with_tables
from dynco.dsl.expr import names_in, symbol
from dynco.dsl.ir import model as ir
from dynco.features.events.flatten import add_prefixed_events
from dynco.features.multibody.flatten import merge_multibody, prefixed_multibody
from dynco.features.multibody.ir import MultibodyIR
from dynco.features.ports.flatten import connection_equations, port_variables


def flatten(model: ir.ModelIR) -> FlatModel:
    """Expand components into one namespace; top-level inputs become free parameters."""
    flat = FlatModel(model.name, model.doc, model.loc, experiment=model.experiment)
    _Flattener(flat).add(model, prefix="", connected={}, overrides=({}, {}))
    tabulated = with_delays(with_tables(lambda expr: expr, model.tables), flat, model.loc)
    for name, expr in _outputs_in_model_names(model).items():
        out = model.outputs[name]
        flat.outputs[name] = FlatOutput(name, tabulated(expr), out.unit, out.loc)
    locate_inputs(flat)
    return flat


def _outputs_in_model_names(model: ir.ModelIR) -> dict[str, sympy.Expr]:
    """Top-level output expressions with the other outputs they use substituted: outputs
    are CSV columns, not unknowns (validation refused circles)."""
    used = model.outputs_used()
    exprs: dict[str, sympy.Expr] = {}
    for name in reversed(list(nx.topological_sort(nx.DiGraph(used)))):
        exprs[name] = model.outputs[name].expr.xreplace(
            {symbol(u): exprs[u] for u in used[name]})
    return {name: exprs[name] for name in model.outputs}


def _renamer(prefix: str):
    """A function that puts `prefix` in front of every name in an expression."""
    def rename(expr: sympy.Expr) -> sympy.Expr:
        if not prefix:
            return expr
        return expr.xreplace({symbol(n): symbol(prefix + n) for n in names_in(expr)})
    return rename


class _Flattener:
    def __init__(self, flat: FlatModel) -> None:
        self.flat = flat

    def add(self, model: ir.ModelIR, prefix: str,
            connected: dict[str, tuple[sympy.Expr, ir.Connection]],
            overrides: tuple[dict[str, sympy.Expr], dict[str, sympy.Expr]]) -> None:
        """Add `model` under `prefix`; `connected` and `overrides` are already renamed."""
        rename = with_delays(with_tables(_renamer(prefix), model.tables), self.flat, model.loc)
        add_table_scales(self.flat, model.tables, prefix)
        param_values, start_values = overrides
        for name, par in model.parameters.items():
            value = param_values.get(name, rename(par.value))
            self.flat.parameters[prefix + name] = FlatParameter(
                prefix + name, value, par.unit, par.doc, par.loc)
        for name, inp in model.inputs.items():
            self.add_input(prefix + name, inp, connected.get(name), rename)
        for name, st in model.states.items():
            start = start_values.get(name, rename(st.start))
            self.flat.states[prefix + name] = replace(st, name=prefix + name, start=start)
        for name, var in model.variables.items():
            expr = None if var.expr is None else rename(var.expr)
            start = None if var.start is None else rename(var.start)
            self.flat.variables[prefix + name] = FlatVariable(prefix + name, expr, var.unit,
                                                              var.doc, var.loc, start=start)
        for name, out in model.outputs.items():  # values of the model, as columns too
            self.flat.variables[prefix + name] = FlatVariable(
                prefix + name, rename(out.expr), out.unit, "", out.loc, alias=True)
        for var in port_variables(model.ports, prefix):
            self.flat.variables[var.name] = var
        for eq in model.equations:
            self.flat.equations.append(
                FlatEquation(rename(eq.lhs), rename(eq.rhs), eq.text, eq.loc))
        if model.multibody is not None:
            self.add_multibody(model.multibody, prefix, rename, start_values)
        for clock_name, clock in model.discrete.items():
            self.flat.discrete.append(FlatClock(
                prefix + clock_name, clock.period,
                {prefix + n: replace(st, name=prefix + n, start=rename(st.start))
                 for n, st in clock.states.items()},
                {prefix + n: FlatEquation(rename(eq.lhs), rename(eq.rhs), eq.text, eq.loc)
                 for n, eq in clock.updates.items()},
                clock.loc, clock.period_loc))
        add_prefixed_events(self.flat.events, model.events, prefix, rename)
        if model.blocks:
            lower_blocks(self.flat, model.blocks, prefix, rename)
        lower_noise(self.flat, model.noise, prefix, rename)
        for comp_name, component in model.components.items():
            self.add_component(prefix, comp_name, component, model.connections, rename)
        # after the components: a contradiction is then reported at the connect line
        self.flat.equations += connection_equations(model, prefix)

    def add_multibody(self, system: MultibodyIR, prefix: str, rename,
                      start_values: dict[str, sympy.Expr]) -> None:
        """Coordinates and speeds become states, measures variables; the rest is merged."""
        renamed = prefixed_multibody(system, prefix, rename)
        for local, item in (*system.coordinates.items(), *system.speeds.items()):
            start = start_values.get(local, rename(item.start))
            self.flat.states[prefix + local] = FlatState(prefix + local, start, item.unit,
                                                         item.doc, item.loc)
        for measure in renamed.measures.values():
            self.flat.variables[measure.name] = FlatVariable(measure.name, None, measure.unit,
                                                             measure.doc, measure.loc)
        self.flat.multibody = merge_multibody(self.flat.multibody, renamed)

    def add_input(self, name: str, inp: ir.Input,
                  source: tuple[sympy.Expr, ir.Connection] | None, rename) -> None:
        if source is not None:
            expr, conn = source
            self.flat.variables[name] = FlatVariable(
                name, expr, inp.unit, inp.doc, conn.loc, alias=True,
                definition=f"the connection `{conn.source} -> {conn.target}`")
            return
        value = sympy.Integer(0) if inp.value is None else rename(inp.value)
        self.flat.parameters[name] = FlatParameter(name, value, inp.unit, inp.doc, inp.loc,
                                                   is_input=True)

    def add_component(self, prefix: str, comp_name: str, component: ir.Component,
                      connections: list[ir.Connection], rename) -> None:
        sub_prefix = f"{prefix}{comp_name}."
        if not prefix and component.model.sources:
            self.flat.parts[comp_name] = (component.loc, component.model.sources[0])
        connected = {conn.target.partition(".")[2]: (symbol(prefix + conn.source), conn)
                     for conn in connections if conn.target.partition(".")[0] == comp_name}
        overrides = ({k: rename(o.value) for k, o in component.parameters.items()},
                     {k: rename(o.value) for k, o in component.starts.items()})
        self.add(component.model, sub_prefix, connected, overrides)
