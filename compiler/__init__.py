"""dynco.compiler: ModelIR -> symbolic -> C, build, CLI. `simulate`, `build_model`, `sweep`
(compiler/sweeps.py), `analyze` (compiler/analysis/api.py) and `lyapunov_exponents`
(compiler/analysis/lyapunov_exponents.py) are the API."""
from importlib import import_module

__all__ = ["simulate", "build_model", "SimulationResult", "SimulationFailed", "sweep", "analyze",
           "lyapunov_exponents"]
_MODULE = {"sweep": "dynco.compiler.sweeps", "analyze": "dynco.compiler.analysis.api",
           "lyapunov_exponents": "dynco.compiler.analysis.lyapunov_exponents"}
"""Where a name of the API lives, when not in dynco.compiler.api."""


def __getattr__(name: str):
    if name in __all__:
        return getattr(import_module(_MODULE.get(name, "dynco.compiler.api")), name)
    raise AttributeError(f"module 'dynco.compiler' has no attribute {name!r}")
