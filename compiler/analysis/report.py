"""An AnalysisReport as a readable table or as JSON (schema `dynco-analysis/1`, docs/analysis.md):
the JSON is a serialisation of the report's objects, field by field."""
from __future__ import annotations

import math

import numpy as np
import sympy

from dynco.compiler.analysis.conditions import Condition, expression_text
from dynco.compiler.analysis.frf import FrequencyResponse
from dynco.compiler.analysis.linearise import Channel, Linearisation

SCHEMA = "dynco-analysis/1"
# `AnalysisReport` below is compiler.analysis.AnalysisReport, named in annotations only:
# the package imports this module (AnalysisReport.to_json), so this one cannot import it.


def _number(value: float | None) -> float | None:
    return None if value is None or not math.isfinite(value) else float(value)


def _complex_list(values: np.ndarray | None) -> list[list[float]] | None:
    if values is None:
        return None
    return [[float(v.real), float(v.imag)] for v in np.sort_complex(np.asarray(values, complex))]


def _matrix(matrix: np.ndarray) -> list[list[float]]:
    return [[float(x) for x in row] for row in np.asarray(matrix)]


def _symbolic(matrix: sympy.Matrix) -> list[list[str]]:
    return [[expression_text(e) for e in matrix.row(i)] for i in range(matrix.rows)]


def to_json(report: AnalysisReport) -> dict:
    loop = report.loop
    data: dict = {"schema": SCHEMA, "model": report.model, "file": report.file,
                  "parameters": report.parameters, "inputs": report.inputs}
    if report.equilibrium is not None:
        eq = report.equilibrium
        data["operating_point"] = {
            "name": eq.name, "time": eq.time, "states": report.operating_point,
            "inputs": {u.name: eq.values[u] for u in loop.inputs},
            "exact": eq.exact is not None, "newton_iterations": eq.iterations,
            "residual": eq.residual,
            "drifting": {loop.states[i].name: rate for i, rate in eq.drifting.items()}}
    if report.linearisation is not None:
        data["linearisation"] = _linearisation_json(report.linearisation)
    if report.stability_limit is not None:
        limit = report.stability_limit
        data["stability_limit"] = {
            "parameter": limit.parameter, "nominal": limit.nominal, "method": limit.method,
            "intervals": [[_number(a), _number(b)] for a, b in limit.intervals],
            "nominal_interval": ([_number(x) for x in limit.nominal_interval]
                                 if limit.nominal_interval else None),
            "nominal_stable": limit.nominal_interval is not None,
            "conditions": limit.conditions,
            "characteristic_polynomial": limit.characteristic_polynomial,
            "searched": list(limit.searched) if limit.searched else None,
            "note": limit.note, "distrusted": limit.distrusted, "verified": limit.verified}
    if report.auto_lyapunov is not None:
        auto = report.auto_lyapunov
        data["auto_lyapunov"] = {
            "P": _matrix(auto.P) if auto.P is not None else None, "Q": _matrix(auto.Q),
            "sample_time": auto.sample_time, "decay_rate": _number(auto.decay_rate),
            "step_factor": auto.step_factor, "reason": auto.reason or None}
    if report.certificate is not None:
        data["lyapunov"] = _certificate_json(report.certificate)
    if report.frf is not None:
        data["frequency_response"] = _frf_json(report.frf)
    if report.regressor is not None:
        data["regressor"] = [{
            "equation": row.equation.text, "location": str(row.equation.loc),
            "Y": [expression_text(y) for y in row.Y], "phi": [expression_text(p) for p in row.phi],
            "known": expression_text(row.known)} for row in report.regressor]
    return data


def _linearisation_json(lin: Linearisation) -> dict:
    return {
        "states": lin.states, "inputs": lin.inputs, "outputs": lin.outputs,
        "A": _matrix(lin.A), "B": _matrix(lin.B), "C": _matrix(lin.C), "D": _matrix(lin.D),
        "symbolic": {k: _symbolic(m) for k, m in lin.symbolic.items()} if lin.symbolic else None,
        "poles": _complex_list(lin.poles), "stable": lin.stable,
        "transmission_zeros": _complex_list(lin.transmission_zeros),
        "channels": [_channel_json(c) for c in lin.channels],
        "on_switch_surface": bool(lin.averaged_switches),
        "averaged_switches": lin.averaged_switches}


def _frf_json(frf: FrequencyResponse) -> dict:
    return {"unit": frf.unit, "frequencies": [float(f) for f in frf.frequencies],
            "channels": [{"input": c.input, "output": c.output,
                          "magnitude": [float(m) for m in c.magnitude],
                          "phase_deg": [float(p) for p in c.phase_deg],
                          "peak": {"frequency": c.peak_frequency, "magnitude": c.peak_magnitude}}
                         for c in frf.channels]}


def _channel_json(channel: Channel) -> dict:
    return {"output": channel.output, "input": channel.input, "gain": channel.gain,
            "zeros": _complex_list(channel.zeros), "poles": _complex_list(channel.poles),
            "numerator": [float(np.real(c)) for c in channel.numerator()],
            "denominator": [float(np.real(c)) for c in channel.denominator()],
            "dc_gain": _number(channel.dc_gain)}


def _condition_json(condition: Condition) -> dict:
    return {"condition": condition.text(), "lhs": expression_text(condition.lhs),
            "rhs": expression_text(condition.rhs), "source": condition.source,
            "lhs_value": condition.lhs_value, "rhs_value": condition.rhs_value,
            "satisfied": condition.satisfied, "margin": _number(condition.margin),
            "sampled": condition.sampled}


def _certificate_json(cert) -> dict:
    sampled = cert.sampled
    return {
        "coordinates": cert.coordinates, "V": expression_text(cert.V),
        "proven": cert.proven, "valid": cert.valid,
        "W": _symbolic(cert.W) if cert.W is not None else None,
        "N": _symbolic(cert.N) if cert.N is not None else None,
        "dV_dt": expression_text(_minus_form(cert)) if cert.N is not None else None,
        "absent_from_dV": cert.absent, "absent_from_V": cert.absent_from_v,
        "held_inputs": cert.held_inputs,
        "positivity": [_condition_json(c) for c in cert.positivity],
        "decrease": [_condition_json(c) for c in cert.decrease],
        "diagonal_dominance": [_condition_json(c) for c in cert.dominance],
        "guaranteed_decay": cert.guaranteed_decay, "claimed_decay": cert.claimed_decay,
        "decay_holds": cert.decay_holds,
        "sampled": None if sampled is None else {
            "region": {k: list(v) for k, v in sampled.region.items()},
            "samples": sampled.samples, "min_V": sampled.min_v, "max_dV_dt": sampled.max_dv,
            "V_positive": sampled.v_positive, "dV_dt_negative": sampled.dv_negative,
            "worst_point": sampled.worst_point, "too_large": sampled.too_large}}


def _minus_form(cert) -> sympy.Expr:
    rho = sympy.Matrix([sympy.Symbol(c) for c in cert.coordinates])
    return -sympy.expand((rho.T * cert.N * rho)[0, 0])


# -- the readable table ------------------------------------------------------------------

def to_text(report: AnalysisReport) -> str:
    loop = report.loop
    lines = [f"model {loop.ode.name}"]
    if report.equilibrium is not None:
        lines += _operating_point_text(report)
    if report.linearisation is not None:
        lines += _linearisation_text(report.linearisation)
    if report.stability_limit is not None:
        lines += _stability_text(report.stability_limit)
    if report.auto_lyapunov is not None:
        lines += _auto_text(report.auto_lyapunov, report.linearisation)
    if report.certificate is not None:
        lines += _certificate_text(report.certificate)
    if report.frf is not None:
        lines += _frf_text(report.frf)
    if report.regressor is not None:
        lines += _regressor_text(report.regressor)
    return "\n".join(lines) + "\n"


def _frf_text(frf: FrequencyResponse) -> list[str]:
    lines = []
    for c in frf.channels:
        lines += ["", f"frequency response {c.input} -> {c.output} "
                  f"(peak {c.peak_magnitude:.6g} at {c.peak_frequency:.6g} {frf.unit})",
                  f"  {'frequency [' + frf.unit + ']':>16} {'magnitude':>14} {'dB':>10} "
                  f"{'phase [deg]':>12}"]
        lines += [f"  {f:>16.6g} {m:>14.6g} {20 * math.log10(m) if m > 0 else -math.inf:>10.4g} "
                  f"{p:>12.5g}" for f, m, p in zip(frf.frequencies, c.magnitude, c.phase_deg)]
    return lines


def _fmt(value: float | None) -> str:
    return "-" if value is None else f"{value:.6g}"


def _complex_text(value: complex) -> str:
    if abs(value.imag) <= 1e-12 * max(1.0, abs(value)):
        return f"{value.real:.6g}"
    return f"{value.real:.6g} {'+' if value.imag > 0 else '-'} {abs(value.imag):.6g}j"


def _operating_point_text(report: AnalysisReport) -> list[str]:
    eq, loop = report.equilibrium, report.loop
    how = "the start values, exactly" if eq.exact is not None else \
        f"Newton, {eq.iterations} steps, residual {eq.residual:.2g}"
    name = f" {eq.name!r}" if eq.name else ""
    lines = ["", f"operating point{name} at time {eq.time:g} (inputs held; {how})"]
    lines += [f"  {s.name:<24} {v:.6g}" for s, v in zip(loop.states, eq.states)]
    lines += [f"  {u.name:<24} {eq.values[u]:.6g}  (input)" for u in loop.inputs]
    if eq.drifting:
        names = ", ".join(loop.states[i].name for i in eq.drifting)
        lines += [f"  a steady motion, not an equilibrium: {names} drift (no other state "
                  "depends on them), the others are at rest; the linearisation is of "
                  "the others, with these rates:"]
        lines += [f"  der({loop.states[i].name}){'':<{max(0, 19 - len(loop.states[i].name))}}"
                  f" {rate:.6g}" for i, rate in eq.drifting.items()]
    return lines


def _matrix_text(name: str, matrix: np.ndarray, rows: list[str]) -> list[str]:
    if not matrix.size:
        return [f"  {name} = []"]
    return [f"  {name}  {label:<20} " + "  ".join(f"{x:>12.5g}" for x in row)
            for label, row in zip(rows, matrix)]


def _linearisation_text(lin: Linearisation) -> list[str]:
    lines = ["", f"linearisation: {len(lin.states)} states, inputs "
             f"[{', '.join(lin.inputs) or 'none'}], outputs [{', '.join(lin.outputs) or 'none'}]"]
    lines += _matrix_text("A", lin.A, lin.states) + _matrix_text("B", lin.B, lin.states)
    lines += _matrix_text("C", lin.C, lin.outputs) + _matrix_text("D", lin.D, lin.outputs)
    if lin.averaged_switches:
        lines += ["  the operating point lies on a switch surface: A, B, C, D take the mean of "
                  "the slopes", "  on either side of " + ", ".join(lin.averaged_switches)]
    if lin.symbolic:
        lines.append("  symbolic entries (nonzero):")
        for key, matrix in lin.symbolic.items():
            for i in range(matrix.rows):
                for j in range(matrix.cols):
                    if matrix[i, j] != 0:
                        lines.append(f"    {key}[{i + 1},{j + 1}] = {expression_text(matrix[i, j])}")
    lines.append(f"  poles ({'stable' if lin.stable else 'not asymptotically stable'}): " +
                 ", ".join(_complex_text(p) for p in np.sort_complex(lin.poles)))
    if lin.transmission_zeros is not None:
        lines.append("  transmission zeros: " + (", ".join(
            _complex_text(z) for z in lin.transmission_zeros) or "none"))
    for channel in lin.channels:
        lines.append(f"  {channel.input} -> {channel.output}: " + _tf_text(channel))
    return lines


def _tf_text(channel: Channel) -> str:
    if channel.gain == 0:
        return "0"
    numerator = _poly_text(channel.numerator())
    denominator = _poly_text(channel.denominator())
    zeros = ", ".join(_complex_text(z) for z in channel.zeros) or "none"
    return (f"G(s) = ({numerator}) / ({denominator}); zeros: {zeros}; "
            f"DC gain {_fmt(channel.dc_gain) if channel.dc_gain is not None else 'infinite'}")


def _poly_text(coefficients: np.ndarray) -> str:
    degree = len(coefficients) - 1
    terms = []
    for k, c in enumerate(np.real(coefficients)):
        power = degree - k
        if abs(c) < 1e-14 * np.max(np.abs(coefficients)):
            continue
        s = "" if power == 0 else ("s" if power == 1 else f"s^{power}")
        terms.append(s if s and c == 1 else f"{c:.6g}" + (f" {s}" if s else ""))
    return " + ".join(terms).replace("+ -", "- ") or "0"


def _stability_text(limit) -> list[str]:
    intervals = ", ".join(f"({_fmt(a)}, {_fmt(b)})" for a, b in limit.intervals) or "none"
    inside = limit.nominal_interval
    lines = ["", f"stability limit of {limit.parameter} ({limit.method}"
             f"{', verified' if limit.verified else ', NOT verified'}):",
             f"  stable for {limit.parameter} in {intervals}"]
    if limit.characteristic_polynomial:
        lines.append(f"  characteristic polynomial: {limit.characteristic_polynomial}")
    lines += [f"  Routh: {c}" for c in limit.conditions]
    if limit.note:
        lines.append(f"  {limit.note}")
    if limit.searched:
        lines.append(f"  searched {_fmt(limit.searched[0])} .. {_fmt(limit.searched[1])}; "
                     "interval ends at these bounds are not limits")
    if limit.distrusted:
        lines.append(f"  {limit.distrusted}")
    state = f"stable, in ({_fmt(inside[0])}, {_fmt(inside[1])})" if inside else "NOT stable"
    lines.append(f"  nominal {limit.parameter} = {limit.nominal:g}: {state}")
    return lines


def _auto_text(auto, lin: Linearisation) -> list[str]:
    kind = f"A_d^T P A_d - P = -Q, A_d = exp(A*{auto.sample_time:g})" if auto.sample_time \
        else "A^T P + P A = -Q"
    lines = ["", f"quadratic Lyapunov function of the linearisation ({kind}, Q = S^-2: "
             "the identity in balanced coordinates):"]
    if auto.P is None:
        return lines + [f"  none: {auto.reason}"]
    lines.append("  Q diagonal: " + ", ".join(f"{q:.4g}" for q in np.diag(auto.Q)))
    lines += _matrix_text("P", auto.P, lin.states)
    lines.append(f"  guaranteed decay: dV/dt <= -{auto.decay_rate:.6g} V" if not auto.sample_time
                 else f"  V(k+1) <= {auto.step_factor:.6g} V(k) (rate {auto.decay_rate:.6g} 1/s)")
    return lines


def _conditions_text(title: str, conditions: list[Condition]) -> list[str]:
    if not conditions:
        return [f"  {title}: holds whenever the parameters have the signs of their values"]
    lines = [f"  {title}:"]
    for c in conditions:
        verdict = "satisfied" if c.satisfied else "VIOLATED"
        margin = f", margin x{c.margin:.4g}" if c.margin is not None else ""
        sampled = " (sampled over the states)" if c.sampled else ""
        lines.append(f"    {c.text():<44} {verdict}: {_fmt(c.lhs_value)} vs "
                     f"{_fmt(c.rhs_value)}{margin}{sampled}   [{c.source}]")
    return lines


def _certificate_text(cert) -> list[str]:
    lines = ["", f"Lyapunov certificate in ({', '.join(cert.coordinates)}): V = "
             f"{expression_text(cert.V)}"]
    if cert.held_inputs:
        lines.append("  inputs held: " + ", ".join(f"{k} = {v:g}"
                                                     for k, v in cert.held_inputs.items()))
    if cert.sampled is not None:
        return lines + _sampled_text(cert.sampled)
    lines.append("  dV/dt = " + expression_text(_minus_form(cert)) + "   (proven identity)")
    lines += _matrix_lines("W", cert.W) + _matrix_lines("N", cert.N)
    if cert.absent_from_v:
        lines.append(f"  V does not depend on {', '.join(cert.absent_from_v)}")
    if cert.absent:
        lines.append(f"  dV/dt does not depend on {', '.join(cert.absent)}: it is only negative "
                     "semidefinite in all coordinates")
    lines.append("  (conditions simplified assuming every parameter has the sign of its value)")
    lines += _conditions_text("V > 0 (W > 0)", cert.positivity)
    lines += _conditions_text("dV/dt < 0 (N > 0)", cert.decrease)
    if cert.dominance:
        lines += _conditions_text("alternative, sufficient, depends on the units: diagonal "
                                  "dominance of N", cert.dominance)
    if cert.guaranteed_decay is not None and cert.guaranteed_decay > 0:
        lines.append(f"  guaranteed decay: dV/dt <= -{cert.guaranteed_decay:.6g} V "
                     f"(errors decay at least at half this rate)")
    if cert.claimed_decay is not None:
        lines.append(f"  claimed decay {cert.claimed_decay:g}: "
                     f"{'holds' if cert.decay_holds else 'NOT guaranteed'}")
    lines.append(f"  certificate: {'valid' if cert.valid else 'NOT established'}")
    return lines


def _matrix_lines(name: str, matrix: sympy.Matrix) -> list[str]:
    rows = ["[" + ", ".join(expression_text(e) for e in matrix.row(i)) + "]"
            for i in range(matrix.rows)]
    return [f"  {name if i == 0 else ' ' * len(name)} {'=' if i == 0 else ' '} {row}"
            for i, row in enumerate(rows)]


def _sampled_text(check) -> list[str]:
    box = ", ".join(f"{k} in [{a:g}, {b:g}]" for k, (a, b) in check.region.items())
    point = ", ".join(f"{k} = {v:.4g}" for k, v in check.worst_point.items())
    verdict = "holds" if check.v_positive and check.dv_negative else "FAILS"
    why = (f"dV/dt too large for the exact identity ({check.too_large} operations)"
           if check.too_large else "not a quadratic form")
    return [f"  {why}: SAMPLED, NOT PROVEN ({check.samples} points, {box})",
            f"  min V = {check.min_v:.6g}; max dV/dt away from V = 0: {check.max_dv:.6g}",
            f"  V > 0 and dV/dt < 0 on the samples: {verdict} (worst point: {point})"]


def _regressor_text(rows) -> list[str]:
    lines = ["", "regressor: equation = Y phi + known"]
    for row in rows:
        lines.append(f"  {row.equation.text}   [{row.equation.loc}]")
        lines.append("    Y   = [" + ", ".join(expression_text(y) for y in row.Y) + "]")
        lines.append("    phi = [" + ", ".join(expression_text(p) for p in row.phi) + "]")
        lines.append(f"    known = {expression_text(row.known)}")
    return lines
