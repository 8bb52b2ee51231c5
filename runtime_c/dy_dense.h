/* dy_dense.h - the dense solvers of both targets: one LU with partial pivoting and one
 * Cholesky, column-major (A(i, j) is a[i + n * j], as in CVODE's dense matrices and the
 * Jacobians of dy_model.h), in place, in the includer's precision; no heap, no stdio.
 * b becomes the solution, or NaN when the matrix is singular (LU) or not positive
 * definite (Cholesky), and the solvers then return -1 (0 on success): a failed solve
 * shows in the caller's results instead of in a status it may ignore.
 *
 * The includer defines DY_REAL (float or double) and DY_FABS, DY_SQRT in that precision
 * first: a generated simulation model in double, an embedded loop in its own precision.
 * Operation counts: dy_costs.h, to be changed with the loops here.
 */
#ifndef DY_DENSE_H
#define DY_DENSE_H

#ifndef DY_REAL
#error "define DY_REAL (float or double), DY_FABS and DY_SQRT before including dy_dense.h"
#endif

#include <math.h> /* NAN */

typedef DY_REAL dy_real;

static inline int dy_dense_fail(int n, dy_real *b)
{
    int i;
    for (i = 0; i < n; ++i)
        b[i] = (dy_real)NAN;
    return -1;
}

/* A (n x n, lower triangle read) = L L^T; b <- A^-1 b. A is overwritten. */
static inline int dy_dense_cholesky_solve(int n, dy_real *a, dy_real *b)
{
    int i, j, k;
    for (j = 0; j < n; ++j) {
        dy_real d = a[j + n * j];
        for (k = 0; k < j; ++k)
            d -= a[j + n * k] * a[j + n * k];
        if (!(d > 0))
            return dy_dense_fail(n, b);
        d = DY_SQRT(d);
        a[j + n * j] = d;
        for (i = j + 1; i < n; ++i) {
            dy_real s = a[i + n * j];
            for (k = 0; k < j; ++k)
                s -= a[i + n * k] * a[j + n * k];
            a[i + n * j] = s / d;
        }
    }
    for (i = 0; i < n; ++i) { /* L y = b */
        dy_real s = b[i];
        for (k = 0; k < i; ++k)
            s -= a[i + n * k] * b[k];
        b[i] = s / a[i + n * i];
    }
    for (i = n - 1; i >= 0; --i) { /* L^T x = y */
        dy_real s = b[i];
        for (k = i + 1; k < n; ++k)
            s -= a[k + n * i] * b[k];
        b[i] = s / a[i + n * i];
    }
    return 0;
}

/* A (n x n) = P L U; b <- A^-1 b, b's rows exchanged along with A's. A is overwritten. */
static inline int dy_dense_lu_solve(int n, dy_real *a, dy_real *b)
{
    int i, j, k;
    for (k = 0; k < n; ++k) {
        int pivot = k;
        for (i = k + 1; i < n; ++i)
            if (DY_FABS(a[i + n * k]) > DY_FABS(a[pivot + n * k]))
                pivot = i;
        if (!(DY_FABS(a[pivot + n * k]) > 0))
            return dy_dense_fail(n, b);
        if (pivot != k) {
            dy_real t;
            for (j = 0; j < n; ++j) {
                t = a[k + n * j];
                a[k + n * j] = a[pivot + n * j];
                a[pivot + n * j] = t;
            }
            t = b[k];
            b[k] = b[pivot];
            b[pivot] = t;
        }
        for (i = k + 1; i < n; ++i) {
            dy_real factor = a[i + n * k] / a[k + n * k];
            for (j = k + 1; j < n; ++j)
                a[i + n * j] -= factor * a[k + n * j];
            b[i] -= factor * b[k];
        }
    }
    for (i = n - 1; i >= 0; --i) {
        dy_real s = b[i];
        for (j = i + 1; j < n; ++j)
            s -= a[i + n * j] * b[j];
        b[i] = s / a[i + n * i];
    }
    return 0;
}

#endif /* DY_DENSE_H */
