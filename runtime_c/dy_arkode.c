/* dy_arkode.c - ARKODE's explicit Runge-Kutta methods (ERKStep) as the ODE
 * executable's dy_stepper (dy_ode.h): an order-8 or order-5 table by default
 * (set_table), adaptive steps, root finding on the events. A one-step method restarts after an
 * event or a sample at no cost in order, where CVODE falls back to order 1.
 *
 * Builds against SUNDIALS 6.x and 7.x (double precision).
 */
#include <string.h>

#include <arkode/arkode_erkstep.h>

#include "dy_ode.h"

/* Error test failures in one step before the run fails (ARKODE's default 7):
 * crossing a jump of the right-hand side (a pulse input, no event) at rtol
 * 1e-11 takes the step down by eight orders of magnitude, about twenty
 * failures at ARKODE's reduction per failure. */
#define MAX_ERROR_TEST_FAILS 50

/* SUNDIALS 7.1 moved the calls every ARKODE stepper shares to ARKode* and
 * deprecated their ERKStep* names */
#if SUNDIALS_VERSION_MAJOR > 7 || (SUNDIALS_VERSION_MAJOR == 7 && SUNDIALS_VERSION_MINOR >= 1)
#define DY_ARK(call) ARKode##call
#else
#define DY_ARK(call) ERKStep##call
#endif

static void arkode_free(dy_stepper *s)
{
    DY_ARK(Free)(&s->mem);
    dy_sundials_free(&s->c);
}

static int arkode_stiff_failure(const dy_stepper *s, int flag)
{
    (void)s;
    return flag == ARK_TOO_MUCH_WORK || flag == ARK_ERR_FAILURE;
}

/* An explicit method has no Jacobian, linear solver or nonlinear iteration. */
static int none(void *mem, long *count)
{
    (void)mem;
    *count = 0;
    return 0;
}

static int table_order(void *mem, int *order)
{
    ARKodeButcherTable table = NULL;
    *order = 0;
    if (ERKStepGetCurrentButcherTable(mem, &table) != ARK_SUCCESS || table == NULL)
        return -1;
    *order = table->q;
    return 0;
}

static void arkode_print_stats(const dy_stepper *s)
{
    dy_stats stats = {"rhs", DY_ARK(GetNumSteps), ERKStepGetNumRhsEvals, NULL, none,
                      none, none, DY_ARK(GetNumErrTestFails), table_order,
                      DY_ARK(GetLastStep), dy_linear_solver_name(&s->c)};
    dy_print_stats(s->mem, &stats);
}

static const dy_stepper_ops arkode_ops = {
    "ARKODE", DY_ARK(SetMinStep), DY_ARK(SetStopTime), DY_ARK(SetMaxNumSteps),
    DY_ARK(Evolve), DY_ARK(Reset), DY_ARK(RootInit), DY_ARK(SetRootDirection),
    DY_ARK(SetNoInactiveRootWarn), DY_ARK(GetRootInfo), DY_ARK(GetReturnFlagName),
    DY_ARK(GetNumSteps), DY_ARK(GetLastStep), DY_ARK(GetErrWeights),
    DY_ARK(GetEstLocalErrors), arkode_stiff_failure,
    arkode_print_stats, arkode_free, NULL, "re-initialising ARKODE failed",
    ERKStepGetNumRhsEvals};

#if ARK_ROOT_RETURN != DY_STEP_ROOT || ARK_TOO_MUCH_WORK != DY_STEP_TOO_MUCH_WORK || \
    ARK_NORMAL != DY_NORMAL
#error "ARKODE's flags are not the ones dy_ode.h expects"
#endif

/* The table of that order (ERKStep's default of each), or with order 0
 * dynco's default: Verner's 13-stage 8(7) pair where SUNDIALS has it (6.7
 * and later), else Dormand and Prince's 5(4). Not Fehlberg's 7(8), ERKStep's
 * order 8 before 6.7: its error estimate uses stages at the step's two ends
 * only, so it cannot see an error in what depends on t alone, and a pulse
 * input within one step passes with a wrong impulse and no rejected step. */
static int set_table(void *mem, int order)
{
#ifdef DY_HAVE_VERNER
    if (order == 0)
        return ERKStepSetTableNum(mem, ARKODE_VERNER_13_7_8);
#endif
    return DY_ARK(SetOrder)(mem, order == 0 ? 5 : order);
}

int dy_arkode_create(dy_stepper *s, const dy_model *m, const dy_options *o,
                     dy_callbacks *rs, double t0, const double *x0)
{
    memset(s, 0, sizeof *s);
    s->ops = &arkode_ops;
    s->method = DY_METHOD_ERK;
    if (dy_sundials_create(&s->c, m->n_states, x0) != 0)
        return -1;
    s->mem = ERKStepCreate(dy_ode_rhs, t0, s->c.x, s->c.ctx);
    if (s->mem == NULL ||
        DY_KEEP_ERRORS(s->mem, s->c.ctx, rs, ERKStepSetErrHandlerFn) != 0 ||
        DY_ARK(SetUserData)(s->mem, rs) != ARK_SUCCESS ||
        set_table(s->mem, o->erk_order) != ARK_SUCCESS ||
        dy_set_tolerances(s->mem, m, &s->c, o, DY_ARK(SStolerances),
                          DY_ARK(SVtolerances)) != ARK_SUCCESS ||
        DY_ARK(SetMaxHnilWarns)(s->mem, 1) != ARK_SUCCESS ||
        DY_ARK(SetMaxErrTestFails)(s->mem, MAX_ERROR_TEST_FAILS) != ARK_SUCCESS ||
        (m->max_step > 0.0 && DY_ARK(SetMaxStep)(s->mem, m->max_step) != ARK_SUCCESS) ||
        DY_ARK(SetStopTime)(s->mem, o->stop_time) != ARK_SUCCESS)
        return -1;
    return dy_ode_attach_roots(s, m);
}
