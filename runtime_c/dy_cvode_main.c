/* dy_cvode_main.c - the simulation executable's main for an ODE model: the
 * command line, exit statuses and rows are dy_driver.h's, the run (output
 * grid, samples, events, the method `auto` picks) dy_ode.c's, on CVODE
 * (dy_cvode.c) or ARKODE (dy_arkode.c).
 *
 * Builds against SUNDIALS 6.x and 7.x (double precision).
 */
#include "dy_driver.h"

/* the shared library (dy_library.c) has no main */
#ifndef DY_LIBRARY
int main(int argc, char **argv)
{
    return dy_driver_main(argc, argv, "SUNDIALS (CVODE, ARKODE)", dy_driver_simulate);
}
#endif
