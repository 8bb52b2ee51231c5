/* dy_sundials.c - the SUNDIALS parts the drivers share (dy_sundials.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "dy_nvector.h"
#include "dy_sundials.h"

#ifdef DY_HAVE_KLU
#include <sunlinsol/sunlinsol_klu.h>
#endif

/* CV_WARNING and IDA_WARNING: the code SUNDIALS 6 gives a warning */
#define SOLVER_WARNING 99

void dy_callbacks_init(dy_callbacks *rs, const dy_model *m, const double *p,
                       const double *d)
{
    memset(rs, 0, sizeof *rs);
    rs->m = m;
    rs->p = p;
    rs->d = d;
    rs->fault_row = -1;
}

int dy_check_finite(dy_callbacks *rs, const double *a, int count, double t)
{
    int k;
    for (k = 0; k < count; ++k) {
        if (!isfinite(a[k])) {
            rs->fault_row = k;
            rs->fault_col = -1;
            rs->fault_time = t;
            rs->fault_value = a[k];
            return 1;
        }
    }
    return 0;
}

int dy_sundials_create(dy_sundials *s, int n, const double *x0)
{
    memset(s, 0, sizeof *s);
    if (SUNContext_Create(DY_NO_COMM, &s->ctx) != 0)
        return -1;
    s->x = N_VNew_Serial(n, s->ctx);
    if (s->x == NULL)
        return -1;
    dy_fast_vector(s->x);
    memcpy(NV_DATA_S(s->x), x0, (size_t)n * sizeof *x0);
    return 0;
}

static int has_pattern(const dy_model *m)
{
    return m->jac_column_start != NULL;
}

/* The largest row - col (lower) and col - row (upper) of a nonzero; without
 * a pattern, the full matrix's. */
static void bandwidths(const dy_model *m, sunindextype *lower, sunindextype *upper)
{
    int j, k;
    *lower = *upper = has_pattern(m) ? 0 : m->n_states - 1;
    for (j = 0; has_pattern(m) && j < m->n_states; ++j)
        for (k = m->jac_column_start[j]; k < m->jac_column_start[j + 1]; ++k) {
            if (m->jac_row[k] - j > *lower)
                *lower = m->jac_row[k] - j;
            if (j - m->jac_row[k] > *upper)
                *upper = j - m->jac_row[k];
        }
}

/* A band matrix's entries per column: lower + upper + 1 diagonals and the
 * LU's fill of lower more above them. */
static double band_columns(const dy_model *m)
{
    sunindextype lower, upper;
    bandwidths(m, &lower, &upper);
    return (double)(2 * lower + upper + 1);
}

dy_linear_solver dy_linear_choice(const dy_model *m)
{
    double n = m->n_states;
    if (!has_pattern(m) || m->n_states <= DY_DENSE_MAX_STATES ||
        m->jac_nnz > DY_SPARSE_MAX_DENSITY * n * n)
        return DY_LINEAR_DENSE;
#ifdef DY_HAVE_KLU
    return DY_LINEAR_KLU;
#else
    return band_columns(m) <= DY_BAND_MAX_WIDTH * n ? DY_LINEAR_BAND : DY_LINEAR_DENSE;
#endif
}

/* Whether an n x n matrix of `columns` stored entries per column is too
 * large (said on stderr). */
static int too_large(const char *what, double n, double columns)
{
    double bytes = n * columns * (double)sizeof(sunrealtype);
    if (bytes <= DY_MATRIX_MAX_BYTES)
        return 0;
    fprintf(dy_messages(),
            "dynco: the %s Jacobian of %.0f unknowns would take %.1f GB, more than "
            "the %.0f GB dynco allows\n  hint: %s\n", what, n, bytes / 1e9,
            DY_MATRIX_MAX_BYTES / 1e9,
#ifdef DY_HAVE_KLU
            "use the sparse solver: --linear-solver klu");
#else
            "use the sparse solver: install KLU (sudo apt-get install libsuitesparse-dev), "
            "rebuild the model and run it with --linear-solver klu");
#endif
    return 1;
}

int dy_linear_refused(const dy_model *m, dy_linear_solver choice)
{
    double n = m->n_states;
    if (choice == DY_LINEAR_AUTO)
        choice = dy_linear_choice(m);
    if (choice == DY_LINEAR_DENSE)
        return too_large("dense", n, n);
    if (choice == DY_LINEAR_BAND)
        return too_large("band", n, band_columns(m));
#ifdef DY_HAVE_KLU
    if (!has_pattern(m)) {
        fputs("dynco: --linear-solver klu needs the model's analytic Jacobian, which "
              "this model does not have (it solves linear systems or large torn loops "
              "at run time)\n  hint: use --linear-solver dense or band\n", dy_messages());
        return 1;
    }
    return 0;
#else
    fputs("dynco: --linear-solver klu: this executable was built without KLU\n"
          "  hint: install it with `sudo apt-get install libsuitesparse-dev`, then "
          "rebuild the model (dynco links KLU when it finds it)\n", dy_messages());
    return 1;
#endif
}

static int create_dense(dy_sundials *s, sunindextype n)
{
    s->J = SUNDenseMatrix(n, n, s->ctx);
    if (s->J == NULL)
        return -1;
    s->ls = SUNLinSol_Dense(s->x, s->J, s->ctx);
    return s->ls == NULL ? -1 : 0;
}

static int create_band(dy_sundials *s, const dy_model *m, sunindextype n)
{
    sunindextype lower, upper;
    bandwidths(m, &lower, &upper);
    s->J = SUNBandMatrix(n, upper, lower, s->ctx);
    if (s->J == NULL)
        return -1;
    s->ls = SUNLinSol_Band(s->x, s->J, s->ctx);
    return s->ls == NULL ? -1 : 0;
}

#ifdef DY_HAVE_KLU
/* The model's pattern with every diagonal entry (dy_sparse_pattern); 0 or -1. */
static int sparse_with_diagonal(dy_sparse_pattern *p, const dy_model *m)
{
    int n = m->n_states, j, k;
    p->start = malloc((size_t)(n + 1) * sizeof *p->start);
    p->rows = malloc((size_t)(m->jac_nnz + n) * sizeof *p->rows);
    p->slot = malloc((size_t)(m->jac_nnz > 0 ? m->jac_nnz : 1) * sizeof *p->slot);
    if (p->start == NULL || p->rows == NULL || p->slot == NULL)
        return -1;
    p->nnz = 0;
    for (j = 0; j < n; ++j) {
        int diagonal = 0;
        p->start[j] = p->nnz;
        for (k = m->jac_column_start[j]; k < m->jac_column_start[j + 1]; ++k) {
            if (!diagonal && m->jac_row[k] >= j) {
                diagonal = 1;
                if (m->jac_row[k] > j)
                    p->rows[p->nnz++] = j;
            }
            p->slot[k] = (int)p->nnz;
            p->rows[p->nnz++] = m->jac_row[k];
        }
        if (!diagonal)
            p->rows[p->nnz++] = j;
    }
    p->start[n] = p->nnz;
    return 0;
}
#endif

static int create_klu(dy_sundials *s, const dy_model *m, sunindextype n)
{
#ifdef DY_HAVE_KLU
    if (sparse_with_diagonal(&s->sparse, m) != 0)
        return -1;
    s->J = SUNSparseMatrix(n, n, s->sparse.nnz, CSC_MAT, s->ctx);
    if (s->J == NULL)
        return -1;
    s->ls = SUNLinSol_KLU(s->x, s->J, s->ctx);
    return s->ls == NULL ? -1 : 0;
#else
    (void)s; (void)m; (void)n;
    return -1;
#endif
}

int dy_sundials_linear(dy_sundials *s, const dy_model *m, dy_linear_solver choice,
                       dy_callbacks *rs)
{
    sunindextype n = N_VGetLength(s->x);
    int flag;
    if (choice == DY_LINEAR_AUTO)
        choice = dy_linear_choice(m);
    if (dy_linear_refused(m, choice))
        return -1;
    flag = choice == DY_LINEAR_KLU    ? create_klu(s, m, n)
           : choice == DY_LINEAR_BAND ? create_band(s, m, n)
                                      : create_dense(s, n);
    if (flag == 0 && has_pattern(m)) {
        s->values = malloc((size_t)(m->jac_nnz > 0 ? m->jac_nnz : 1) * sizeof *s->values);
        flag = s->values == NULL ? -1 : 0;
    }
    rs->jac_values = s->values;
    rs->sparse = choice == DY_LINEAR_KLU ? &s->sparse : NULL;
    return flag;
}

const char *dy_linear_solver_name(const dy_sundials *s)
{
    if (s->J == NULL)
        return "none";
    switch (SUNMatGetID(s->J)) {
    case SUNMATRIX_BAND:
        return "band";
    case SUNMATRIX_SPARSE:
        return "klu";
    default:
        return "dense";
    }
}

/* The pattern's column starts and rows into a sparse matrix, which the
 * solver zeroes (indices too) before it asks for a Jacobian, and its
 * structural zeros. */
static void sparse_pattern(const dy_sparse_pattern *p, SUNMatrix J)
{
    sunindextype n = SUNSparseMatrix_Columns(J), k;
    sunindextype *start = SUNSparseMatrix_IndexPointers(J);
    sunindextype *rows = SUNSparseMatrix_IndexValues(J);
    sunrealtype *data = SUNSparseMatrix_Data(J);
    memcpy(start, p->start, (size_t)(n + 1) * sizeof *start);
    memcpy(rows, p->rows, (size_t)p->nnz * sizeof *rows);
    for (k = 0; k < p->nnz; ++k)
        data[k] = 0.0;
}

double *dy_jacobian_values(const dy_callbacks *rs, SUNMatrix J)
{
    (void)J;
    return rs->jac_values;
}

/* Records nonzero k, of column j, when it is not finite. */
static int check_nonzero(dy_callbacks *rs, int k, int j, double t, double value)
{
    if (isfinite(value))
        return 0;
    rs->fault_row = rs->m->jac_row[k];
    rs->fault_col = j;
    rs->fault_time = t;
    rs->fault_value = value;
    return 1;
}

int dy_jacobian_store(dy_callbacks *rs, SUNMatrix J, double t)
{
    const dy_model *m = rs->m;
    SUNMatrix_ID id = SUNMatGetID(J);
    const double *v = rs->jac_values;
    sunrealtype *data = id == SUNMATRIX_SPARSE ? SUNSparseMatrix_Data(J) : NULL;
    int j, k;
    if (id == SUNMATRIX_SPARSE)
        sparse_pattern(rs->sparse, J);
    else
        SUNMatZero(J);
    for (j = 0; j < m->n_states; ++j) {
        sunrealtype *column = id == SUNMATRIX_DENSE  ? SUNDenseMatrix_Column(J, j)
                              : id == SUNMATRIX_BAND ? SUNBandMatrix_Column(J, j)
                                                     : NULL;
        for (k = m->jac_column_start[j]; k < m->jac_column_start[j + 1]; ++k) {
            if (check_nonzero(rs, k, j, t, v[k]))
                return 1;
            if (id == SUNMATRIX_DENSE)
                column[m->jac_row[k]] = v[k];
            else if (id == SUNMATRIX_BAND)
                SM_COLUMN_ELEMENT_B(column, m->jac_row[k], j) = v[k];
            else
                data[rs->sparse->slot[k]] = v[k];
        }
    }
    return 0;
}

void dy_sundials_free(dy_sundials *s)
{
    free(s->values);
    free(s->sparse.start);
    free(s->sparse.rows);
    free(s->sparse.slot);
    if (s->ls)
        SUNLinSolFree(s->ls);
    if (s->J)
        SUNMatDestroy(s->J);
    if (s->x)
        N_VDestroy(s->x);
    if (s->ctx)
        SUNContext_Free(&s->ctx);
    memset(s, 0, sizeof *s);
}

/* The solver's messages are kept for the one-line failure report instead of
 * being printed as they happen. */
#if SUNDIALS_VERSION_MAJOR >= 7
static void error_callback(int line, const char *func, const char *file,
                           const char *msg, SUNErrCode code, void *user,
                           SUNContext ctx)
{
    (void)line; (void)func; (void)file; (void)code; (void)ctx;
    dy_keep_message(((dy_callbacks *)user)->message, msg);
}

int dy_keep_errors(SUNContext ctx, dy_callbacks *rs)
{
    if (SUNContext_ClearErrHandlers(ctx) != 0)
        return -1;
    return SUNContext_PushErrHandler(ctx, error_callback, rs) == 0 ? 0 : -1;
}
#else
void dy_error_handler(int code, const char *module, const char *function,
                      char *msg, void *user)
{
    (void)module; (void)function;
    if (code == SOLVER_WARNING)
        fprintf(dy_messages(), "dynco: warning: %s\n", msg);
    else
        dy_keep_message(((dy_callbacks *)user)->message, msg);
}
#endif

int dy_set_tolerances(void *mem, const dy_model *m, const dy_sundials *s,
                      const dy_options *o,
                      dy_scalar_tolerances scalar, dy_vector_tolerances vector)
{
    N_Vector abstol;
    sunrealtype *a;
    int i, flag;
    if (m->state_nominal == NULL)
        return scalar(mem, o->rtol, o->atol);
    abstol = N_VClone(s->x);
    if (abstol == NULL)
        return -1;
    a = NV_DATA_S(abstol);
    for (i = 0; i < m->n_states; ++i) {
        double nominal = fabs(m->state_nominal[i]);
        /* a zero or broken nominal must not make the tolerance zero */
        a[i] = o->atol * (isfinite(nominal) && nominal > 0.0 ? nominal : 1.0);
    }
    flag = vector(mem, o->rtol, abstol); /* copies abstol */
    N_VDestroy(abstol);
    return flag;
}

int dy_worst_local_error(void *mem, const dy_sundials *s, dy_counter steps,
                         dy_vector_getter weights, dy_vector_getter errors)
{
    N_Vector w = N_VClone(s->x), e = N_VClone(s->x);
    long taken = 0;
    int i, worst = -1;
    double largest = 0.0;
    if (w && e && steps(mem, &taken) == 0 && taken > 0 && weights(mem, w) == 0 &&
        errors(mem, e) == 0) {
        for (i = 0; i < (int)N_VGetLength(s->x); ++i) {
            double v = fabs(NV_Ith_S(w, i) * NV_Ith_S(e, i));
            if (v > largest || (isnan(v) && worst < 0)) {
                largest = v;
                worst = i;
            }
        }
    }
    if (w)
        N_VDestroy(w);
    if (e)
        N_VDestroy(e);
    return worst;
}

void dy_report_start(const dy_callbacks *rs, const char *what, double t,
                     char *flag_name)
{
    fprintf(dy_messages(), "dynco: %s at t = %.9g (%s)", what, t,
            flag_name ? flag_name : "unknown flag");
    free(flag_name);
    if (rs->message[0])
        fprintf(dy_messages(), ": %s", rs->message);
}

void dy_print_stats(void *mem, const dy_stats *g)
{
    long steps = 0, evals = 0, jac = 0, setups = 0, iters = 0, conv_fails = 0,
         err_fails = 0;
    int order = 0;
    sunrealtype h = 0.0;
    g->steps(mem, &steps);
    g->evaluations(mem, &evals);
    if (g->jacobians)
        g->jacobians(mem, &jac);
    g->setups(mem, &setups);
    g->iterations(mem, &iters);
    g->conv_fails(mem, &conv_fails);
    g->error_fails(mem, &err_fails);
    g->order(mem, &order);
    g->last_step(mem, &h);
    fprintf(dy_messages(),
            "dynco: steps %ld, %s evals %ld, jacobian evals %ld, "
            "linear setups %ld, nonlinear iters %ld, nonlinear conv fails %ld, "
            "error test fails %ld, last order %d, last step %g\n",
            steps, g->evals, evals, jac, setups, iters, conv_fails, err_fails,
            order, h);
    if (g->linear_solver) /* a driver without a linear solver leaves it NULL */
        fprintf(dy_messages(), "dynco: linear solver %s\n", g->linear_solver);
}
