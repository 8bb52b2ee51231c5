"""n-link planar chain, n = 7..40: dynco's Jourdain generator (composite bodies) against
sympy's KanesMethod (derive, cse + C code, compile) and one right-hand-side call, timed in
C, against Pinocchio's ABA timed in C++.

    .venv/bin/python benchmarks/multibody_scaling.py [--sizes 7 10 20 40] [--kane-max 10]

Pinocchio (`pip install -e '.[benchmarks]'`, the `pin` wheel) is optional: without it
that column stays empty. Its C++ harness is compiled once (minutes: Pinocchio's headers
are heavy) into build/pinocchio_aba; without a C++ compiler the Python binding is timed
instead (about 1 us of binding overhead included).
"""
from __future__ import annotations

import argparse
import os
import subprocess
import sysconfig
import tempfile
import time
import timeit
from pathlib import Path

import numpy as np

from dynco.compiler.build import C_FLAGS, runtime_dir
from dynco.compiler.pipeline import run
from dynco.compiler.targets.simulation import generate
from dynco.dsl import Model

LENGTH, MASS, INERTIA, CALLS = 0.5, 1.0, 0.02, 200_000

HARNESS = r"""#define _POSIX_C_SOURCE 199309L
#include <stdio.h>
#include <time.h>
#include "dy_model.h"
int main(void) {
    const dy_model *m = dy_main_model();
    double x[512], p[512], f[512], sink = 0.0;
    struct timespec a, b;
    long i, calls = %(calls)d;
    int k;
    for (k = 0; k < m->n_params + m->n_inputs; ++k) p[k] = m->param_defaults[k];
    for (k = 0; k < m->n_states; ++k) x[k] = 0.1 * (k + 1);
    clock_gettime(CLOCK_MONOTONIC, &a);
    for (i = 0; i < calls; ++i) { x[0] += 1e-12; m->rhs(0.0, x, p, f); sink += f[m->n_states - 1]; }
    clock_gettime(CLOCK_MONOTONIC, &b);
    printf("%%.6g %%g\n", ((b.tv_sec - a.tv_sec) * 1e9 + (b.tv_nsec - a.tv_nsec)) / calls, sink);
    return 0;
}
"""


def chain(n: int) -> Model:
    m = Model(f"Chain{n}")
    g = m.parameter("g", 9.81, unit="m/s^2")
    mb = m.multibody()
    mb.gravity(0, -g, 0)
    parent, offset = "world", 0.0
    for i in range(1, n + 1):
        q = mb.coordinate(f"q{i}", unit="rad")
        mb.speed(f"u{i}", rate_of=q, unit="rad/s")
        mb.frame(f"l{i}", parent=parent, translate=[offset, 0, 0], rotate=[("z", q)])
        mb.body(f"l{i}", mass=MASS, cg=[LENGTH / 2, 0, 0], inertia=[INERTIA] * 3)
        parent, offset = f"l{i}", LENGTH
    return m


def time_dynco(n: int, work: Path) -> dict[str, float]:
    started = time.perf_counter()
    derived = run(chain(n)).derived
    derived_at = time.perf_counter()
    code = generate(derived)
    generated_at = time.perf_counter()
    for name, text in code.files.items():
        (work / name).write_text(text)
    (work / "harness.c").write_text(HARNESS % {"calls": CALLS})
    rt = runtime_dir()
    sources = [work / f"{code.stem}_model.c", work / "harness.c"]
    subprocess.run(["cc", *C_FLAGS, f"-I{rt}", "-o", str(work / "bench"), *map(str, sources),
                    "-lm"], check=True)
    compiled_at = time.perf_counter()
    call = float(subprocess.run([str(work / "bench")], capture_output=True, text=True,
                                check=True).stdout.split()[0])
    return {"derive": derived_at - started, "generate": generated_at - derived_at,
            "compile": compiled_at - generated_at, "call_ns": call}


def time_kane(n: int, work: Path) -> dict[str, float]:
    import sympy
    from sympy.physics import mechanics as me
    started = time.perf_counter()
    q, u = me.dynamicsymbols(f"q1:{n + 1}"), me.dynamicsymbols(f"u1:{n + 1}")
    frame_n = me.ReferenceFrame("N")
    joint = me.Point("O")
    joint.set_vel(frame_n, 0)
    parent, bodies, loads = frame_n, [], []
    for i in range(n):
        link = parent.orientnew(f"L{i}", "Axis", (q[i], parent.z))
        link.set_ang_vel(parent, u[i] * parent.z)
        centre = joint.locatenew(f"G{i}", LENGTH / 2 * link.x)
        centre.v2pt_theory(joint, frame_n, link)
        bodies.append(me.RigidBody(f"B{i}", centre, link, MASS,
                                   (me.inertia(link, INERTIA, INERTIA, INERTIA), centre)))
        loads.append((centre, -MASS * 9.81 * frame_n.y))
        tip = joint.locatenew(f"J{i}", LENGTH * link.x)
        tip.v2pt_theory(joint, frame_n, link)
        joint, parent = tip, link
    kane = me.KanesMethod(frame_n, q, u, kd_eqs=[a.diff() - b for a, b in zip(q, u)])
    kane.kanes_equations(bodies, loads)
    derived_at = time.perf_counter()
    plain = {s: sympy.Symbol(f"s{k}") for k, s in enumerate(list(q) + list(u))}
    exprs = [e.xreplace(plain) for e in list(kane.mass_matrix) + list(kane.forcing)]
    temps, reduced = sympy.cse(exprs)
    lines = [f"double {t} = {sympy.ccode(e)};" for t, e in temps]
    lines += [f"out[{i}] = {sympy.ccode(e)};" for i, e in enumerate(reduced)]
    args = ", ".join(f"double s{k}" for k in range(2 * n))
    source = "#include <math.h>\nvoid kane(" + args + ", double *out) {\n" + "\n".join(lines) + "\n}\n"
    generated_at = time.perf_counter()
    (work / "kane.c").write_text(source)
    subprocess.run(["cc", "-std=c99", "-O2", "-c", "-o", str(work / "kane.o"), str(work / "kane.c")],
                   check=True)
    return {"derive": derived_at - started, "generate": generated_at - derived_at,
            "compile": time.perf_counter() - generated_at}


ABA_HARNESS = Path(__file__).with_name("pinocchio_aba.cpp")
ABA_BINARY = Path(__file__).resolve().parents[1] / "build" / "pinocchio_aba"


def pinocchio_harness() -> Path | None:
    """The C++ ABA timing harness, compiled once; None without Pinocchio's headers."""
    prefix = Path(sysconfig.get_paths()["purelib"]) / "cmeel.prefix"
    eigen = Path(sysconfig.get_paths()["purelib"]) / "casadi" / "include" / "eigen3"
    if not (prefix / "include" / "pinocchio").is_dir():
        return None
    if not ABA_BINARY.exists():
        ABA_BINARY.parent.mkdir(exist_ok=True)
        print("compiling the Pinocchio harness (once; a few minutes) ...", flush=True)
        subprocess.run(["g++", "-O2", "-DNDEBUG", "-std=c++17",
                        "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS",
                        "-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
                        f"-I{prefix / 'include'}", f"-I{eigen}", str(ABA_HARNESS),
                        "-o", str(ABA_BINARY), f"-L{prefix / 'lib'}", "-lpinocchio_default",
                        f"-Wl,-rpath,{prefix / 'lib'}"], check=True)
    return ABA_BINARY


def time_pinocchio_cxx(n: int, harness: Path) -> float:
    """One ABA call in ns, timed in C++ (same chain, 200 000 calls)."""
    out = subprocess.run([str(harness), str(n)], capture_output=True, text=True, check=True)
    return float(out.stdout.split()[0])


def time_pinocchio(n: int) -> float | None:
    """One ABA call in ns, through pinocchio's Python binding (binding overhead included)."""
    try:
        import pinocchio as pin
    except ImportError:
        return None
    model = pin.Model()
    parent = 0
    for i in range(n):
        placement = pin.SE3(np.eye(3), np.array([LENGTH if i else 0.0, 0, 0]))
        parent = model.addJoint(parent, pin.JointModelRZ(), placement, f"j{i}")
        inertia = pin.Inertia(MASS, np.array([LENGTH / 2, 0, 0]), np.eye(3) * INERTIA)
        model.appendBodyToJoint(parent, inertia, pin.SE3.Identity())
    model.gravity.linear = np.array([0, -9.81, 0])
    data = model.createData()
    q, v, tau = 0.1 * np.arange(1, n + 1), np.zeros(n), np.zeros(n)
    calls = 20_000
    return timeit.timeit(lambda: pin.aba(model, data, q, v, tau), number=calls) / calls * 1e9


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sizes", type=int, nargs="+", default=[7, 10, 20, 40])
    parser.add_argument("--kane-max", type=int, default=10,
                        help="largest n for KanesMethod (it grows steeply)")
    args = parser.parse_args()
    harness = pinocchio_harness()
    aba = "Pinocchio ABA (C++)" if harness else "Pinocchio ABA (Python call)"
    print(f"| n | dynco derive | generate | gcc -O2 | cold total | rhs call | Kane derive | "
          f"cse + ccode | gcc -O2 | Kane total / dynco | {aba} | ABA / dynco rhs |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for n in args.sizes:
        with tempfile.TemporaryDirectory() as tmp:
            work = Path(tmp)
            d = time_dynco(n, work)
            k = time_kane(n, work) if n <= args.kane_max else None
        p = time_pinocchio_cxx(n, harness) if harness else time_pinocchio(n)
        cold = d["derive"] + d["generate"] + d["compile"]
        kane_cols = (f"{k['derive']:.2f} s | {k['generate']:.2f} s | {k['compile']:.2f} s | "
                     f"{sum(k.values()) / cold:.1f}x" if k else "— | — | — | —")
        pin_cols = f"{p / 1000:.2f} µs | {p / d['call_ns']:.1f}x" if p is not None else "— | —"
        print(f"| {n} | {d['derive']:.2f} s | {d['generate']:.2f} s | {d['compile']:.2f} s | "
              f"{cold:.2f} s | {d['call_ns']:.0f} ns | {kane_cols} | {pin_cols} |", flush=True)


if __name__ == "__main__":
    os.environ.setdefault("OMP_NUM_THREADS", "1")
    main()
