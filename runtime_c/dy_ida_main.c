/* dy_ida_main.c - the simulation executable's main for a DAE model: takes the
 * dy_model from dy_main_model(), makes its initial values consistent with
 * IDACalcIC, integrates F(t, x, x') = 0 with IDA (BDF, dense Newton with the
 * model's analytic Jacobian) and writes CSV; the command line, exit statuses
 * and rows are dy_driver.h's. Samples and events (dy_events.h) are handled as
 * the ODE executable handles them; after each, IDACalcIC makes the algebraic
 * unknowns consistent with the new states and discrete values.
 *
 * Builds against SUNDIALS 6.x and 7.x (double precision).
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ida/ida.h>

#include "dy_events.h"
#include "dy_sundials.h"

/* A consistent start value further than this many tolerances from the
 * declared one does not honour it (IDACalcIC itself converges to a few
 * hundredths of a tolerance). */
#define START_TOLERANCES 100.0

typedef dy_callbacks run_state;

typedef struct {
    dy_sundials c; /* c.x: the unknowns */
    void *ida;
    N_Vector xp, id;
} solver;

/* ---- IDA callbacks --------------------------------------------------- */

static int residual_callback(sunrealtype t, N_Vector x, N_Vector xp, N_Vector r,
                             void *user)
{
    run_state *rs = user;
    const dy_model *m = rs->m;
    if (m->residual_d != NULL)
        m->residual_d(t, NV_DATA_S(x), NV_DATA_S(xp), rs->p, rs->d, NV_DATA_S(r));
    else
        m->residual(t, NV_DATA_S(x), NV_DATA_S(xp), rs->p, NV_DATA_S(r));
    return dy_check_finite(rs, NV_DATA_S(r), rs->m->n_states, t);
}

static int root_callback(sunrealtype t, N_Vector x, N_Vector xp, sunrealtype *g,
                         void *user)
{
    run_state *rs = user;
    (void)xp;
    dy_events_roots(rs->m, t, NV_DATA_S(x), rs->p, rs->d, g);
    return 0;
}

static int jac_callback(sunrealtype t, sunrealtype cj, N_Vector x, N_Vector xp,
                        N_Vector r, SUNMatrix J, void *user, N_Vector tmp1,
                        N_Vector tmp2, N_Vector tmp3)
{
    run_state *rs = user;
    const dy_model *m = rs->m;
    double *values = dy_jacobian_values(rs, J);
    (void)r; (void)tmp1; (void)tmp2; (void)tmp3;
    if (m->residual_jac_d != NULL)
        m->residual_jac_d(t, NV_DATA_S(x), NV_DATA_S(xp), rs->p, rs->d, cj, values);
    else
        m->residual_jac(t, NV_DATA_S(x), NV_DATA_S(xp), rs->p, cj, values);
    return dy_jacobian_store(rs, J, t);
}

/* ---- solver set-up --------------------------------------------------- */

static void solver_free(solver *s)
{
    IDAFree(&s->ida);
    if (s->xp)
        N_VDestroy(s->xp);
    if (s->id)
        N_VDestroy(s->id);
    dy_sundials_free(&s->c);
}

/* x from the start values, x' zero, the id vector: 1 differential, 0 algebraic */
static int solver_vectors(solver *s, const dy_model *m, const double *x0)
{
    int i;
    if (dy_sundials_create(&s->c, m->n_states, x0) != 0)
        return -1;
    s->xp = N_VClone(s->c.x);
    s->id = N_VClone(s->c.x);
    if (s->xp == NULL || s->id == NULL)
        return -1;
    N_VConst(0.0, s->xp);
    for (i = 0; i < m->n_states; ++i)
        NV_Ith_S(s->id, i) = i < m->n_differential ? 1.0 : 0.0;
    return 0;
}

/* Root finding on the event indicators, each in its own direction. */
static int attach_roots(solver *s, const dy_model *m)
{
    int *direction = dy_events_directions(m), flag;
    if (direction == NULL)
        return -1;
    flag = IDARootInit(s->ida, m->n_events, root_callback) != IDA_SUCCESS ||
           IDASetRootDirection(s->ida, direction) != IDA_SUCCESS ||
           IDASetNoInactiveRootWarn(s->ida) != IDA_SUCCESS;
    free(direction); /* IDA keeps a copy */
    return flag ? -1 : 0;
}

static int solver_create(solver *s, const dy_model *m, const dy_options *o,
                         run_state *rs, const double *x0)
{
    memset(s, 0, sizeof *s);
    if (solver_vectors(s, m, x0) != 0)
        return -1;
    s->ida = IDACreate(s->c.ctx);
    if (s->ida == NULL ||
        DY_KEEP_ERRORS(s->ida, s->c.ctx, rs, IDASetErrHandlerFn) != 0 ||
        IDAInit(s->ida, residual_callback, 0.0, s->c.x, s->xp) != IDA_SUCCESS ||
        IDASetUserData(s->ida, rs) != IDA_SUCCESS ||
        dy_set_tolerances(s->ida, m, &s->c, o, IDASStolerances, IDASVtolerances) !=
            IDA_SUCCESS)
        return -1;
    /* the dummy derivatives of a reduced DAE stay out of the error test */
    if (IDASetId(s->ida, s->id) != IDA_SUCCESS ||
        IDASetSuppressAlg(s->ida, m->reduced_index ? SUNTRUE : SUNFALSE) != IDA_SUCCESS ||
        IDASetMaxNumSteps(s->ida, DY_MAX_STEPS_PER_OUTPUT) != IDA_SUCCESS ||
        (m->max_step > 0.0 && IDASetMaxStep(s->ida, m->max_step) != IDA_SUCCESS) ||
        IDASetStopTime(s->ida, o->stop_time) != IDA_SUCCESS)
        return -1;
    if (dy_sundials_linear(&s->c, m, o->linear_solver, rs) != 0 ||
        IDASetLinearSolver(s->ida, s->c.ls, s->c.J) != IDA_SUCCESS)
        return -1;
    if (IDASetJacFn(s->ida, jac_callback) != IDA_SUCCESS)
        return -1;
    return m->n_events > 0 ? attach_roots(s, m) : 0;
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

static void report_failure(const solver *s, const run_state *rs, int flag,
                           double t, const char *what)
{
    const char *const *names = rs->m->state_names;
    int worst = dy_worst_local_error(s->ida, &s->c, IDAGetNumSteps,
                                     IDAGetErrWeights, IDAGetEstLocalErrors);
    dy_report_start(rs, what, t, IDAGetReturnFlagName(flag));
    if (rs->fault_row >= 0 && rs->fault_col < 0)
        fprintf(dy_messages(), "; residual %d was %g at t = %.9g", rs->fault_row,
                rs->fault_value, rs->fault_time);
    else if (rs->fault_row >= 0)
        fprintf(dy_messages(), "; Jacobian entry d residual %d / d %s was %g at t = %.9g",
                rs->fault_row, names[rs->fault_col], rs->fault_value,
                rs->fault_time);
    if (worst >= 0)
        fprintf(dy_messages(), "; largest local error in '%s'", names[worst]);
    if (rs->m->reduced_index)
        report_static_states(rs->m);
    fputc('\n', dy_messages());
}

static void print_stats(const solver *s)
{
    dy_stats stats = {"residual", IDAGetNumSteps, IDAGetNumResEvals,
                      IDAGetNumJacEvals, IDAGetNumLinSolvSetups,
                      IDAGetNumNonlinSolvIters, IDAGetNumNonlinSolvConvFails,
                      IDAGetNumErrTestFails, IDAGetLastOrder, IDAGetLastStep,
                      dy_linear_solver_name(&s->c)};
    dy_print_stats(s->ida, &stats);
}

/* ---- simulation ------------------------------------------------------ */

/* A run: the solver, its callbacks' data, the rows and the events. */
typedef struct {
    const dy_model *m;
    const dy_options *o;
    solver s;
    run_state rs;
    dy_run run;
    dy_events ev;
} ida_run;

/* IDACalcIC at t: the algebraic unknowns and the derivatives from the
 * differential states in x (IDA's y'), xp the derivatives' first guess. */
static int calc_ic(ida_run *r, double t)
{
    solver *s = &r->s;
    double ahead = t + r->o->output_interval;
    int flag = IDACalcIC(s->ida, IDA_YA_YDP_INIT, ahead);
    if (flag < 0) {
        /* The line search refuses a full Newton step that raises the residual on
         * its way to convergence (a dummy derivative guessed 0 in a quadratic
         * term): once more from the same values, with plain Newton. */
        r->rs.message[0] = '\0';
        if (IDAReInit(s->ida, t, s->c.x, s->xp) == IDA_SUCCESS &&
            IDASetLineSearchOffIC(s->ida, SUNTRUE) == IDA_SUCCESS)
            flag = IDACalcIC(s->ida, IDA_YA_YDP_INIT, ahead);
        IDASetLineSearchOffIC(s->ida, SUNFALSE);
    }
    if (flag >= 0)
        IDAGetConsistentIC(s->ida, s->c.x, s->xp);
    return flag;
}

/* The algebraic unknowns and every derivative from the differential start
 * values; a declared start value the constraints change is a warning. */
static int consistent_start(ida_run *r)
{
    const dy_model *m = r->m;
    const double *x0 = r->run.x0;
    int i, flag = calc_ic(r, 0.0);
    if (flag < 0) {
        report_failure(&r->s, &r->rs, flag, 0.0, "no consistent initial values");
        return DY_EXIT_SIMULATION;
    }
    for (i = 0; i < m->n_states; ++i) {
        double given = x0[i], got = NV_Ith_S(r->s.c.x, i);
        if (m->declared_start[i] &&
            fabs(got - given) > START_TOLERANCES * (r->o->rtol * fabs(given) + r->o->atol))
            fprintf(dy_messages(), "dynco: warning: the start value %g of %s cannot be "
                            "honoured: the constraints make it %.9g\n",
                    given, m->state_names[i], got);
    }
    return 0;
}

/* After a sample or an event changed x or d at t: IDA restarts there, with
 * the algebraic unknowns made consistent (as a Modelica tool re-initialises
 * after an event). Returns 0, or DY_EXIT_SIMULATION with a message. */
static int reinitialise_at(ida_run *r, double t, const char *what)
{
    int flag = IDAReInit(r->s.ida, t, r->s.c.x, r->s.xp);
    if (flag == IDA_SUCCESS)
        flag = calc_ic(r, t);
    if (flag >= 0)
        return 0;
    report_failure(&r->s, &r->rs, flag, t, what);
    return DY_EXIT_SIMULATION;
}

static int reinitialise_hook(void *user, double t, double *x, const double *d)
{
    (void)x; (void)d; /* IDA's own vector and the run's d */
    return reinitialise_at(user, t, "no consistent values after the event");
}

/* The derivatives for the sliding look-ahead: IDA's x', the algebraic
 * unknowns held. */
static int derivative_hook(void *user, double t, const double *x, const double *d,
                           double *xdot)
{
    const ida_run *r = user;
    int i;
    (void)t; (void)x; (void)d;
    for (i = 0; i < r->m->n_states; ++i)
        xdot[i] = i < r->m->n_differential ? NV_Ith_S(r->s.xp, i) : 0.0;
    return 0;
}

/* Relative distance below which an advance counts as already there. */
#define ADVANCE_ROUNDING (4.0 * DBL_EPSILON)

/* IDA from *tcur to t, never beyond stop; IDA_ROOT_RETURN where an event's
 * root lies on the way (*tcur there), a failure flag, or 0 at t. */
static int advance(ida_run *r, double *tcur, double t, double stop)
{
    solver *s = &r->s;
    sunrealtype tret = *tcur;
    int flag;
    if (!(t - *tcur > ADVANCE_ROUNDING * fabs(t))) {
        *tcur = t;
        return 0;
    }
    r->rs.fault_row = -1;
    IDASetMinStep(s->ida, DY_MIN_STEP_ULPS * DBL_EPSILON * fabs(t));
    IDASetStopTime(s->ida, stop);
    flag = IDASolve(s->ida, t, &tret, s->c.x, s->xp, IDA_NORMAL);
    *tcur = flag == IDA_ROOT_RETURN || flag < 0 ? tret : t;
    return flag == IDA_ROOT_RETURN || flag < 0 ? flag : 0;
}

/* To t (IDA not beyond stop) through the events on the way; 0 (ev.stopped: a
 * stop event ended the run), or DY_EXIT_SIMULATION, reported. */
static int advance_through_events(ida_run *r, double *tcur, double t, double stop)
{
    dy_events *ev = &r->ev;
    while (!ev->stopped) {
        double te = dy_events_next_time(ev, *tcur);
        double target = te < t ? te : t;
        int flag = advance(r, tcur, target, te < stop ? te : stop);
        if (flag < 0) {
            dy_csv_flush(&r->run.csv);
            report_failure(&r->s, &r->rs, flag, *tcur, "solver failed");
            return DY_EXIT_SIMULATION;
        }
        if (flag != IDA_ROOT_RETURN && target < te)
            return 0; /* reached t, no event on the way */
        if (flag == IDA_ROOT_RETURN)
            IDAGetRootInfo(r->s.ida, ev->roots);
        dy_events_mark(ev, flag == IDA_ROOT_RETURN ? ev->roots : NULL, *tcur);
        if (dy_events_handle(ev, *tcur, NV_DATA_S(r->s.c.x), r->rs.p, r->run.d) != 0)
            return DY_EXIT_SIMULATION;
        if (*tcur >= t)
            return 0;
    }
    return 0;
}

/* The discrete update at the sample ts, the switches settled, IDA restarted. */
static int sample_at(ida_run *r, double ts, long tick)
{
    double *x = NV_DATA_S(r->s.c.x);
    r->m->discrete_update(ts, x, r->rs.p, r->run.d, tick);
    if (dy_events_settle(&r->ev, ts, x, r->rs.p, r->run.d) != 0)
        return DY_EXIT_SIMULATION;
    return reinitialise_at(r, ts, "no consistent values after the sample");
}

/* Rows 1..n, the samples and events between them as in the ODE executable
 * (dy_ode.c): a row at a sample shows the values after its update. */
static int integrate(ida_run *r)
{
    const dy_model *m = r->m;
    const dy_options *o = r->o;
    long i, n = r->run.n_intervals, tick = 1;
    double tcur = 0.0, tol = 1e-9 * m->base_period;
    double sample = m->base_period > 0.0 ? m->base_period : INFINITY;
    int status = 0;
    for (i = 1; i <= n && status == 0 && !r->ev.stopped; ++i) {
        double tout = dy_output_time(o, i, n);
        while (status == 0 && !r->ev.stopped && sample <= tout + tol) {
            double ts = fabs(sample - tout) <= tol ? tout : sample;
            status = advance_through_events(r, &tcur, ts, ts);
            if (status == 0 && !r->ev.stopped)
                status = sample_at(r, ts, tick);
            sample = (double)++tick * m->base_period;
        }
        if (status == 0 && !r->ev.stopped) {
            double stop = sample < o->stop_time ? sample : o->stop_time;
            status = advance_through_events(r, &tcur, tout, stop > tout ? stop : tout);
        }
        if (status == 0 && !r->ev.stopped && r->ev.last_time != tout)
            status = dy_run_row(&r->run, m, o, tout, NV_DATA_S(r->s.c.x), r->rs.p);
    }
    if (status != 0)
        dy_csv_flush(&r->run.csv);
    return status;
}

/* Consistent start values, the events' set-up (the switches settled, IDA
 * restarted if they moved) and the row at t = 0. */
static int start_run(ida_run *r)
{
    dy_event_hooks hooks = {derivative_hook, reinitialise_hook, NULL};
    int status = consistent_start(r);
    hooks.user = r;
    if (status != 0)
        return status;
    status = dy_events_create(&r->ev, r->m, r->o, &r->run, NV_DATA_S(r->s.c.x), r->rs.p,
                              r->run.d, &hooks);
    if (status < 0) {
        fputs("dynco: out of memory\n", dy_messages());
        return DY_EXIT_IO;
    }
    return status != 0 ? status : dy_run_row(&r->run, r->m, r->o, 0.0, NV_DATA_S(r->s.c.x),
                                             r->rs.p);
}

int dy_driver_simulate(const dy_model *m, const dy_options *o, double *p, FILE *out)
{
    ida_run r;
    int status;
    if (o->method == DY_METHOD_ADAMS || o->method == DY_METHOD_ERK) {
        fprintf(dy_messages(), "dynco: %s: IDA integrates by BDF only; use --bdf\n",
                o->method == DY_METHOD_ADAMS ? "--adams" : "--erk");
        return DY_EXIT_USAGE;
    }
    if (dy_linear_refused(m, o->linear_solver))
        return DY_EXIT_USAGE;
    memset(&r, 0, sizeof r);
    r.m = m;
    r.o = o;
    status = dy_run_open(&r.run, m, o, p, out);
    dy_callbacks_init(&r.rs, m, p, r.run.d);
    if (status == 0 && solver_create(&r.s, m, o, &r.rs, r.run.x0) != 0) {
        fprintf(dy_messages(), "dynco: setting up IDA failed%s%s\n",
                r.rs.message[0] ? ": " : "", r.rs.message);
        status = DY_EXIT_IO;
    }
    if (status == 0)
        status = start_run(&r);
    if (status == 0) {
        status = integrate(&r);
        if (o->stats)
            print_stats(&r.s);
        if (o->stats && m->n_events > 0)
            fprintf(dy_messages(), "dynco: events at %ld instants\n", r.ev.instants);
    }
    dy_events_free(&r.ev);
    if (r.s.c.ctx)
        solver_free(&r.s);
    return dy_run_close(&r.run, o, status);
}

/* the shared library (dy_library.c) has no main */
#ifndef DY_LIBRARY
int main(int argc, char **argv)
{
    return dy_driver_main(argc, argv, "IDA", dy_driver_simulate);
}
#endif
