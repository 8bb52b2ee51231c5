/* dy_fast_vector's operations against SUNDIALS' serial vector's: the same bits
 * (signed zeros included) on vectors holding zeros of both signs, values of
 * every magnitude and an infinity, for the linear sums CVODE forms (a and b of
 * 1, -1, 0, equal and opposite) with z apart from x and y and z == x, z == y.
 * Prints each difference and exits 1, or exits 0. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <sundials/sundials_config.h>

#include "dy_nvector.h"

#define N 64

#if SUNDIALS_VERSION_MAJOR >= 7
#define NO_COMM SUN_COMM_NULL
#else
#define NO_COMM NULL
#endif

static int wrong;

/* Zeros of both signs, magnitudes 1e-3 .. 1e3 and, unless `finite`, infinities. */
static void fill(N_Vector v, int seed, int finite)
{
    sunrealtype *d = NV_DATA_S(v);
    int i;
    for (i = 0; i < N; ++i)
        d[i] = (i + seed) % 9 == 0                ? 0.0
               : (i + seed) % 9 == 1              ? -0.0
               : !finite && (i + seed) % 13 == 0 ? INFINITY
                                                  : sin(1.7 * i + seed) * pow(10.0, (i * seed) % 7 - 3);
}

static void same(N_Vector ours, N_Vector theirs, const char *what, double a, double b)
{
    if (memcmp(NV_DATA_S(ours), NV_DATA_S(theirs), N * sizeof(sunrealtype)) != 0) {
        printf("differs: %s a = %g b = %g\n", what, a, b);
        wrong = 1;
    }
}

static void same_number(sunrealtype ours, sunrealtype theirs, const char *what)
{
    if (memcmp(&ours, &theirs, sizeof ours) != 0) {
        printf("differs: %s %.17g %.17g\n", what, ours, theirs);
        wrong = 1;
    }
}

/* v[0]: SUNDIALS' vectors, v[1]: dy_fast_vector's; x, y, z at 0, 1, 2. The last
 * entries of x and y pair zeros of opposite signs and equal values, where
 * a*(x - y) and y - x differ in the sign of zero. */
static void reset(N_Vector v[2][3])
{
    static const double x_end[] = {0.0, -0.0, 1.5, -0.0}, y_end[] = {-0.0, 0.0, 1.5, -0.0};
    int k, j;
    for (k = 0; k < 2; ++k) {
        for (j = 0; j < 3; ++j)
            fill(v[k][j], 3 * j + 1, 0);
        for (j = 0; j < 4; ++j) {
            NV_Ith_S(v[k][0], N - 4 + j) = x_end[j];
            NV_Ith_S(v[k][1], N - 4 + j) = y_end[j];
        }
    }
}

int main(void)
{
    static const double coefficients[] = {1.0, -1.0, 0.0, -0.0, 2.5, -2.5, 0.3, 1e-300};
    int count = (int)(sizeof coefficients / sizeof *coefficients), i, j, k, target;
    SUNContext ctx;
    N_Vector v[2][3];
    if (SUNContext_Create(NO_COMM, &ctx) != 0)
        return 1;
    for (k = 0; k < 2; ++k)
        for (j = 0; j < 3; ++j) {
            v[k][j] = N_VNew_Serial(N, ctx);
            if (k == 1)
                dy_fast_vector(v[k][j]);
        }
    for (i = 0; i < count; ++i)
        for (j = 0; j < count; ++j)
            for (target = 0; target < 3; ++target) {
                double a = coefficients[i], b = coefficients[j];
                reset(v);
                for (k = 0; k < 2; ++k)
                    N_VLinearSum(a, v[k][0], b, v[k][1], v[k][target]);
                same(v[1][target], v[0][target], "N_VLinearSum", a, b);
            }
    for (i = 0; i < count; ++i)
        for (target = 0; target < 3; target += 2) {
            reset(v);
            for (k = 0; k < 2; ++k)
                N_VScale(coefficients[i], v[k][0], v[k][target]);
            same(v[1][target], v[0][target], "N_VScale", coefficients[i], 0.0);
        }
    reset(v);
    for (k = 0; k < 2; ++k) {
        N_VProd(v[k][0], v[k][1], v[k][2]);
        N_VDiv(v[k][2], v[k][1], v[k][0]);
        N_VAbs(v[k][0], v[k][1]);
        N_VInv(v[k][1], v[k][2]);
        N_VAddConst(v[k][2], 0.7, v[k][0]);
    }
    for (j = 0; j < 3; ++j)
        same(v[1][j], v[0][j], "N_VProd, N_VDiv, N_VAbs, N_VInv, N_VAddConst", 0.0, 0.0);
    for (k = 0; k < 2; ++k)
        for (j = 1; j < 3; ++j)
            fill(v[k][j], 2 * j, 1);
    same_number(N_VWrmsNorm(v[1][1], v[1][2]), N_VWrmsNorm(v[0][1], v[0][2]), "N_VWrmsNorm");
    same_number(N_VWSqrSumLocal(v[1][1], v[1][2]), N_VWSqrSumLocal(v[0][1], v[0][2]),
                "N_VWSqrSumLocal");
    same_number(N_VMaxNorm(v[1][1]), N_VMaxNorm(v[0][1]), "N_VMaxNorm");
    same_number(N_VDotProd(v[1][1], v[1][2]), N_VDotProd(v[0][1], v[0][2]), "N_VDotProd");
    for (k = 0; k < 2; ++k)
        N_VConst(-0.0, v[k][2]);
    same(v[1][2], v[0][2], "N_VConst", -0.0, 0.0);
    return wrong;
}
