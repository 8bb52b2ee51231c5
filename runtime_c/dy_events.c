/* dy_events.c - the events of a run (dy_events.h), shared by the ODE and the
 * DAE drivers. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dy_events.h"

/* Rounds of actions at one instant before the run stops as chattering. */
#define MAX_EVENT_ITERATIONS 100
/* How far (relative to max(|t|, 1)) after a switch the new branch is followed
 * to see whether it crosses straight back (a sliding mode). */
#define SLIDING_LOOKAHEAD 1e-8

static int condition_holds(const dy_model *m, int k, double g)
{
    double v = m->event_direction[k] * g;
    return m->event_inclusive[k] ? v >= 0.0 : v > 0.0;
}

void dy_events_free(dy_events *ev)
{
    free(ev->g);
    free(ev->roots);
    free(ev->holds);
}

/* The indicators a moment (SLIDING_LOOKAHEAD) after t, an Euler step on the
 * branches chosen now, in ev->g_ahead; a DAE's algebraic unknowns consistent
 * with the differential states there (the driver's derivative hook), not
 * held at their values at t. */
static void look_ahead(dy_events *ev, double t, const double *x, const double *p,
                       const double *d)
{
    const dy_model *m = ev->m;
    double h = SLIDING_LOOKAHEAD * (fabs(t) > 1.0 ? fabs(t) : 1.0);
    int i;
    memcpy(ev->x_ahead, x, (size_t)m->n_states * sizeof *x);
    if (ev->hooks.derivative != NULL)
        ev->hooks.derivative(ev->hooks.user, t, ev->x_ahead, d, ev->xdot);
    else
        dy_call_model(m->rhs_d, m->rhs, t, x, p, d, ev->xdot);
    for (i = 0; i < m->n_states; ++i)
        ev->x_ahead[i] += h * ev->xdot[i];
    if (ev->hooks.derivative != NULL) /* the algebraic unknowns at t + h */
        ev->hooks.derivative(ev->hooks.user, t + h, ev->x_ahead, d, ev->xdot);
    m->event_indicators(t + h, ev->x_ahead, p, d, ev->g_ahead);
}

/* Whether event k rises through the upper edge of a switch's hysteresis band
 * (its indicator g - eps) and the next falls through the lower (g + eps), as
 * compiler/phases/derive/switching.py generates them, and g lies inside. */
static int inside_band(const dy_model *m, int k, const double *g)
{
    return m->event_switch[k] && !m->event_timed[k] && m->event_direction[k] > 0 &&
           k + 1 < m->n_events && m->event_switch[k + 1] && !m->event_timed[k + 1] &&
           m->event_direction[k + 1] < 0 && !condition_holds(m, k, g[k]) &&
           !condition_holds(m, k + 1, g[k + 1]);
}

/* At the start, a switch inside its band takes the branch of its relation at
 * the initial point, as a Modelica tool initialises: g > 0, or g >= 0 for
 * `>=` and `<=` (then the rising event is inclusive); g is the mean of the two
 * events' indicators. Where the dynamics on that branch move g across the
 * band, root finding switches it right after the start. */
static int relation_at_start(const dy_model *m, int k, const double *g)
{
    double mid = 0.5 * (g[k] + g[k + 1]);
    return m->event_inclusive[k] ? mid >= 0.0 : mid > 0.0;
}

/* After actions at t: the driver's reinitialise (a DAE's algebraic unknowns
 * from the new x and d); 0, or nonzero and ev->failed set. */
static int reinitialise(dy_events *ev, double t, double *x, const double *d)
{
    if (ev->hooks.reinitialise == NULL || ev->hooks.reinitialise(ev->hooks.user, t, x, d) == 0)
        return 0;
    ev->failed = 1;
    return -1;
}

/* After a sample moved the discrete states (and at the start: start set),
 * every switch takes the branch of its indicator's sign (on the surface
 * itself: the sign a moment later, where the state moves into; at the start
 * inside the hysteresis band: relation_at_start), in rounds until no flag
 * changes (a switch inside another settles first). A DAE's unknowns are made
 * consistent with the sample's discrete states first, so that indicators on
 * algebraic unknowns read their new values. */
static int settle(dy_events *ev, double t, double *x, const double *p, double *d,
                  int start)
{
    const dy_model *m = ev->m;
    int k, round, changed = 1;
    if (m->event_switch == NULL)
        return 0;
    if (!start && reinitialise(ev, t, x, d) != 0)
        return DY_EXIT_SIMULATION;
    for (round = 0; changed && round < MAX_EVENT_ITERATIONS; ++round) {
        changed = 0;
        m->event_indicators(t, x, p, d, ev->g);
        look_ahead(ev, t, x, p, d);
        for (k = 0; k < m->n_events; ++k) {
            double g = ev->g[k] != 0.0 ? ev->g[k] : ev->g_ahead[k];
            int holds = start && inside_band(m, k, ev->g) ? relation_at_start(m, k, ev->g)
                                                          : condition_holds(m, k, g);
            if (!m->event_switch[k] || !holds)
                continue;
            memcpy(ev->pre_d, d, (size_t)m->n_discrete * sizeof *d);
            m->event_action(k, t, x, p, d, x, ev->pre_d);
            changed |= memcmp(ev->pre_d, d, (size_t)m->n_discrete * sizeof *d) != 0;
        }
        if (changed && reinitialise(ev, t, x, d) != 0)
            return DY_EXIT_SIMULATION;
    }
    return 0;
}

int dy_events_settle(dy_events *ev, double t, double *x, const double *p, double *d)
{
    return settle(ev, t, x, p, d, 0);
}

/* The conditions that hold at the start do not fire: an event fires when its
 * condition starts to hold. */
int dy_events_create(dy_events *ev, const dy_model *m, const dy_options *o,
                     dy_run *run, double *x, const double *p, double *d,
                     const dy_event_hooks *hooks)
{
    size_t ne = (size_t)m->n_events;
    memset(ev, 0, sizeof *ev);
    ev->m = m;
    ev->o = o;
    ev->run = run;
    ev->last_time = -INFINITY;
    if (hooks != NULL)
        ev->hooks = *hooks;
    ev->g = calloc(3 * ne + 3 * (size_t)m->n_states + (size_t)m->n_discrete + 1,
                   sizeof *ev->g);
    ev->roots = calloc(ne + 1, sizeof *ev->roots);
    ev->holds = calloc(3 * ne + 1, 1);
    if (ev->g == NULL || ev->roots == NULL || ev->holds == NULL) {
        dy_events_free(ev);
        return -1;
    }
    ev->times = ev->g + ne;
    ev->pre_x = ev->times + ne;
    ev->pre_d = ev->pre_x + m->n_states;
    ev->g_ahead = ev->pre_d + m->n_discrete;
    ev->x_ahead = ev->g_ahead + ne;
    ev->xdot = ev->x_ahead + m->n_states;
    ev->fired = ev->holds + ne;
    ev->fired_now = ev->fired + ne;
    if (ne > 0) {
        size_t k;
        if (settle(ev, 0.0, x, p, d, 1) != 0)
            return DY_EXIT_SIMULATION;
        m->event_indicators(0.0, x, p, d, ev->g);
        for (k = 0; k < ne; ++k)
            ev->holds[k] = (unsigned char)condition_holds(m, (int)k, ev->g[k]);
        m->event_times(p, d, ev->times);
    }
    return 0;
}

/* the next instant after t at which a timed event fires; INFINITY: none */
void dy_events_roots(const dy_model *m, double t, const double *x, const double *p,
                     const double *d, double *g)
{
    int k;
    m->event_indicators(t, x, p, d, g);
    for (k = 0; k < m->n_events; ++k)
        if (m->event_timed[k])
            g[k] = 1.0;
}

int dy_events_holds(const dy_model *m, int k, double g)
{
    return condition_holds(m, k, g);
}

int *dy_events_directions(const dy_model *m)
{
    int *direction = malloc((size_t)m->n_events * sizeof *direction), k;
    if (direction != NULL)
        for (k = 0; k < m->n_events; ++k)
            direction[k] = m->event_direction[k];
    return direction;
}

void dy_events_mark(dy_events *ev, const int *roots, double t)
{
    int k;
    for (k = 0; k < ev->m->n_events; ++k)
        ev->fired[k] = (unsigned char)(roots != NULL ? roots[k] != 0
                                                     : ev->m->event_timed[k] && ev->times[k] == t);
}

double dy_events_next_time(const dy_events *ev, double t)
{
    double next = INFINITY;
    int k;
    for (k = 0; k < ev->m->n_events; ++k)
        if (ev->m->event_timed[k] && ev->times[k] > t && ev->times[k] < next)
            next = ev->times[k];
    return next;
}

/* One round: the fired events' actions in declaration order, the driver's
 * reinitialise, then which conditions start to hold because of them. Returns
 * whether any does (0 when reinitialise failed). */
static int event_round(dy_events *ev, double t, double *x, const double *p, double *d)
{
    const dy_model *m = ev->m;
    int k, again = 0;
    for (k = 0; k < m->n_events; ++k) {
        if (!ev->fired[k])
            continue;
        ev->fired_now[k] = 1;
        m->event_action(k, t, x, p, d, ev->pre_x, ev->pre_d);
        ev->stopped |= m->event_stop[k];
    }
    if (reinitialise(ev, t, x, d) != 0)
        return 0;
    m->event_indicators(t, x, p, d, ev->g);
    for (k = 0; k < m->n_events; ++k) {
        int holds = condition_holds(m, k, ev->g[k]);
        ev->fired[k] = (unsigned char)(holds && !ev->holds[k]);
        ev->holds[k] = (unsigned char)holds;
        again |= ev->fired[k];
    }
    return again;
}

/* After a switch: a switch event, root-found, that fired now but whose
 * condition no longer holds a moment later on the branches just chosen (an
 * Euler step of SLIDING_LOOKAHEAD): the new branch drives its indicator straight
 * back, a sliding mode that events cannot follow. Switches that did not fire
 * are not looked at: one whose indicator sits inside its hysteresis band and
 * leaves it soon is the next event, not a sliding one. Returns that event, or
 * -1. */
static int sliding_switch(dy_events *ev, double t, const double *x, const double *p,
                          const double *d)
{
    const dy_model *m = ev->m;
    int k, switched = 0;
    if (m->event_switch == NULL)
        return -1;
    for (k = 0; k < m->n_events; ++k)
        switched |= m->event_switch[k] && !m->event_timed[k] && ev->fired_now[k];
    if (!switched)
        return -1;
    look_ahead(ev, t, x, p, d);
    for (k = 0; k < m->n_events; ++k)
        if (m->event_switch[k] && !m->event_timed[k] && ev->fired_now[k] &&
            !condition_holds(m, k, ev->g_ahead[k]))
            return k;
    return -1;
}

/* The events that fire at t (ev->fired), then each one whose condition the
 * actions make hold, until none does: a row before and one after (none when
 * only switches fired: the output grid of a model stays as it was). Returns
 * 0, or DY_EXIT_SIMULATION when the rounds do not settle (chattering). */
int dy_events_handle(dy_events *ev, double t, double *x, const double *p, double *d)
{
    const dy_model *m = ev->m;
    int k, round, rows = 0;
    for (k = 0; k < m->n_events; ++k) /* a switch alone writes no rows */
        rows |= ev->fired[k] && (m->event_switch == NULL || !m->event_switch[k]);
    if (rows && dy_run_row(ev->run, m, ev->o, t, x, p) != 0)
        return DY_EXIT_SIMULATION;
    memcpy(ev->pre_x, x, (size_t)m->n_states * sizeof *x);
    memcpy(ev->pre_d, d, (size_t)m->n_discrete * sizeof *d);
    /* the conditions as they were just before: they changed since the last look */
    m->event_indicators(t, x, p, d, ev->g);
    for (k = 0; k < m->n_events; ++k) {
        ev->holds[k] = (unsigned char)(ev->fired[k] || condition_holds(m, k, ev->g[k]));
        ev->fired_now[k] = 0;
    }
    for (round = 1; event_round(ev, t, x, p, d); ++round) {
        if (round == MAX_EVENT_ITERATIONS) {
            for (k = 0; !ev->fired[k]; ++k)
                ;
            dy_csv_flush(&ev->run->csv);
            fprintf(dy_messages(), "dynco: event %s chatters at t = %.9g: it fires again "
                                   "after %d rounds of actions at that instant\n",
                    m->event_names[k], t, MAX_EVENT_ITERATIONS);
            return DY_EXIT_SIMULATION;
        }
    }
    if (ev->failed)
        return DY_EXIT_SIMULATION;
    k = sliding_switch(ev, t, x, p, d);
    if (rows && dy_run_row(ev->run, m, ev->o, t, x, p) != 0)
        return DY_EXIT_SIMULATION;
    if (k >= 0) {
        dy_csv_flush(&ev->run->csv);
        fprintf(dy_messages(), "dynco: %s chatters at t = %.9g: its branch would switch "
                               "straight back (a sliding mode, which events cannot "
                               "follow); wrap the expression in noevent(...) or smooth it\n",
                m->event_names[k], t);
        return DY_EXIT_SIMULATION;
    }
    m->event_times(p, d, ev->times);
    if (rows)
        ev->last_time = t;
    ++ev->instants;
    return 0;
}

