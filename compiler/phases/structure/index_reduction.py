"""index_reduction: structural checks, Pantelides' algorithm and dummy derivatives.

Structural check: the equations against the variables (a state and its derivative count
as one variable) must have a perfect matching; otherwise the Dulmage-Mendelsohn
decomposition of a maximum matching names the over-determined part (the equations and
unknowns reachable by alternating paths from an unmatched equation) and the
under-determined part (reachable from an unmatched unknown).

Pantelides, "The consistent initialization of differential-algebraic systems", SIAM J.
Sci. Stat. Comput. 9(2), 1988: match the equations to the highest derivatives of the
variables; an unmatched equation and what its alternating paths reach form a
structurally singular subset with one equation too many, so every equation of the
subset is differentiated in time and every unknown of it raised to its next derivative;
repeated until every equation is matched.

Mattsson and Söderlind, "Index reduction in differential-algebraic equations using
dummy derivatives", SIAM J. Sci. Comput. 14(3), 1993: all equations are kept,
differentiated ones beside the originals, and one derivative per differentiation becomes
an algebraic unknown (a dummy derivative). Level by level, from the most differentiated
equations down to those differentiated once, the equations of the level choose as many
of their derivatives as they are equations, such that the Jacobian of the equations with
respect to the chosen ones is non-singular; the next level chooses among the chosen ones
with one derivative less.

The choice is the heuristic of `_choose_columns` (static, except where one constraint
chose between two states at every level: `Alternative`, which state_selection.py
switches at run time):
a derivative whose variable is not a declared state (a derivative of a derivative, or of
an algebraic variable) becomes a dummy before one of a declared state, so that the states
the user listed stay states where they can; among equals, Gaussian elimination on the
Jacobian at the start values (declared start values and parameter values; every other
unknown taken as 0) takes the largest pivot, and the later-declared variable on a tie.
When no choice is regular at the start values the model is refused.
"""
from __future__ import annotations

from dataclasses import dataclass, field

import networkx as nx
import numpy as np
import sympy
from networkx.algorithms import bipartite

from dynco.compiler.ir.flat import FlatEquation, FlatModel
from dynco.dsl.expr import TIME, symbol
from dynco.dsl.source import DyncoError, SourceLoc

MAX_DIFFERENTIATIONS_PER_EQUATION = 8
"""Pantelides terminates on a structurally regular system; this guards the rest."""

PIVOT_TOLERANCE = 1e-10
"""A pivot below this (relative to the largest Jacobian entry) counts as zero."""

_NUMBER_WORDS = ("no", "one", "two", "three", "four", "five", "six", "seven", "eight", "nine")


@dataclass
class Reduced:
    """The equations after index reduction: as many as `unknowns`, of index at most one."""

    equations: list[tuple[FlatEquation, sympy.Expr]]
    """(equation, residual): the flat equations, defined variables substituted, then
    their time derivatives."""
    differential: list[str]
    """The declared states that stay states, in declaration order."""
    demoted: list[str]
    """The declared states that the constraints determine (their derivative is a dummy)."""
    unknowns: dict[sympy.Symbol, str]
    """Every unknown with its label: der(x) of each differential state, and the
    algebraic ones (demoted states, dummy derivatives, undefined variables)."""
    differentiated: int = 0
    """How many equations were differentiated; 0: the model needed no reduction."""
    alternative: Alternative | None = None
    """The other choice of states, where one constraint chooses between two."""


@dataclass
class Alternative:
    """One constraint's other regular choice of dummy derivatives (dynamic state
    selection, structure/state_selection.py): per level where the constraint chose one of
    two declared states' derivatives, the state it kept and the one it demoted; and the
    lowest level's equation, whose Jacobian entries for the two are the pivots."""

    pairs: list[tuple[str, str]]
    """(kept, demoted) of the static choice, the lowest derivative level last."""
    pivot_equation: sympy.Expr
    """The lowest level's equation (the constraint differentiated once)."""


@dataclass
class _Version:
    origin: int
    """Index of the flat equation it derives from."""
    order: int
    residual: sympy.Expr


@dataclass
class _Variables:
    """The variables (declared states and undefined algebraic variables) and the symbols
    of their derivatives: der(x), der(der(x)), ..."""

    names: list[str]
    states: set[str]
    highest: dict[str, int] = field(default_factory=dict)
    symbols: dict[sympy.Symbol, tuple[str, int]] = field(default_factory=dict)

    def __post_init__(self):
        for name in self.names:
            self.highest[name] = 1 if name in self.states else 0
            for order in range(self.highest[name] + 1):
                self.at(name, order)

    def at(self, name: str, order: int) -> sympy.Symbol:
        sym = symbol("der(" * order + name + ")" * order)
        self.symbols.setdefault(sym, (name, order))
        return sym

    def derivative(self, sym: sympy.Symbol) -> sympy.Symbol:
        name, order = self.symbols[sym]
        return self.at(name, order + 1)

    def incidence(self, residual: sympy.Expr, highest_only: bool) -> set[str]:
        found = (self.symbols.get(s) for s in residual.free_symbols)
        return {name for name, order in filter(None, found)
                if not highest_only or order == self.highest[name]}


def reduce_index(flat: FlatModel, residuals: list[tuple[FlatEquation, sympy.Expr]],
                 definitions: dict[sympy.Symbol, sympy.Expr],
                 aliases: list[tuple[FlatEquation, set[str]]] = ()) -> Reduced:
    """Check the structure, reduce the index and choose the dummy derivatives.
    `residuals` use derivative symbols; `definitions` are the defined variables'
    expressions, substituted here; `aliases` the alias equations eliminated before, by
    the unknowns they joined, for the messages."""
    expanded = expanded_definitions(definitions)
    equations = [(eq, r.xreplace(expanded)) for eq, r in residuals]
    undefined = [n for n, v in flat.variables.items() if v.expr is None]
    variables = _Variables(list(flat.states) + undefined, set(flat.states))
    _check_regular(flat, equations, variables, aliases)
    versions = [_Version(i, 0, r) for i, (_, r) in enumerate(equations)]
    _pantelides(versions, variables, flat, equations)
    differentiated = [v for v in versions if v.order > 0]
    if not differentiated:
        unknowns = {variables.at(n, 1): f"der({n})" for n in flat.states}
        unknowns.update({symbol(n): n for n in undefined})
        return Reduced(equations, list(flat.states), [], unknowns)
    dummies, alternative = _dummy_derivatives(versions, variables, flat, equations)
    differential, unknowns = _final_unknowns(variables, dummies, flat)
    final = [(_differentiated_equation(equations[v.origin][0], v.order), v.residual)
             for v in versions]
    demoted = [n for n in flat.states if n not in differential]
    return Reduced(final, differential, demoted, unknowns, len(differentiated), alternative)


def expanded_definitions(definitions: dict[sympy.Symbol, sympy.Expr]
                          ) -> dict[sympy.Symbol, sympy.Expr]:
    """Each defined variable in terms of undefined quantities only."""
    expanded: dict[sympy.Symbol, sympy.Expr] = {}

    def expand(sym: sympy.Symbol, seen: tuple) -> sympy.Expr:
        if sym not in expanded:
            if sym in seen:  # a cycle: reported by the block sorting with its names
                return sym
            expr = definitions[sym]
            inner = {s: expand(s, seen + (sym,)) for s in expr.free_symbols & definitions.keys()}
            expanded[sym] = expr.xreplace(inner)
        return expanded[sym]

    for sym in definitions:
        expand(sym, ())
    return expanded


def _differentiated_equation(eq: FlatEquation, order: int) -> FlatEquation:
    """The flat equation standing for its order-th time derivative, in messages."""
    if order == 0:
        return eq
    power = "" if order == 1 else f"^{order}"
    return FlatEquation(eq.lhs, eq.rhs, f"d{power}/dt{power} of `{eq.text}`", eq.loc)


# ---- structure ---------------------------------------------------------------------

def _bipartite(rows: dict[int, set[str]]) -> tuple[nx.Graph, dict]:
    """The graph of equations ("e", i) and variables ("v", name), and a maximum matching."""
    graph = nx.Graph()
    graph.add_nodes_from((("e", i) for i in rows), bipartite=0)
    for i, names in rows.items():
        graph.add_edges_from((("e", i), ("v", n)) for n in names)
    matching = bipartite.maximum_matching(graph, top_nodes=[("e", i) for i in rows])
    return graph, matching


def _alternating_reach(graph: nx.Graph, matching: dict, starts: list) -> set:
    """Every node reachable from `starts` (unmatched) along edges, then matched edges."""
    seen, frontier = set(starts), list(starts)
    while frontier:
        node = frontier.pop()
        for neighbour in graph.neighbors(node):
            partner = matching.get(neighbour)
            for step in (neighbour, partner):
                if step is not None and step not in seen:
                    seen.add(step)
                    frontier.append(step)
    return seen


def _check_regular(flat: FlatModel, equations, variables: _Variables,
                   aliases: list[tuple[FlatEquation, set[str]]]) -> None:
    """A located error naming the over- and under-determined parts, if any, with the
    alias equations eliminated among their unknowns."""
    rows = {i: variables.incidence(r, highest_only=False) for i, (_, r) in enumerate(equations)}
    _check_mentioned(flat, variables, set().union(*rows.values()))
    graph, matching = _bipartite(rows)
    graph.add_nodes_from(("v", n) for n in variables.names)
    free_equations = [("e", i) for i in rows if ("e", i) not in matching]
    free_unknowns = [("v", n) for n in variables.names if ("v", n) not in matching]
    if not free_equations and not free_unknowns:
        return
    over = _alternating_reach(graph, matching, free_equations) if free_equations else set()
    under = _alternating_reach(graph, matching, free_unknowns) if free_unknowns else set()
    if over:
        last = max(i for kind, i in over if kind == "e")
        where = equations[last][0].loc
    else:
        first = next(n for n in variables.names if ("v", n) in under)
        where = _declaration(flat, first)
    parts = []
    if over:
        parts.append("over-determined: " + _part(over, equations, aliases, where))
    if under:
        parts.append("under-determined: " + _part(under, equations, aliases, where))
    raise DyncoError("the system is structurally singular; " + "; ".join(parts), where,
                     "every unknown needs exactly one equation: remove an over-determined "
                     "equation or declare the unknown it should determine; give an "
                     "under-determined unknown an equation")


def _check_mentioned(flat: FlatModel, variables: _Variables, mentioned: set[str]) -> None:
    for name in variables.names:
        if name in mentioned:
            continue
        if name in flat.states:
            raise DyncoError(f"state {name} has no equation", flat.states[name].loc,
                             f"add an equation with der({name}), e.g. `der({name}) = ...`")
        raise DyncoError(f"variable {name} has no definition and appears in no equation",
                         flat.variables[name].loc,
                         f"give it `expr:` or add an equation for {name}")


def _part(nodes: set, equations, aliases: list[tuple[FlatEquation, set[str]]],
          where: SourceLoc) -> str:
    """The equations and unknowns of one part; the alias equations eliminated among its
    unknowns after them (they were substituted, but the model has them)."""
    rows = sorted(i for kind, i in nodes if kind == "e")
    names = sorted(n for kind, n in nodes if kind == "v")
    listed = ", ".join(_listed(equations[i][0], where) for i in rows)
    joined = [eq for eq, kept in aliases if kept & set(names)]
    substituted = "; alias equations eliminated among them: " + ", ".join(
        _listed(eq, where) for eq in joined) if joined else ""
    return (f"{_count(len(rows), 'equation')}{' ' + listed if rows else ''} for "
            f"{_count(len(names), 'unknown')}{' ' + ', '.join(names) if names else ''}"
            f"{substituted}")


def _listed(eq: FlatEquation, where: SourceLoc) -> str:
    """`text` (line N), or (file:line) for an equation in another file than the error."""
    at = f"line {eq.loc.line}" if eq.loc.file == where.file else f"{eq.loc.file}:{eq.loc.line}"
    return f"`{eq.text}` ({at})"


def _count(n: int, noun: str) -> str:
    word = _NUMBER_WORDS[n] if n < len(_NUMBER_WORDS) else str(n)
    return f"{word} {noun}{'' if n == 1 else 's'}"


def _declaration(flat: FlatModel, name: str) -> SourceLoc:
    return flat.states[name].loc if name in flat.states else flat.variables[name].loc


# ---- Pantelides --------------------------------------------------------------------

def _pantelides(versions: list[_Version], variables: _Variables, flat: FlatModel,
                equations) -> None:
    """Differentiate structurally singular subsets until the highest derivatives match;
    appends the derivatives to `versions` and raises `variables.highest`."""
    active = list(range(len(versions)))
    limit = MAX_DIFFERENTIATIONS_PER_EQUATION * max(len(versions), 1)
    while True:
        rows = {k: variables.incidence(versions[e].residual, highest_only=True)
                for k, e in enumerate(active)}
        graph, matching = _bipartite(rows)
        unmatched = [k for k in rows if ("e", k) not in matching]
        if not unmatched:
            return
        subset = _alternating_reach(graph, matching, [("e", unmatched[0])])
        if len(versions) > limit:
            eq = equations[versions[active[unmatched[0]]].origin][0]
            raise DyncoError(f"index reduction does not terminate at `{eq.text}`", eq.loc,
                             "the equations are structurally singular in their derivatives")
        for name in [n for kind, n in subset if kind == "v"]:
            variables.highest[name] += 1
            variables.at(name, variables.highest[name])
        for k in [k for kind, k in subset if kind == "e"]:
            old = versions[active[k]]
            derivative = _time_derivative(old.residual, variables)
            if derivative.has(sympy.Heaviside, sympy.DiracDelta, sympy.Derivative):
                eq = equations[old.origin][0]
                raise DyncoError(f"index reduction has to differentiate `{eq.text}` in time, "
                                 "and it holds a function that has no derivative everywhere",
                                 eq.loc, "write the constraint with smooth functions (no abs, "
                                 "sign, min, max or if_else)")
            versions.append(_Version(old.origin, old.order + 1, derivative))
            active[k] = len(versions) - 1


def _time_derivative(expr: sympy.Expr, variables: _Variables) -> sympy.Expr:
    """d/dt expr: parameters, inputs and discrete states are constant."""
    total = sympy.diff(expr, TIME)
    for sym in expr.free_symbols:
        if sym in variables.symbols:
            total += sympy.diff(expr, sym) * variables.derivative(sym)
    return total


# ---- dummy derivatives -------------------------------------------------------------

def _dummy_derivatives(versions: list[_Version], variables: _Variables, flat: FlatModel,
                       equations) -> tuple[set[sympy.Symbol], Alternative | None]:
    """Mattsson-Söderlind, level by level from the most differentiated equations; and the
    other choice where each level's declared-state pick is one of exactly two."""
    by_origin: dict[int, dict[int, _Version]] = {}
    for version in versions:
        by_origin.setdefault(version.origin, {})[version.order] = version
    level = [max(v.values(), key=lambda v: v.order) for v in by_origin.values()]
    level = [v for v in level if v.order > 0]
    candidates = _by_declaration({s for v in level for s in v.residual.free_symbols
                                  if _is_highest_derivative(s, variables)}, variables)
    values = _start_values(flat)
    dummies: set[sympy.Symbol] = set()
    swaps: list[tuple[sympy.Symbol, sympy.Symbol] | None] = []
    while level:
        chosen = _choose_columns(level, candidates, variables, values, equations)
        dummies.update(chosen)
        swaps.append(_two_way_pick(candidates, chosen, variables))
        lowest = level
        level = [by_origin[v.origin][v.order - 1] for v in level if v.order > 1]
        candidates = _by_declaration({_lower(s, variables) for s in chosen
                                      if variables.symbols[s][1] > 1}, variables)
    return dummies, _alternative(swaps, lowest, dummies, variables, flat)


def _two_way_pick(candidates: list[sympy.Symbol], chosen: list[sympy.Symbol],
                  variables: _Variables) -> tuple[sympy.Symbol, sympy.Symbol] | None:
    """(the pick, the other) where a level picked one of exactly two declared states'
    derivatives (the rest of its picks free)."""
    declared = [c for c in candidates if not _is_free_choice(c, variables)]
    picked = [c for c in chosen if c in declared]
    if len(declared) != 2 or len(picked) != 1:
        return None
    return picked[0], next(c for c in declared if c != picked[0])


def _alternative(swaps, lowest: list[_Version], dummies: set[sympy.Symbol],
                 variables: _Variables, flat: FlatModel) -> Alternative | None:
    """The other choice when every level's declared pick is two-way, one constraint at
    the lowest level, and the other choice keeps only declared states."""
    if len(lowest) != 1 or not swaps or None in swaps:
        return None
    others = (dummies - {pick for pick, _ in swaps}) | {other for _, other in swaps}
    try:
        _final_unknowns(variables, others, flat)
    except DyncoError:
        return None
    return Alternative([(variables.symbols[other][0], variables.symbols[pick][0])
                        for pick, other in swaps], lowest[0].residual)


def _is_highest_derivative(sym: sympy.Symbol, variables: _Variables) -> bool:
    if sym not in variables.symbols:
        return False
    name, order = variables.symbols[sym]
    return order > 0 and order == variables.highest[name]


def _by_declaration(symbols: set[sympy.Symbol], variables: _Variables) -> list[sympy.Symbol]:
    """In the order the variables are declared, lower derivatives first."""
    position = {name: i for i, name in enumerate(variables.names)}
    return sorted(symbols, key=lambda s: (position[variables.symbols[s][0]],
                                          variables.symbols[s][1]))


def _lower(sym: sympy.Symbol, variables: _Variables) -> sympy.Symbol:
    name, order = variables.symbols[sym]
    return variables.at(name, order - 1)


def default_parameters(flat: FlatModel) -> dict[sympy.Symbol, sympy.Expr]:
    """Every parameter's default value, with the parameters it is computed from substituted."""
    exact = {symbol(p.name): p.value for p in flat.parameters.values()}
    for _ in range(len(exact) + 1):
        exact = {s: e.xreplace(exact) for s, e in exact.items()}
    return exact


def _start_values(flat: FlatModel) -> dict[sympy.Symbol, float]:
    """Parameters and declared start values as numbers; time 0."""
    exact = default_parameters(flat)
    values = {TIME: 0.0}
    for sym, expr in exact.items():
        values[sym] = _number(expr)
    for name, state in flat.states.items():
        values[symbol(name)] = _number(sympy.sympify(state.start).xreplace(exact))
    return values


def _number(expr) -> float:
    try:
        return float(expr)
    except (TypeError, ValueError):
        return 0.0


def _choose_columns(level: list[_Version], candidates: list[sympy.Symbol],
                    variables: _Variables, values: dict, equations) -> list[sympy.Symbol]:
    """As many candidates as equations in `level`, with a regular Jacobian at the start
    values: Gaussian elimination, pivots first among derivatives of undeclared variables
    (tier 0) then of declared states (tier 1), the largest pivot of the tier, the later
    candidate on a tie."""
    jacobian = np.array([[_entry(v.residual, c, values) for c in candidates] for v in level],
                        dtype=float).reshape(len(level), len(candidates))
    tier = [0 if _is_free_choice(c, variables) else 1 for c in candidates]
    scale = max(1.0, float(np.abs(jacobian).max(initial=0.0)))
    rows, columns, chosen = set(range(len(level))), set(range(len(candidates))), []
    for _ in range(len(level)):
        pivot = _pivot(jacobian, rows, columns, tier, PIVOT_TOLERANCE * scale)
        if pivot is None:
            _refuse_dynamic(level, candidates, rows, equations)
        r, c = pivot
        for other in rows - {r}:
            jacobian[other] -= jacobian[other, c] / jacobian[r, c] * jacobian[r]
        rows.discard(r)
        columns.discard(c)
        chosen.append(candidates[c])
    return chosen


def _entry(residual: sympy.Expr, column: sympy.Symbol, values: dict) -> float:
    derivative = sympy.diff(residual, column)
    return _number(derivative.xreplace({s: values.get(s, 0.0) for s in derivative.free_symbols}))


def _is_free_choice(sym: sympy.Symbol, variables: _Variables) -> bool:
    """A dummy here costs no declared state: the variable it derives is not one."""
    name, order = variables.symbols[sym]
    return order > 1 or name not in variables.states


def _pivot(jacobian, rows, columns, tier, tolerance) -> tuple[int, int] | None:
    """(row, column) of the largest entry of the first tier that has one above
    `tolerance`; sizes equal to ten digits go to the later column."""
    for level in (0, 1):
        entries = [(float(f"{abs(jacobian[r, c]):.10g}"), c, r) for c in columns
                   if tier[c] == level for r in rows if abs(jacobian[r, c]) > tolerance]
        if entries:
            _, c, r = max(entries)
            return r, c
    return None


def _refuse_dynamic(level, candidates, rows, equations) -> None:
    eq = equations[level[min(rows)].origin][0]
    names = ", ".join(c.name for c in candidates)
    raise DyncoError(
        f"index reduction needs dummy derivatives among {names} for `{eq.text}` and its "
        "derivatives, and every choice is singular at the start values; dynco chooses "
        "them at the start values (and switches them later only between two regular "
        "choices: dynamic state selection)", eq.loc,
        "start the model where the constraint's Jacobian is regular, or write it in "
        "coordinates that need no switching (e.g. an angle instead of x and y)")


def _final_unknowns(variables: _Variables, dummies: set[sympy.Symbol], flat: FlatModel
                    ) -> tuple[list[str], dict[sympy.Symbol, str]]:
    """The differential states and every unknown: a variable whose derivative is no dummy
    stays a state (its derivative is the unknown), every other symbol is algebraic."""
    differential: list[str] = []
    unknowns: dict[sympy.Symbol, str] = {}
    for name in variables.names:
        highest = variables.highest[name]
        for order in range(highest + 1):
            sym = variables.at(name, order)
            if order < highest and variables.at(name, order + 1) not in dummies:
                if order > 0 or name not in variables.states:
                    _refuse_new_state(sym, flat, name)
                differential.append(name)
            else:
                unknowns[sym] = sym.name
    return differential, unknowns


def _refuse_new_state(sym: sympy.Symbol, flat: FlatModel, name: str) -> None:
    raise DyncoError(f"index reduction would make {sym.name} a state, which has no "
                     "declared start value", _declaration(flat, name),
                     f"declare it as a state with an equation, e.g. `der({name}) = v_{name}`")
