/* dy_nvector.h - faster operations for a serial N_Vector (dy_nvector.c). */
#ifndef DY_NVECTOR_H
#define DY_NVECTOR_H

#include <nvector/nvector_serial.h>

/* Replaces v's hot operations (linear sums, scaling, norms) by the runtime's,
 * which compute the same numbers; the vectors CVODE, ARKODE and IDA clone
 * from v inherit them. */
void dy_fast_vector(N_Vector v);

#endif
