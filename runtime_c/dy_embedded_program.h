/* dy_embedded_program.h - helpers of the embedded target for models that solve linear
 * systems at run time (multibody: M z' = Q by Cholesky, K y' = z by LU).
 *
 * Included by a generated <m>.c after dy_embedded.h, with DY_REAL, DY_FABS and DY_SQRT
 * defined, so everything is in the model's precision. The solves are those of
 * dy_linalg.c (row-major, in place, b becomes the solution, NaN on failure), which is
 * double-only; these are the same algorithms for dy_real. No heap, no stdio.
 */
#ifndef DY_EMBEDDED_PROGRAM_H
#define DY_EMBEDDED_PROGRAM_H

#include <math.h> /* NAN */

static inline void dy_dense_fail(int n, dy_real *b)
{
    int i;
    for (i = 0; i < n; ++i)
        b[i] = (dy_real)NAN;
}

/* A (n x n row-major, lower triangle read) = L L^T; b <- A^-1 b. A is overwritten. */
static inline void dy_dense_cholesky_solve(int n, dy_real *a, dy_real *b)
{
    int i, j, k;
    for (j = 0; j < n; ++j) {
        dy_real d = a[j * n + j];
        for (k = 0; k < j; ++k)
            d -= a[j * n + k] * a[j * n + k];
        if (!(d > 0)) {
            dy_dense_fail(n, b);
            return;
        }
        d = DY_SQRT(d);
        a[j * n + j] = d;
        for (i = j + 1; i < n; ++i) {
            dy_real s = a[i * n + j];
            for (k = 0; k < j; ++k)
                s -= a[i * n + k] * a[j * n + k];
            a[i * n + j] = s / d;
        }
    }
    for (i = 0; i < n; ++i) { /* L y = b */
        dy_real s = b[i];
        for (k = 0; k < i; ++k)
            s -= a[i * n + k] * b[k];
        b[i] = s / a[i * n + i];
    }
    for (i = n - 1; i >= 0; --i) { /* L^T x = y */
        dy_real s = b[i];
        for (k = i + 1; k < n; ++k)
            s -= a[k * n + i] * b[k];
        b[i] = s / a[i * n + i];
    }
}

/* A (n x n row-major) = P L U with partial pivoting; b <- A^-1 b. A is overwritten. */
static inline void dy_dense_lu_solve(int n, dy_real *a, dy_real *b)
{
    int i, j, k;
    for (k = 0; k < n; ++k) {
        int pivot = k;
        for (i = k + 1; i < n; ++i)
            if (DY_FABS(a[i * n + k]) > DY_FABS(a[pivot * n + k]))
                pivot = i;
        if (!(DY_FABS(a[pivot * n + k]) > 0)) {
            dy_dense_fail(n, b);
            return;
        }
        if (pivot != k) {
            dy_real t;
            for (j = 0; j < n; ++j) {
                t = a[k * n + j];
                a[k * n + j] = a[pivot * n + j];
                a[pivot * n + j] = t;
            }
            t = b[k];
            b[k] = b[pivot];
            b[pivot] = t;
        }
        for (i = k + 1; i < n; ++i) {
            dy_real factor = a[i * n + k] / a[k * n + k];
            for (j = k + 1; j < n; ++j)
                a[i * n + j] -= factor * a[k * n + j];
            b[i] -= factor * b[k];
        }
    }
    for (i = n - 1; i >= 0; --i) {
        dy_real s = b[i];
        for (j = i + 1; j < n; ++j)
            s -= a[i * n + j] * b[j];
        b[i] = s / a[i * n + i];
    }
}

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
