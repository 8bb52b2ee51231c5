/* dy_model.h - the contract between a generated <m>_model.c and the
 * hand-written simulation drivers in runtime_c/: dy_cvode_main.c for an ODE
 * (rhs set), dy_ida_main.c for a DAE (residual set).
 *
 * A generated model file fills one dy_model descriptor by designated initializers
 * and exposes it through dy_main_model(): a field it leaves out is 0 or NULL, which
 * each field's comment says how to read. Every function takes caller-owned arrays;
 * none allocates.
 */
#ifndef DY_MODEL_H
#define DY_MODEL_H

#ifdef __cplusplus
extern "C" {
#endif

/* What a model's torn nonlinear loops (dy_newton.h) keep between calls of its
 * functions. The driver sets the Newton tolerances and reads and clears `failed`. */
typedef struct dy_loops {
    double rtol, atol;  /* a Newton step below rtol |z_i| + atol has converged */
    int failed;         /* 0, or 1 + the first loop whose iteration failed */
    double failed_time; /* the t of that call */
    double *guess;      /* every loop's last solution, the next call's first guess */
    int *solved;        /* [n_loops]: 0 until the loop has converged (guess: start values) */
} dy_loops;

/* What a variable is, and where its slot points (the storage layout every target shares). */
typedef enum dy_kind {
    DY_STATE,        /* x[slot]                                                */
    DY_PARAMETER,    /* p[slot]                                                */
    DY_INPUT,        /* the input at slot: p[n_params + slot] in the simulation */
    DY_DISCRETE,     /* d[slot]: the discrete states' own array (n_discrete)   */
    DY_RECORDED,     /* y[slot] of columns(): a top-level output (slot <
                      * n_outputs) or an algebraic variable                    */
    DY_DERIVATIVE    /* xdot[slot] of rhs(): the derivative of state slot       */
} dy_kind;

/* One variable as a tool that reads or sets it by value reference (FMI) needs it. */
typedef struct dy_variable {
    const char *name;              /* flattened dotted name; a derivative's: der(x) */
    unsigned int value_reference;  /* unique, from 1 (0 is time's); the same in every
                                    * target's header (<M>_VR_<kind>_<name>)          */
    dy_kind kind;
    int slot;
    const char *unit;              /* as declared, in SI; NULL: none declared        */
    double start;                  /* the declared value, when has_start             */
    int has_start;                 /* 0: computed from parameters or at run time (a
                                    * parameter without one is FMI's calculatedParameter) */
} dy_variable;

/* The integration methods of an ODE (dy_ode.h): CVODE BDF with Newton and the
 * dense solver, CVODE Adams with fixed-point iterations, ARKODE explicit
 * Runge-Kutta, or the one of those the stiffness estimate picks. */
typedef enum dy_method {
    DY_METHOD_BDF,
    DY_METHOD_ADAMS,
    DY_METHOD_ERK,
    DY_METHOD_AUTO
} dy_method;

typedef struct dy_model {
    const char *name;
    int n_states;
    /* p holds the parameters, at the slots every target gives them (independent
     * ones first, then dependent ones), then the inputs, which a simulation holds
     * constant; discrete states have their own array d (below) */
    int n_params;
    int n_inputs;
    int n_columns;   /* CSV columns after time: outputs, states, variables  */
    /* the --param settable entries of p, in declaration order: p[free_params[i]];
     * free_params NULL: the first n_free_params */
    int n_free_params;
    const int *free_params;

    const char *const *state_names;   /* [n_states], flattened dotted names */
    const char *const *param_names;   /* [n_params + n_inputs]               */
    const double *param_defaults;     /* [n_params + n_inputs]; dependent ones unused */
    const char *const *column_names;  /* [n_columns]                         */

    /* experiment defaults, overridable on the command line */
    double stop_time;
    double rtol;
    double atol;
    double output_interval;
    int method;                       /* dy_method: the experiment's solver  */

    /* the dependent entries of p from the settable ones */
    void (*dependent_params)(double *p);
    /* x0[n_states] at the start time 0 */
    void (*start)(const double *p, double *x0);
    /* xdot[n_states] = f(t, x, p) */
    void (*rhs)(double t, const double *x, const double *p, double *xdot);
    /* J = df/dx by its structural nonzeros: J[k], k < jac_nnz, is entry
     * (jac_row[k], j) for jac_column_start[j] <= k < jac_column_start[j + 1]
     * (below); the driver puts them into a dense, band or sparse matrix. NULL:
     * the solver takes difference quotients */
    void (*jac)(double t, const double *x, const double *p, double *J);
    /* y[n_columns]: the CSV row after time */
    void (*columns)(double t, const double *x, const double *p, double *y);

    /* [n_states] or NULL (all 1): state i gets absolute tolerance
     * atol * state_nominal[i], like Modelica's nominal attribute, so states
     * in Pa and in m can share one --atol */
    const double *state_nominal;

    /* largest step CVODE may take; 0: no limit */
    double max_step;

    /* Discrete states, piecewise constant, live in an array of their own,
     * d[n_discrete], which the caller allocates next to x and p. A model with
     * discrete states gives rhs_d, jac_d and columns_d, which read d, in place
     * of rhs, jac and columns (those are then NULL); a model without leaves
     * every field of this part 0 or NULL, so its file is what it was before d.
     *
     * d holds the sampled states first, then the discrete variables of events.
     * Samples are at t_k = k * base_period for k = 1, 2, ... (base_period 0: no
     * samples); sampled d[j] is updated at the ticks k that are multiples of
     * discrete_every[j]. */
    int n_discrete;
    double base_period;
    const int *discrete_every;        /* [the sampled states]                */
    /* d[n_discrete]: the start values, from the parameters and inputs */
    void (*discrete_start)(const double *p, double *d);
    /* at the sample t = tick * base_period: computes every next value from the
     * current t, x, p and d first, then writes those due at this tick */
    void (*discrete_update)(double t, const double *x, const double *p, double *d,
                            long tick);
    void (*rhs_d)(double t, const double *x, const double *p, const double *d,
                  double *xdot);
    void (*jac_d)(double t, const double *x, const double *p, const double *d,
                  double *J);
    void (*columns_d)(double t, const double *x, const double *p, const double *d,
                      double *y);

    /* Events: n_events `when` clauses, read with the d above. Event k's condition
     * holds where event_direction[k] * g[k] > 0 (>= 0 where event_inclusive[k]),
     * g from event_indicators, and it fires when it starts to hold: a timed event
     * (event_timed[k]) at the instant event_times gives it, the others where root
     * finding locates the crossing of g[k]. event_action applies event k's
     * assignments to x and d; pre_x, pre_d hold the values just before the event.
     * event_stop[k]: the run ends at the event. event_switch[k] (NULL: none):
     * event k flips the branch of a switching function (min, max, abs, sign,
     * if_else); after it the new branch must move away from the switching
     * surface, or the run stops as a sliding mode. n_events 0: the rest unused. */
    int n_events;
    const int *event_direction;       /* [n_events] +1 or -1                 */
    const int *event_inclusive;       /* [n_events]                          */
    const int *event_timed;           /* [n_events]                          */
    const int *event_stop;            /* [n_events]                          */
    const int *event_switch;          /* [n_events] or NULL                  */
    const char *const *event_names;   /* [n_events] the clause and its file:line:col */
    void (*event_indicators)(double t, const double *x, const double *p,
                             const double *d, double *g);
    void (*event_times)(const double *p, const double *d, double *times);
    void (*event_action)(int k, double t, double *x, const double *p, double *d,
                         const double *pre_x, const double *pre_d);

    /* the first n_outputs columns are the model's top-level outputs; with
     * --outputs-only the driver writes just those */
    int n_outputs;

    /* The structural nonzeros of jac's or residual_jac's J, by compressed sparse
     * columns: the rows of column j, ascending, are jac_row[jac_column_start[j] ..
     * jac_column_start[j + 1]), and jac_nnz = jac_column_start[n_states]. NULL when
     * jac and residual_jac are NULL. */
    int jac_nnz;
    const int *jac_column_start;      /* [n_states + 1]                      */
    const int *jac_row;               /* [jac_nnz]                           */

    /* Nonlinear algebraic loops, torn and solved by Newton's method inside rhs and
     * columns; n_loops 0: none, the rest NULL. loop_messages[i] locates loop i in the
     * model file ("file:line:col: error: Newton iteration for ..."), for the driver to
     * complete with " did not converge at t = ...". */
    int n_loops;
    dy_loops *loops;
    const char *const *loop_messages; /* [n_loops]                          */
    /* the length of loops->guess: an FMU instance keeps its own guesses (dy_fmu.c) */
    int n_loop_guesses;

    /* every variable with a value reference, in reference order */
    int n_variables;
    const dy_variable *variables;     /* [n_variables]                       */

    /* A DAE for IDA: F(t, x, xp) = 0 in the n_states unknowns x, of which the
     * first n_differential are differential (xp their derivatives) and the rest
     * algebraic (their xp unused); rhs and jac are NULL, and start() gives every
     * unknown's start value or guess. residual (and residual_d) NULL: an ODE. */
    int n_differential;
    void (*residual)(double t, const double *x, const double *xp, const double *p,
                     double *r);
    /* J = dF/dx + cj dF/dxp by its structural nonzeros, as jac's J above */
    void (*residual_jac)(double t, const double *x, const double *xp,
                         const double *p, double cj, double *J);
    /* A DAE with discrete states or events (n_discrete > 0) gives these, which
     * read d, in place of residual and residual_jac (then NULL) */
    void (*residual_d)(double t, const double *x, const double *xp, const double *p,
                       const double *d, double *r);
    void (*residual_jac_d)(double t, const double *x, const double *xp,
                           const double *p, const double *d, double cj, double *J);
    /* [n_states]: 1 where start() gives a declared start value of an algebraic
     * unknown (a state the constraints determine): the driver warns when the
     * consistent initial values differ from it */
    const int *declared_start;
    /* 1: the DAE comes from index reduction; its algebraic unknowns (dummy
     * derivatives, states the constraints determine) follow from the states and
     * are left out of IDA's local error test, whose weights they would distort */
    int reduced_index;

    /* the experiment's linear solver for the Newton iteration, a dy_linear_solver
     * (dy_driver.h): 0 automatic, 1 dense, 2 band, 3 sparse KLU; --linear-solver
     * overrides it */
    int linear_solver;

    /* Transport delays (dy_delay.h): n_delays lines whose histories rhs and
     * columns read; delay_record appends every line's input at (t, x) (0, or -1:
     * out of memory), delay_times gives each line's T, then its T_max
     * ([2 n_delays]), delay_texts the calls as written. n_delays 0: the rest
     * unused. */
    int n_delays;
    struct dy_delay *delays;          /* [n_delays]                          */
    int (*delay_record)(double t, const double *x, const double *p, const double *d);
    void (*delay_times)(const double *p, double *times);
    const char *const *delay_texts;   /* [n_delays]                          */
} dy_model;

/* Defined by the generated <m>_model.c. */
const dy_model *dy_main_model(void);

#ifdef __cplusplus
}
#endif

#endif /* DY_MODEL_H */
