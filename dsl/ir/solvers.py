"""The solver names a model's experiment and the command line share (no sympy: the
`dynco` command's parser reads them)."""

LINEAR_SOLVERS = ("auto", "dense", "band", "klu")
"""The Newton iteration's linear solvers, in the order of the runtime's dy_linear_solver."""
METHODS = ("bdf", "adams", "erk", "auto")
"""The ODE executable's integrators, in the order of the runtime's dy_method (dy_model.h):
what `--solver` and `solver=` choose at run time (`solver: ida` is chosen at compile time)."""
