/* dy_ode.h - the ODE executable's run, whichever integrator steps it: the
 * output grid with its samples and events, the callbacks every integrator
 * takes (right-hand side, event indicators), the failure report, and the
 * choice of method (`auto`, docs/model-format.md) with its switch to BDF.
 *
 * An integrator is a dy_stepper: CVODE BDF and Adams (dy_cvode.c), ARKODE's
 * explicit Runge-Kutta methods (dy_arkode.c), and for a DAE IDA (dy_ida.c);
 * what every stepper shares is dy_stepper.c's, which an FMU's co-simulation
 * steps use too (dy_fmu_cvode.c). The executable's main picks the steppers
 * (dy_cvode_main.c, dy_ida_main.c) and hands them to dy_ode_simulate.
 *
 * Builds against SUNDIALS 6.x and 7.x (double precision).
 */
#ifndef DY_ODE_H
#define DY_ODE_H

#include <sundials/sundials_nonlinearsolver.h>

#include "dy_events.h"
#include "dy_sundials.h"

/* what advance (dy_ode.c) makes of the integrator's return flag */
#define DY_STEP_REACHED 0
#define DY_STEP_ROOT 2 /* CV_ROOT_RETURN, ARK_ROOT_RETURN and IDA_ROOT_RETURN */
/* auto: the non-stiff method took check_steps steps in this call and wants
 * its stiffness checked before it goes on */
#define DY_STEP_CHECK 3
/* CV_TOO_MUCH_WORK and ARK_TOO_MUCH_WORK */
#define DY_STEP_TOO_MUCH_WORK (-1)
/* CV_NORMAL and ARK_NORMAL: to the output time, interpolated */
#define DY_NORMAL 1

typedef struct dy_stepper dy_stepper;
typedef int (*dy_root_fn)(sunrealtype t, N_Vector x, sunrealtype *g, void *user);

/* An integrator's calls; CVODE's and ARKODE's ERKStep have the same
 * signatures and return flags (above), IDA's where it needs x' are wrapped. */
typedef struct {
    const char *name; /* "CVODE", "ARKODE" or "IDA", for messages */
    int (*set_min_step)(void *mem, sunrealtype h);
    int (*set_stop_time)(void *mem, sunrealtype t);
    int (*set_max_steps)(void *mem, long count);
    int (*evolve)(void *mem, sunrealtype t, N_Vector x, sunrealtype *tret, int task);
    /* from the current x at t, after an event or a sample changed the model */
    int (*reset)(void *mem, sunrealtype t, N_Vector x);
    int (*root_init)(void *mem, int count, dy_root_fn g);
    int (*set_root_direction)(void *mem, int *direction);
    int (*no_inactive_root_warn)(void *mem);
    int (*root_info)(void *mem, int *roots);
    char *(*flag_name)(long flag);
    dy_counter steps;
    int (*last_step)(void *mem, sunrealtype *h);
    dy_vector_getter weights, local_errors;
    /* whether failure flag says a non-stiff method met stiffness */
    int (*stiff_failure)(const dy_stepper *s, int flag);
    void (*print_stats)(const dy_stepper *s);
    void (*free)(dy_stepper *s);
    /* a failure report's causes after "dynco: <what> at t = ... (FLAG): ...";
     * NULL: an ODE's (the derivative or Jacobian entry, the largest local error) */
    void (*report_cause)(const dy_stepper *s, const dy_callbacks *rs);
    /* what a failed reset is reported as, before "after the event/sample" */
    const char *reset_failure;
    dy_counter rhs_evals; /* NULL: auto counts steps instead */
} dy_stepper_ops;

struct dy_stepper {
    const dy_stepper_ops *ops;
    dy_sundials c; /* c.x: the states */
    void *mem;
    SUNNonlinearSolver nls;
    int method; /* dy_method (dy_model.h) */
    /* > 0: advance returns DY_STEP_CHECK after this many steps in one call */
    long check_steps;
    /* the events' hooks (a DAE's: the unknowns made consistent after actions,
     * which then also restarts the integrator); an ODE's all NULL */
    dy_event_hooks hooks;
    void *data; /* the stepper's own (IDA's x') */
    /* non-NULL: the model has delay lines (dy_delays.h), every step is
     * recorded; the callbacks' model, parameters and discrete states */
    const dy_callbacks *recording;
};

/* Creates a stepper of the method from x0 at t0: 0, -1 (set-up failed), or
 * an exit status already reported (no consistent initial values); call
 * s->ops->free either way. rs is every callback's user data. */
typedef int (*dy_stepper_create)(dy_stepper *s, const dy_model *m, const dy_options *o,
                                 int method, dy_callbacks *rs, double t0,
                                 const double *x0);

/* CVODE BDF or Adams, and ARKODE ERK (order o->erk_order), from x0 at t0;
 * 0 or -1 (call s->ops->free either way). rs is every callback's user data. */
int dy_cvode_create(dy_stepper *s, const dy_model *m, const dy_options *o,
                    int method, dy_callbacks *rs, double t0, const double *x0);
int dy_arkode_create(dy_stepper *s, const dy_model *m, const dy_options *o,
                     dy_callbacks *rs, double t0, const double *x0);
/* The order of the table dy_arkode_create sets for o, and the stability limit
 * of its steps: the largest |h lambda| on the negative real axis it takes
 * (dy_stepper.c's, not dy_arkode.c's: the run in dy_ode.c asks for it, and the
 * DAE executable links that run without ARKODE). */
int dy_arkode_order(const dy_options *o, double *stability_limit);
/* Verner's 8(7) pair, dy_arkode_create's default table where SUNDIALS has it */
#if SUNDIALS_VERSION_MAJOR > 6 || (SUNDIALS_VERSION_MAJOR == 6 && SUNDIALS_VERSION_MINOR >= 7)
#define DY_HAVE_VERNER 1
#endif
/* IDA BDF for a DAE (m->residual), its unknowns made consistent at t0. */
int dy_ida_create(dy_stepper *s, const dy_model *m, const dy_options *o, int method,
                  dy_callbacks *rs, double t0, const double *x0);

/* The executable's run (dy_driver_simulate's) on the steppers create makes:
 * rows on the output grid, samples and events between them, `auto`'s choice
 * of method. Returns an exit status. */
int dy_ode_simulate(const dy_model *m, const dy_options *o, double *p, FILE *out,
                    dy_stepper_create create);

/* The right-hand side every integrator takes (CVRhsFn and ARKRhsFn are the
 * same type); user is a dy_callbacks. */
int dy_ode_rhs(sunrealtype t, N_Vector x, N_Vector xdot, void *user);
/* Root finding on the model's event indicators, each in its own direction;
 * 0 or -1. */
int dy_ode_attach_roots(dy_stepper *s, const dy_model *m);
/* One call of the integrator: to t, never beyond stop; *tret where it
 * stopped (in: where it starts). Returns DY_STEP_REACHED, DY_STEP_ROOT,
 * DY_STEP_CHECK (after s->check_steps steps, if set) or a failure flag. */
int dy_ode_step_to(dy_stepper *s, double t, double stop, double *tret);

#endif /* DY_ODE_H */
