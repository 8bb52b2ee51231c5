/* dy_fmu_cvode.c - co-simulation steps of an FMU instance (dy_fmu.h) on the
 * executable's CVODE stepper (dy_cvode.c, dy_stepper.c): BDF with Newton, the
 * model's analytic Jacobian and the linear solver the simulation driver would
 * choose, root finding on the events' indicators, each event handled where
 * CVODE locates it and every time event and sample at its instant.
 *
 * Builds against SUNDIALS 6.x and 7.x (double precision).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dy_fmu.h"
#include "dy_ode.h"

struct dy_fmu_solver {
    dy_stepper stepper; /* stepper.c.x: the states CVODE integrates */
    dy_callbacks cb;
    int *roots; /* [n_events] the integrator's root info */
};

void dy_fmu_solver_free(dy_fmu *f)
{
    dy_fmu_solver *s = f->solver;
    if (s == NULL)
        return;
    if (s->stepper.ops != NULL)
        s->stepper.ops->free(&s->stepper);
    free(s->roots);
    free(s);
    f->solver = NULL;
}

/* CVODE BDF from f->x at f->t, at the experiment's tolerance; 0 or -1. */
static int solver_setup(dy_fmu_solver *s, dy_fmu *f)
{
    const dy_model *m = f->m;
    dy_options o;
    memset(&o, 0, sizeof o);
    o.rtol = f->rtol;
    o.atol = m->atol * (f->rtol / m->rtol);
    o.stop_time = INFINITY; /* each step sets its own (dy_ode_step_to) */
    o.linear_solver = (dy_linear_solver)m->linear_solver;
    dy_callbacks_init(&s->cb, m, f->p, f->d);
    s->roots = calloc((size_t)m->n_events + 1, sizeof *s->roots);
    if (s->roots == NULL)
        return -1;
    return dy_cvode_create(&s->stepper, m, &o, DY_METHOD_BDF, &s->cb, f->t, f->x);
}

static dy_fmu_status solver_create(dy_fmu *f)
{
    f->solver = calloc(1, sizeof *f->solver);
    if (f->solver == NULL)
        return dy_fmu_error(f, "%s: out of memory", f->m->name);
    if (solver_setup(f->solver, f) == 0)
        return DY_FMU_OK;
    dy_fmu_error(f, "%s: setting up CVODE failed%s%s", f->m->name,
                 f->solver->cb.message[0] ? ": " : "", f->solver->cb.message);
    dy_fmu_solver_free(f);
    return DY_FMU_ERROR;
}

/* CVODE starts again from f->x after an event or a change of the inputs. */
static dy_fmu_status restart(dy_fmu *f)
{
    dy_stepper *s = &f->solver->stepper;
    memcpy(NV_DATA_S(s->c.x), f->x, (size_t)f->m->n_states * sizeof *f->x);
    if (s->ops->reset(s->mem, f->t, s->c.x) == 0)
        return DY_FMU_OK;
    return dy_fmu_error(f, "%s: re-initialising CVODE at t = %.9g failed: %s", f->m->name,
                        f->t, f->solver->cb.message);
}

/* The rounds of the events at f->t until none fires again. */
static dy_fmu_status handle_events(dy_fmu *f, const int *roots, int *terminated)
{
    dy_fmu_events ev;
    do {
        if (dy_fmu_event_round(f, roots, &ev) != DY_FMU_OK)
            return DY_FMU_ERROR;
        roots = NULL;
    } while (ev.again);
    dy_fmu_event_done(f);
    *terminated = ev.terminate;
    return DY_FMU_OK;
}

/* Advances f to at most stop, CVODE stopping there exactly; *root set when it
 * stopped at a state event instead. */
static dy_fmu_status advance(dy_fmu *f, double stop, int *root)
{
    dy_fmu_solver *s = f->solver;
    double tret = f->t;
    int flag;
    s->cb.fault_row = -1;
    flag = dy_ode_step_to(&s->stepper, stop, stop, &tret);
    if (flag < 0) {
        char *name = s->stepper.ops->flag_name(flag);
        dy_fmu_error(f, "%s: CVODE failed at t = %.9g (%s): %s", f->m->name, tret, name,
                     s->cb.message);
        free(name);
        return DY_FMU_ERROR;
    }
    *root = flag == DY_STEP_ROOT;
    if (*root)
        s->stepper.ops->root_info(s->stepper.mem, s->roots);
    dy_fmu_set_time(f, *root ? tret : stop);
    dy_fmu_set_states(f, NV_DATA_S(s->stepper.c.x));
    return DY_FMU_OK;
}

/* Whether t is so close to end that CVODE cannot step between them. */
static int too_close(double t, double end)
{
    return end - t <= 1e-12 * (fabs(end) > 1.0 ? fabs(end) : 1.0);
}

dy_fmu_status dy_fmu_step(dy_fmu *f, double h, int *terminated)
{
    double end = f->t + h;
    int states = f->m->n_states > 0;
    *terminated = 0;
    if (states && (f->solver == NULL ? solver_create(f)
                                     : f->inputs_changed ? restart(f) : DY_FMU_OK) != DY_FMU_OK)
        return DY_FMU_ERROR;
    f->inputs_changed = 0;
    for (;;) {
        double next;
        int root = 0, timed;
        if (dy_fmu_due(f) && (handle_events(f, NULL, terminated) != DY_FMU_OK ||
                              (states && restart(f) != DY_FMU_OK)))
            return DY_FMU_ERROR;
        if (*terminated || too_close(f->t, end))
            break;
        timed = dy_fmu_next_time(f, &next) && next < end;
        if (!states || too_close(f->t, timed ? next : end))
            dy_fmu_set_time(f, timed ? next : end);
        else if (advance(f, timed ? next : end, &root) != DY_FMU_OK)
            return DY_FMU_ERROR;
        if (!root) {
            dy_fmu_observe(f); /* CVODE finds the crossings; this forgets the conditions */
            continue;
        }
        if (handle_events(f, f->solver->roots, terminated) != DY_FMU_OK ||
            restart(f) != DY_FMU_OK)
            return DY_FMU_ERROR;
        if (*terminated)
            break;
    }
    dy_fmu_set_time(f, *terminated ? f->t : end);
    return DY_FMU_OK;
}
