/* dy_delays.c - the simulation's delay lines (dy_delay.h): their buffers,
 * grown while the history of the last T seconds does not fit, the record of
 * every accepted step, and the integrator stepped one step at a time for that,
 * stopping at the delays' discontinuities t = k T (the start's kink seen again
 * k delays later).
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dy_delays.h"
#include "dy_driver.h"

#define DY_DELAY_FIRST_CAPACITY 64
/* k T for k up to this are stops: later discontinuities are smoothed away */
#define DY_DELAY_ORDERS 3
#define DY_ONE_STEP 2 /* CV_ONE_STEP and ARK_ONE_STEP */

/* Twice the room, the samples unrolled in order; 0 or -1. */
static int grow(dy_delay *l)
{
    const int capacity = l->capacity > 0 ? 2 * l->capacity : DY_DELAY_FIRST_CAPACITY;
    double *t = malloc((size_t)capacity * sizeof *t);
    double *v = malloc((size_t)capacity * sizeof *v);
    int i;
    if (t == NULL || v == NULL) {
        free(t);
        free(v);
        return -1;
    }
    for (i = 0; i < l->count; ++i) {
        t[i] = l->t[dy_delay_slot(l, i)];
        v[i] = l->v[dy_delay_slot(l, i)];
    }
    free(l->t);
    free(l->v);
    l->t = t;
    l->v = v;
    l->capacity = capacity;
    l->first = 0;
    return 0;
}

int dy_delay_append(dy_delay *l, double t, double v)
{
    /* the oldest sample may go once the third oldest is older than t - T: reads
       come after t - T and interpolate between the two samples around them and
       one more on each side */
    if (l->count == l->capacity &&
        (l->count < 3 || l->t[dy_delay_slot(l, 2)] >= t - l->time) && grow(l) != 0)
        return -1;
    dy_delay_push(l, t, v);
    return 0;
}

int dy_delays_start(const dy_model *m, double t, const double *x, const double *p,
                    const double *d)
{
    double *times;
    int k, status = 0;
    if (m->n_delays == 0)
        return 0;
    times = malloc(2 * (size_t)m->n_delays * sizeof *times);
    if (times == NULL) {
        fputs("dynco: out of memory\n", dy_messages());
        return DY_EXIT_IO;
    }
    m->delay_times(p, times);
    for (k = 0; k < m->n_delays && status == 0; ++k) {
        dy_delay *l = &m->delays[k];
        if (!(times[k] > 0.0) || times[k] > times[m->n_delays + k]) {
            fprintf(dy_messages(), "dynco: %s: the delay time is %g s; it must be positive "
                                   "and at most the maximum delay, %g s\n",
                    m->delay_texts[k], times[k], times[m->n_delays + k]);
            status = DY_EXIT_USAGE;
        }
        l->time = times[k];
        l->first = l->count = 0;
        if (l->capacity == 0 && grow(l) != 0) {
            fputs("dynco: out of memory\n", dy_messages());
            status = DY_EXIT_IO;
        }
    }
    free(times);
    if (status == 0 && m->delay_record(t, x, p, d) != 0) {
        fputs("dynco: out of memory\n", dy_messages());
        status = DY_EXIT_IO;
    }
    return status;
}

void dy_delays_free(const dy_model *m)
{
    int k;
    for (k = 0; k < m->n_delays; ++k) {
        dy_delay *l = &m->delays[k];
        free(l->t);
        free(l->v);
        memset(l, 0, sizeof *l);
    }
}

/* The first k T (k <= DY_DELAY_ORDERS) of any line after t; INFINITY: none. */
static double next_discontinuity(const dy_model *m, double t)
{
    double next = INFINITY;
    int k, order;
    for (k = 0; k < m->n_delays; ++k)
        for (order = 1; order <= DY_DELAY_ORDERS; ++order) {
            const double at = order * m->delays[k].time;
            if (at > t * (1.0 + 1e-12) + 1e-300 && at < next)
                next = at;
        }
    return next;
}

int dy_delays_step_to(dy_stepper *s, double t, double stop, double *tret)
{
    const dy_stepper_ops *ops = s->ops;
    const dy_callbacks *rs = s->recording;
    const dy_model *m = rs->m;
    long steps = 0;
    const long most = s->check_steps > 0 ? s->check_steps : DY_MAX_STEPS_PER_OUTPUT;
    for (;;) {
        const double kink = next_discontinuity(m, *tret);
        const double limit = kink < t ? kink : t; /* the step lands on t */
        sunrealtype reached = *tret;
        int flag;
        ops->set_min_step(s->mem, DY_MIN_STEP_ULPS * DBL_EPSILON * fabs(*tret));
        ops->set_stop_time(s->mem, limit < stop ? limit : stop);
        flag = ops->evolve(s->mem, limit, s->c.x, &reached, DY_ONE_STEP);
        if (flag < 0)
            return flag;
        *tret = reached;
        if (m->delay_record(reached, NV_DATA_S(s->c.x), rs->p, rs->d) != 0)
            return DY_STEP_TOO_MUCH_WORK; /* out of memory for the history */
        if (flag == DY_STEP_ROOT)
            return flag;
        if (reached >= t)
            return DY_STEP_REACHED;
        if (++steps >= most)
            return s->check_steps > 0 ? DY_STEP_CHECK : DY_STEP_TOO_MUCH_WORK;
    }
}
