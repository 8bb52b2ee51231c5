/* dy_costs.h - the work sizes and operation counts of the embedded runtime's functions
 * (dy_embedded.h, dy_dense.h, dy_newton.h) as integer macros of the problem sizes: no
 * types, no code.
 * A generated <m>.h sizes its work array with them, and its host harness prints the
 * counts (--costs) for the cost report, so both follow this file. Change them with the
 * loops: tests/test_runtime_costs.py runs every function on a number type that counts
 * its operations and checks each macro here.
 *
 * DY_<FUNCTION>_COSTS(X, k, sizes...) expands to items X(kind, count), the counts of k
 * calls of dy_<function>; a kind may come more than once, its counts add up. Kinds: rhs
 * and jac (calls of the model's f and Jacobian), residual (calls of a torn loop's
 * residual function), add (binary + and -), mul, div, compare, DY_FABS and DY_SQRT
 * (calls). Integer work (indices, row exchanges) is free.
 */
#ifndef DY_COSTS_H
#define DY_COSTS_H

/* ISO C has no empty arrays: the length of an array for `size` (maybe 0) elements */
#define DY_ARRAY_LENGTH(size) ((size) > 0 ? (size) : 1)

#define DY_PAIRS(n) ((n) * ((n) - 1) / 2)               /* i > j, both below n */
#define DY_TRIPLES(n) ((n) * ((n) - 1) * ((n) - 2) / 6) /* i > j > l, all below n */

/* dy_dense.h, on success */
#define DY_DENSE_LU_SOLVE_COSTS(X, k, n)                                   \
    X(add, (k) * (2 * DY_TRIPLES(n) + 3 * DY_PAIRS(n)))                    \
    X(mul, (k) * (2 * DY_TRIPLES(n) + 3 * DY_PAIRS(n)))                    \
    X(div, (k) * (DY_PAIRS(n) + (n)))                                      \
    X(compare, (k) * (DY_PAIRS(n) + (n)))                                  \
    X(DY_FABS, (k) * (2 * DY_PAIRS(n) + (n)))
#define DY_DENSE_CHOLESKY_SOLVE_COSTS(X, k, n)                             \
    X(add, (k) * (DY_TRIPLES(n) + 3 * DY_PAIRS(n)))                        \
    X(mul, (k) * (DY_TRIPLES(n) + 3 * DY_PAIRS(n)))                        \
    X(div, (k) * (DY_PAIRS(n) + 2 * (n)))                                  \
    X(compare, (k) * (n))                                                  \
    X(DY_SQRT, (k) * (n))

/* dy_embedded.h */
#define DY_ITERATION_MATRIX_COSTS(X, k, m) X(add, (k) * (m) * (m)) X(mul, (k) * (m) * (m))

#define DY_STEP_EULER_WORK(n) (n)
#define DY_STEP_EULER_COSTS(X, k, n) X(rhs, (k)) X(add, (k) * (n)) X(mul, (k) * (n))

#define DY_STEP_RK4_WORK(n) (5 * (n))
#define DY_STEP_RK4_COSTS(X, k, n)                                         \
    X(rhs, (k) * 4) X(add, (k) * (7 * (n) + 3)) X(mul, (k) * 5 * (n))      \
    X(div, (k) * ((n) + 1))

#define DY_STEP_IMPLICIT_EULER_WORK(n) ((n) * (n) + 2 * (n))
#define DY_STEP_IMPLICIT_EULER_COSTS(X, k, n, iterations)                  \
    X(add, (k)) X(rhs, (k) * (iterations)) X(jac, (k) * (iterations))      \
    X(add, (k) * (iterations) * 3 * (n)) X(mul, (k) * (iterations) * (n))  \
    DY_ITERATION_MATRIX_COSTS(X, (k) * (iterations), n)                    \
    DY_DENSE_LU_SOLVE_COSTS(X, (k) * (iterations), n)

#define DY_STEP_LINEARLY_IMPLICIT_EULER_WORK(n, m) ((m) * (m) + (n) + (m))
#define DY_STEP_LINEARLY_IMPLICIT_EULER_COSTS(X, k, n, m)                  \
    X(rhs, (k)) X(jac, (k)) X(add, (k) * (n)) X(mul, (k) * ((m) + (n)))    \
    DY_ITERATION_MATRIX_COSTS(X, k, m) DY_DENSE_LU_SOLVE_COSTS(X, k, m)

/* dy_newton.h: a solve of m tearing variables that converges in `steps` Newton steps,
 * each taken whole (no halving); kind residual: calls of the loop's residual function */
#define DY_NEWTON_WORK(m) (2 * (m) * (m) + 4 * (m))
#define DY_NEWTON_SOLVE_COSTS(X, k, m, steps)                              \
    X(residual, (k) * ((steps) + 1))                                       \
    X(add, (k) * (2 * (m) + (steps) * (4 * (m) + 1)))                      \
    X(mul, (k) * ((m) + (steps) * (4 * (m) + 1)))                          \
    X(compare, (k) * ((m) + 1 + (steps) * (2 * (m) + 3)))                  \
    X(div, (k) * (steps)) X(DY_FABS, (k) * (steps) * 2 * (m))              \
    DY_DENSE_LU_SOLVE_COSTS(X, (k) * (steps), m)

/* columns perturbed in all groups together, entries differenced */
#define DY_FD_JACOBIAN_COSTS(X, k, groups, columns, entries)               \
    X(rhs, (k) * (groups)) X(DY_FABS, (k) * (columns))                     \
    X(add, (k) * (2 * (columns) + (entries))) X(mul, (k) * (columns))      \
    X(div, (k) * (entries))

#endif /* DY_COSTS_H */
