/* dy_fmu.h - one FMU instance over a generated dy_model (dy_model.h): what the
 * FMI glue (dy_fmi2.c, dy_fmi3.c) needs beyond the descriptor, independent of the FMI
 * version. Variables are read and set by the value references of the one
 * storage layout (dy_variable); derivatives, recorded columns and indicators
 * are computed when asked for, from the instance's t, x, p and d; events fire
 * as in the simulation driver (dy_ode.c): when their conditions start
 * to hold, a timed one at its instant, the sampled states at each tick.
 *
 * Co-simulation (dy_fmu_step) integrates on the simulation's CVODE stepper
 * (dy_ode.h, dy_fmu_cvode.c), or with `--method` on the embedded fixed-step
 * loop (the generated <stem>_fmu_step.c, compiler/targets/fmu/fixed_step.py).
 */
#ifndef DY_FMU_H
#define DY_FMU_H

#include <stddef.h>

#include "dy_events.h"
#include "dy_model.h"

/* the status of every call, ordered as FMI's: ok < warning < discard < error */
typedef enum { DY_FMU_OK, DY_FMU_WARNING, DY_FMU_DISCARD, DY_FMU_ERROR } dy_fmu_status;

/* Where the instance's messages go (the FMI logger); error: 1 for an error. */
typedef void (*dy_fmu_logger)(void *env, int error, const char *message);

/* What one round of event handling (dy_fmu_event_round) reports. */
typedef struct {
    int again;          /* another round is needed at this instant */
    int terminate;      /* a stop: true event fired */
    int states_changed; /* an action set a continuous state */
    int has_next_time;  /* next_time holds the next time event or sample */
    double next_time;
} dy_fmu_events;

typedef struct dy_fmu_solver dy_fmu_solver; /* co-simulation's CVODE (dy_fmu_cvode.c) */

/* Where an instance is in FMI's state machine (both versions). */
typedef enum {
    DY_FMU_INSTANTIATED, DY_FMU_INITIALIZING, DY_FMU_EVENT_MODE, DY_FMU_CONTINUOUS_MODE,
    DY_FMU_TERMINATED
} dy_fmu_phase;
#define DY_FMU_IN(phase) (1u << (phase))
#define DY_FMU_ANY_PHASE 0x1fu

typedef struct {
    const dy_model *m;
    dy_fmu_logger log;
    void *log_env;
    double t;
    double *x, *p, *d;          /* [n_states] [n_params + n_inputs] [n_discrete] */
    double *xdot, *y, *g, *J;   /* computed: [n_states] [n_columns] [n_events], and J
                                 * the Jacobian's nonzeros (at most n*n) */
    double *pre_x, *pre_d, *times, *fired_time, *g_scale; /* events' work arrays */
    unsigned char *holds, *fired, *state_set;   /* [n_events] [n_events] [n_states +
                                                 * n_discrete] */
    double *guess;              /* [n_loop_guesses] the torn loops' last solutions */
    int *solved;                /* [n_loops]: the loops' convergence (dy_loops) */
    size_t n_reals, n_flags;    /* the lengths of the blocks x and holds begin */
    int xdot_valid, y_valid;    /* xdot, y are those of the current t, x, p, d */
    int round;                  /* rounds of actions at this instant */
    long tick;                  /* the next sample is at tick * base_period */
    double rtol;                /* the integrator's tolerance (setup experiment) */
    int inputs_changed;         /* since the last co-simulation step */
    dy_events switches;         /* the run's event logic (dy_events.h): switches
                                 * settled at the start and after each sample */
    int has_switches;           /* switches was created (dy_fmu_initialize) */
    dy_fmu_solver *solver;      /* co-simulation only; NULL before the first step */
    dy_fmu_phase phase;
    int co_simulation;
    int terminated;             /* co-simulation: a stop event ended the run */
} dy_fmu;

/* The model description's guid, generated beside the model (<stem>_fmi.c). */
extern const char dy_fmu_guid[];

/* A new instance at its start values (parameters at their defaults); NULL when
 * out of memory. */
dy_fmu *dy_fmu_create(const dy_model *m, dy_fmu_logger log, void *log_env);
void dy_fmu_free(dy_fmu *f);
/* Back to the state dy_fmu_create gave. */
void dy_fmu_reset(dy_fmu *f);
/* Logs an error (a printf format) and returns DY_FMU_ERROR. */
dy_fmu_status dy_fmu_error(const dy_fmu *f, const char *format, ...);

/* The end of initialisation: the dependent parameters, the discrete and the
 * continuous start values (keeping the states set since), and which event
 * conditions hold at the start (they do not fire). */
dy_fmu_status dy_fmu_initialize(dy_fmu *f);

/* The model's torn loops (dy_model.h's one dy_loops) work on f's own guesses at f's
 * tolerances until another instance binds its own: every call that may evaluate the
 * model binds first (dy_fmu_check), so instances may be used interleaved. */
void dy_fmu_bind_loops(dy_fmu *f);

/* The variable with value reference vr, or NULL (logged). */
const dy_variable *dy_fmu_variable(const dy_fmu *f, unsigned int vr);
dy_fmu_status dy_fmu_get(dy_fmu *f, unsigned int vr, double *value);
/* Sets a free parameter, an input, a state or a discrete state; initializing:
 * parameters may be set (before dy_fmu_initialize). */
dy_fmu_status dy_fmu_set(dy_fmu *f, unsigned int vr, double value, int initializing);

void dy_fmu_set_time(dy_fmu *f, double t);
void dy_fmu_set_states(dy_fmu *f, const double *x);
/* xdot of the current values, computed once per change. */
dy_fmu_status dy_fmu_derivatives(dy_fmu *f, const double **xdot);
/* The events' indicators; a timed event's is held at 1 (FMI schedules it by
 * its time instead). */
void dy_fmu_indicators(dy_fmu *f, double *g);
/* After calls of the model that may run torn loops: an error (logged) when a
 * Newton iteration failed. */
dy_fmu_status dy_fmu_loops_checked(const dy_fmu *f);
/* dv_unknown = J dv_known (dy_fmu_directional.c): unknowns derivatives, recorded
 * variables (outputs) or states, knowns states or inputs. Derivatives with
 * respect to states alone multiply the model's analytic Jacobian; any other
 * pair is a central difference quotient along dv_known. */
dy_fmu_status dy_fmu_directional(dy_fmu *f, const unsigned int *unknowns, size_t n_unknowns,
                                 const unsigned int *knowns, size_t n_knowns,
                                 const double *dv_known, double *dv_unknown);

/* One round of event handling at f->t: the first round of an instant fires
 * the events whose conditions started to hold (roots: CVODE's root info, or
 * NULL), the timed events due and the sample due; later rounds those the
 * previous actions made hold. Errors on chattering. */
dy_fmu_status dy_fmu_event_round(dy_fmu *f, const int *roots, dy_fmu_events *out);
/* After an integrator step: forgets the conditions seen clearly false;
 * returns 1 when a condition started to hold without an event (missed). */
int dy_fmu_observe(dy_fmu *f);
/* Ends the instant: the next round is the first of a new one. */
void dy_fmu_event_done(dy_fmu *f);
/* Whether a time event or a sample is due at f->t. */
int dy_fmu_due(const dy_fmu *f);
/* The next time event or sample after f->t; 0 when there is none. */
int dy_fmu_next_time(const dy_fmu *f, double *next);

/* ---- what the FMI functions of both versions do (dy_fmu.c) ----------------
 * Each checks the phase first: an error, logged with the function's name,
 * unless f is in one of the allowed phases (a mask of DY_FMU_IN bits). The
 * arrays of states, derivatives, nominals and indicators must have the
 * model's length n. */
dy_fmu_status dy_fmu_check(dy_fmu *f, unsigned allowed, const char *function);
dy_fmu_status dy_fmu_enter_initialization(dy_fmu *f, int tolerance_defined, double tolerance,
                                          double start_time);
dy_fmu_status dy_fmu_exit_initialization(dy_fmu *f);
dy_fmu_status dy_fmu_enter_event_mode(dy_fmu *f);
dy_fmu_status dy_fmu_enter_continuous_mode(dy_fmu *f);
dy_fmu_status dy_fmu_terminate(dy_fmu *f);
dy_fmu_status dy_fmu_restart(dy_fmu *f); /* FMI's reset */
dy_fmu_status dy_fmu_get_values(dy_fmu *f, const unsigned int *vr, size_t n, double *values);
dy_fmu_status dy_fmu_set_values(dy_fmu *f, const unsigned int *vr, size_t n,
                                const double *values);
dy_fmu_status dy_fmu_new_time(dy_fmu *f, double t);
dy_fmu_status dy_fmu_get_states(dy_fmu *f, double *x, size_t n);
dy_fmu_status dy_fmu_put_states(dy_fmu *f, const double *x, size_t n);
dy_fmu_status dy_fmu_get_derivatives(dy_fmu *f, double *xdot, size_t n);
dy_fmu_status dy_fmu_get_nominals(dy_fmu *f, double *nominal, size_t n);
dy_fmu_status dy_fmu_get_indicators(dy_fmu *f, double *g, size_t n);
dy_fmu_status dy_fmu_get_directional(dy_fmu *f, const unsigned int *unknowns,
                                     size_t n_unknowns, const unsigned int *knowns,
                                     size_t n_knowns, const double *seed, double *sensitivity);
/* A round of event handling in event mode, the instant ended when it settles. */
dy_fmu_status dy_fmu_update(dy_fmu *f, dy_fmu_events *ev);
/* After an integrator step: *enter_event_mode when a condition started to hold. */
dy_fmu_status dy_fmu_completed_step(dy_fmu *f, int *enter_event_mode);
/* A co-simulation step from t (dy_fmu_step); after a stop event every further
 * step does nothing, *terminated set. */
dy_fmu_status dy_fmu_do_step(dy_fmu *f, double t, double h, int *terminated);

/* ---- the FMU state (dy_fmu_state.c): FMI's get, set, free and serialise ----
 * A state is one block of bytes, also its serialised form; *state NULL: a new
 * one is allocated, else the one given is overwritten. Saving and restoring
 * restart co-simulation's CVODE at the state's t and x, so that a run continued
 * from a state repeats the steps of the run that saved it. */
dy_fmu_status dy_fmu_get_state(dy_fmu *f, void **state);
dy_fmu_status dy_fmu_set_state(dy_fmu *f, const void *state);
dy_fmu_status dy_fmu_free_state(dy_fmu *f, void **state);
dy_fmu_status dy_fmu_state_size(dy_fmu *f, const void *state, size_t *size);
dy_fmu_status dy_fmu_serialize_state(dy_fmu *f, const void *state, unsigned char *bytes,
                                     size_t size);
dy_fmu_status dy_fmu_deserialize_state(dy_fmu *f, const unsigned char *bytes, size_t size,
                                       void **state);

/* Co-simulation: integrates from f->t to f->t + h with CVODE, handling the
 * events on the way (dy_fmu_cvode.c); *terminated set when a stop event fired. */
dy_fmu_status dy_fmu_step(dy_fmu *f, double h, int *terminated);
void dy_fmu_solver_free(dy_fmu *f);

/* ---- the entry points this FMU does not provide, in either version ----
 * dy_fmu_not_provided: an error (logged with the function's name unless f is
 * NULL). dy_fmu_no_values: a getter or setter of a type without variables
 * (every variable is a real): ok for no values, else an error. */
dy_fmu_status dy_fmu_not_provided(const dy_fmu *f, const char *function);
dy_fmu_status dy_fmu_no_values(const dy_fmu *f, size_t n, const char *function,
                               const char *real_type);
/* Their FMI functions, one line each: params is the parenthesised parameter
 * list (the instance named i, the count of values nvr), unused the parameters
 * they ignore, as (void)a; (void)b. The FMI file defines DY_FMI_STATUS (its
 * status type), DY_FMI_REAL (its real type's name), STATUS[] and fmu_of. */
#define DY_FMI_NOT_PROVIDED(name, params, unused)                                  \
    DY_FMI_STATUS name params                                                      \
    {                                                                              \
        unused;                                                                    \
        return STATUS[dy_fmu_not_provided(fmu_of(i), #name)];                      \
    }
#define DY_FMI_NO_VALUES(name, params, unused)                                     \
    DY_FMI_STATUS name params                                                      \
    {                                                                              \
        unused;                                                                    \
        return STATUS[dy_fmu_no_values(fmu_of(i), nvr, #name, DY_FMI_REAL)];       \
    }

#endif /* DY_FMU_H */
