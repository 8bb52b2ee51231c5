"""The simulation's shared library (runtime_c/dy_library.h) loaded in this process with
ctypes: runs without a process start, the rows straight into numpy."""
from __future__ import annotations

import ctypes
import threading
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from dynco.dsl.ir.solvers import LINEAR_SOLVERS, METHODS

MESSAGE_SIZE = 4096
"""dy_linear_solver's order (runtime_c/dy_driver.h)."""
EVENT_ROW_MARGIN = 64
"""Rows reserved beyond the grid for a model with events (two per event); a run that
needs more is run again with room for them."""


class _Options(ctypes.Structure):
    _fields_ = [("stop_time", ctypes.c_double), ("rtol", ctypes.c_double),
                ("atol", ctypes.c_double), ("output_interval", ctypes.c_double),
                ("method", ctypes.c_int), ("outputs_only", ctypes.c_int),
                ("max_rows", ctypes.c_long), ("linear_solver", ctypes.c_int)]


class _Sizes(ctypes.Structure):
    _fields_ = [("n_values", ctypes.c_int), ("n_columns", ctypes.c_int),
                ("n_outputs", ctypes.c_int), ("n_events", ctypes.c_int)]


@dataclass
class Run:
    """What one run gives: the exit status of the executable's contract (0 ok, 1 out of
    memory, 2 settings refused, 3 the solver failed), its rows (time first) and messages."""

    status: int
    rows: np.ndarray
    names: list[str]
    message: str


_DOUBLES = np.ctypeslib.ndpointer(dtype=np.float64, flags="C_CONTIGUOUS")


class Library:
    """One model's loaded library; one run at a time (the model keeps static state)."""

    def __init__(self, path: Path):
        lib = ctypes.CDLL(str(path))
        self.path = path
        self._lib = lib
        self._lock = threading.Lock()
        lib.dy_library_model_name.restype = ctypes.c_char_p
        lib.dy_library_column_name.restype = ctypes.c_char_p
        lib.dy_library_value_name.restype = ctypes.c_char_p
        lib.dy_library_defaults.argtypes = [ctypes.POINTER(_Options), _DOUBLES]
        lib.dy_library_find_param.argtypes = [ctypes.c_char_p, ctypes.c_char_p, ctypes.c_int]
        lib.dy_library_grid_rows.argtypes = [ctypes.POINTER(_Options), ctypes.c_char_p,
                                             ctypes.c_int]
        lib.dy_library_grid_rows.restype = ctypes.c_long
        lib.dy_library_run.argtypes = [ctypes.POINTER(_Options), _DOUBLES, _DOUBLES,
                                       ctypes.c_long, ctypes.POINTER(ctypes.c_long),
                                       ctypes.c_char_p, ctypes.c_int]
        sizes = _Sizes()
        lib.dy_library_sizes_of(ctypes.byref(sizes))
        self.sizes = sizes
        self.name = lib.dy_library_model_name().decode()
        self.columns = [lib.dy_library_column_name(i).decode()
                        for i in range(sizes.n_columns)]
        self.values = [lib.dy_library_value_name(i).decode() for i in range(sizes.n_values)]
        self._defaults = _Options()
        self._p = np.empty(max(sizes.n_values, 1))
        lib.dy_library_defaults(ctypes.byref(self._defaults), self._p)
        self._message = ctypes.create_string_buffer(MESSAGE_SIZE)

    def slot(self, name: str) -> int | str:
        """The slot of p that `name` sets (the --param rule), or the message why none."""
        with self._lock:
            slot = self._lib.dy_library_find_param(name.encode(), self._message, MESSAGE_SIZE)
            return slot if slot >= 0 else self._message.value.decode().strip()

    def options(self, stop_time=None, rtol=None, atol=None, output_interval=None,
                outputs_only=False, max_rows=None, linear_solver=None, solver=None
                ) -> _Options | str:
        """The model's settings with these replaced (None: the model's), or the message why
        they cannot be."""
        o = _Options.from_buffer_copy(self._defaults)
        if linear_solver is not None:
            if linear_solver not in LINEAR_SOLVERS:
                return (f"dynco: --linear-solver must be {', '.join(LINEAR_SOLVERS[:-1])} or "
                        f"{LINEAR_SOLVERS[-1]}, got {linear_solver!r}")
            o.linear_solver = LINEAR_SOLVERS.index(linear_solver)
        if solver is not None:
            if solver not in METHODS:
                return f"dynco: --solver must be {', '.join(METHODS[:-1])} or {METHODS[-1]}, " \
                       f"got {solver!r}"
            o.method = METHODS.index(solver)
        for field, value in (("stop_time", stop_time), ("rtol", rtol), ("atol", atol),
                             ("output_interval", output_interval)):
            if value is not None:
                setattr(o, field, float(value))
        if max_rows is not None:
            o.max_rows = int(max_rows)
        o.outputs_only = int(bool(outputs_only))
        return o

    def parameters(self, slots: dict[int, float]) -> np.ndarray:
        """p with the model's defaults and the values at these slots."""
        p = self._p.copy()
        for slot, value in slots.items():
            p[slot] = value
        return p

    def grid_rows(self, options: _Options) -> int:
        """The rows of the output grid, or -1 when the settings are refused (last_message
        says why)."""
        with self._lock:
            return self._lib.dy_library_grid_rows(ctypes.byref(options), self._message,
                                                  MESSAGE_SIZE)

    def last_message(self) -> str:
        return self._message.value.decode(errors="replace").strip()

    def run(self, options: _Options, p: np.ndarray) -> Run:
        names = self.columns[:self.sizes.n_outputs] if options.outputs_only else self.columns
        grid = self.grid_rows(options)
        if grid < 0:
            return Run(2, np.empty((0, len(names) + 1)), names, self.last_message())
        with self._lock:
            capacity = grid + (EVENT_ROW_MARGIN if self.sizes.n_events else 0)
            while True:
                rows = np.empty((capacity, len(names) + 1))
                made = ctypes.c_long(0)
                status = self._lib.dy_library_run(ctypes.byref(options), p, rows, capacity,
                                                  ctypes.byref(made), self._message,
                                                  MESSAGE_SIZE)
                if made.value <= capacity:
                    return Run(status, rows[:made.value], names, self.last_message())
                capacity = made.value


_LOADED: dict[Path, Library] = {}


def load(path: Path) -> Library:
    """The library at `path`, loaded once per process."""
    library = _LOADED.get(path)
    if library is None:
        library = _LOADED[path] = Library(path)
    return library
