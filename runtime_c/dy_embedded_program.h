/* dy_embedded_program.h - helpers of the embedded target for models that solve linear
 * systems at run time (multibody: M z' = Q by Cholesky, K y' = z by LU).
 *
 * Included by a generated <m>.c after dy_embedded.h, with DY_REAL, DY_FABS and DY_SQRT
 * defined, so everything is in the model's precision. The solves come from
 * dy_dense_solve.h, which dy_linalg.c also uses for the simulation target. No heap,
 * no stdio.
 */
#ifndef DY_EMBEDDED_PROGRAM_H
#define DY_EMBEDDED_PROGRAM_H

#include "dy_dense_solve.h"

/* Forward differences of J = df/dx at (t, x) (column-major n x n) in the entries the
 * method reads, by groups of columns that share no such row (Curtis, Powell & Reid):
 * group k perturbs columns[column_start[k] .. column_start[k+1]) at once and yields the
 * entries J[entry_row[e] + n entry_column[e]], e in entry_start[k] .. entry_start[k+1].
 * The cost is fixed, groups + 1 calls of f, so the step time stays bounded. State c
 * moves by epsilon (|x_c| + scale_c): relative for large states, scale_c (its nominal)
 * near zero. Scratch: f0, xp, fg, increment, n reals each. */
static inline void dy_fd_jacobian(int n, int groups, const int *column_start, const int *columns,
                                  const int *entry_start, const int *entry_row,
                                  const int *entry_column, const dy_real *scale, dy_real epsilon,
                                  dy_rhs_fn f, const void *context, dy_real t, const dy_real *x,
                                  dy_real *J, dy_real *f0, dy_real *xp, dy_real *fg,
                                  dy_real *increment)
{
    int i, k, e;
    f(context, t, x, f0);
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
            J[entry_row[e] + n * entry_column[e]] =
                (fg[entry_row[e]] - f0[entry_row[e]]) / increment[entry_column[e]];
        for (i = column_start[k]; i < column_start[k + 1]; ++i)
            xp[columns[i]] = x[columns[i]];
    }
}

#endif /* DY_EMBEDDED_PROGRAM_H */
