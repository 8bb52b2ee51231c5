/* dy_ida_main.c - the simulation executable's main for a DAE model: the
 * command line, exit statuses and rows are dy_driver.h's, the run (output
 * grid, samples, events) dy_ode.c's, on IDA (dy_ida.c), which integrates
 * F(t, x, x') = 0 by BDF and makes the algebraic unknowns consistent with
 * IDACalcIC at the start and after every sample and event.
 *
 * Builds against SUNDIALS 6.x and 7.x (double precision).
 */
#include <stdio.h>

#include "dy_ode.h"

int dy_driver_simulate(const dy_model *m, const dy_options *o, double *p, FILE *out)
{
    dy_options bdf;
    if (o->method == DY_METHOD_ADAMS || o->method == DY_METHOD_ERK) {
        fprintf(dy_messages(), "dynco: %s: IDA integrates by BDF only; use --bdf\n",
                o->method == DY_METHOD_ADAMS ? "--adams" : "--erk");
        return DY_EXIT_USAGE;
    }
    if (dy_linear_refused(m, o->linear_solver))
        return DY_EXIT_USAGE;
    bdf = *o; /* auto has nothing to choose on a DAE */
    bdf.method = DY_METHOD_BDF;
    return dy_ode_simulate(m, &bdf, p, out, dy_ida_create);
}

/* the shared library (dy_library.c) has no main */
#ifndef DY_LIBRARY
int main(int argc, char **argv)
{
    return dy_driver_main(argc, argv, "IDA", dy_driver_simulate);
}
#endif
