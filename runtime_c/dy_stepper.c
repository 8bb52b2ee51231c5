/* dy_stepper.c - what every dy_stepper (dy_ode.h) shares, whoever runs it
 * (the executable's run in dy_ode.c, an FMU's co-simulation steps in
 * dy_fmu_cvode.c): the right-hand side and event-indicator callbacks, the
 * root finding set-up and one call of the integrator.
 */
#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "dy_delays.h"
#include "dy_events.h"
#include "dy_ode.h"

/* ---- callbacks every integrator takes -------------------------------- */

int dy_ode_rhs(sunrealtype t, N_Vector x, N_Vector xdot, void *user)
{
    dy_callbacks *rs = user;
    dy_clear_loops(rs->m);
    dy_call_model(rs->m->rhs_d, rs->m->rhs, t, NV_DATA_S(x), rs->p, rs->d,
                  NV_DATA_S(xdot));
    if (dy_loop_failed(rs->m))
        return 1; /* recoverable: the integrator retries with a smaller step */
    return dy_check_finite(rs, NV_DATA_S(xdot), rs->m->n_states, t);
}

/* The state events' indicators; a timed event is scheduled exactly instead
 * (event_times), so its indicator is held away from zero here. */
static int event_roots(sunrealtype t, N_Vector x, sunrealtype *g, void *user)
{
    dy_callbacks *rs = user;
    dy_events_roots(rs->m, t, NV_DATA_S(x), rs->p, rs->d, g);
    return 0;
}

int dy_ode_attach_roots(dy_stepper *s, const dy_model *m)
{
    const dy_stepper_ops *ops = s->ops;
    int *direction, flag;
    if (m->n_events == 0)
        return 0;
    direction = dy_events_directions(m);
    if (direction == NULL)
        return -1;
    flag = ops->root_init(s->mem, m->n_events, event_roots) != 0 ||
           ops->set_root_direction(s->mem, direction) != 0 ||
           ops->no_inactive_root_warn(s->mem) != 0;
    free(direction); /* the integrator keeps a copy */
    return flag ? -1 : 0;
}

int dy_ode_step_to(dy_stepper *s, double t, double stop, double *tret)
{
    const dy_stepper_ops *ops = s->ops;
    sunrealtype reached = *tret;
    int flag;
    if (s->recording != NULL)
        return dy_delays_step_to(s, t, stop, tret);
    ops->set_min_step(s->mem, DY_MIN_STEP_ULPS * DBL_EPSILON * fabs(*tret));
    ops->set_stop_time(s->mem, stop);
    ops->set_max_steps(s->mem, s->check_steps > 0 ? s->check_steps : DY_MAX_STEPS_PER_OUTPUT);
    flag = ops->evolve(s->mem, t, s->c.x, &reached, DY_NORMAL);
    *tret = reached;
    if (flag == DY_STEP_TOO_MUCH_WORK && s->check_steps > 0)
        return DY_STEP_CHECK;
    return flag == DY_STEP_ROOT || flag < 0 ? flag : DY_STEP_REACHED;
}

/* Stability limits measured where the steps are held by stability, on ROBER
 * (benchmarks/README.md): Dormand-Prince 5(4) 3.2, Verner 8(7) 5.9, Fehlberg
 * 7(8) 0.4 (its error estimate rejects steps long before it turns unstable);
 * the other orders' tables about 2. */
int dy_arkode_order(const dy_options *o, double *stability_limit)
{
    int order = o->erk_order;
#ifdef DY_HAVE_VERNER
    if (order == 0 || order == 8) {
        *stability_limit = 5.9;
        return 8;
    }
#endif
    if (order == 0)
        order = 5;
    *stability_limit = order == 5 ? 3.2 : order == 8 ? 0.4 : 2.0;
    return order;
}
