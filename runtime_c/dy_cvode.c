/* dy_cvode.c - CVODE as a dy_stepper (dy_ode.h): BDF with Newton and the
 * linear solver dy_sundials_linear chooses, or Adams with fixed-point
 * iterations. The executable's run (dy_ode.c) and an FMU's co-simulation
 * steps (dy_fmu_cvode.c) both step on it.
 *
 * Builds against SUNDIALS 6.x and 7.x (double precision).
 */
#include <string.h>

#include <cvode/cvode.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include "dy_ode.h"

typedef dy_callbacks run_state;

/* ---- CVODE callbacks ------------------------------------------------- */

static int jac_callback(sunrealtype t, N_Vector x, N_Vector fx, SUNMatrix J,
                        void *user, N_Vector tmp1, N_Vector tmp2, N_Vector tmp3)
{
    run_state *rs = user;
    (void)fx; (void)tmp1; (void)tmp2; (void)tmp3;
    dy_clear_loops(rs->m);
    dy_call_model(rs->m->jac_d, rs->m->jac, t, NV_DATA_S(x), rs->p, rs->d,
                  dy_jacobian_values(rs, J));
    if (dy_loop_failed(rs->m))
        return 1; /* recoverable: CVODE retries with a smaller step */
    return dy_jacobian_store(rs, J, t);
}

/* ---- the stepper ----------------------------------------------------- */

static void cvode_free(dy_stepper *s)
{
    CVodeFree(&s->mem);
    if (s->nls)
        SUNNonlinSolFree(s->nls);
    dy_sundials_free(&s->c);
}

static int cvode_stiff_failure(const dy_stepper *s, int flag)
{
    return s->method == DY_METHOD_ADAMS &&
           (flag == CV_TOO_MUCH_WORK || flag == CV_CONV_FAILURE);
}

static void cvode_print_stats(const dy_stepper *s)
{
    dy_stats stats = {"rhs", CVodeGetNumSteps, CVodeGetNumRhsEvals, NULL,
                      CVodeGetNumLinSolvSetups, CVodeGetNumNonlinSolvIters,
                      CVodeGetNumNonlinSolvConvFails, CVodeGetNumErrTestFails,
                      CVodeGetLastOrder, CVodeGetLastStep,
                      dy_linear_solver_name(&s->c)};
    if (s->c.ls)
        stats.jacobians = CVodeGetNumJacEvals;
    dy_print_stats(s->mem, &stats);
}

static const dy_stepper_ops cvode_ops = {
    "CVODE", CVodeSetMinStep, CVodeSetStopTime, CVodeSetMaxNumSteps, CVode, CVodeReInit,
    CVodeRootInit, CVodeSetRootDirection, CVodeSetNoInactiveRootWarn, CVodeGetRootInfo,
    CVodeGetReturnFlagName, CVodeGetNumSteps, CVodeGetLastStep, CVodeGetErrWeights,
    CVodeGetEstLocalErrors, cvode_stiff_failure, cvode_print_stats, cvode_free, NULL,
    "re-initialising CVODE failed", CVodeGetNumRhsEvals};

#if CV_ROOT_RETURN != DY_STEP_ROOT || CV_TOO_MUCH_WORK != DY_STEP_TOO_MUCH_WORK || \
    CV_NORMAL != DY_NORMAL
#error "CVODE's flags are not the ones dy_ode.h expects"
#endif

/* ---- set-up ---------------------------------------------------------- */

static int attach_newton(dy_stepper *s, const dy_model *m, const dy_options *o,
                         run_state *rs)
{
    if (dy_sundials_linear(&s->c, m, o->linear_solver, rs) != 0 ||
        CVodeSetLinearSolver(s->mem, s->c.ls, s->c.J) != 0)
        return -1;
    return m->jac || m->jac_d ? CVodeSetJacFn(s->mem, jac_callback) : 0;
}

static int attach_fixed_point(dy_stepper *s)
{
    s->nls = SUNNonlinSol_FixedPoint(s->c.x, 0, s->c.ctx);
    if (s->nls == NULL)
        return -1;
    return CVodeSetNonlinearSolver(s->mem, s->nls);
}

int dy_cvode_create(dy_stepper *s, const dy_model *m, const dy_options *o,
                    int method, dy_callbacks *rs, double t0, const double *x0)
{
    memset(s, 0, sizeof *s);
    s->ops = &cvode_ops;
    s->method = method;
    if (dy_sundials_create(&s->c, m->n_states, x0) != 0)
        return -1;
    s->mem = CVodeCreate(method == DY_METHOD_ADAMS ? CV_ADAMS : CV_BDF, s->c.ctx);
    if (s->mem == NULL ||
        DY_KEEP_ERRORS(s->mem, s->c.ctx, rs, CVodeSetErrHandlerFn) != 0 ||
        CVodeInit(s->mem, dy_ode_rhs, t0, s->c.x) != CV_SUCCESS ||
        CVodeSetUserData(s->mem, rs) != CV_SUCCESS ||
        dy_set_tolerances(s->mem, m, &s->c, o, CVodeSStolerances,
                          CVodeSVtolerances) != CV_SUCCESS ||
        CVodeSetMaxHnilWarns(s->mem, 1) != CV_SUCCESS ||
        (m->max_step > 0.0 && CVodeSetMaxStep(s->mem, m->max_step) != CV_SUCCESS) ||
        CVodeSetStopTime(s->mem, o->stop_time) != CV_SUCCESS ||
        dy_ode_attach_roots(s, m) != 0)
        return -1;
    return method == DY_METHOD_ADAMS ? attach_fixed_point(s) : attach_newton(s, m, o, rs);
}
