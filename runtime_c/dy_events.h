/* dy_events.h - the events of a simulation run (dy_model.h's `when` clauses
 * and switches), whichever driver integrates between them: the conditions
 * that hold, the rounds of actions at one instant until none fires (with the
 * chattering and sliding-mode stops), the two rows at every event and the
 * next timed event. dy_ode.c (CVODE, ARKODE) and dy_ida_main.c (IDA) use it.
 */
#ifndef DY_EVENTS_H
#define DY_EVENTS_H

#include "dy_driver.h"

/* What the driver does for the events: the derivative of x for the sliding
 * look-ahead, and (a DAE) the unknowns made consistent after actions changed
 * x or d. */
typedef struct {
    /* xdot[n_states] at (t, x, d); a DAE's first makes the algebraic unknowns
     * of x (a copy, not the integrator's) consistent with its differential
     * states, and gives their xdot 0. NULL: the model's rhs */
    int (*derivative)(void *user, double t, double *x, const double *d, double *xdot);
    /* after actions at t: x made consistent with the new x and d (IDA's
     * algebraic unknowns); 0, or nonzero reported by it. NULL: nothing to do */
    int (*reinitialise)(void *user, double t, double *x, const double *d);
    void *user;
} dy_event_hooks;

/* The run's events, and where their rows go. */
typedef struct {
    const dy_model *m;
    const dy_options *o;
    dy_run *run;                       /* the CSV and the row buffer */
    dy_event_hooks hooks;
    double *g, *times, *pre_x, *pre_d; /* [n_events] [n_events] [n_states] [n_discrete] */
    double *g_ahead, *x_ahead, *xdot;  /* [n_events] [n_states] [n_states]  */
    int *roots;                        /* [n_events] the integrator's root info */
    unsigned char *holds;              /* condition k held at the last look */
    unsigned char *fired;              /* event k fires in this round      */
    unsigned char *fired_now;          /* event k fired at this instant    */
    double last_time;                  /* of the last event's rows; -INFINITY none */
    long instants;                     /* at which events fired (--stats)  */
    int stopped;                       /* a stop: true event fired         */
    int failed;                        /* the reinitialise hook failed     */
} dy_events;

/* Returns 0, -1 out of memory, or DY_EXIT_SIMULATION when reinitialise
 * failed (hooks NULL: an ODE's, which cannot fail). The switches take
 * their branches; the conditions that hold at the start do not fire: an
 * event fires when its condition starts to hold. */
int dy_events_create(dy_events *ev, const dy_model *m, const dy_options *o,
                     dy_run *run, double *x, const double *p, double *d,
                     const dy_event_hooks *hooks);
void dy_events_free(dy_events *ev);
/* The root functions: the state events' indicators g[n_events]; a timed
 * event is scheduled exactly instead (dy_events_next_time), so its indicator
 * is held away from zero. */
void dy_events_roots(const dy_model *m, double t, const double *x, const double *p,
                     const double *d, double *g);
/* Whether event k's condition holds at indicator value g (its direction and
 * inclusiveness). */
int dy_events_holds(const dy_model *m, int k, double g);
/* A heap copy of the events' root directions, which the integrators' SetRootDirection
 * takes as a non-const array (and copies); NULL when out of memory. Free it. */
int *dy_events_directions(const dy_model *m);
/* Marks the events that fire at t (ev->fired): where the integrator found a
 * root (roots: its root info, ev->roots), else (roots NULL) the timed ones
 * due at t. */
void dy_events_mark(dy_events *ev, const int *roots, double t);
/* the next instant after t at which a timed event fires; INFINITY: none */
double dy_events_next_time(const dy_events *ev, double t);
/* After a sample moved the discrete states: every switch takes the branch of
 * its indicator's sign. 0, or DY_EXIT_SIMULATION when reinitialise failed. */
int dy_events_settle(dy_events *ev, double t, double *x, const double *p, double *d);
/* The events that fire at t (ev->fired), then each one whose condition the
 * actions make hold, until none does: a row before and one after (none when
 * only switches fired). Returns 0, or DY_EXIT_SIMULATION (reported). */
int dy_events_handle(dy_events *ev, double t, double *x, const double *p, double *d);

#endif /* DY_EVENTS_H */
