/* hydraulic_p.c - hand-written CVODE program for the hydraulic cylinder
 * under proportional position control: the "expert C" baseline dynco's
 * generated simulations are measured against.
 *
 *   yd(t) = -2t^7 + 7t^6 - 8.4t^5 + 3.5t^4  (t <= 1),  0.1  (t > 1)
 *   u     = P (yd - y)
 *   y'    = v
 *   M v'  = -B v + A pD
 *   V/(4 beta) pD' = -A v - Kc pD + KQ u
 *
 * BDF + Newton + dense LU with the analytic Jacobian, rtol 1e-8.
 * Absolute tolerances: 1e-10 for y [m] and v [m/s], 1e-4 Pa for pD. The
 * pressure swings through zero 32 times with |pD| up to 5.7e4 Pa; 1e-10 Pa
 * there would ask for 1e-15 relative accuracy near each crossing and cost 1.8x
 * the steps without making y any better (max |y - y_ref| 3e-10 vs 8e-10 m,
 * both within rtol * |y|). 1e-4 Pa is atol scaled by the pressure/position
 * magnitude ratio (1e5 Pa / 0.1 m = 1e6): the dynco descriptor gives pD
 * state_nominal 1e6 for the same tolerances. -DATOL_PD=1e-10 builds the
 * uniform-atol variant.
 * The reference to the trajectory is smooth to third order at t = 1, so
 * no event handling is needed.
 *
 * Writes CSV time,y,yd,e (e = y - yd) every 1 ms to stdout, or to the file
 * named by the only argument.
 *
 * Build: gcc -O2 hydraulic_p.c -lsundials_cvode -lsundials_nvecserial \
 *        -lsundials_sunmatrixdense -lsundials_sunlinsoldense -lm
 *        (SUNDIALS 7: add -lsundials_core)
 */
#include <stdio.h>
#include <stdlib.h>

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#if SUNDIALS_VERSION_MAJOR >= 7
#define SUN_NO_COMM SUN_COMM_NULL
#else
#define SUN_NO_COMM NULL
#endif

#define NEQ 3
#define STOP_TIME 4.0
#define OUTPUT_STEP 1e-3
#define RTOL 1e-8
#define ATOL 1e-10
#ifndef ATOL_PD
#define ATOL_PD 1e-4
#endif

typedef struct {
    double M, B, A, V, beta, Kc, KQ, P;
} Params;

static double reference(double t)
{
    if (t > 1.0)
        return 0.1;
    return t * t * t * t * (3.5 + t * (-8.4 + t * (7.0 - 2.0 * t)));
}

static int rhs(sunrealtype t, N_Vector x, N_Vector xdot, void *data)
{
    const Params *p = data;
    const sunrealtype *s = N_VGetArrayPointer(x);
    sunrealtype *ds = N_VGetArrayPointer(xdot);
    double y = s[0], v = s[1], pD = s[2];
    double u = p->P * (reference(t) - y);

    ds[0] = v;
    ds[1] = (-p->B * v + p->A * pD) / p->M;
    ds[2] = 4.0 * p->beta / p->V * (-p->A * v - p->Kc * pD + p->KQ * u);
    return 0;
}

static int jac(sunrealtype t, N_Vector x, N_Vector fx, SUNMatrix J, void *data,
               N_Vector t1, N_Vector t2, N_Vector t3)
{
    const Params *p = data;
    double c = 4.0 * p->beta / p->V;
    (void)t; (void)x; (void)fx; (void)t1; (void)t2; (void)t3;

    /* CVODE zeroes J before each call: set the nonzeros only */
    SM_ELEMENT_D(J, 2, 0) = -c * p->KQ * p->P;
    SM_ELEMENT_D(J, 0, 1) = 1.0;
    SM_ELEMENT_D(J, 1, 1) = -p->B / p->M;
    SM_ELEMENT_D(J, 2, 1) = -c * p->A;
    SM_ELEMENT_D(J, 1, 2) = p->A / p->M;
    SM_ELEMENT_D(J, 2, 2) = -c * p->Kc;
    return 0;
}

static int check(int flag, const char *call)
{
    if (flag < 0) {
        fprintf(stderr, "hydraulic_p: %s failed with flag %d\n", call, flag);
        return 1;
    }
    return 0;
}

static int check_ptr(const void *ptr, const char *call)
{
    if (ptr == NULL) {
        fprintf(stderr, "hydraulic_p: %s returned NULL\n", call);
        return 1;
    }
    return 0;
}

static void write_row(FILE *out, double t, N_Vector x)
{
    double y = NV_Ith_S(x, 0), yd = reference(t);
    fprintf(out, "%.10g,%.10g,%.10g,%.10g\n", t, y, yd, y - yd);
}

static int set_tolerances(void *cvode, N_Vector x)
{
    N_Vector abstol = N_VClone(x);
    int flag;
    if (check_ptr(abstol, "N_VClone"))
        return 1;
    NV_Ith_S(abstol, 0) = ATOL;
    NV_Ith_S(abstol, 1) = ATOL;
    NV_Ith_S(abstol, 2) = ATOL_PD;
    flag = CVodeSVtolerances(cvode, RTOL, abstol); /* CVODE keeps a copy */
    N_VDestroy(abstol);
    return check(flag, "CVodeSVtolerances");
}

static int simulate(SUNContext ctx, FILE *out)
{
    Params p = {128.7, 162.73, 1.075e-3, 0.874e-3, 1.4e8, 2.5e-12, 0.76, 4e-3};
    long n_out = (long)(STOP_TIME / OUTPUT_STEP + 0.5), i;
    void *cvode = NULL;
    SUNMatrix J = NULL;
    SUNLinearSolver LS = NULL;
    N_Vector x = N_VNew_Serial(NEQ, ctx);
    int status = 1;

    if (check_ptr(x, "N_VNew_Serial"))
        return 1;
    N_VConst(0.0, x);

    cvode = CVodeCreate(CV_BDF, ctx);
    J = SUNDenseMatrix(NEQ, NEQ, ctx);
    LS = J ? SUNLinSol_Dense(x, J, ctx) : NULL;
    if (check_ptr(cvode, "CVodeCreate") || check_ptr(J, "SUNDenseMatrix") ||
        check_ptr(LS, "SUNLinSol_Dense"))
        goto done;
    if (check(CVodeInit(cvode, rhs, 0.0, x), "CVodeInit") ||
        set_tolerances(cvode, x) ||
        check(CVodeSetUserData(cvode, &p), "CVodeSetUserData") ||
        check(CVodeSetLinearSolver(cvode, LS, J), "CVodeSetLinearSolver") ||
        check(CVodeSetJacFn(cvode, jac), "CVodeSetJacFn") ||
        check(CVodeSetMaxNumSteps(cvode, 1000000), "CVodeSetMaxNumSteps") ||
        check(CVodeSetStopTime(cvode, STOP_TIME), "CVodeSetStopTime"))
        goto done;

    fputs("time,y,yd,e\n", out);
    write_row(out, 0.0, x);
    for (i = 1; i <= n_out; ++i) {
        sunrealtype tout = i == n_out ? STOP_TIME : (double)i * OUTPUT_STEP, t;
        if (check(CVode(cvode, tout, x, &t, CV_NORMAL), "CVode"))
            goto done;
        write_row(out, t, x);
    }
    status = 0;

done:
    CVodeFree(&cvode);
    SUNLinSolFree(LS);
    SUNMatDestroy(J);
    N_VDestroy(x);
    return status;
}

int main(int argc, char **argv)
{
    static char out_buffer[1 << 16];
    SUNContext ctx = NULL;
    FILE *out = stdout;
    int status;

    if (argc > 1 && (out = fopen(argv[1], "w")) == NULL) {
        perror(argv[1]);
        return 1;
    }
    setvbuf(out, out_buffer, _IOFBF, sizeof out_buffer);
    if (SUNContext_Create(SUN_NO_COMM, &ctx) != 0) {
        fputs("hydraulic_p: SUNContext_Create failed\n", stderr);
        return 1;
    }
    status = simulate(ctx, out);
    SUNContext_Free(&ctx);
    if (fclose(out) != 0) {
        perror("hydraulic_p: writing output");
        status = 1;
    }
    return status;
}
