"""structure: FlatModel -> OdeSystem, by matching, strongly connected components and solving.

The structure is checked first: alias equations (a = b, a = -b, a = 0: aliases.py) are
removed and their unknowns substituted, and where constraints need it the index is
reduced (index_reduction.py: Pantelides, dummy derivatives). Every other equation is then
matched to one unknown (a state derivative or an algebraic variable without a
definition); the blocks of the dependency graph are solved one by one in evaluation order
(BLT). A block of several unknowns (an algebraic loop) is solved symbolically when it is
linear in its unknowns (a large one by sparse elimination, linear.py), and torn otherwise
(tearing.py): a few tearing variables, solved for by Newton's method at run time,
determine the others by explicit assignments. A reduced model whose constraints stay
implicit (a block not solved symbolically), or one with `solver: ida`, becomes residuals
for IDA.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path

import networkx as nx
import sympy
from networkx.algorithms import bipartite
from sympy.solvers.solveset import NonlinearError

from dynco.compiler.ir.flat import FlatModel, FlatParameter
from dynco.compiler.ir.linear_system import LinearSystem
from dynco.compiler.ir.system import (Block, ExplicitBlock, ImplicitSystem, OdeSystem,
                                      TornBlock, derivative_symbol)
from dynco.compiler.phases.structure.aliases import Elimination, eliminate_aliases
from dynco.compiler.phases.structure.discrete import schedule
from dynco.compiler.phases.structure.index_reduction import (Reduced, default_parameters,
                                                             expanded_definitions, reduce_index)
from dynco.compiler.phases.structure.linear import sparse_solution
from dynco.compiler.phases.structure.state_selection import dynamic_selection
from dynco.compiler.phases.structure.tearing import tear
from dynco.dsl.expr import TIME, der, symbol
from dynco.dsl.resolve import LIBRARY
from dynco.dsl.source import DyncoError, DyncoWarning, SourceLoc

MAX_DENSE_BLOCK = 12
"""Linear blocks up to this size are solved by a dense symbolic LU, larger ones by sparse
elimination (structure/linear.py)."""
MAX_LINEAR_BLOCK = 400
"""Beyond this a block is not even tried as linear (its matrix would be built dense)."""
MAX_TORN_BLOCK = 60
"""The greedy tearing takes about n^4 set operations: a loop beyond this is refused."""


@dataclass
class _Node:
    symbol: sympy.Symbol
    residual: sympy.Expr | None
    """lhs - rhs of the matched equation; None for a defined variable."""
    definition: sympy.Expr | None
    loc: SourceLoc
    label: str
    system: LinearSystem | None = None
    """The numerically solved linear system that determines this unknown, if any."""
    start: sympy.Expr = sympy.Integer(0)
    """The first guess, should a nonlinear loop be torn at this unknown."""

    @property
    def equation(self) -> sympy.Expr:
        """The node's equation as a residual: a definition is `symbol - definition`."""
        return self.residual if self.residual is not None else self.symbol - self.definition


def analyse_structure(flat: FlatModel) -> OdeSystem:
    """Drop the aliases, then sort and solve the flat equations into an explicit ODE,
    reducing the index first where constraints need it; a DAE that stays implicit (or
    `solver: ida`) becomes the residual system for IDA."""
    to_dummy = {der(symbol(s)): derivative_symbol(s) for s in flat.states}
    elimination = eliminate_aliases(
        flat, [(eq, (eq.lhs - eq.rhs).xreplace(to_dummy)) for eq in flat.equations])
    try:
        system = _structured(flat, elimination, to_dummy)
    except DyncoError as error:
        raise in_user_model(flat, error) from None
    if elimination.warnings:
        system = replace(system, warnings=[*elimination.warnings, *system.warnings])
    return system


def in_user_model(flat: FlatModel, error: DyncoError) -> DyncoError:
    """An error located in an installed library part, located instead at the line of the
    user's model that instantiates the part (the one the message names, when several
    are instances of the same file), the part's own line kept in the message."""
    library = (LIBRARY / "library").resolve()
    try:
        inside = Path(error.loc.file).resolve().is_relative_to(library)
    except (OSError, ValueError):
        inside = False
    same_file = [name for name, (_, file) in flat.parts.items()
                 if Path(file).resolve() == Path(error.loc.file).resolve()]
    if not inside or not same_file:
        return error
    named = [name for name in same_file if f"{name}." in error.message]
    name = (named or same_file)[0]
    part = f"{Path(error.loc.file).resolve().relative_to(LIBRARY)}:{error.loc.line}:" \
           f"{max(error.loc.col, 1)}"
    return DyncoError(f"in component {name} ({part}): {error.message}", flat.parts[name][0],
                      error.hint)


def _structured(flat: FlatModel, elimination: Elimination,
                to_dummy: dict[sympy.Expr, sympy.Symbol]) -> OdeSystem:
    """The system of the equations alias elimination left."""
    recording = _recording(flat, elimination)
    flat, residuals = elimination.flat, elimination.residuals
    _check_derivatives_known(flat, residuals, to_dummy)
    system_nodes = _system_nodes(flat.linear_systems, to_dummy)
    if system_nodes:
        unknowns = {derivative_symbol(s): f"der({s})" for s in flat.states}
        unknowns.update({symbol(n): n for n, v in flat.variables.items() if v.expr is None})
        return _explicit(flat, residuals, unknowns, system_nodes, list(flat.states), [],
                         recording)
    definitions = {symbol(n): v.expr for n, v in flat.variables.items() if v.expr is not None}
    if flat.experiment.solver != "ida" and _explicit_ode(flat, residuals, definitions):
        unknowns = {derivative_symbol(s): f"der({s})" for s in flat.states}
        return _explicit(flat, residuals, unknowns, {}, list(flat.states), [], recording)
    reduced = reduce_index(flat, residuals, definitions, elimination.removed)
    if flat.experiment.solver == "ida":
        return _implicit(flat, reduced, definitions, recording)
    if not reduced.differentiated:
        return _explicit(flat, residuals, reduced.unknowns, {}, list(flat.states), [],
                         recording)
    try:
        system = _explicit(flat, reduced.equations, reduced.unknowns, {}, reduced.differential,
                           reduced.demoted, recording)
    except DyncoError:  # a block after the reduction that the explicit path cannot take
        return _implicit(flat, reduced, definitions, recording)
    if system.torn_blocks:
        # IDA's consistent initial values and error control keep to the constraints'
        # branch the start values choose; a torn loop would hold it by its last guess only
        return _implicit(flat, reduced, definitions, recording)
    return system


def _explicit(flat: FlatModel, residuals, unknowns: dict[sympy.Symbol, str],
              system_nodes: dict[sympy.Symbol, _Node], differential: list[str],
              demoted: list[str], recording: _Recording) -> OdeSystem:
    """Match, sort and solve: the blocks of an explicit ODE in the differential states;
    demoted states are recorded as variables."""
    nodes = _match(flat, residuals, {u: n for u, n in unknowns.items() if u not in system_nodes})
    for name, var in flat.variables.items():
        if var.expr is None and var.start is not None:
            nodes[symbol(name)].start = var.start
    nodes.update(system_nodes)
    for name, var in flat.variables.items():
        if var.expr is not None:
            nodes[symbol(name)] = _Node(symbol(name), None, var.expr, var.loc, name)
    blocks = _solve_in_order(nodes)
    return OdeSystem(
        flat.name, flat.doc, flat.loc, [flat.states[n] for n in differential],
        _order_parameters(flat), blocks, [derivative_symbol(s) for s in differential],
        outputs=[(n, out.expr) for n, out in flat.outputs.items()],
        variables=demoted + recording.variables, experiment=flat.experiment,
        discrete=schedule(flat), discrete_variables=list(flat.events.variables.values()),
        events=flat.located_events, units=recording.units, aliases=recording.aliases,
        warnings=_overridden_starts(flat, blocks, differential, demoted),
        locations={sym: node.loc for sym, node in nodes.items()}, delays=flat.delays)


def _implicit(flat: FlatModel, reduced: Reduced, definitions, recording: _Recording
              ) -> OdeSystem:
    """The residual system F(t, y, y') = 0: differential states first, then the algebraic
    unknowns (demoted states first); sampled blocks and events as on the ODE path."""
    derivatives = [derivative_symbol(n) for n in reduced.differential]
    algebraic = [symbol(n) for n in reduced.demoted]
    algebraic += [u for u in reduced.unknowns if u not in derivatives and u not in algebraic]
    unknowns = [symbol(n) for n in reduced.differential] + algebraic
    if not unknowns:
        raise DyncoError(f"{flat.name} has no unknowns for IDA to integrate", flat.loc,
                         "remove `solver: ida`")
    expanded = expanded_definitions(definitions)
    residuals = [r for _, r in reduced.equations]
    for (eq, residual) in reduced.equations:
        looped = residual.free_symbols & definitions.keys()
        if looped:
            raise DyncoError(f"algebraic loop among {', '.join(sorted(map(str, looped)))}",
                             flat.variables[str(looped.pop())].loc,
                             "each of these is defined in terms of the others; break the cycle")
    guesses = [_guess(flat, u.name) for u in unknowns]
    n_differential = len(derivatives)
    declared = [i >= n_differential and u.name in flat.states for i, u in enumerate(unknowns)]
    implicit = ImplicitSystem(unknowns, derivatives, residuals, guesses, declared, expanded,
                              reduced.differentiated > 0)
    discrete_variables = list(flat.events.variables.values())
    events = flat.located_events
    selection = dynamic_selection(flat, reduced.alternative, implicit)
    if selection is not None:
        implicit = selection.implicit
        discrete_variables.append(selection.variable)
        events = [*events, selection.event]
    return OdeSystem(
        flat.name, flat.doc, flat.loc, list(flat.states.values()), _order_parameters(flat),
        [], [], outputs=[(n, out.expr) for n, out in flat.outputs.items()],
        variables=recording.variables, experiment=flat.experiment, units=recording.units,
        aliases=recording.aliases, discrete=schedule(flat), delays=flat.delays,
        discrete_variables=discrete_variables, events=events, implicit=implicit)


@dataclass
class _Recording:
    """What the system records of the variables as declared, eliminated aliases included."""
    variables: list[str]
    units: dict[str, str | None]
    """The declared unit (SI) of every top-level output, algebraic variable and state (a
    demoted state is recorded as a variable)."""
    aliases: dict[str, sympy.Expr]


def _recording(declared: FlatModel, elimination: Elimination) -> _Recording:
    recorded = [n for n, v in declared.variables.items() if not v.alias]
    return _Recording(
        recorded, {name: item.unit for table in (declared.outputs, declared.variables,
                                                 declared.states) for name, item in table.items()},
        {n: elimination.aliases[n] for n in recorded if n in elimination.aliases})


def _guess(flat: FlatModel, name: str) -> sympy.Expr:
    """A start value for IDACalcIC: the declared one (a state's `start`, a variable's
    `start:`), else 0."""
    if name in flat.states:
        return flat.states[name].start
    var = flat.variables.get(name)
    return var.start if var is not None and var.start is not None else sympy.Integer(0)


START_MISMATCH = 1e-6
"""Relative difference from which a computed start value no longer honours the declared one."""


def _overridden_starts(flat: FlatModel, blocks: list[Block], differential: list[str],
                       demoted: list[str]) -> list[DyncoWarning]:
    """A warning per demoted state whose declared start differs from the value the
    constraints give it at t = 0 (default parameters)."""
    if not demoted or not all(isinstance(b, ExplicitBlock) for b in blocks):
        return []  # loops: such a model goes to IDA, whose driver checks the starts
    values = {TIME: sympy.Integer(0)}
    params = default_parameters(flat)
    values.update(params)
    values.update({symbol(n): flat.states[n].start.xreplace(params) for n in differential})
    for block in blocks:
        for sym, expr in block.assignments:
            values[sym] = expr.xreplace(values)
    warnings = []
    for name in demoted:
        state = flat.states[name]
        try:
            given, computed = float(state.start.xreplace(params)), float(values[symbol(name)])
        except (TypeError, ValueError):  # depends on discrete states or is not real: unchecked
            continue
        if abs(given - computed) > START_MISMATCH * max(1.0, abs(given)):
            warnings.append(DyncoWarning(
                f"the start value {given:g} of {name} cannot be honoured: the constraints "
                f"determine {name}, which is {computed:.6g} at t = 0", state.loc))
    return warnings


def _explicit_ode(flat: FlatModel, residuals, definitions: dict[sympy.Symbol, sympy.Expr]
                  ) -> bool:
    """Every equation der(x) = f with no derivative in f or in a defined variable, one per
    state, and no undefined variable: index 0, so no reduction (whose expansion of the
    definitions grows exponentially with their depth, e.g. articulated-body recursions)."""
    derivatives = {derivative_symbol(s) for s in flat.states}
    if len(residuals) != len(derivatives) or any(v.expr is None for v in flat.variables.values()):
        return False
    solved = set()
    for _, residual in residuals:
        present = residual.free_symbols & derivatives
        if len(present) != 1:
            return False
        (derivative,) = present
        if (residual - derivative).free_symbols & derivatives:
            return False
        solved.add(derivative)
    return solved == derivatives and not any(
        expr.free_symbols & derivatives for expr in definitions.values())


def _check_derivatives_known(flat: FlatModel, residuals, to_dummy) -> None:
    for eq, residual in residuals:
        leftover = residual.atoms(der)
        if leftover:
            raise DyncoError(f"equation `{eq.text}` takes the derivative of "
                             f"{leftover.pop().args[0]}, which is not a state", eq.loc,
                             "der() applies to states, and to a port variable connected "
                             "to one; declare the variable a state if its derivative "
                             "is meant")


def _match(flat: FlatModel, residuals, unknowns: dict[sympy.Symbol, str]
           ) -> dict[sympy.Symbol, _Node]:
    graph = nx.Graph()
    graph.add_nodes_from(range(len(residuals)), bipartite=0)
    graph.add_nodes_from(unknowns, bipartite=1)
    for index, (eq, residual) in enumerate(residuals):
        present = residual.free_symbols & unknowns.keys()
        if not present and residual.free_symbols & {symbol(s) for s in flat.states}:
            _raise_state_constraint(flat, eq, residual)
        if not present:
            raise DyncoError(f"equation `{eq.text}` contains no derivative and no undefined "
                             "variable, so it determines nothing", eq.loc,
                             "an algebraic constraint between states needs a DAE solver; "
                             "define a variable, or remove the equation")
        graph.add_edges_from((index, u) for u in _by_name(present))
    matching = bipartite.maximum_matching(graph, top_nodes=range(len(residuals)))
    for index, (eq, residual) in enumerate(residuals):
        if index not in matching:
            _raise_surplus(flat, residuals, index, matching, unknowns)
    for unknown, label in unknowns.items():
        if unknown not in matching:
            _raise_undetermined(flat, residuals, unknown, label)
    return {u: _Node(u, residuals[matching[u]][1], None, residuals[matching[u]][0].loc,
                     unknowns[u])
            for u in unknowns}


def _raise_state_constraint(flat: FlatModel, eq, residual: sympy.Expr) -> None:
    states = sorted(s.name for s in residual.free_symbols if s.name in flat.states)
    raise DyncoError(f"equation `{eq.text}` constrains the states {', '.join(states)} "
                     "(after the connections are substituted): the system needs index "
                     "reduction, which dynco does not do for models with multibody "
                     "systems yet", eq.loc,
                     "express the constraint in the multibody section's coordinates, or "
                     "couple the parts through a spring")


def _raise_surplus(flat, residuals, index, matching, unknowns) -> None:
    eq, residual = residuals[index]
    present = sorted(unknowns[u] for u in residual.free_symbols & unknowns.keys())
    for u in residual.free_symbols & unknowns.keys():
        other = residuals[matching[u]][0] if u in matching else None
        if other is not None and unknowns[u].startswith("der("):
            raise DyncoError(
                f"state {unknowns[u][4:-1]} has two equations: `{other.text}` "
                f"(line {other.loc.line}) and `{eq.text}`", eq.loc,
                "each state needs exactly one equation for its derivative")
    raise DyncoError(f"equation `{eq.text}` is one too many: {', '.join(present)} "
                     "are already determined by other equations", eq.loc,
                     "remove it, or declare the unknown it should determine")


def _raise_undetermined(flat, residuals, unknown, label) -> None:
    mentioned = [eq for eq, r in residuals if unknown in r.free_symbols]
    if label.startswith("der("):
        state = flat.states[label[4:-1]]
        if not mentioned:
            raise DyncoError(f"state {state.name} has no equation", state.loc,
                             f"add an equation with der({state.name}), e.g. "
                             f"`der({state.name}) = ...`")
        where = state.loc
    else:
        var = flat.variables[label]
        if not mentioned:
            raise DyncoError(f"variable {label} has no definition and appears in no equation",
                             var.loc, f"give it `expr:` or add an equation for {label}")
        where = var.loc
    lines = ", ".join(str(eq.loc.line) for eq in mentioned)
    raise DyncoError(f"{label} is not determined: the equations it appears in (lines {lines}) "
                     "are all used for other unknowns", where,
                     "the model has fewer equations than unknowns")


def _system_nodes(systems: list[LinearSystem], to_dummy) -> dict[sympy.Symbol, _Node]:
    """One node per unknown of each system; each depends on all of the system's inputs
    and on the other unknowns, so that the system stays one block."""
    nodes = {}
    for given in systems:
        system = replace(given, matrix={k: e.xreplace(to_dummy) for k, e in given.matrix.items()},
                         rhs=[e.xreplace(to_dummy) for e in given.rhs])
        unknowns = [derivative_symbol(s) for s in system.states]
        inputs = sympy.Tuple(*system.expressions(), *unknowns)
        for unknown, state in zip(unknowns, system.states):
            nodes[unknown] = _Node(unknown, None, inputs, system.loc, f"der({state})", system)
    return nodes


def _system_block(block: list[_Node]) -> LinearSystem:
    system = block[0].system
    if len(block) != system.size or any(node.system is not system for node in block):
        _raise_loop(block)
    unknowns = {derivative_symbol(s) for s in system.states}
    if any(e.free_symbols & unknowns for e in system.expressions()):
        raise DyncoError(f"algebraic loop: {system.label} depends on its own unknowns",
                         system.loc, "forces may not depend on accelerations")
    return system


def _solve_in_order(nodes: dict[sympy.Symbol, _Node]) -> list[Block]:
    """The strongly connected components in topological order, each solved; consecutive
    assignments form one explicit block."""
    graph = nx.DiGraph()
    graph.add_nodes_from(nodes)
    for sym, node in nodes.items():
        expr = node.residual if node.residual is not None else node.definition
        graph.add_edges_from((dep, sym) for dep in _by_name(expr.free_symbols & nodes.keys())
                             if dep != sym or node.residual is None)
    condensed = nx.condensation(graph)
    blocks: list[Block] = []
    for block_id in nx.topological_sort(condensed):
        members = sorted(condensed.nodes[block_id]["members"], key=lambda s: s.name)
        block = [nodes[m] for m in members]
        if any(node.system is not None for node in block):
            blocks.append(_system_block(block))
            continue
        solved = _solve_block(block)
        if isinstance(solved, TornBlock):
            blocks.append(solved)
        elif blocks and isinstance(blocks[-1], ExplicitBlock):
            blocks[-1].assignments.extend(solved)
        else:
            blocks.append(ExplicitBlock(solved))
    return blocks


def _by_name(symbols: set[sympy.Symbol]) -> list[sympy.Symbol]:
    """A set in a fixed order: graph algorithms follow insertion order, and the order of a
    set of symbols changes with PYTHONHASHSEED (and with it the generated C)."""
    return sorted(symbols, key=lambda s: s.name)


def _solve_block(block: list[_Node]) -> list[tuple[sympy.Symbol, sympy.Expr]] | TornBlock:
    """Assignments of the block's unknowns, solved symbolically, or the block torn."""
    if len(block) == 1 and block[0].residual is None:
        node = block[0]
        if node.symbol in node.definition.free_symbols:
            raise DyncoError(f"algebraic loop: {node.label} is defined in terms of itself",
                             node.loc, "break the loop, or make one of its quantities a state")
        return [(node.symbol, node.definition)]
    if len(block) == 1 and (solved := solved_at_sight(block[0].equation, block[0].symbol)):
        return [(block[0].symbol, solved)]
    unknowns = [node.symbol for node in block]
    matrix = None
    if len(block) <= MAX_LINEAR_BLOCK:
        try:
            matrix, rhs = sympy.linear_eq_to_matrix([node.equation for node in block], unknowns)
        except NonlinearError:
            pass
    if matrix is None or any(matrix.has(u) or rhs.has(u) for u in unknowns):
        return _torn_block(block)
    if len(block) == 1:
        if matrix[0, 0] == 0:
            _raise_singular(block)
        return [(unknowns[0], rhs[0] / matrix[0, 0])]
    if len(block) > MAX_DENSE_BLOCK:
        return sparse_solution(matrix, rhs, unknowns) or _raise_singular(block)
    if matrix.det() == 0:
        _raise_singular(block)
    return list(zip(unknowns, matrix.LUsolve(rhs)))


def solved_at_sight(residual: sympy.Expr, unknown: sympy.Symbol) -> sympy.Expr | None:
    """The solution of `unknown + rest = 0` with rest free of the unknown (der(x) = ...
    written as a residual): -rest, as sympy.linear_eq_to_matrix and the division by its
    coefficient 1 give it, without building the matrices (a third of the structure phase
    on a 5000-equation chain); None for any other residual."""
    terms = sympy.Add.make_args(residual)
    rest = [term for term in terms if term != unknown]
    if len(rest) != len(terms) - 1 or any(unknown in term.free_symbols for term in rest):
        return None
    return -sympy.Add(*rest) / sympy.S.One


def _torn_block(block: list[_Node]) -> TornBlock:
    """The nonlinear block torn at algebraic variables; a derivative that cannot be
    computed causally from them is an error (an implicit ODE, not solved here)."""
    unknowns = [node.symbol for node in block]
    equations = [node.equation for node in block]
    derivatives = {node.symbol for node in block if node.label.startswith("der(")}
    if len(block) > MAX_TORN_BLOCK:
        _raise_loop(block, f": {len(block)} unknowns, more than the {MAX_TORN_BLOCK} dynco "
                    "tears")
    torn = tear(equations, unknowns, set(unknowns) - derivatives)
    if torn is None:
        if len(block) == 1:
            node = block[0]
            raise DyncoError(f"the equation for {node.label} cannot be solved for it: "
                             f"{node.label} does not appear linearly", node.loc,
                             f"rewrite the equation so that {node.label} appears linearly, "
                             "e.g. `der(x) = ...`")
        _raise_loop(block, ": its derivatives cannot be computed explicitly from algebraic "
                    "tearing variables")
    by_symbol = {node.symbol: node for node in block}
    return TornBlock(
        tearing=torn.tearing, inner=[(var, value) for _, var, value in torn.inner],
        residuals=[equations[eq] for eq in torn.residuals],
        start=[by_symbol[var].start for var in torn.tearing],
        labels=[node.label for node in block],
        locs=sorted((node.loc for node in block), key=lambda l: (l.file, l.line, l.col)))


def _raise_singular(block: list[_Node]) -> None:
    raise DyncoError(f"the algebraic loop among {', '.join(n.label for n in block)} is "
                     "singular", block[0].loc, "its equations do not determine these unknowns")


def _raise_loop(block: list[_Node], why: str = "") -> None:
    names = ", ".join(node.label for node in block)
    raise DyncoError(f"algebraic loop among {names}{why}", block[0].loc,
                     "each of these is computed from the others; break the cycle, e.g. by "
                     "making one of them a state or solving the loop by hand")


def _order_parameters(flat: FlatModel) -> list[FlatParameter]:
    free = [p for p in flat.parameters.values() if p.free]
    dependent = {symbol(p.name): p for p in flat.parameters.values() if not p.free}
    graph = nx.DiGraph()
    graph.add_nodes_from(dependent)
    for sym, par in dependent.items():
        graph.add_edges_from((dep, sym) for dep in par.value.free_symbols & dependent.keys())
    try:
        order = list(nx.lexicographical_topological_sort(graph, key=lambda s: s.name))
    except nx.NetworkXUnfeasible:
        cycle = nx.find_cycle(graph)
        first = dependent[cycle[0][0]]
        raise DyncoError("parameters defined in a circle: " +
                         " -> ".join(str(a) for a, _ in cycle), first.loc,
                         "give one of them a number") from None
    return free + [dependent[s] for s in order]
