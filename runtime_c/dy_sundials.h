/* dy_sundials.h - what the SUNDIALS drivers (dy_cvode_main.c, dy_ida_main.c)
 * share beyond dy_driver.h: the context, the unknowns and the linear solver
 * (dense, band, or sparse KLU when built with DY_HAVE_KLU), what the callbacks saw, the error handler, the tolerances and the
 * failure report's common parts. The integrator-specific calls come in as
 * function pointers: CVODE's and IDA's getters and setters have the same
 * signatures.
 *
 * Builds against SUNDIALS 6.x and 7.x (double precision).
 */
#ifndef DY_SUNDIALS_H
#define DY_SUNDIALS_H

#include <nvector/nvector_serial.h>
#include <sundials/sundials_config.h>
#include <sunlinsol/sunlinsol_band.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_band.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include "dy_driver.h"

#if !defined(SUNDIALS_DOUBLE_PRECISION)
#error "dynco models use double: SUNDIALS must be built in double precision"
#endif

/* A sparse J's pattern: the model's nonzeros and every diagonal entry, a
 * structural zero where the model has none. CVODE adds the identity to J at
 * each linear setup; a diagonal missing from the pattern makes SUNDIALS
 * rebuild the whole matrix there (88 % of a 5000-unknown run). */
typedef struct {
    sunindextype *start; /* [n_states + 1] column starts */
    sunindextype *rows;  /* [nnz] ascending in each column */
    int *slot;           /* [jac_nnz]: where the model's nonzero k goes */
    sunindextype nnz;
} dy_sparse_pattern;

/* What the callbacks saw, for the failure report: the user data of both
 * integrators. */
typedef struct {
    const dy_model *m;
    const double *p;
    const double *d;          /* the discrete states, d[n_discrete] */
    int fault_row, fault_col; /* non-finite f[row] or J[row][col]; -1 none */
    double fault_time, fault_value;
    char message[DY_MESSAGE_SIZE]; /* the solver's last error message */
    double *jac_values; /* [jac_nnz]: where J's nonzeros are written (pattern
                         * order) before they are scattered into J */
    const dy_sparse_pattern *sparse; /* J's pattern when sparse, else NULL */
} dy_callbacks;

/* The context, the unknowns x (n_states) and the Newton iteration's linear
 * solver: its matrix J, the nonzeros' buffer and, for KLU, J's pattern. */
typedef struct {
    SUNContext ctx;
    N_Vector x;
    SUNMatrix J;
    SUNLinearSolver ls;
    double *values;
    dy_sparse_pattern sparse;
} dy_sundials;

/* The automatic choice (dy_linear_choice): dense up to DY_DENSE_MAX_STATES
 * unknowns, without an analytic Jacobian, or when more than
 * DY_SPARSE_MAX_DENSITY of the entries are nonzero; above, KLU when linked,
 * else band when the band LU's storage (2 lower + upper + 1 diagonals) is at
 * most DY_BAND_MAX_WIDTH of the unknowns. KLU is ahead of band even on the
 * chain's narrow band (lower 3, upper 1) from 100 unknowns: the distributions'
 * SUNDIALS, band LU included, is built unoptimised, SuiteSparse is not
 * (benchmarks/linear_solvers.py, benchmarks/README.md). */
#define DY_DENSE_MAX_STATES 50
#define DY_SPARSE_MAX_DENSITY 0.2
#define DY_BAND_MAX_WIDTH 0.1
/* Dense or band storage above this is refused before it is allocated. */
#define DY_MATRIX_MAX_BYTES 4.0e9

typedef int (*dy_counter)(void *mem, long *count);
typedef int (*dy_vector_getter)(void *mem, N_Vector v);
typedef int (*dy_scalar_tolerances)(void *mem, sunrealtype rtol, sunrealtype atol);
typedef int (*dy_vector_tolerances)(void *mem, sunrealtype rtol, N_Vector atol);

/* The integrator's counters for --stats, in the order they are printed. */
typedef struct {
    const char *evals; /* "rhs" or "residual" */
    dy_counter steps, evaluations, jacobians, setups, iterations, conv_fails,
        error_fails; /* jacobians NULL: 0, no linear solver */
    int (*order)(void *mem, int *order);
    int (*last_step)(void *mem, sunrealtype *h);
    const char *linear_solver; /* dy_linear_solver_name; NULL: not printed */
} dy_stats;

void dy_callbacks_init(dy_callbacks *rs, const dy_model *m, const double *p,
                       const double *d);
/* Records the first non-finite a[k], k < count; returns 1 if there is one:
 * recoverable, the solver retries with a smaller step. */
int dy_check_finite(dy_callbacks *rs, const double *a, int count, double t);

/* The context and x = x0; 0 or -1. */
int dy_sundials_create(dy_sundials *s, int n, const double *x0);
/* Whether the linear solver cannot be had (KLU not linked, or asked for
 * without the model's Jacobian; a dense or band matrix above
 * DY_MATRIX_MAX_BYTES): 1, said on stderr with a hint, before any allocation. */
int dy_linear_refused(const dy_model *m, dy_linear_solver choice);
/* The matrix and linear solver for x as chosen (DY_LINEAR_AUTO: by
 * dy_linear_choice); 0 or -1. Sets rs->jac_values and rs->sparse. */
int dy_sundials_linear(dy_sundials *s, const dy_model *m, dy_linear_solver choice,
                       dy_callbacks *rs);
/* "dense", "band", "klu", or "none" (no Newton iteration). */
const char *dy_linear_solver_name(const dy_sundials *s);
/* The solver DY_LINEAR_AUTO picks for m. */
dy_linear_solver dy_linear_choice(const dy_model *m);
/* Where the model writes J's jac_nnz nonzeros (pattern order):
 * rs->jac_values. */
double *dy_jacobian_values(const dy_callbacks *rs, SUNMatrix J);
/* J from the values dy_jacobian_values gave; checks them: returns 0, or 1 at
 * a non-finite one (recorded; recoverable). */
int dy_jacobian_store(dy_callbacks *rs, SUNMatrix J, double t);
void dy_sundials_free(dy_sundials *s);

/* DY_KEEP_ERRORS(mem, ctx, rs, set_handler): the solver's errors kept in
 * rs->message for the one-line report instead of printed as they happen; 0 or
 * -1. set_handler is CVodeSetErrHandlerFn or IDASetErrHandlerFn (SUNDIALS 6;
 * SUNDIALS 7 handles errors per context). */
#if SUNDIALS_VERSION_MAJOR >= 7
#define DY_NO_COMM SUN_COMM_NULL
int dy_keep_errors(SUNContext ctx, dy_callbacks *rs);
#define DY_KEEP_ERRORS(mem, ctx, rs, set_handler) dy_keep_errors(ctx, rs)
#else
#define DY_NO_COMM NULL
/* warnings printed, errors kept; user is a dy_callbacks */
void dy_error_handler(int code, const char *module, const char *function,
                      char *msg, void *user);
#define DY_KEEP_ERRORS(mem, ctx, rs, set_handler) \
    ((set_handler)((mem), dy_error_handler, (rs)) == 0 ? 0 : -1)
#endif

/* rtol and atol, atol scaled per unknown by the model's nominal values. */
int dy_set_tolerances(void *mem, const dy_model *m, const dy_sundials *s,
                      const dy_options *o,
                      dy_scalar_tolerances scalar, dy_vector_tolerances vector);
/* The unknown with the largest weighted local error after a step, or -1. */
int dy_worst_local_error(void *mem, const dy_sundials *s, dy_counter steps,
                         dy_vector_getter weights, dy_vector_getter errors);
/* "dynco: <what> at t = T (FLAG): message"; frees flag_name (malloc'ed by
 * the solver's GetReturnFlagName). The caller ends the line. */
void dy_report_start(const dy_callbacks *rs, const char *what, double t,
                     char *flag_name);
void dy_print_stats(void *mem, const dy_stats *stats);

#endif /* DY_SUNDIALS_H */
