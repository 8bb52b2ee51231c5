/* dy_linalg.c - see dy_linalg.h: the solvers of dy_dense_solve.h in double. */
#include <math.h>

#include "dy_linalg.h"

typedef double dy_real;
#define DY_FABS fabs
#define DY_SQRT sqrt
#include "dy_dense_solve.h"

int dy_cholesky_solve(int n, double *a, double *b)
{
    return dy_dense_cholesky_solve(n, a, b);
}

int dy_lu_solve(int n, double *a, double *b)
{
    return dy_dense_lu_solve(n, a, b);
}
