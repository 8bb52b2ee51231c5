/* dy_linalg.c - see dy_linalg.h. */
#include <math.h>

#include "dy_linalg.h"

static int fail(int n, double *b)
{
    int i;
    for (i = 0; i < n; ++i)
        b[i] = NAN;
    return -1;
}

int dy_cholesky_solve(int n, double *a, double *b)
{
    int i, j, k;
    for (j = 0; j < n; ++j) {
        double d = a[j * n + j];
        for (k = 0; k < j; ++k)
            d -= a[j * n + k] * a[j * n + k];
        if (!(d > 0.0))
            return fail(n, b);
        d = sqrt(d);
        a[j * n + j] = d;
        for (i = j + 1; i < n; ++i) {
            double s = a[i * n + j];
            for (k = 0; k < j; ++k)
                s -= a[i * n + k] * a[j * n + k];
            a[i * n + j] = s / d;
        }
    }
    for (i = 0; i < n; ++i) { /* L y = b */
        double s = b[i];
        for (k = 0; k < i; ++k)
            s -= a[i * n + k] * b[k];
        b[i] = s / a[i * n + i];
    }
    for (i = n - 1; i >= 0; --i) { /* L^T x = y */
        double s = b[i];
        for (k = i + 1; k < n; ++k)
            s -= a[k * n + i] * b[k];
        b[i] = s / a[i * n + i];
    }
    return 0;
}

int dy_lu_solve(int n, double *a, double *b)
{
    int i, j, k;
    for (k = 0; k < n; ++k) {
        int pivot = k;
        for (i = k + 1; i < n; ++i)
            if (fabs(a[i * n + k]) > fabs(a[pivot * n + k]))
                pivot = i;
        if (!(fabs(a[pivot * n + k]) > 0.0))
            return fail(n, b);
        if (pivot != k) {
            double t;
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
            double factor = a[i * n + k] / a[k * n + k];
            for (j = k + 1; j < n; ++j)
                a[i * n + j] -= factor * a[k * n + j];
            b[i] -= factor * b[k];
        }
    }
    for (i = n - 1; i >= 0; --i) {
        double s = b[i];
        for (j = i + 1; j < n; ++j)
            s -= a[i * n + j] * b[j];
        b[i] = s / a[i * n + i];
    }
    return 0;
}
