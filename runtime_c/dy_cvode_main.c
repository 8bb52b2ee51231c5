/* dy_cvode_main.c - the simulation executable's main for an ODE model: the
 * command line, exit statuses and rows are dy_driver.h's, the run (output
 * grid, samples, events, the method `auto` picks) dy_ode.c's, on CVODE
 * (dy_cvode.c) or ARKODE (dy_arkode.c).
 *
 * Builds against SUNDIALS 6.x and 7.x (double precision).
 */
#include "dy_ode.h"

/* The stepper of an ODE's method: ARKODE for ERK, else CVODE. */
static int ode_stepper(dy_stepper *s, const dy_model *m, const dy_options *o, int method,
                       dy_callbacks *rs, double t0, const double *x0)
{
    return method == DY_METHOD_ERK ? dy_arkode_create(s, m, o, rs, t0, x0)
                                   : dy_cvode_create(s, m, o, method, rs, t0, x0);
}

int dy_driver_simulate(const dy_model *m, const dy_options *o, double *p, FILE *out)
{
    if (o->method != DY_METHOD_ADAMS && o->method != DY_METHOD_ERK && m->n_states > 0 &&
        dy_linear_refused(m, o->linear_solver))
        return DY_EXIT_USAGE;
    return dy_ode_simulate(m, o, p, out, ode_stepper);
}

/* the shared library (dy_library.c) has no main */
#ifndef DY_LIBRARY
int main(int argc, char **argv)
{
    return dy_driver_main(argc, argv, "SUNDIALS (CVODE, ARKODE)", dy_driver_simulate);
}
#endif
