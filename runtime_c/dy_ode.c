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
    long last_count;  /* auto: the integrator's step counter at the last look */
    long since_check; /* steps since the last stiffness check */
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
/* auto picks ERK below this rtol among the non-stiff: a high-order one-step
 * method takes fewer steps than Adams there and reaches more digits; above it
 * Adams needs fewer rhs calls */
#define AUTO_ERK_RTOL 1e-7
/* auto checks the non-stiff method's stiffness every this many steps (within
 * one call, between two rows, samples or events, or over several) */
#define AUTO_CHECK_STEPS 200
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

/* The largest |lambda| of df/dx at (t, x), by power iteration on difference
 * quotients in the states scaled by state_scale (a similarity transform: the
 * eigenvalues are those of df/dx); NAN where f cannot be evaluated. */
static double spectral_radius(ode_run *r, double t, const double *x)
{
    int i, k, n = r->m->n_states;
    double *f0 = r->work, *v = f0 + n, *xv = v + n, *w = xv + n;
    double root_eps = sqrt(DBL_EPSILON), log_growth = 0.0, size;
    if (rhs_at(r, t, x, f0) != 0)
        return NAN;
    for (i = 0; i < n; ++i)
        v[i] = 1.0 + 0.5 * cos(2.399963 * i); /* no special direction */
    size = norm2(v, n);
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
    return exp(log_growth / (POWER_ITERATIONS - POWER_ITERATIONS / 2));
}

/* auto's method at the start: BDF where stiff, else ERK at tight tolerances
 * and Adams at loose ones. */
static int method_at_start(ode_run *r, double *rho)
{
    *rho = spectral_radius(r, 0.0, r->x);
    if (!(*rho * r->o->stop_time <= AUTO_STIFF_AT_START)) /* NAN: BDF */
        return DY_METHOD_BDF;
    return r->o->rtol < AUTO_ERK_RTOL ? DY_METHOD_ERK : DY_METHOD_ADAMS;
}

static const char *const method_names[] = {"CVODE BDF", "CVODE Adams", "ARKODE ERK"};

static int create_stepper(ode_run *r, int method, double t)
{
    double rho = 0.0;
    int status;
    if (method == DY_METHOD_AUTO) {
        method = method_at_start(r, &rho);
        if (r->o->stats)
            fprintf(dy_messages(), "dynco: auto: %s (spectral radius %g at t = 0, stop time %g)\n",
                    method_names[method], rho, r->o->stop_time);
    }
    status = r->create(&r->stepper, r->m, r->o, method, &r->rs, t, r->x);
    if (status == 0 && r->o->method == DY_METHOD_AUTO && method != DY_METHOD_BDF)
        r->stepper.check_steps = AUTO_CHECK_STEPS;
    r->stepper.recording = r->m->n_delays > 0 ? &r->rs : NULL;
    r->s = &r->stepper;
    r->x = NV_DATA_S(r->stepper.c.x);
    r->last_count = r->since_check = 0;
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

/* Whether the non-stiff method took AUTO_CHECK_STEPS steps since the last
 * stiffness check; marks a check. */
static int due_for_check(ode_run *r)
{
    long count = 0;
    r->s->ops->steps(r->s->mem, &count);
    r->since_check += count - r->last_count;
    r->last_count = count;
    if (r->since_check < AUTO_CHECK_STEPS)
        return 0;
    r->since_check = 0;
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
            (flag >= 0 && !due_for_check(r)) ||
            (flag < 0 && !r->s->ops->stiff_failure(r->s, flag)))
            break;
        /* auto's non-stiff method: AUTO_CHECK_STEPS steps since the last check
         * (in this call or over several), or failed in a way stiffness explains */
        *tcur = tret;
        if (flag == DY_STEP_CHECK && (taken += r->s->check_steps) >= DY_MAX_STEPS_PER_OUTPUT)
            return DY_STEP_TOO_MUCH_WORK;
        if (flag >= 0 && !stability_limited(r, tret, &rho, &h)) {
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
    if (r->work == NULL) {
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
