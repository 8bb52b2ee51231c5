/* dy_nvector.c - the serial vector's operations the integrators spend their
 * time in, compiled with the runtime (dy_nvector.h).
 *
 * Why: Debian's and Ubuntu's libsundials (6.4.1+dfsg1) is built without
 * optimisation, so each element of N_VLinearSum costs about 20 instructions;
 * at 5000 unknowns these loops were 60 % of a run (benchmarks/README.md,
 * "Run time against CasADi"). Each operation computes what SUNDIALS'
 * serial vector computes, with the same arithmetic in the same order, so
 * results are unchanged to the last bit; the special cases of N_VLinearSum
 * that change rounding (a == b, a == -b) are kept.
 */
#include <math.h>

#include "dy_nvector.h"

#define LENGTH(v) NV_LENGTH_S(v)
#define DATA(v) NV_DATA_S(v)

/* Whether SUNDIALS' N_VLinearSum rounds a*x + b*y as c*(x + y) or c*(x - y):
 * when a == b or a == -b and neither is 1 or -1 (its cases with a or b of
 * magnitude 1 all equal a*x + b*y exactly, signed zeros included). */
static int factored(sunrealtype a, sunrealtype b)
{
    return a != 1.0 && a != -1.0 && b != 1.0 && b != -1.0 && (a == b || a == -b);
}

static void linear_sum(sunrealtype a, N_Vector x, sunrealtype b, N_Vector y, N_Vector z)
{
    const sunrealtype *xd = DATA(x), *yd = DATA(y);
    sunrealtype *zd = DATA(z);
    sunindextype i, n = LENGTH(x);
    if (factored(a, b) && a == b)
        for (i = 0; i < n; ++i)
            zd[i] = a * (xd[i] + yd[i]);
    else if (factored(a, b))
        for (i = 0; i < n; ++i)
            zd[i] = a * (xd[i] - yd[i]);
    else
        for (i = 0; i < n; ++i)
            zd[i] = a * xd[i] + b * yd[i];
}

static void set_constant(sunrealtype c, N_Vector z)
{
    sunrealtype *zd = DATA(z);
    sunindextype i, n = LENGTH(z);
    for (i = 0; i < n; ++i)
        zd[i] = c;
}

static void product(N_Vector x, N_Vector y, N_Vector z)
{
    const sunrealtype *xd = DATA(x), *yd = DATA(y);
    sunrealtype *zd = DATA(z);
    sunindextype i, n = LENGTH(x);
    for (i = 0; i < n; ++i)
        zd[i] = xd[i] * yd[i];
}

static void quotient(N_Vector x, N_Vector y, N_Vector z)
{
    const sunrealtype *xd = DATA(x), *yd = DATA(y);
    sunrealtype *zd = DATA(z);
    sunindextype i, n = LENGTH(x);
    for (i = 0; i < n; ++i)
        zd[i] = xd[i] / yd[i];
}

static void scale(sunrealtype c, N_Vector x, N_Vector z)
{
    const sunrealtype *xd = DATA(x);
    sunrealtype *zd = DATA(z);
    sunindextype i, n = LENGTH(x);
    for (i = 0; i < n; ++i)
        zd[i] = c * xd[i];
}

static void absolute(N_Vector x, N_Vector z)
{
    const sunrealtype *xd = DATA(x);
    sunrealtype *zd = DATA(z);
    sunindextype i, n = LENGTH(x);
    for (i = 0; i < n; ++i)
        zd[i] = fabs(xd[i]);
}

static void inverse(N_Vector x, N_Vector z)
{
    const sunrealtype *xd = DATA(x);
    sunrealtype *zd = DATA(z);
    sunindextype i, n = LENGTH(x);
    for (i = 0; i < n; ++i)
        zd[i] = 1.0 / xd[i];
}

static void add_constant(N_Vector x, sunrealtype b, N_Vector z)
{
    const sunrealtype *xd = DATA(x);
    sunrealtype *zd = DATA(z);
    sunindextype i, n = LENGTH(x);
    for (i = 0; i < n; ++i)
        zd[i] = xd[i] + b;
}

static sunrealtype weighted_square_sum(N_Vector x, N_Vector w)
{
    const sunrealtype *xd = DATA(x), *wd = DATA(w);
    sunrealtype sum = 0.0;
    sunindextype i, n = LENGTH(x);
    for (i = 0; i < n; ++i) {
        sunrealtype term = xd[i] * wd[i];
        sum += term * term;
    }
    return sum;
}

static sunrealtype weighted_rms_norm(N_Vector x, N_Vector w)
{
    sunrealtype mean = weighted_square_sum(x, w) / (sunrealtype)LENGTH(x);
    return mean <= 0.0 ? 0.0 : sqrt(mean);
}

static sunrealtype max_norm(N_Vector x)
{
    const sunrealtype *xd = DATA(x);
    sunrealtype largest = 0.0;
    sunindextype i, n = LENGTH(x);
    for (i = 0; i < n; ++i)
        if (fabs(xd[i]) > largest)
            largest = fabs(xd[i]);
    return largest;
}

static sunrealtype dot_product(N_Vector x, N_Vector y)
{
    const sunrealtype *xd = DATA(x), *yd = DATA(y);
    sunrealtype sum = 0.0;
    sunindextype i, n = LENGTH(x);
    for (i = 0; i < n; ++i)
        sum += xd[i] * yd[i];
    return sum;
}

void dy_fast_vector(N_Vector v)
{
    v->ops->nvlinearsum = linear_sum;
    v->ops->nvconst = set_constant;
    v->ops->nvprod = product;
    v->ops->nvdiv = quotient;
    v->ops->nvscale = scale;
    v->ops->nvabs = absolute;
    v->ops->nvinv = inverse;
    v->ops->nvaddconst = add_constant;
    v->ops->nvwsqrsumlocal = weighted_square_sum;
    v->ops->nvwrmsnorm = weighted_rms_norm;
    v->ops->nvmaxnorm = max_norm;
    v->ops->nvdotprod = dot_product;
}
