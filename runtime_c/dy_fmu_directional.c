/* dy_fmu_directional.c - directional derivatives of an FMU instance (dy_fmu.h):
 * FMI's GetDirectionalDerivative for any unknowns (derivatives, outputs and
 * other recorded variables, states) and knowns (states, inputs).
 *
 * Derivatives with respect to states alone multiply the model's analytic
 * Jacobian (exact); every other pair is a sum over the knowns of central
 * difference quotients of the model's own functions, each known stepped by
 * its own scale, the torn loops' guesses kept as they were.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dy_driver.h"
#include "dy_fmu.h"

/* The relative step of a central difference quotient: the cube root of the
 * double epsilon, where truncation and rounding errors balance. */
#define CENTRAL_STEP 6.0554544523933395e-06

#define BIT(kind) (1u << (kind))
#define UNKNOWN_KINDS (BIT(DY_DERIVATIVE) | BIT(DY_RECORDED) | BIT(DY_STATE))
#define KNOWN_KINDS (BIT(DY_STATE) | BIT(DY_INPUT))

/* vr's variable if it is of one of the kinds, else NULL (logged). */
static const dy_variable *variable_of(dy_fmu *f, unsigned int vr, unsigned kinds,
                                      const char *role)
{
    const dy_variable *v = dy_fmu_variable(f, vr);
    if (v != NULL && !(kinds & BIT(v->kind))) {
        dy_fmu_error(f, "directional derivatives of %s: %s is not %s", f->m->name, v->name,
                     role);
        return NULL;
    }
    return v;
}

/* An error (logged) unless every variable is of the kinds; *all_of cleared unless
 * every one is of that kind. */
static dy_fmu_status check_all(dy_fmu *f, const unsigned int *vr, size_t n, unsigned kinds,
                               const char *role, dy_kind kind, int *all_of)
{
    size_t i;
    for (i = 0; i < n; ++i) {
        const dy_variable *v = variable_of(f, vr[i], kinds, role);
        if (v == NULL)
            return DY_FMU_ERROR;
        *all_of &= v->kind == kind;
    }
    return DY_FMU_OK;
}

/* J[row][column] from the model's nonzeros (dy_model.h: by compressed columns). */
static double jacobian_entry(const dy_model *m, const double *nonzeros, int row, int column)
{
    int k;
    for (k = m->jac_column_start[column]; k < m->jac_column_start[column + 1]; ++k)
        if (m->jac_row[k] == row)
            return nonzeros[k];
    return 0.0;
}

/* d(der x)/dx dv by the analytic Jacobian. */
static dy_fmu_status analytic(dy_fmu *f, const unsigned int *unknowns, size_t n_unknowns,
                              const unsigned int *knowns, size_t n_knowns, const double *seed,
                              double *sensitivity)
{
    const dy_model *m = f->m;
    size_t i, j;
    dy_clear_loops(m);
    dy_call_model(m->jac_d, m->jac, f->t, f->x, f->p, f->d, f->J);
    if (dy_fmu_loops_checked(f) != DY_FMU_OK)
        return DY_FMU_ERROR;
    for (i = 0; i < n_unknowns; ++i) {
        int row = dy_fmu_variable(f, unknowns[i])->slot;
        sensitivity[i] = 0.0;
        for (j = 0; j < n_knowns; ++j)
            sensitivity[i] += jacobian_entry(m, f->J, row, dy_fmu_variable(f, knowns[j])->slot) *
                              seed[j];
    }
    return DY_FMU_OK;
}

/* Where a known's value lives, and the scale of its step. */
static double *known_value(dy_fmu *f, const dy_variable *v, double *scale)
{
    const dy_model *m = f->m;
    double *at = v->kind == DY_STATE ? &f->x[v->slot] : &f->p[m->n_params + v->slot];
    double nominal = v->kind == DY_STATE && m->state_nominal ? m->state_nominal[v->slot] : 1.0;
    *scale = fabs(*at) > fabs(nominal) ? fabs(*at) : fabs(nominal);
    return at;
}

/* The unknowns with the known at `at` set to value. */
static dy_fmu_status unknowns_at(dy_fmu *f, double *at, double value,
                                 const unsigned int *unknowns, size_t n, double *values)
{
    size_t i;
    *at = value;
    f->xdot_valid = f->y_valid = 0;
    for (i = 0; i < n; ++i)
        if (dy_fmu_get(f, unknowns[i], &values[i]) != DY_FMU_OK)
            return DY_FMU_ERROR;
    return DY_FMU_OK;
}

/* Adds seed (u(known + h) - u(known - h)) / 2h for each known to sensitivity;
 * work: [2 n_unknowns]. */
static dy_fmu_status differences(dy_fmu *f, const unsigned int *unknowns, size_t n_unknowns,
                                 const unsigned int *knowns, size_t n_knowns,
                                 const double *seed, double *sensitivity, double *work)
{
    double *up = work, *down = work + n_unknowns;
    size_t i, j;
    for (j = 0; j < n_knowns; ++j) {
        double scale, *at, saved, above, below;
        dy_fmu_status status;
        if (seed[j] == 0.0)
            continue;
        at = known_value(f, dy_fmu_variable(f, knowns[j]), &scale);
        saved = *at;
        above = saved + CENTRAL_STEP * scale;
        below = saved - CENTRAL_STEP * scale;
        status = unknowns_at(f, at, above, unknowns, n_unknowns, up);
        if (status == DY_FMU_OK)
            status = unknowns_at(f, at, below, unknowns, n_unknowns, down);
        *at = saved;
        if (status != DY_FMU_OK)
            return DY_FMU_ERROR;
        for (i = 0; i < n_unknowns; ++i)
            sensitivity[i] += seed[j] * (up[i] - down[i]) / (above - below);
    }
    return DY_FMU_OK;
}

/* The difference quotients, the torn loops' guesses and the instance's values left as
 * they were. */
static dy_fmu_status numeric(dy_fmu *f, const unsigned int *unknowns, size_t n_unknowns,
                             const unsigned int *knowns, size_t n_knowns, const double *seed,
                             double *sensitivity)
{
    const dy_model *m = f->m;
    size_t ng = (size_t)m->n_loop_guesses, nl = (size_t)m->n_loops;
    double *work = malloc((2 * n_unknowns + ng + 1) * sizeof *work);
    int *solved = malloc((nl + 1) * sizeof *solved);
    dy_fmu_status status = DY_FMU_ERROR;
    if (work == NULL || solved == NULL) {
        dy_fmu_error(f, "%s: out of memory", m->name);
    } else {
        memcpy(work + 2 * n_unknowns, f->guess, ng * sizeof *work);
        memcpy(solved, f->solved, nl * sizeof *solved);
        memset(sensitivity, 0, n_unknowns * sizeof *sensitivity);
        status = differences(f, unknowns, n_unknowns, knowns, n_knowns, seed, sensitivity,
                             work);
        memcpy(f->guess, work + 2 * n_unknowns, ng * sizeof *work);
        memcpy(f->solved, solved, nl * sizeof *solved);
        f->xdot_valid = f->y_valid = 0;
    }
    free(work);
    free(solved);
    return status;
}

dy_fmu_status dy_fmu_directional(dy_fmu *f, const unsigned int *unknowns, size_t n_unknowns,
                                 const unsigned int *knowns, size_t n_knowns,
                                 const double *dv_known, double *dv_unknown)
{
    int by_jacobian = 1;
    if (check_all(f, unknowns, n_unknowns, UNKNOWN_KINDS,
                  "a derivative, a recorded variable or a state", DY_DERIVATIVE,
                  &by_jacobian) != DY_FMU_OK ||
        check_all(f, knowns, n_knowns, KNOWN_KINDS, "a state or an input", DY_STATE,
                  &by_jacobian) != DY_FMU_OK)
        return DY_FMU_ERROR;
    if (by_jacobian && (f->m->jac != NULL || f->m->jac_d != NULL))
        return analytic(f, unknowns, n_unknowns, knowns, n_knowns, dv_known, dv_unknown);
    return numeric(f, unknowns, n_unknowns, knowns, n_knowns, dv_known, dv_unknown);
}
