/* Dormand-Prince 5(4) with FSAL and 4th-order dense output, on fixed-size
 * arrays (no allocation), for systems of at most SWIM_ODE_MAX_DIM states.
 *
 * Error control: a step is accepted when the weighted RMS norm of the
 * embedded error estimate is at most 1,
 *
 *     sqrt( 1/n sum_i ( e_i / (atol + rtol max(|y0_i|, |y1_i|)) )^2 ) <= 1,
 *
 * so rtol is the relative local error per step and atol the absolute floor
 * (in the units of each state). The global error grows with the number of
 * steps; tests measure it, they do not assume it.
 *
 * Step-size control is Hairer's PI controller (beta = 0.04); the first step
 * comes from Hairer's starting-step estimate. The caller owns breakpoints:
 * swim_ode_step never steps past t_stop and lands on it exactly. */
#ifndef SWIM_ODE_H
#define SWIM_ODE_H

#include "swim_status.h"

#define SWIM_ODE_MAX_DIM 10

/* Returns 0 on success, nonzero to abort the integration. */
typedef int (*swim_ode_rhs)(double t, const double *y, double *dydt, void *ctx);

typedef struct {
    long steps;          /* accepted steps */
    long rejected;       /* rejected steps */
    long rhs_evals;      /* right-hand-side evaluations */
} swim_ode_counts;

typedef struct {
    int n;
    swim_ode_rhs rhs;
    void *ctx;
    double rtol, atol;
    double h_max;        /* 0: unlimited */

    double t, h;         /* current time, next trial step */
    double y[SWIM_ODE_MAX_DIM];
    double f[SWIM_ODE_MAX_DIM];     /* f(t, y): first stage of the next step */
    int f_valid;
    double err_old;

    /* Dense output over the last accepted step [t_prev, t]. */
    double t_prev, h_prev;
    double cont[5][SWIM_ODE_MAX_DIM];

    swim_ode_counts counts;
} swim_ode;

void swim_ode_init(swim_ode *ode, int n, swim_ode_rhs rhs, void *ctx,
                   double rtol, double atol);

/* Restarts at (t, y): the right-hand side may have changed (an event or a
 * breakpoint), so f is recomputed. The last step size is kept as a guess. */
swim_status swim_ode_restart(swim_ode *ode, double t, const double *y);

/* One accepted step towards t_stop (> t). On return ode->t, ode->y hold the
 * new point (ode->t == t_stop exactly when the step reached it) and the dense
 * output covers [t_prev, t]. */
swim_status swim_ode_step(swim_ode *ode, double t_stop);

/* Dense output of component i (or of all, into out) at t in [t_prev, t]. */
double swim_ode_dense1(const swim_ode *ode, int i, double t);
void swim_ode_dense(const swim_ode *ode, double t, double *out);

#endif
