/* A method's table and what the methods share; internal to model/swim_ode*.c.
 *
 * A method provides, as GSL's step types do: its name and order, alloc and
 * free of its private state, one accepted step, dense output (one
 * component cheaply, the whole state at the method's accuracy) and
 * truncation of the last step at an event. Its state holds nothing from
 * one accepted step to the next that the step does not set again, so a
 * reset (swim_ode_reset) needs nothing from the method. The
 * helpers below (swim_ode_common.c) are the same for every method: the
 * error norm, the starting step, landing on t_stop, the bookkeeping of an
 * accepted step. */
#ifndef SWIM_ODE_METHOD_H
#define SWIM_ODE_METHOD_H

#include "swim_ode.h"

struct swim_ode_type {
    const char *name;
    int order;
    swim_status (*alloc)(swim_ode *ode);
    swim_status (*step)(swim_ode *ode, double t_stop);
    double (*dense1)(const swim_ode *ode, int i, double t);
    swim_status (*dense)(swim_ode *ode, double t, double *out);
    swim_status (*truncate)(swim_ode *ode, double t_end);
    void (*free)(swim_ode *ode);
};

extern const swim_ode_type swim_ode_type_rk8pd;
extern const swim_ode_type swim_ode_type_dopri5;

/* f = rhs(t, y), counted; SWIM_ERR_NONFINITE if it fails or is not finite. */
swim_status swim_ode_eval(swim_ode *ode, double t, const double *y, double *f);
int swim_ode_all_finite(const double *v, int n);

/* The weighted RMS norm of v (swim_ode.h), scaled by y0 and y1. */
double swim_ode_norm(const swim_ode *ode, const double *v, const double *y0,
                     const double *y1);

/* Checks the request and makes f and the trial step ready; *span = t_stop - t. */
swim_status swim_ode_step_prologue(swim_ode *ode, double t_stop, double *span);

/* The trial step *h, landing on t_stop exactly (stretched by up to 1 %
 * rather than leave a sliver behind); *last says it lands. Fails with
 * SWIM_ERR_STEP_UNDERFLOW below round-off. */
swim_status swim_ode_trial_step(const swim_ode *ode, double span, double *h, int *last);

/* Bookkeeping of an accepted step from t to t_new of size h. */
void swim_ode_accept(swim_ode *ode, double t, double h, double t_new,
                     double h_next, int last);

#endif
