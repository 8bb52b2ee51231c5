/* dy_embedded.h - fixed-step integration methods for dynco's embedded target.
 *
 * Header-only: a generated <m>.c defines DY_REAL (float or double) and DY_FABS, DY_SQRT
 * in that precision, then includes this file, so the methods and the dense solves of
 * dy_dense.h are compiled in the model's own precision. Every function works on
 * caller-owned arrays of fixed size: no heap, no stdio, no recursion. Unused helpers cost
 * nothing (static inline). Work sizes and operation counts: dy_costs.h, to be changed
 * with the loops here.
 */
#ifndef DY_EMBEDDED_H
#define DY_EMBEDDED_H

#include "dy_dense.h"

/* xdot = f(t, x); `context` carries the model's parameters and inputs, and the memory
 * of its torn loops (their last solutions), which a call updates. */
typedef void (*dy_rhs_fn)(void *context, dy_real t, const dy_real *x, dy_real *xdot);
/* The block of J = df/dx on the m states a method solves implicitly: J[i + m j] =
 * df_(index i) / dx_(index j), column-major m x m; J arrives zeroed. f = f(t, x), which
 * the method has already evaluated (a difference Jacobian starts from it). */
typedef void (*dy_jac_fn)(void *context, dy_real t, const dy_real *x, const dy_real *f,
                          dy_real *J);

static inline void dy_axpy(int n, dy_real a, const dy_real *x, const dy_real *y, dy_real *out)
{
    int i;
    for (i = 0; i < n; ++i)
        out[i] = y[i] + a * x[i];
}

static inline void dy_zero(int n, dy_real *v)
{
    int i;
    for (i = 0; i < n; ++i)
        v[i] = 0;
}

/* work: DY_STEP_EULER_WORK(n) reals */
static inline void dy_step_euler(int n, dy_rhs_fn f, void *context, dy_real t, dy_real h,
                                 dy_real *x, dy_real *work)
{
    f(context, t, x, work);
    dy_axpy(n, h, work, x, x);
}

/* Classical fourth-order Runge-Kutta. work: DY_STEP_RK4_WORK(n) reals */
static inline void dy_step_rk4(int n, dy_rhs_fn f, void *context, dy_real t, dy_real h,
                               dy_real *x, dy_real *work)
{
    dy_real *k1 = work, *k2 = work + n, *k3 = work + 2 * n, *k4 = work + 3 * n;
    dy_real *stage = work + 4 * n;
    const dy_real half = h / 2;
    int i;
    f(context, t, x, k1);
    dy_axpy(n, half, k1, x, stage);
    f(context, t + half, stage, k2);
    dy_axpy(n, half, k2, x, stage);
    f(context, t + half, stage, k3);
    dy_axpy(n, h, k3, x, stage);
    f(context, t + h, stage, k4);
    for (i = 0; i < n; ++i)
        x[i] += h / 6 * (k1[i] + 2 * (k2[i] + k3[i]) + k4[i]);
}

/* W <- I - h W, in place: the m x m iteration matrix from the Jacobian's block. */
static inline void dy_iteration_matrix(int m, dy_real h, dy_real *W)
{
    int i, j;
    for (j = 0; j < m; ++j)
        for (i = 0; i < m; ++i)
            W[i + m * j] = (i == j ? 1 : 0) - h * W[i + m * j];
}

/* Implicit Euler, x1 = x + h f(t + h, x1), by exactly `iterations` Newton steps
 * from x1 = x, so that the worst-case step time is fixed. Starting from x rather
 * than an explicit predictor keeps the first iterate bounded on stiff modes (the
 * first Newton step is then the linearly implicit Euler step).
 * index: 0..n-1; work: DY_STEP_IMPLICIT_EULER_WORK(n) reals. */
static inline void dy_step_implicit_euler(int n, dy_rhs_fn f, dy_jac_fn jac,
                                          void *context, dy_real t, dy_real h,
                                          int iterations, const int *index, dy_real *x,
                                          dy_real *work)
{
    dy_real *W = work, *x1 = work + n * n, *correction = x1 + n;
    const dy_real t1 = t + h;
    int i, iteration;
    for (i = 0; i < n; ++i)
        x1[i] = x[i];
    (void)index; /* all states: the block is the whole Jacobian */
    for (iteration = 0; iteration < iterations; ++iteration) {
        f(context, t1, x1, correction);
        dy_zero(n * n, W);
        jac(context, t1, x1, correction, W);
        dy_iteration_matrix(n, h, W);
        for (i = 0; i < n; ++i)
            correction[i] = x[i] + h * correction[i] - x1[i];
        dy_dense_lu_solve(n, W, correction);
        for (i = 0; i < n; ++i)
            x1[i] += correction[i];
    }
    for (i = 0; i < n; ++i)
        x[i] = x1[i];
}

/* Linearly implicit (Rosenbrock-Euler) step on the m states listed in `implicit`,
 * explicit Euler on the others: one Jacobian block J_II, one m x m factorisation and
 * one solve per step, (I - h J_II) dx_I = h f_I(t, x), the cross terms J_IE dropped.
 * With position and velocity of a stiff subsystem both implicit this is Rill's
 * partial implicit Euler. `known`: f(t, x) if the caller has it (from the outputs of
 * the last step at the same state), else NULL. work:
 * DY_STEP_LINEARLY_IMPLICIT_EULER_WORK(n, m) reals. */
static inline void dy_step_linearly_implicit_euler(int n, int m, const int *implicit,
                                                   dy_rhs_fn f, dy_jac_fn jac,
                                                   void *context, dy_real t, dy_real h,
                                                   const dy_real *known, dy_real *x,
                                                   dy_real *work)
{
    dy_real *W = work, *delta = W + m * m, *block = delta + n;
    int i;
    if (known)
        for (i = 0; i < n; ++i)
            delta[i] = known[i];
    else
        f(context, t, x, delta);
    dy_zero(m * m, W);
    jac(context, t, x, delta, W);
    dy_iteration_matrix(m, h, W);
    for (i = 0; i < m; ++i)
        block[i] = h * delta[implicit[i]];
    dy_dense_lu_solve(m, W, block);
    for (i = 0; i < n; ++i)
        delta[i] *= h;
    for (i = 0; i < m; ++i)
        delta[implicit[i]] = block[i];
    for (i = 0; i < n; ++i)
        x[i] += delta[i];
}

/* Forward differences of J = df/dx at (t, x) in the entries the method reads, by
 * groups of columns that share no such row (Curtis, Powell & Reid): group k perturbs
 * columns[column_start[k] .. column_start[k+1]) at once and yields the entries
 * e in entry_start[k] .. entry_start[k+1], df_(entry_row[e]) / dx_(entry_column[e]),
 * stored in J[entry_slot[e]]. f0 = f(t, x), given. The cost is fixed, `groups` calls
 * of f, so the step time stays bounded. State c moves by epsilon (|x_c| + scale_c):
 * relative for large states, scale_c (its nominal) near zero. Scratch: xp, fg,
 * increment, n reals each. */
static inline void dy_fd_jacobian(int n, int groups, const int *column_start, const int *columns,
                                  const int *entry_start, const int *entry_row,
                                  const int *entry_column, const int *entry_slot,
                                  const dy_real *scale, dy_real epsilon, dy_rhs_fn f,
                                  void *context, dy_real t, const dy_real *x, const dy_real *f0,
                                  dy_real *J, dy_real *xp, dy_real *fg, dy_real *increment)
{
    int i, k, e;
    for (i = 0; i < n; ++i)
        xp[i] = x[i];
    for (k = 0; k < groups; ++k) {
        for (i = column_start[k]; i < column_start[k + 1]; ++i) {
            const int c = columns[i];
            increment[c] = epsilon * (DY_FABS(x[c]) + scale[c]);
            xp[c] = x[c] + increment[c];
        }
        f(context, t, xp, fg);
        for (e = entry_start[k]; e < entry_start[k + 1]; ++e)
            J[entry_slot[e]] = (fg[entry_row[e]] - f0[entry_row[e]]) / increment[entry_column[e]];
        for (i = column_start[k]; i < column_start[k + 1]; ++i)
            xp[columns[i]] = x[columns[i]];
    }
}

#endif /* DY_EMBEDDED_H */
