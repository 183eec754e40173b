/* What the two methods of swim_ode share, and what each provides; internal
 * to model/swim_ode*.c. */
#ifndef SWIM_ODE_METHOD_H
#define SWIM_ODE_METHOD_H

#include "swim_ode.h"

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

swim_status swim_dopri5_step(swim_ode *ode, double t_stop);
double swim_dopri5_dense1(const swim_ode *ode, int i, double t);

swim_status swim_rk8pd_alloc(swim_ode *ode);
void swim_rk8pd_free(swim_ode *ode);
swim_status swim_rk8pd_step(swim_ode *ode, double t_stop);
double swim_rk8pd_dense1(const swim_ode *ode, int i, double t);
swim_status swim_rk8pd_dense(swim_ode *ode, double t, double *out);
swim_status swim_rk8pd_truncate(swim_ode *ode, double t_end);

#endif
