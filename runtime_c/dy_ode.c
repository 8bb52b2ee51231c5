/* dy_ode.c - the simulation executable's run (dy_ode.h): rows on the output
 * grid, samples and events between them, on whichever dy_stepper the method
 * names (an ODE's CVODE or ARKODE, a DAE's IDA); `auto` picks the method by a
 * stiffness estimate at the start and moves from the explicit method to BDF
 * when its steps turn out to be stability-limited.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dy_delays.h"
#include "dy_events.h"
#include "dy_ode.h"

typedef dy_callbacks run_state;

/* ---- the run --------------------------------------------------------- */

/* What the loop below works on: the integrator (s NULL without states; auto
 * may replace it during the run) and x, the states it integrates. */
typedef struct {
    const dy_model *m;
    const dy_options *o;
    dy_stepper_create create;
    run_state rs;
    dy_stepper stepper, *s;
    double *x;
    double *work; /* [4 n_states] for spectral_radius */
    double *jacobian; /* its nonzeros, where the model has an analytic one */
    long last_count;  /* auto: the integrator's rhs counter at the last look */
    long since_check; /* rhs calls since the last stiffness check */
    long check_ratio; /* the next check after this many checks' work */
    double stability_limit; /* of auto's non-stiff method: |h lambda| */
    long earlier_steps; /* before the last restart, which zeroes the counters */
    long restarts;
} ode_run;

/* ---- failure report -------------------------------------------------- */

/* An ODE's causes: the non-finite derivative or Jacobian entry, the largest
 * local error, the hint for a stiff model. */
static void report_fault(const run_state *rs)
{
    const char *const *names = rs->m->state_names;
    if (rs->fault_row < 0)
        return;
    if (rs->fault_col < 0)
        fprintf(dy_messages(), "; derivative of state '%s' was %g at t = %.9g",
                names[rs->fault_row], rs->fault_value, rs->fault_time);
    else
        fprintf(dy_messages(),
                "; Jacobian entry d der(%s)/d %s was %g at t = %.9g",
                names[rs->fault_row], names[rs->fault_col], rs->fault_value,
                rs->fault_time);
}

static void report_ode_cause(const ode_run *r, int flag)
{
    const dy_stepper *s = r->s;
    int worst = dy_worst_local_error(s->mem, &s->c, s->ops->steps, s->ops->weights,
                                     s->ops->local_errors);
    report_fault(&r->rs);
    if (worst >= 0)
        fprintf(dy_messages(), "; largest local error in state '%s'",
                r->m->state_names[worst]);
    if (s->ops->stiff_failure(s, flag))
        fputs("; if the model is stiff, try --bdf", dy_messages());
}

static void report_failure(const ode_run *r, int flag, double t, const char *what)
{
    const dy_stepper *s = r->s;
    if (dy_loop_failed(r->m))
        dy_report_loop_failure(r->m);
    dy_report_start(&r->rs, what, t, s->ops->flag_name(flag));
    if (s->ops->report_cause != NULL)
        s->ops->report_cause(s, &r->rs);
    else
        report_ode_cause(r, flag);
    fputc('\n', dy_messages());
}

/* ---- the choice of method (auto) ------------------------------------- */

/* Power iterations of the spectral radius estimate; the radius is the mean
 * growth over the second half, after the start vector's other parts died out. */
#define POWER_ITERATIONS 40
/* auto picks BDF at the start where an explicit method held to its stability
 * limit (|h lambda| about 1 to 5) over the whole run would need more steps
 * than this: spectral radius times stop time */
#define AUTO_STIFF_AT_START 1e5
/* auto picks ERK at this rtol and below among the non-stiff, by the order of its
 * table (benchmarks/README.md): an order-8 method takes fewer steps than
 * Adams there and reaches more digits; an order-5 one takes about as many
 * steps as Adams at four to five times the rhs calls, and pays for that only
 * in the digit it gains at the tightest tolerances. Above it Adams. */
#define AUTO_ERK_RTOL_ORDER_8 1e-8
#define AUTO_ERK_RTOL 1e-11
/* Adams' stability limit on the negative real axis as the fixed-point
 * iteration meets it (|h lambda| about 1, measured on ROBER) */
#define ADAMS_STABILITY_LIMIT 1.0
/* The order taken for Adams' accurate step at the start (it varies its
 * order up to 12; on these problems it runs at 4 to 6 most of the time) */
#define ADAMS_ORDER 5
/* auto checks the non-stiff method's stiffness when it has spent this many
 * times a check's rhs calls since the last check, and doubles that work
 * after each check that keeps the method, up to AUTO_CHECK_MAX_RATIO: a
 * check costs at most a fifth of the work before it, and later a fortieth,
 * and a method stiff from the start is caught after a few dozen steps. */
#define AUTO_CHECK_RATIO 5
#define AUTO_CHECK_MAX_RATIO 40
/* the integrator returns every this many steps so that auto can look at
 * the work it did (within one call, between two rows, samples or events) */
#define AUTO_POLL_STEPS 25
/* ... and moves to BDF when |h| times the spectral radius is above this, by
 * method (dy_method). Measured (benchmarks/README.md): accurate steps on the
 * non-stiff Test Set problems at rtol 1e-7..1e-12 stay at 0.02-0.09 for both
 * methods; stability-limited ones on ROBER sit at 3.2 (ERK, Dormand-Prince
 * 5(4)), 5.9 (Verner 8(7)), 0.4 (Fehlberg 7(8), --erk-order 8 before SUNDIALS
 * 6.7, whose error estimate rejects steps long before the method turns
 * unstable) and 1 (Adams, whose fixed-point iteration stops converging). */
static const double auto_stability_limited[] = {INFINITY, 0.5, 0.3};

static int rhs_at(ode_run *r, double t, const double *x, double *f)
{
    const dy_model *m = r->m;
    int i;
    dy_clear_loops(m);
    dy_call_model(m->rhs_d, m->rhs, t, x, r->rs.p, r->rs.d, f);
    if (dy_loop_failed(m))
        return -1;
    for (i = 0; i < m->n_states; ++i)
        if (!isfinite(f[i]))
            return -1;
    return 0;
}

static double norm2(const double *v, int n)
{
    double sum = 0.0;
    int i;
    for (i = 0; i < n; ++i)
        sum += v[i] * v[i];
    return sqrt(sum);
}

/* The magnitude at which state i's tolerance turns from absolute to relative,
 * or its own if larger: the scale of the difference quotients. */
static double state_scale(const ode_run *r, int i, double xi)
{
    const double *nominal = r->m->state_nominal;
    double atol = r->o->atol * (nominal && fabs(nominal[i]) > 0.0 ? fabs(nominal[i]) : 1.0);
    return fabs(xi) + atol / r->o->rtol;
}

/* The start vector of the power iterations: no special direction. */
static double start_vector(double *v, int n)
{
    int i;
    for (i = 0; i < n; ++i)
        v[i] = 1.0 + 0.5 * cos(2.399963 * i);
    return norm2(v, n);
}

/* The radius from the growth of the iterates' sizes, over the second half
 * of the iterations; 0 where the map sends v to 0. */
static double mean_growth(double log_growth)
{
    return exp(log_growth / (POWER_ITERATIONS - POWER_ITERATIONS / 2));
}

/* As spectral_radius, by difference quotients in the states scaled by
 * state_scale (a similarity transform: the eigenvalues are those of df/dx). */
static double difference_radius(ode_run *r, double t, const double *x)
{
    int i, k, n = r->m->n_states;
    double *f0 = r->work, *v = f0 + n, *xv = v + n, *w = xv + n;
    double root_eps = sqrt(DBL_EPSILON), log_growth = 0.0, size = start_vector(v, n);
    for (k = 0; k < POWER_ITERATIONS; ++k) {
        for (i = 0; i < n; ++i)
            xv[i] = x[i] + root_eps * state_scale(r, i, x[i]) * v[i] / size;
        if (rhs_at(r, t, xv, w) != 0)
            return NAN;
        for (i = 0; i < n; ++i)
            v[i] = (w[i] - f0[i]) / (root_eps * state_scale(r, i, x[i]));
        size = norm2(v, n);
        if (!(size > 0.0))
            return 0.0; /* f does not depend on x */
        if (k >= POWER_ITERATIONS / 2)
            log_growth += log(size);
    }
    return mean_growth(log_growth);
}

/* As spectral_radius, on the model's analytic Jacobian (its structural
 * nonzeros, by column): one evaluation and sparse products, where the
 * difference quotients cost a right-hand side each. */
static double jacobian_radius(ode_run *r, double t, const double *x)
{
    const dy_model *m = r->m;
    int i, j, k, n = m->n_states, nonzeros = m->jac_column_start[n];
    double *v = r->work + m->n_states, *w = v + n, *J = r->jacobian;
    double log_growth = 0.0, size = start_vector(v, n);
    dy_clear_loops(m);
    dy_call_model(m->jac_d, m->jac, t, x, r->rs.p, r->rs.d, J);
    if (dy_loop_failed(m))
        return NAN;
    for (k = 0; k < nonzeros; ++k)
        if (!isfinite(J[k]))
            return NAN;
    for (k = 0; k < POWER_ITERATIONS; ++k) {
        memset(w, 0, (size_t)n * sizeof *w);
        for (j = 0; j < n; ++j)
            for (i = m->jac_column_start[j]; i < m->jac_column_start[j + 1]; ++i)
                w[m->jac_row[i]] += J[i] * v[j] / size;
        memcpy(v, w, (size_t)n * sizeof *v);
        size = norm2(v, n);
        if (!(size > 0.0))
            return 0.0;
        if (k >= POWER_ITERATIONS / 2)
            log_growth += log(size);
    }
    return mean_growth(log_growth);
}

/* The largest |lambda| of df/dx at (t, x) by power iteration, on the
 * analytic Jacobian where the model has one, else on difference quotients;
 * NAN where f or J cannot be evaluated. Leaves f(t, x) in r->work. */
static double spectral_radius(ode_run *r, double t, const double *x)
{
    if (rhs_at(r, t, x, r->work) != 0)
        return NAN;
    return r->jacobian ? jacobian_radius(r, t, x) : difference_radius(r, t, x);
}

/* The rate at which the states change at the start, relative to their scale
 * (the largest |f_i| / state_scale_i, f = r->work as spectral_radius left it);
 * at least once over the run. */
static double start_rate(const ode_run *r)
{
    double rate = 1.0 / r->o->stop_time;
    int i;
    for (i = 0; i < r->m->n_states; ++i) {
        double ri = fabs(r->work[i]) / state_scale(r, i, r->x[i]);
        if (ri > rate)
            rate = ri;
    }
    return rate;
}

/* The step an explicit method of this order takes for accuracy alone on a
 * solution changing at rate: local error (h rate)^(order + 1) at rtol. */
static double accurate_step(const ode_run *r, int order, double rate)
{
    return pow(r->o->rtol, 1.0 / (order + 1)) / rate;
}

/* auto's non-stiff method for the tolerance (ERK at tight ones, Adams at
 * loose ones), with its order and stability limit. */
static int non_stiff_method(const ode_run *r, int *order, double *limit)
{
    double erk_limit;
    int erk_order = dy_arkode_order(r->o, &erk_limit);
    if (r->o->rtol <= (erk_order >= 8 ? AUTO_ERK_RTOL_ORDER_8 : AUTO_ERK_RTOL)) {
        *order = erk_order;
        *limit = erk_limit;
        return DY_METHOD_ERK;
    }
    *order = ADAMS_ORDER;
    *limit = ADAMS_STABILITY_LIMIT;
    return DY_METHOD_ADAMS;
}

/* auto's method at the start: BDF where the non-stiff method's accurate step
 * h (from the tolerance and the rate at which the states change) times the
 * spectral radius is beyond its stability limit, so that its steps would be
 * held by stability at more of them than accuracy needs, or where the run
 * is long against the fastest mode; else the non-stiff method. */
static int method_at_start(ode_run *r, double *rho, double *h)
{
    int order, method = non_stiff_method(r, &order, &r->stability_limit);
    *rho = spectral_radius(r, 0.0, r->x);
    *h = NAN;
    if (!(*rho * r->o->stop_time <= AUTO_STIFF_AT_START)) /* NAN: BDF */
        return DY_METHOD_BDF;
    *h = accurate_step(r, order, start_rate(r));
    return *rho * *h > r->stability_limit ? DY_METHOD_BDF : method;
}

static const char *const method_names[] = {"CVODE BDF", "CVODE Adams", "ARKODE ERK"};

static int create_stepper(ode_run *r, int method, double t)
{
    double rho = 0.0, h = 0.0;
    int status;
    if (method == DY_METHOD_AUTO) {
        method = method_at_start(r, &rho, &h);
        if (r->o->stats)
            fprintf(dy_messages(), "dynco: auto: %s (spectral radius %g at t = 0, stop time "
                                   "%g, accurate step %g: |h lambda| %g of %g)\n",
                    method_names[method], rho, r->o->stop_time, h, rho * h,
                    r->stability_limit);
    }
    status = r->create(&r->stepper, r->m, r->o, method, &r->rs, t, r->x);
    if (status == 0 && r->o->method == DY_METHOD_AUTO && method != DY_METHOD_BDF)
        r->stepper.check_steps = AUTO_POLL_STEPS;
    r->stepper.recording = r->m->n_delays > 0 ? &r->rs : NULL;
    r->s = &r->stepper;
    r->x = NV_DATA_S(r->stepper.c.x);
    r->last_count = r->since_check = 0;
    r->check_ratio = AUTO_CHECK_RATIO;
    return status;
}

/* Whether the non-stiff method's last step at (t, x) was held by stability. */
static int stability_limited(ode_run *r, double t, double *rho, double *h)
{
    sunrealtype last = 0.0;
    r->s->ops->last_step(r->s->mem, &last);
    *h = fabs(last);
    *rho = spectral_radius(r, t, r->x);
    return *rho * *h > auto_stability_limited[r->s->method];
}

/* auto: BDF from the current state at t, where the non-stiff method's steps
 * are held by stability (flag >= 0: rho h above its limit) or where it failed
 * as stiffness makes it fail (flag < 0); with --stats its counters first.
 * Returns 0 or -1. */
static int switch_to_bdf(ode_run *r, double t, int flag, double rho, double h)
{
    dy_stepper old = r->stepper;
    if (r->o->stats) {
        old.ops->print_stats(&old);
        if (flag >= 0)
            fprintf(dy_messages(), "dynco: auto: %s is stability-limited at t = %.9g "
                            "(step %g, spectral radius %g): CVODE BDF from here\n",
                    method_names[old.method], t, h, rho);
        else
            fprintf(dy_messages(), "dynco: auto: %s failed at t = %.9g (%s): CVODE BDF from "
                            "here\n", method_names[old.method], t, r->rs.message);
    }
    r->rs.message[0] = '\0';
    r->rs.fault_row = -1;
    if (create_stepper(r, DY_METHOD_BDF, t) != 0) {
        fprintf(dy_messages(), "dynco: setting up CVODE at t = %.9g failed%s%s\n", t,
                r->rs.message[0] ? ": " : "", r->rs.message);
        r->stepper.ops->free(&r->stepper);
        r->stepper = old;
        r->x = NV_DATA_S(old.c.x);
        return -1;
    }
    old.ops->free(&old);
    return 0;
}

/* Whether the non-stiff method spent check_ratio times a stiffness check's
 * cost since the last check (its steps where it does not count its rhs
 * calls); marks a check and doubles the ratio for the next. */
static int due_for_check(ode_run *r)
{
    const dy_stepper_ops *ops = r->s->ops;
    /* in rhs calls: the Jacobian counted as the difference quotients it saves */
    long count = 0, check_cost = 1 + (r->jacobian && r->m->n_states < POWER_ITERATIONS
                                          ? r->m->n_states : POWER_ITERATIONS);
    (ops->rhs_evals ? ops->rhs_evals : ops->steps)(r->s->mem, &count);
    r->since_check += count - r->last_count;
    r->last_count = count;
    if (r->since_check < r->check_ratio * check_cost)
        return 0;
    r->since_check = 0;
    if (r->check_ratio < AUTO_CHECK_MAX_RATIO)
        r->check_ratio *= 2;
    return 1;
}

/* Relative distance below which an advance counts as already there. */
#define ADVANCE_ROUNDING (4.0 * DBL_EPSILON)

/* Advances the continuous states (if any) from *tcur to t, which must not
 * lie beyond the next sample; the integrator stops exactly at stop and never
 * steps over it. Returns DY_STEP_REACHED (also without states), DY_STEP_ROOT,
 * or the integrator's failure flag. */
static int advance(ode_run *r, double *tcur, double t, double stop)
{
    double tret = *tcur;
    long taken = 0;
    int flag;
    /* within rounding of t (a timed event on a grid point i * interval): reached,
     * an integrator refuses so short a step */
    if (r->s == NULL || !(t - *tcur > ADVANCE_ROUNDING * fabs(t))) {
        *tcur = t;
        return DY_STEP_REACHED;
    }
    r->rs.fault_row = -1;
    for (;;) {
        double rho = NAN, h = NAN;
        flag = dy_ode_step_to(r->s, t, stop, &tret);
        if (r->s->check_steps == 0 || flag == DY_STEP_ROOT ||
            (flag < 0 && !r->s->ops->stiff_failure(r->s, flag)))
            break;
        /* auto's non-stiff method: on its way (a check when it did enough work
         * since the last), or failed in a way stiffness explains */
        *tcur = tret;
        if (flag == DY_STEP_CHECK && (taken += r->s->check_steps) >= DY_MAX_STEPS_PER_OUTPUT)
            return DY_STEP_TOO_MUCH_WORK;
        if (flag >= 0 && (!due_for_check(r) || !stability_limited(r, tret, &rho, &h))) {
            if (flag == DY_STEP_CHECK)
                continue;
            break;
        }
        if (switch_to_bdf(r, tret, flag, rho, h) != 0)
            return flag == DY_STEP_CHECK ? DY_STEP_TOO_MUCH_WORK : flag;
        if (flag == DY_STEP_REACHED)
            break;
    }
    *tcur = flag < 0 || flag == DY_STEP_ROOT ? tret : t;
    return flag;
}

/* The integrator restarts from the current state after a sample or an event
 * changed the model (a DAE's with its unknowns made consistent). Returns 0, or
 * DY_EXIT_SIMULATION with a message. */
static int restart(ode_run *r, double t, const char *what)
{
    char failure[DY_MESSAGE_SIZE];
    long count = 0;
    int flag;
    if (r->s == NULL)
        return 0;
    r->last_count = 0; /* the integrator's counters start again */
    if (r->s->ops->steps(r->s->mem, &count) == 0) {
        r->earlier_steps += count;
        ++r->restarts;
    }
    if (r->m->n_delays > 0 && r->m->delay_record(t, r->x, r->rs.p, r->rs.d) != 0) {
        fputs("dynco: out of memory\n", dy_messages());
        return DY_EXIT_IO;
    }
    flag = r->s->ops->reset(r->s->mem, t, r->s->c.x);
    if (flag >= 0)
        return 0;
    snprintf(failure, sizeof failure, "%s after the %s", r->s->ops->reset_failure, what);
    report_failure(r, flag, t, failure);
    return DY_EXIT_SIMULATION;
}

/* Whether the events' reinitialise hook restarted the integrator already. */
static int restarted_by_events(const ode_run *r)
{
    return r->s != NULL && r->s->hooks.reinitialise != NULL;
}

/* A sample this close to an output time is taken to be at it, so that
 * k * base_period and i * output_interval meant to coincide do. */
#define SAMPLE_COINCIDENCE 1e-9

/* Marks the events that fire at t: those whose root the integrator found
 * (flag DY_STEP_ROOT), or the timed ones due at t. */
static void mark_fired(dy_events *ev, ode_run *r, int flag, double t)
{
    if (flag == DY_STEP_ROOT)
        r->s->ops->root_info(r->s->mem, ev->roots);
    dy_events_mark(ev, flag == DY_STEP_ROOT ? ev->roots : NULL, t);
}

/* Advances to t (the integrator not beyond stop) through the events on the
 * way, each located and handled. Returns 0 (ev->stopped: a stop event ended
 * the run), or DY_EXIT_SIMULATION: *flag < 0 when the integrator failed, else
 * reported here. */
static int advance_through_events(ode_run *r, dy_events *ev, double *tcur,
                                  double t, double stop, double *d, int *flag)
{
    while (!ev->stopped) {
        double te = dy_events_next_time(ev, *tcur);
        double target = te < t ? te : t;
        int status;
        *flag = advance(r, tcur, target, te < stop ? te : stop);
        if (*flag < 0)
            return DY_EXIT_SIMULATION;
        if (*flag != DY_STEP_ROOT && target < te)
            return 0; /* reached t, no event on the way */
        mark_fired(ev, r, *flag, *tcur);
        status = dy_events_handle(ev, *tcur, r->x, r->rs.p, d);
        if (status == 0 && !restarted_by_events(r))
            status = restart(r, *tcur, "event");
        if (status != 0)
            return status;
        if (*tcur >= t)
            return 0;
    }
    return 0;
}

/* The integrator of the method asked for (without states none); 0, or an
 * exit status with a message. */
static int ode_run_open(ode_run *r, const dy_model *m, const dy_options *o, double *p,
                        dy_run *run, dy_stepper_create create)
{
    int status;
    memset(r, 0, sizeof *r);
    r->m = m;
    r->o = o;
    r->create = create;
    r->x = run->x0;
    dy_callbacks_init(&r->rs, m, p, run->d);
    status = dy_delays_start(m, 0.0, r->x, p, run->d);
    if (status != 0 || m->n_states == 0)
        return status;
    r->work = malloc(4 * (size_t)m->n_states * sizeof *r->work);
    if (o->method == DY_METHOD_AUTO && (m->jac || m->jac_d))
        r->jacobian = malloc(((size_t)m->jac_column_start[m->n_states] + 1) *
                             sizeof *r->jacobian);
    if (r->work == NULL || (o->method == DY_METHOD_AUTO && (m->jac || m->jac_d) &&
                            r->jacobian == NULL)) {
        fputs("dynco: out of memory\n", dy_messages());
        return DY_EXIT_IO;
    }
    status = create_stepper(r, o->method, 0.0);
    if (status < 0) {
        fprintf(dy_messages(), "dynco: setting up %s failed%s%s\n", r->stepper.ops->name,
                r->rs.message[0] ? ": " : "", r->rs.message);
        return DY_EXIT_IO;
    }
    return status; /* > 0: reported (a DAE without consistent initial values) */
}

static void ode_run_close(ode_run *r)
{
    long count = 0;
    if (r->s != NULL && r->o->stats) {
        r->s->ops->print_stats(r->s);
        if (r->restarts > 0 && r->s->ops->steps(r->s->mem, &count) == 0)
            fprintf(dy_messages(), "dynco: steps in all %ld (the counters above are since "
                                   "the last of %ld restarts at samples and events)\n",
                    r->earlier_steps + count, r->restarts);
    }
    if (r->stepper.ops != NULL)
        r->stepper.ops->free(&r->stepper);
    dy_delays_free(r->m);
    free(r->work);
    free(r->jacobian);
}

/* Writes rows 0..n. Returns an exit status.
 * Discrete states are sampled at k * base_period: the integrator reaches each
 * sample instant exactly, the discrete update runs there, and the integrator
 * restarts from the same continuous state, so a row at a sample instant shows
 * the values after the update. A model without discrete states has its next
 * sample at infinity; one without continuous states has no integrator. */
static int integrate(const dy_model *m, const dy_options *o, double *p,
                     dy_run *run, dy_stepper_create create)
{
    long n = run->n_intervals;
    double *d = run->d;
    ode_run r;
    dy_events ev;
    double tcur = 0.0;
    double tol = SAMPLE_COINCIDENCE * m->base_period;
    double sample = m->base_period > 0.0 ? m->base_period : INFINITY;
    long i, tick = 1;
    int status, flag = DY_STEP_REACHED;

    status = ode_run_open(&r, m, o, p, run, create);
    if (status != 0) {
        ode_run_close(&r);
        return status;
    }
    status = dy_events_create(&ev, m, o, run, r.x, p, d, r.s ? &r.s->hooks : NULL);
    if (status != 0) { /* out of memory (ev freed), or reported */
        if (status < 0)
            fputs("dynco: out of memory\n", dy_messages());
        else
            dy_events_free(&ev);
        ode_run_close(&r);
        return status < 0 ? DY_EXIT_IO : status;
    }
    status = dy_run_row(run, m, o, 0.0, r.x, p); /* the switches settled */
    for (i = 1; i <= n && status == 0 && !ev.stopped; ++i) {
        double tout = dy_output_time(o, i, n);
        while (status == 0 && !ev.stopped && sample <= tout + tol) {
            double ts = fabs(sample - tout) <= tol ? tout : sample;
            status = advance_through_events(&r, &ev, &tcur, ts, ts, d, &flag);
            if (status != 0 || ev.stopped)
                break;
            m->discrete_update(ts, r.x, p, d, tick);
            status = dy_events_settle(&ev, ts, r.x, p, d);
            if (status == 0)
                status = restart(&r, ts, "sample");
            sample = (double)++tick * m->base_period;
        }
        if (status == 0 && !ev.stopped) {
            double stop = sample < o->stop_time ? sample : o->stop_time;
            status = advance_through_events(&r, &ev, &tcur, tout,
                                            stop > tout ? stop : tout, d, &flag);
        }
        if (status != 0) {
            dy_csv_flush(&run->csv);
            if (flag < 0)
                report_failure(&r, flag, tcur, "solver failed");
            break;
        }
        if (!ev.stopped && ev.last_time != tout) /* an event wrote this row */
            status = dy_run_row(run, m, o, tout, r.x, p);
    }
    dy_events_free(&ev);
    if (o->stats && m->n_events > 0)
        fprintf(dy_messages(), "dynco: events at %ld instants\n", ev.instants);
    ode_run_close(&r);
    return status;
}

int dy_ode_simulate(const dy_model *m, const dy_options *o, double *p, FILE *out,
                    dy_stepper_create create)
{
    dy_run run;
    int status = dy_run_open(&run, m, o, p, out);
    if (status == 0)
        status = integrate(m, o, p, &run, create);
    return dy_run_close(&run, o, status);
}
