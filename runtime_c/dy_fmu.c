/* dy_fmu.c - an FMU instance over a generated dy_model (dy_fmu.h). */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dy_driver.h"
#include "dy_events.h"
#include "dy_fmu.h"

/* Rounds of actions at one instant before the instant counts as chattering
 * (as in the simulation driver, dy_ode.c). */
#define MAX_EVENT_ROUNDS 100
/* A sample this close to t (in base periods) is due at t. */
#define SAMPLE_COINCIDENCE 1e-9
/* An indicator within this fraction of its largest magnitude so far from
 * making its condition hold counts as holding at an event instant: an
 * importer locates a crossing on either side of it. */
#define EVENT_HYSTERESIS 1e-9
/* the torn loops' Newton tolerances as a fraction of the integrator's (dy_driver.c) */
#define NEWTON_FRACTION 0.01

dy_fmu_status dy_fmu_error(const dy_fmu *f, const char *format, ...)
{
    char message[1024];
    va_list args;
    va_start(args, format);
    vsnprintf(message, sizeof message, format, args);
    va_end(args);
    if (f->log)
        f->log(f->log_env, 1, message);
    return DY_FMU_ERROR;
}

static int allocate(dy_fmu *f)
{
    const dy_model *m = f->m;
    size_t n = (size_t)m->n_states, ne = (size_t)m->n_events;
    size_t nd = (size_t)m->n_discrete, np = (size_t)(m->n_params + m->n_inputs);
    size_t ng = (size_t)m->n_loop_guesses;
    double *r;
    unsigned char *b;
    int *solved;
    /* one block of doubles, one of flags and one of the loops' ints; +1 keeps every
     * part non-empty */
    f->n_reals = 3 * n + n * n + np + 2 * nd + (size_t)m->n_columns + 5 * ne + ng + 1;
    f->n_flags = 2 * ne + n + nd + 1;
    r = calloc(f->n_reals, sizeof *r);
    b = calloc(f->n_flags, 1);
    solved = calloc((size_t)m->n_loops + 1, sizeof *solved);
    if (r == NULL || b == NULL || solved == NULL) {
        free(r);
        free(b);
        free(solved);
        return -1;
    }
    f->x = r;
    f->xdot = f->x + n;
    f->pre_x = f->xdot + n;
    f->J = f->pre_x + n;
    f->p = f->J + n * n;
    f->d = f->p + np;
    f->pre_d = f->d + nd;
    f->y = f->pre_d + nd;
    f->g = f->y + m->n_columns;
    f->times = f->g + ne;
    f->fired_time = f->times + ne;
    f->g_scale = f->fired_time + ne;
    f->guess = f->g_scale + ne;
    f->solved = solved;
    f->holds = b;
    f->fired = f->holds + ne;
    f->state_set = f->fired + ne;
    return 0;
}

static void invalidate(dy_fmu *f)
{
    f->xdot_valid = 0;
    f->y_valid = 0;
}

/* The start values from the parameters, but those set by the importer. */
static void compute_start(dy_fmu *f)
{
    const dy_model *m = f->m;
    int i, n = m->n_states;
    if (m->dependent_params)
        m->dependent_params(f->p);
    memcpy(f->pre_x, f->x, (size_t)n * sizeof *f->x);
    memcpy(f->pre_d, f->d, (size_t)m->n_discrete * sizeof *f->d);
    m->start(f->p, f->x);
    if (m->n_discrete > 0)
        m->discrete_start(f->p, f->d);
    for (i = 0; i < n; ++i)
        if (f->state_set[i])
            f->x[i] = f->pre_x[i];
    for (i = 0; i < m->n_discrete; ++i)
        if (f->state_set[n + i])
            f->d[i] = f->pre_d[i];
    invalidate(f);
}

static void free_switches(dy_fmu *f)
{
    if (f->has_switches)
        dy_events_free(&f->switches);
    f->has_switches = 0;
}

void dy_fmu_reset(dy_fmu *f)
{
    const dy_model *m = f->m;
    memcpy(f->p, m->param_defaults, (size_t)(m->n_params + m->n_inputs) * sizeof *f->p);
    memset(f->state_set, 0, (size_t)(m->n_states + m->n_discrete));
    memset(f->solved, 0, (size_t)m->n_loops * sizeof *f->solved);
    f->t = 0.0;
    f->round = 0;
    f->tick = 1;
    f->rtol = m->rtol;
    f->inputs_changed = 0;
    f->phase = DY_FMU_INSTANTIATED;
    f->terminated = 0;
    dy_fmu_solver_free(f);
    free_switches(f);
    compute_start(f);
}

dy_fmu *dy_fmu_create(const dy_model *m, dy_fmu_logger log, void *log_env)
{
    dy_fmu *f = calloc(1, sizeof *f);
    if (f == NULL)
        return NULL;
    f->m = m;
    f->log = log;
    f->log_env = log_env;
    if (allocate(f) != 0) {
        free(f);
        return NULL;
    }
    dy_fmu_bind_loops(f);
    dy_fmu_reset(f);
    return f;
}

void dy_fmu_free(dy_fmu *f)
{
    if (f == NULL)
        return;
    dy_fmu_solver_free(f);
    free_switches(f);
    free(f->x);
    free(f->holds);
    free(f->solved);
    free(f);
}

/* Where event k's condition stands: holding, clearly not (beyond the
 * hysteresis), or in between. Records the indicator's magnitude. */
typedef enum { NOT_HOLDING, NEAR, HOLDING } standing;

static standing stands(dy_fmu *f, int k, double g)
{
    const dy_model *m = f->m;
    double v = m->event_direction[k] * g;
    if (fabs(g) > f->g_scale[k])
        f->g_scale[k] = fabs(g);
    if (dy_events_holds(m, k, g))
        return HOLDING;
    return v >= -EVENT_HYSTERESIS * f->g_scale[k] ? NEAR : NOT_HOLDING;
}

/* holds[k]: the condition held or the event fired, and the condition has not
 * been seen clearly false since. */
static void update_holds(dy_fmu *f, int k, standing now, int fired)
{
    f->holds[k] = (unsigned char)(fired || now == HOLDING || (f->holds[k] && now == NEAR));
}

static int timed_due(const dy_fmu *f, int k)
{
    double eps = 1e-12 * (fabs(f->t) > 1.0 ? fabs(f->t) : 1.0);
    return f->times[k] <= f->t + eps && f->times[k] != f->fired_time[k];
}

static int sample_due(const dy_fmu *f)
{
    double base = f->m->base_period;
    return base > 0.0 && (double)f->tick * base <= f->t + SAMPLE_COINCIDENCE * base;
}

void dy_fmu_bind_loops(dy_fmu *f)
{
    dy_loops *loops = f->m->loops;
    if (loops == NULL)
        return;
    loops->rtol = NEWTON_FRACTION * f->rtol;
    loops->atol = NEWTON_FRACTION * f->m->atol;
    loops->guess = f->guess;
    loops->solved = f->solved;
}

/* Every switch on the branch of its indicator at f->t, as the simulation's
 * (dy_events_settle: on the surface, the side the state moves into). */
static dy_fmu_status settle_switches(dy_fmu *f)
{
    if (f->m->event_switch == NULL)
        return DY_FMU_OK;
    if (!f->has_switches) {
        if (dy_events_create(&f->switches, f->m, NULL, NULL, f->x, f->p, f->d, NULL) != 0)
            return dy_fmu_error(f, "%s: out of memory", f->m->name);
        f->has_switches = 1;
    }
    dy_events_settle(&f->switches, f->t, f->x, f->p, f->d);
    invalidate(f);
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_initialize(dy_fmu *f)
{
    const dy_model *m = f->m;
    int k;
    dy_fmu_bind_loops(f); /* at the experiment's tolerance */
    compute_start(f);
    if (settle_switches(f) != DY_FMU_OK)
        return DY_FMU_ERROR;
    if (m->base_period > 0.0)
        f->tick = (long)floor(f->t / m->base_period) + 1;
    if (m->n_events == 0)
        return DY_FMU_OK;
    m->event_indicators(f->t, f->x, f->p, f->d, f->g);
    m->event_times(f->p, f->d, f->times);
    for (k = 0; k < m->n_events; ++k) {
        f->g_scale[k] = 0.0;
        /* a condition that holds at the start does not fire, nor one on its
         * boundary (as the simulation's root finding skips t = 0) */
        f->holds[k] = (unsigned char)(stands(f, k, f->g[k]) != NOT_HOLDING);
        f->fired_time[k] = m->event_timed[k] && f->times[k] <= f->t ? f->times[k] : -INFINITY;
    }
    return DY_FMU_OK;
}

const dy_variable *dy_fmu_variable(const dy_fmu *f, unsigned int vr)
{
    int low = 0, high = f->m->n_variables - 1;
    while (low <= high) { /* the variables are in reference order */
        int mid = (low + high) / 2;
        unsigned int at = f->m->variables[mid].value_reference;
        if (at == vr)
            return &f->m->variables[mid];
        if (at < vr)
            low = mid + 1;
        else
            high = mid - 1;
    }
    dy_fmu_error(f, "%s has no variable with value reference %u", f->m->name, vr);
    return NULL;
}

dy_fmu_status dy_fmu_loops_checked(const dy_fmu *f)
{
    const dy_model *m = f->m;
    if (!dy_loop_failed(m))
        return DY_FMU_OK;
    return dy_fmu_error(f, "%s did not converge at t = %.9g",
                        m->loop_messages[m->loops->failed - 1], m->loops->failed_time);
}

dy_fmu_status dy_fmu_derivatives(dy_fmu *f, const double **xdot)
{
    const dy_model *m = f->m;
    *xdot = f->xdot;
    if (f->xdot_valid || m->n_states == 0)
        return DY_FMU_OK;
    dy_clear_loops(m);
    dy_call_model(m->rhs_d, m->rhs, f->t, f->x, f->p, f->d, f->xdot);
    f->xdot_valid = !dy_loop_failed(m);
    return dy_fmu_loops_checked(f);
}

static dy_fmu_status columns(dy_fmu *f)
{
    const dy_model *m = f->m;
    if (f->y_valid)
        return DY_FMU_OK;
    dy_clear_loops(m);
    dy_call_model(m->columns_d, m->columns, f->t, f->x, f->p, f->d, f->y);
    f->y_valid = !dy_loop_failed(m);
    return dy_fmu_loops_checked(f);
}

dy_fmu_status dy_fmu_get(dy_fmu *f, unsigned int vr, double *value)
{
    const dy_variable *v = dy_fmu_variable(f, vr);
    const double *xdot;
    dy_fmu_status status = DY_FMU_OK;
    if (v == NULL)
        return DY_FMU_ERROR;
    switch (v->kind) {
    case DY_STATE: *value = f->x[v->slot]; break;
    case DY_PARAMETER: *value = f->p[v->slot]; break;
    case DY_INPUT: *value = f->p[f->m->n_params + v->slot]; break;
    case DY_DISCRETE: *value = f->d[v->slot]; break;
    case DY_RECORDED:
        status = columns(f);
        *value = f->y[v->slot];
        break;
    case DY_DERIVATIVE:
        status = dy_fmu_derivatives(f, &xdot);
        *value = xdot[v->slot];
        break;
    }
    return status;
}

static int is_free_parameter(const dy_model *m, int slot)
{
    int i;
    for (i = 0; i < m->n_free_params; ++i)
        if ((m->free_params ? m->free_params[i] : i) == slot)
            return 1;
    return 0;
}

dy_fmu_status dy_fmu_set(dy_fmu *f, unsigned int vr, double value, int initializing)
{
    const dy_model *m = f->m;
    const dy_variable *v = dy_fmu_variable(f, vr);
    if (v == NULL)
        return DY_FMU_ERROR;
    if (v->kind == DY_INPUT) {
        f->p[m->n_params + v->slot] = value;
        f->inputs_changed = 1;
        invalidate(f);
        return DY_FMU_OK;
    }
    if (!initializing || !(v->kind == DY_STATE || v->kind == DY_DISCRETE ||
                           v->kind == DY_PARAMETER) ||
        (v->kind == DY_PARAMETER ? !is_free_parameter(m, v->slot) : !v->has_start))
        return dy_fmu_error(f, "%s of %s cannot be set %s", v->name, m->name,
                            initializing ? "(it is computed)" : "after initialisation");
    if (v->kind == DY_PARAMETER)
        f->p[v->slot] = value;
    else if (v->kind == DY_STATE)
        f->x[v->slot] = value;
    else
        f->d[v->slot] = value;
    if (v->kind != DY_PARAMETER)
        f->state_set[v->kind == DY_STATE ? v->slot : m->n_states + v->slot] = 1;
    compute_start(f);
    return DY_FMU_OK;
}

void dy_fmu_set_time(dy_fmu *f, double t)
{
    if (t != f->t)
        invalidate(f);
    f->t = t;
}

void dy_fmu_set_states(dy_fmu *f, const double *x)
{
    memcpy(f->x, x, (size_t)f->m->n_states * sizeof *x);
    invalidate(f);
}

void dy_fmu_indicators(dy_fmu *f, double *g)
{
    if (f->m->n_events > 0)
        dy_events_roots(f->m, f->t, f->x, f->p, f->d, g);
}

int dy_fmu_due(const dy_fmu *f)
{
    int k;
    for (k = 0; k < f->m->n_events; ++k)
        if (f->m->event_timed[k] && timed_due(f, k))
            return 1;
    return sample_due(f);
}

int dy_fmu_next_time(const dy_fmu *f, double *next)
{
    const dy_model *m = f->m;
    double t = m->base_period > 0.0 ? (double)f->tick * m->base_period : INFINITY;
    int k;
    for (k = 0; k < m->n_events; ++k)
        if (m->event_timed[k] && f->times[k] > f->t && f->times[k] < t)
            t = f->times[k];
    *next = t;
    return isfinite(t);
}

/* The first round of an instant: what fires at f->t, and the sample due. */
static void first_round(dy_fmu *f, const int *roots)
{
    const dy_model *m = f->m;
    int k;
    memcpy(f->pre_x, f->x, (size_t)m->n_states * sizeof *f->x);
    memcpy(f->pre_d, f->d, (size_t)m->n_discrete * sizeof *f->d);
    if (m->n_events > 0)
        m->event_indicators(f->t, f->x, f->p, f->d, f->g);
    for (k = 0; k < m->n_events; ++k) {
        standing now;
        if (m->event_timed[k]) {
            f->fired[k] = (unsigned char)timed_due(f, k);
            continue;
        }
        now = stands(f, k, f->g[k]);
        f->fired[k] = (unsigned char)(roots ? roots[k] != 0 : !f->holds[k] && now != NOT_HOLDING);
        update_holds(f, k, now, f->fired[k]);
    }
    if (sample_due(f)) {
        m->discrete_update(f->t, f->x, f->p, f->d, f->tick);
        ++f->tick;
        settle_switches(f); /* created at initialisation: cannot fail here */
    }
}

/* After the actions: which conditions they made start to hold. */
static int fired_again(dy_fmu *f)
{
    const dy_model *m = f->m;
    int k, again = 0;
    if (m->n_events == 0)
        return 0;
    m->event_indicators(f->t, f->x, f->p, f->d, f->g);
    m->event_times(f->p, f->d, f->times);
    for (k = 0; k < m->n_events; ++k) {
        if (m->event_timed[k]) {
            f->fired[k] = (unsigned char)timed_due(f, k);
        } else {
            standing now = stands(f, k, f->g[k]);
            f->fired[k] = (unsigned char)(now == HOLDING && !f->holds[k]);
            update_holds(f, k, now, f->fired[k]);
        }
        again |= f->fired[k];
    }
    return again;
}

dy_fmu_status dy_fmu_event_round(dy_fmu *f, const int *roots, dy_fmu_events *out)
{
    const dy_model *m = f->m;
    int k;
    memset(out, 0, sizeof *out);
    if (f->round == 0) {
        first_round(f, roots);
    } else if (f->round >= MAX_EVENT_ROUNDS) {
        for (k = 0; k < m->n_events && !f->fired[k]; ++k)
            ;
        return dy_fmu_error(f, "event %s chatters at t = %.9g: it fires again after %d "
                            "rounds of actions at that instant",
                            k < m->n_events ? m->event_names[k] : "?", f->t,
                            MAX_EVENT_ROUNDS);
    }
    for (k = 0; k < m->n_events; ++k) {
        if (!f->fired[k])
            continue;
        m->event_action(k, f->t, f->x, f->p, f->d, f->pre_x, f->pre_d);
        out->terminate |= m->event_stop[k];
        if (m->event_timed[k])
            f->fired_time[k] = f->times[k];
    }
    invalidate(f);
    ++f->round;
    out->again = !out->terminate && fired_again(f);
    out->states_changed =
        memcmp(f->x, f->pre_x, (size_t)m->n_states * sizeof *f->x) != 0;
    out->has_next_time = dy_fmu_next_time(f, &out->next_time);
    return DY_FMU_OK;
}

void dy_fmu_event_done(dy_fmu *f)
{
    f->round = 0;
}

int dy_fmu_observe(dy_fmu *f)
{
    const dy_model *m = f->m;
    int k, started = 0;
    if (m->n_events == 0)
        return 0;
    m->event_indicators(f->t, f->x, f->p, f->d, f->g);
    for (k = 0; k < m->n_events; ++k) {
        standing now;
        if (m->event_timed[k])
            continue;
        now = stands(f, k, f->g[k]);
        started |= now == HOLDING && !f->holds[k];
        if (now == NOT_HOLDING) /* a condition starting to hold is the event's to see */
            f->holds[k] = 0;
    }
    return started;
}

/* ---- what the FMI functions of both versions do ----------------------- */

static const char *const PHASE_NAMES[] = {"instantiated", "initialisation mode", "event mode",
                                          "continuous-time or step mode", "terminated"};

dy_fmu_status dy_fmu_check(dy_fmu *f, unsigned allowed, const char *function)
{
    if (f == NULL)
        return DY_FMU_ERROR;
    dy_fmu_bind_loops(f);
    if (allowed & DY_FMU_IN(f->phase))
        return DY_FMU_OK;
    return dy_fmu_error(f, "%s may not be called when %s is %s", function, f->m->name,
                        PHASE_NAMES[f->phase]);
}

/* An error unless n is what the model has. */
static dy_fmu_status counted(dy_fmu *f, size_t n, int expected, const char *what)
{
    if (n == (size_t)expected)
        return DY_FMU_OK;
    return dy_fmu_error(f, "%s has %d %s, not %lu", f->m->name, expected, what,
                        (unsigned long)n);
}

dy_fmu_status dy_fmu_enter_initialization(dy_fmu *f, int tolerance_defined, double tolerance,
                                          double start_time)
{
    if (dy_fmu_check(f, DY_FMU_IN(DY_FMU_INSTANTIATED), "enter initialisation") != DY_FMU_OK)
        return DY_FMU_ERROR;
    if (tolerance_defined && tolerance > 0.0)
        f->rtol = tolerance;
    dy_fmu_set_time(f, start_time);
    f->phase = DY_FMU_INITIALIZING;
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_exit_initialization(dy_fmu *f)
{
    if (dy_fmu_check(f, DY_FMU_IN(DY_FMU_INITIALIZING), "exit initialisation") != DY_FMU_OK)
        return DY_FMU_ERROR;
    f->phase = f->co_simulation ? DY_FMU_CONTINUOUS_MODE : DY_FMU_EVENT_MODE;
    return dy_fmu_initialize(f);
}

dy_fmu_status dy_fmu_enter_event_mode(dy_fmu *f)
{
    unsigned allowed = f != NULL && f->co_simulation ? 0u :
        DY_FMU_IN(DY_FMU_EVENT_MODE) | DY_FMU_IN(DY_FMU_CONTINUOUS_MODE);
    if (dy_fmu_check(f, allowed, "enter event mode") != DY_FMU_OK)
        return DY_FMU_ERROR;
    f->phase = DY_FMU_EVENT_MODE;
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_enter_continuous_mode(dy_fmu *f)
{
    if (dy_fmu_check(f, DY_FMU_IN(DY_FMU_EVENT_MODE), "enter continuous-time mode") !=
        DY_FMU_OK)
        return DY_FMU_ERROR;
    dy_fmu_event_done(f);
    f->phase = DY_FMU_CONTINUOUS_MODE;
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_terminate(dy_fmu *f)
{
    if (f == NULL)
        return DY_FMU_ERROR;
    f->phase = DY_FMU_TERMINATED;
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_restart(dy_fmu *f)
{
    if (f == NULL)
        return DY_FMU_ERROR;
    dy_fmu_reset(f);
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_get_values(dy_fmu *f, const unsigned int *vr, size_t n, double *values)
{
    size_t i;
    if (dy_fmu_check(f, DY_FMU_ANY_PHASE, "get values") != DY_FMU_OK)
        return DY_FMU_ERROR;
    for (i = 0; i < n; ++i)
        if (dy_fmu_get(f, vr[i], &values[i]) != DY_FMU_OK)
            return DY_FMU_ERROR;
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_set_values(dy_fmu *f, const unsigned int *vr, size_t n,
                                const double *values)
{
    size_t i;
    int initializing;
    if (dy_fmu_check(f, DY_FMU_ANY_PHASE & ~DY_FMU_IN(DY_FMU_TERMINATED), "set values") !=
        DY_FMU_OK)
        return DY_FMU_ERROR;
    initializing = f->phase == DY_FMU_INSTANTIATED || f->phase == DY_FMU_INITIALIZING;
    for (i = 0; i < n; ++i)
        if (dy_fmu_set(f, vr[i], values[i], initializing) != DY_FMU_OK)
            return DY_FMU_ERROR;
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_new_time(dy_fmu *f, double t)
{
    if (dy_fmu_check(f, DY_FMU_ANY_PHASE & ~DY_FMU_IN(DY_FMU_TERMINATED), "set time") !=
        DY_FMU_OK)
        return DY_FMU_ERROR;
    dy_fmu_set_time(f, t);
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_get_states(dy_fmu *f, double *x, size_t n)
{
    if (dy_fmu_check(f, DY_FMU_ANY_PHASE, "get states") != DY_FMU_OK ||
        counted(f, n, f->m->n_states, "states") != DY_FMU_OK)
        return DY_FMU_ERROR;
    memcpy(x, f->x, n * sizeof *x);
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_put_states(dy_fmu *f, const double *x, size_t n)
{
    if (dy_fmu_check(f, DY_FMU_IN(DY_FMU_CONTINUOUS_MODE) | DY_FMU_IN(DY_FMU_EVENT_MODE),
                     "set states") != DY_FMU_OK ||
        counted(f, n, f->m->n_states, "states") != DY_FMU_OK)
        return DY_FMU_ERROR;
    dy_fmu_set_states(f, x);
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_get_derivatives(dy_fmu *f, double *xdot, size_t n)
{
    const double *values;
    if (dy_fmu_check(f, DY_FMU_ANY_PHASE & ~DY_FMU_IN(DY_FMU_INSTANTIATED),
                     "get derivatives") != DY_FMU_OK ||
        counted(f, n, f->m->n_states, "states") != DY_FMU_OK ||
        dy_fmu_derivatives(f, &values) != DY_FMU_OK)
        return DY_FMU_ERROR;
    memcpy(xdot, values, n * sizeof *xdot);
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_get_nominals(dy_fmu *f, double *nominal, size_t n)
{
    size_t i;
    if (dy_fmu_check(f, DY_FMU_ANY_PHASE, "get nominals") != DY_FMU_OK ||
        counted(f, n, f->m->n_states, "states") != DY_FMU_OK)
        return DY_FMU_ERROR;
    for (i = 0; i < n; ++i)
        nominal[i] = f->m->state_nominal ? f->m->state_nominal[i] : 1.0;
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_get_indicators(dy_fmu *f, double *g, size_t n)
{
    if (dy_fmu_check(f, DY_FMU_ANY_PHASE & ~DY_FMU_IN(DY_FMU_INSTANTIATED),
                     "get event indicators") != DY_FMU_OK ||
        counted(f, n, f->m->n_events, "event indicators") != DY_FMU_OK)
        return DY_FMU_ERROR;
    dy_fmu_indicators(f, g);
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_get_directional(dy_fmu *f, const unsigned int *unknowns,
                                     size_t n_unknowns, const unsigned int *knowns,
                                     size_t n_knowns, const double *seed, double *sensitivity)
{
    if (dy_fmu_check(f, DY_FMU_ANY_PHASE & ~DY_FMU_IN(DY_FMU_INSTANTIATED),
                     "get directional derivatives") != DY_FMU_OK)
        return DY_FMU_ERROR;
    return dy_fmu_directional(f, unknowns, n_unknowns, knowns, n_knowns, seed, sensitivity);
}

dy_fmu_status dy_fmu_update(dy_fmu *f, dy_fmu_events *ev)
{
    if (dy_fmu_check(f, DY_FMU_IN(DY_FMU_EVENT_MODE), "update discrete states") != DY_FMU_OK ||
        dy_fmu_event_round(f, NULL, ev) != DY_FMU_OK)
        return DY_FMU_ERROR;
    if (!ev->again)
        dy_fmu_event_done(f);
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_completed_step(dy_fmu *f, int *enter_event_mode)
{
    if (dy_fmu_check(f, DY_FMU_IN(DY_FMU_CONTINUOUS_MODE), "complete an integrator step") !=
        DY_FMU_OK)
        return DY_FMU_ERROR;
    *enter_event_mode = dy_fmu_observe(f);
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_do_step(dy_fmu *f, double t, double h, int *terminated)
{
    if (dy_fmu_check(f, f != NULL && f->co_simulation ? DY_FMU_IN(DY_FMU_CONTINUOUS_MODE) : 0u,
                     "do a step") != DY_FMU_OK)
        return DY_FMU_ERROR;
    *terminated = f->terminated;
    if (f->terminated)
        return DY_FMU_OK;
    dy_fmu_set_time(f, t);
    if (dy_fmu_step(f, h, terminated) != DY_FMU_OK)
        return DY_FMU_ERROR;
    f->terminated = *terminated;
    return DY_FMU_OK;
}

dy_fmu_status dy_fmu_not_provided(const dy_fmu *f, const char *function)
{
    if (f != NULL)
        dy_fmu_error(f, "%s is not provided by this FMU", function);
    return DY_FMU_ERROR;
}

dy_fmu_status dy_fmu_no_values(const dy_fmu *f, size_t n, const char *function,
                               const char *real_type)
{
    if (f == NULL)
        return DY_FMU_ERROR;
    if (n == 0)
        return DY_FMU_OK;
    return dy_fmu_error(f, "%s: %s has only %s variables", function, f->m->name, real_type);
}
