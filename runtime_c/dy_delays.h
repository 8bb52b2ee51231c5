/* dy_delays.h - the simulation's delay lines (dy_delays.c), over dy_delay.h. */
#ifndef DY_DELAYS_H
#define DY_DELAYS_H

#include "dy_delay.h"
#include "dy_model.h"
#include "dy_ode.h"

/* Every line's T checked (positive, at most T_max), its history cleared and
   the start recorded; 0 or an exit status with a message. */
int dy_delays_start(const dy_model *m, double t, const double *x, const double *p,
                    const double *d);
void dy_delays_free(const dy_model *m);
/* dy_ode_step_to for a model with delay lines: one step at a time, each
   recorded, landing on t and on the lines' discontinuities. */
int dy_delays_step_to(dy_stepper *s, double t, double stop, double *tret);

#endif
