/* dy_ida.c - IDA as a dy_stepper (dy_ode.h) for a DAE model F(t, x, x') = 0:
 * BDF with Newton on the model's analytic Jacobian dF/dx + cj dF/dx', the
 * linear solver dy_sundials_linear chooses, root finding on the events. What
 * is IDA's own: x' beside x, IDACalcIC for consistent algebraic unknowns and
 * derivatives at the start and after every sample and event (the stepper's
 * reset and its events' reinitialise hook), and the failure report's causes.
 * The executable's run (dy_ode.c, through dy_ida_main.c) steps on it.
 *
 * Builds against SUNDIALS 6.x and 7.x (double precision).
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ida/ida.h>

#include "dy_ode.h"

/* A consistent start value further than this many tolerances from the
 * declared one does not honour it (IDACalcIC itself converges to a few
 * hundredths of a tolerance). */
#define START_TOLERANCES 100.0

/* IDA's user data: what its calls beyond the ODE steppers' need. */
typedef struct {
    dy_callbacks *rs;
    N_Vector xp, id;     /* x', and 1 differential / 0 algebraic */
    N_Vector x_ahead, xp_ahead; /* the events' look-ahead (derivative_hook) */
    dy_root_fn roots;    /* the events' indicators (dy_ode_attach_roots) */
    double ic_horizon;   /* IDACalcIC's first output time, this far ahead */
    double restarted;    /* the time of the last restart (or the start) */
} ida_data;

static ida_data *data_of(void *mem)
{
    void *user = NULL;
    IDAGetUserData(mem, &user);
    return user;
}

/* ---- IDA callbacks --------------------------------------------------- */

static int residual_callback(sunrealtype t, N_Vector x, N_Vector xp, N_Vector r,
                             void *user)
{
    dy_callbacks *rs = ((ida_data *)user)->rs;
    const dy_model *m = rs->m;
    if (m->residual_d != NULL)
        m->residual_d(t, NV_DATA_S(x), NV_DATA_S(xp), rs->p, rs->d, NV_DATA_S(r));
    else
        m->residual(t, NV_DATA_S(x), NV_DATA_S(xp), rs->p, NV_DATA_S(r));
    return dy_check_finite(rs, NV_DATA_S(r), m->n_states, t);
}

static int root_callback(sunrealtype t, N_Vector x, N_Vector xp, sunrealtype *g,
                         void *user)
{
    ida_data *data = user;
    (void)xp;
    return data->roots(t, x, g, data->rs);
}

static int jac_callback(sunrealtype t, sunrealtype cj, N_Vector x, N_Vector xp,
                        N_Vector r, SUNMatrix J, void *user, N_Vector tmp1,
                        N_Vector tmp2, N_Vector tmp3)
{
    dy_callbacks *rs = ((ida_data *)user)->rs;
    const dy_model *m = rs->m;
    double *values = dy_jacobian_values(rs, J);
    (void)r; (void)tmp1; (void)tmp2; (void)tmp3;
    if (m->residual_jac_d != NULL)
        m->residual_jac_d(t, NV_DATA_S(x), NV_DATA_S(xp), rs->p, rs->d, cj, values);
    else
        m->residual_jac(t, NV_DATA_S(x), NV_DATA_S(xp), rs->p, cj, values);
    return dy_jacobian_store(rs, J, t);
}

/* ---- IDA's calls in the stepper's signatures ------------------------- */

/* IDA's step floor is a few ulps of the time asked for, above dy_ode_step_to's
 * (of where the call starts): a reduced DAE whose states stop determining the
 * others then fails at the first such point instead of stepping through it on
 * steps just above the lower floor (tests/physics/test_dae.py). */
static int ida_evolve(void *mem, sunrealtype t, N_Vector x, sunrealtype *tret, int task)
{
    IDASetMinStep(mem, DY_MIN_STEP_ULPS * DBL_EPSILON * fabs(t));
    return IDASolve(mem, t, tret, x, data_of(mem)->xp, task);
}

static int ida_root_init(void *mem, int count, dy_root_fn g)
{
    data_of(mem)->roots = g;
    return IDARootInit(mem, count, root_callback);
}

/* IDA restarted at t from (x, xp), then IDACalcIC: the algebraic unknowns
 * and the derivatives from the differential states in x, x' the derivatives'
 * first guess; both made consistent in place. */
static int consistent_at(void *mem, double t, N_Vector x, N_Vector xp)
{
    ida_data *data = data_of(mem);
    double ahead = t + data->ic_horizon;
    int flag = IDAReInit(mem, t, x, xp);
    if (flag != IDA_SUCCESS)
        return flag;
    flag = IDACalcIC(mem, IDA_YA_YDP_INIT, ahead);
    if (flag < 0) {
        /* The line search refuses a full Newton step that raises the residual on
         * its way to convergence (a dummy derivative guessed 0 in a quadratic
         * term): once more from the same values, with plain Newton. */
        data->rs->message[0] = '\0';
        if (IDAReInit(mem, t, x, xp) == IDA_SUCCESS &&
            IDASetLineSearchOffIC(mem, SUNTRUE) == IDA_SUCCESS)
            flag = IDACalcIC(mem, IDA_YA_YDP_INIT, ahead);
        IDASetLineSearchOffIC(mem, SUNFALSE);
    }
    if (flag >= 0)
        IDAGetConsistentIC(mem, x, xp);
    return flag;
}

/* After a sample or an event changed x or d at t: IDA restarts there, with
 * the algebraic unknowns made consistent (as a Modelica tool re-initialises
 * after an event). */
static int ida_reset(void *mem, sunrealtype t, N_Vector x)
{
    ida_data *data = data_of(mem);
    data->restarted = t;
    return consistent_at(mem, t, x, data->xp);
}

/* ---- failure report -------------------------------------------------- */

/* Index reduction chose the states once, at the start values; the reason a
 * reduced DAE fails is most often that they stop determining the others. */
static void report_static_states(const dy_model *m)
{
    int i;
    fputs("; index reduction chose the states", dy_messages());
    for (i = 0; i < m->n_differential; ++i)
        fprintf(dy_messages(), "%s %s", i ? "," : "", m->state_names[i]);
    fputs(" at the start values: where they no longer determine the other unknowns, "
          "the model needs dynamic state selection, which dynco does only for one "
          "constraint choosing between two states that no event sets", dy_messages());
}

static void report_cause(const dy_stepper *s, const dy_callbacks *rs)
{
    const char *const *names = rs->m->state_names;
    int worst = dy_worst_local_error(s->mem, &s->c, IDAGetNumSteps, IDAGetErrWeights,
                                     IDAGetEstLocalErrors);
    if (rs->fault_row >= 0 && rs->fault_col < 0)
        fprintf(dy_messages(), "; residual %d was %g at t = %.9g", rs->fault_row,
                rs->fault_value, rs->fault_time);
    else if (rs->fault_row >= 0)
        fprintf(dy_messages(), "; Jacobian entry d residual %d / d %s was %g at t = %.9g",
                rs->fault_row, names[rs->fault_col], rs->fault_value, rs->fault_time);
    if (worst >= 0)
        fprintf(dy_messages(), "; largest local error in '%s'", names[worst]);
    if (rs->m->reduced_index)
        report_static_states(rs->m);
}

static void report(const dy_stepper *s, int flag, double t, const char *what)
{
    const dy_callbacks *rs = data_of(s->mem)->rs;
    dy_report_start(rs, what, t, IDAGetReturnFlagName(flag));
    report_cause(s, rs);
    fputc('\n', dy_messages());
}

/* ---- the events' hooks ----------------------------------------------- */

/* The look-ahead's derivatives at (t, x): x's algebraic unknowns made
 * consistent with its differential states (IDACalcIC on a copy), x' of the
 * differential ones. The events look ahead only where IDA has just
 * restarted (the start, a sample, the rounds of an event): it restarts there
 * again, from its own consistent values. */
static int derivative_hook(void *user, double t, double *x, const double *d, double *xdot)
{
    dy_stepper *s = user;
    ida_data *data = s->data;
    int i, n = data->rs->m->n_states, n_differential = data->rs->m->n_differential;
    int flag;
    N_Vector rates;
    const double *xp;
    (void)d; /* the run's, which the residual reads */
    memcpy(NV_DATA_S(data->x_ahead), x, (size_t)n * sizeof *x);
    N_VScale(1.0, data->xp, data->xp_ahead);
    flag = consistent_at(s->mem, t, data->x_ahead, data->xp_ahead);
    if (flag >= 0)
        memcpy(x, NV_DATA_S(data->x_ahead), (size_t)n * sizeof *x);
    /* without consistent values: IDA's x', the algebraic unknowns held */
    rates = flag >= 0 ? data->xp_ahead : data->xp; /* NV_DATA_S is a macro */
    xp = NV_DATA_S(rates);
    for (i = 0; i < n; ++i)
        xdot[i] = i < n_differential ? xp[i] : 0.0;
    IDAReInit(s->mem, data->restarted, s->c.x, data->xp);
    return flag >= 0 ? 0 : -1;
}

static int reinitialise_hook(void *user, double t, double *x, const double *d)
{
    dy_stepper *s = user;
    int flag = ida_reset(s->mem, t, s->c.x);
    (void)x; (void)d; /* IDA's own vector and the run's d */
    if (flag >= 0)
        return 0;
    report(s, flag, t, "no consistent values after the event");
    return DY_EXIT_SIMULATION;
}

/* ---- the stepper ----------------------------------------------------- */

static void ida_free(dy_stepper *s)
{
    ida_data *data = s->data;
    IDAFree(&s->mem);
    if (data != NULL) {
        N_Vector *vectors[] = {&data->xp, &data->id, &data->x_ahead, &data->xp_ahead};
        size_t i;
        for (i = 0; i < sizeof vectors / sizeof *vectors; ++i)
            if (*vectors[i] != NULL)
                N_VDestroy(*vectors[i]);
        free(data);
    }
    dy_sundials_free(&s->c);
}

static int never_stiff_failure(const dy_stepper *s, int flag)
{
    (void)s; (void)flag;
    return 0; /* IDA is BDF: there is nothing stiffer to move to */
}

static void ida_print_stats(const dy_stepper *s)
{
    dy_stats stats = {"residual", IDAGetNumSteps, IDAGetNumResEvals,
                      IDAGetNumJacEvals, IDAGetNumLinSolvSetups,
                      IDAGetNumNonlinSolvIters, IDAGetNumNonlinSolvConvFails,
                      IDAGetNumErrTestFails, IDAGetLastOrder, IDAGetLastStep,
                      dy_linear_solver_name(&s->c)};
    dy_print_stats(s->mem, &stats);
}

static const dy_stepper_ops ida_ops = {
    "IDA", IDASetMinStep, IDASetStopTime, IDASetMaxNumSteps, ida_evolve, ida_reset,
    ida_root_init, IDASetRootDirection, IDASetNoInactiveRootWarn, IDAGetRootInfo,
    IDAGetReturnFlagName, IDAGetNumSteps, IDAGetLastStep, IDAGetErrWeights,
    IDAGetEstLocalErrors, never_stiff_failure, ida_print_stats, ida_free,
    report_cause, "no consistent values", NULL};

#if IDA_ROOT_RETURN != DY_STEP_ROOT || IDA_TOO_MUCH_WORK != DY_STEP_TOO_MUCH_WORK || \
    IDA_NORMAL != DY_NORMAL
#error "IDA's flags are not the ones dy_ode.h expects"
#endif

/* ---- set-up ---------------------------------------------------------- */

/* x from the start values, x' zero, the id vector: 1 differential, 0 algebraic */
static int create_vectors(dy_stepper *s, ida_data *data, const dy_model *m,
                          const double *x0)
{
    int i;
    if (dy_sundials_create(&s->c, m->n_states, x0) != 0)
        return -1;
    data->xp = N_VClone(s->c.x);
    data->id = N_VClone(s->c.x);
    data->x_ahead = N_VClone(s->c.x);
    data->xp_ahead = N_VClone(s->c.x);
    if (data->xp == NULL || data->id == NULL || data->x_ahead == NULL ||
        data->xp_ahead == NULL)
        return -1;
    N_VConst(0.0, data->xp);
    for (i = 0; i < m->n_states; ++i)
        NV_Ith_S(data->id, i) = i < m->n_differential ? 1.0 : 0.0;
    return 0;
}

static int create_ida(dy_stepper *s, ida_data *data, const dy_model *m,
                      const dy_options *o, dy_callbacks *rs, double t0)
{
    s->mem = IDACreate(s->c.ctx);
    if (s->mem == NULL ||
        DY_KEEP_ERRORS(s->mem, s->c.ctx, rs, IDASetErrHandlerFn) != 0 ||
        IDAInit(s->mem, residual_callback, t0, s->c.x, data->xp) != IDA_SUCCESS ||
        IDASetUserData(s->mem, data) != IDA_SUCCESS ||
        dy_set_tolerances(s->mem, m, &s->c, o, IDASStolerances, IDASVtolerances) !=
            IDA_SUCCESS)
        return -1;
    /* the dummy derivatives of a reduced DAE stay out of the error test */
    if (IDASetId(s->mem, data->id) != IDA_SUCCESS ||
        IDASetSuppressAlg(s->mem, m->reduced_index ? SUNTRUE : SUNFALSE) != IDA_SUCCESS ||
        IDASetMaxNumSteps(s->mem, DY_MAX_STEPS_PER_OUTPUT) != IDA_SUCCESS ||
        (m->max_step > 0.0 && IDASetMaxStep(s->mem, m->max_step) != IDA_SUCCESS) ||
        IDASetStopTime(s->mem, o->stop_time) != IDA_SUCCESS)
        return -1;
    if (dy_sundials_linear(&s->c, m, o->linear_solver, rs) != 0 ||
        IDASetLinearSolver(s->mem, s->c.ls, s->c.J) != IDA_SUCCESS ||
        IDASetJacFn(s->mem, jac_callback) != IDA_SUCCESS)
        return -1;
    return dy_ode_attach_roots(s, m);
}

/* The algebraic unknowns and every derivative from the differential start
 * values; a declared start value the constraints change is a warning. */
static int consistent_start(dy_stepper *s, const dy_model *m, const dy_options *o,
                            double t0, const double *x0)
{
    int i, flag = ida_reset(s->mem, t0, s->c.x);
    if (flag < 0) {
        report(s, flag, t0, "no consistent initial values");
        return DY_EXIT_SIMULATION;
    }
    for (i = 0; i < m->n_states; ++i) {
        double given = x0[i], got = NV_Ith_S(s->c.x, i);
        if (m->declared_start[i] &&
            fabs(got - given) > START_TOLERANCES * (o->rtol * fabs(given) + o->atol))
            fprintf(dy_messages(), "dynco: warning: the start value %g of %s cannot be "
                                   "honoured: the constraints make it %.9g\n",
                    given, m->state_names[i], got);
    }
    return 0;
}

int dy_ida_create(dy_stepper *s, const dy_model *m, const dy_options *o, int method,
                  dy_callbacks *rs, double t0, const double *x0)
{
    ida_data *data;
    memset(s, 0, sizeof *s);
    s->ops = &ida_ops;
    s->method = method;
    s->data = data = calloc(1, sizeof *data);
    if (data == NULL)
        return -1;
    data->rs = rs;
    data->ic_horizon = o->output_interval;
    s->hooks.derivative = derivative_hook;
    s->hooks.reinitialise = reinitialise_hook;
    s->hooks.user = s;
    if (create_vectors(s, data, m, x0) != 0 || create_ida(s, data, m, o, rs, t0) != 0)
        return -1;
    return consistent_start(s, m, o, t0, x0);
}
